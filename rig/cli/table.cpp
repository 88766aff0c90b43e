#include "table.h"

#include <algorithm>
#include <cctype>

namespace rig::cli {

namespace {

bool looks_numeric(const std::string& cell) {
  return !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell.back())) != 0) &&
         (std::isdigit(static_cast<unsigned char>(cell.front())) != 0 || cell.front() == '-' ||
          cell.front() == '+');
}

}  // namespace

void Table::print(std::ostream& out) const {
  std::vector<size_t> width(header_.size(), 0);
  for (size_t c = 0; c < header_.size(); ++c) width[c] = header_[c].size();
  for (const auto& row : rows_)
    for (size_t c = 0; c < row.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], row[c].size());

  auto print_row = [&](const std::vector<std::string>& row, bool header) {
    for (size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      const std::string pad(width[c] - cell.size(), ' ');
      if (c) out << "  ";
      if (!header && looks_numeric(cell)) out << pad << cell;
      else if (c + 1 < width.size()) out << cell << pad;
      else out << cell;
    }
    out << '\n';
  };
  print_row(header_, true);
  for (const auto& row : rows_) print_row(row, false);
}

}  // namespace rig::cli
