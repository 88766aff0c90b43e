// The central store's lossless packing of a reading block's doubles (encoding 'decimal',
// schema v9), private to db/. Imported readings come from decimal text: a column of a block
// (every reading's phi, or every meas_x) is then integers q over one power of ten, q / 10^e,
// and its q span far fewer than 64 bits (0.0001 degrees over 360 degrees is 22 bits; 0.001 nT
// over 10^5 nT is 27). 10^5 readings pack from 7.2 MB to about 2.9 MB, and a push of them
// costs the server in proportion (TOAST chunks, WAL, relation extension).
//
// The packed bytes, for each of the block's `stride` columns in the layout's order:
//   1 byte   e: the column's scale, 0 to 18; or 255: the column is raw (below)
//   1 byte   w: bits a value, 0 to 63
//   8 bytes  base: the least q, a little-endian two's complement int64
//   ceil(count * w / 8) bytes: q - base of each reading in w bits, least significant first,
//            packed from the first byte's lowest bit on
// A raw column is the 255 byte and the column's doubles, 8 little-endian bytes each. A column
// is packed only if every value decodes to its own bits again ((double) q / 10^e, an IEEE
// division), so NaN, infinities, -0.0 and values of no decimal form leave it raw.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace rig::db::blocks {

// `f64` holds count * stride little-endian doubles, reading by reading (reading_blocks.h).
std::vector<std::byte> pack_decimal(std::span<const std::byte> f64, std::size_t count,
                                    std::size_t stride);

// The f64 layout again, bit for bit. Throws Error (SQLITE_CORRUPT) for bytes that are not a
// packing of count * stride values: a bad scale or width, too few or too many bytes.
std::vector<std::byte> unpack_decimal(std::span<const std::byte> packed, std::size_t count,
                                      std::size_t stride);

}  // namespace rig::db::blocks
