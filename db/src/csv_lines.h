// A CSV file's physical lines through one buffer of fixed size, private to db/: the import
// streams its file (issue 25) instead of holding it whole (70 MB at 10^6 readings, and every
// page of it a fresh one to fault in).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sha256.h"

namespace rig::db {

// Where the bytes come from, piece by piece: a file (or a pipe, a device) or bytes in memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Up to `size` bytes into `out`; 0 at the end. Throws InputError when the source fails.
  virtual std::size_t read(char* out, std::size_t size) = 0;
  // Whether opening it again gives the same bytes (a regular file, memory; not a pipe).
  virtual bool reopens() const = 0;
};

// Opens the source again from its first byte, for each pass that needs it (a repeated label's
// text is read back from the file rather than kept for every reading).
using OpenSource = std::function<std::unique_ptr<ByteSource>()>;

// Throws InputError (file:0:0) for a directory, a file that cannot be opened, and a regular file
// of more than kMaxCsvBytes.
OpenSource file_source(const std::filesystem::path& file);
OpenSource memory_source(std::string_view bytes);  // the bytes must outlive every source

class LineReader {
 public:
  // `digest`, when given, receives every byte read. A BOM at the start is not part of line 1.
  LineReader(std::unique_ptr<ByteSource> source, std::string name, Sha256* digest = nullptr);

  // The next physical line without its '\n', valid until the next call; false at the end.
  // Throws InputError for a line longer than kMaxCsvLineBytes (/dev/zero), and once more than
  // kMaxCsvBytes have come (a pipe or a device that never ends).
  bool next(std::string_view* line);
  int number() const { return number_; }           // 1-based, of the line last returned
  bool terminated() const { return terminated_; }  // it ended with '\n' (else: the file did)

 private:
  bool fill();  // more bytes after [begin_, end_), moved to the front; false at the end

  std::unique_ptr<ByteSource> source_;
  std::string name_;
  Sha256* digest_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0, total_ = 0;
  bool at_end_ = false, first_ = true, terminated_ = false;
  int number_ = 0;
};

}  // namespace rig::db
