// A placement hint for the few buffers that grow with the readings (the pairs, the fit's
// columns, the per-reading results), shared by the solver and the store. Not maths and not
// I/O: it changes no byte of a result.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>

namespace rig::solver {

// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with transparent
// huge pages, before the buffer is first written. On a VM a first touch of a 4 KiB page costs
// about 10 us (a fit of 10^6 readings touched 90 000 of them, most of its time); the machine's
// THP setting is usually `madvise`, which needs this call (glibc's malloc makes it only when
// GLIBC_TUNABLES asks). Only a hint: its failure (no THP, a small buffer) changes nothing.
// Call it after the buffer is allocated and before it is first written.
inline void advise_huge_pages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 2 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace rig::solver
