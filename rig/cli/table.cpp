#include "table.h"

#include <algorithm>
#include <cctype>

#include "rig/app/common/text_escape.h"

namespace rig::cli {

namespace {

bool looks_numeric(const std::string& cell) {
  return !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell.back())) != 0) &&
         (std::isdigit(static_cast<unsigned char>(cell.front())) != 0 || cell.front() == '-' ||
          cell.front() == '+');
}

void widen(std::vector<size_t>& width, const std::vector<std::string>& row) {
  for (size_t c = 0; c < row.size() && c < width.size(); ++c)
    width[c] = std::max(width[c], row[c].size());
}

void print_row(std::ostream& out, const std::vector<size_t>& width,
               const std::vector<std::string>& row, bool header) {
  for (size_t c = 0; c < width.size(); ++c) {
    const std::string cell = c < row.size() ? row[c] : "";
    const std::string pad(width[c] - std::min(width[c], cell.size()), ' ');
    if (c) out << "  ";
    if (!header && looks_numeric(cell))
      out << pad << cell;
    else if (c + 1 < width.size())
      out << cell << pad;
    else
      out << cell;
  }
  out << '\n';
}

std::vector<size_t> header_widths(const std::vector<std::string>& header) {
  std::vector<size_t> width(header.size(), 0);
  for (size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  return width;
}

void escape_cells(std::vector<std::string>& row) {
  for (std::string& cell : row)
    if (!app::terminal_safe(cell)) cell = app::terminal_text(cell);
}

}  // namespace

void Table::add(std::vector<std::string> row) {
  escape_cells(row);
  rows_.push_back(std::move(row));
}

void Table::print(std::ostream& out) const {
  std::vector<size_t> width = header_widths(header_);
  for (const auto& row : rows_) widen(width, row);
  print_row(out, width, header_, true);
  for (const auto& row : rows_) print_row(out, width, row, false);
}

StreamingTable::StreamingTable(std::vector<std::string> header, std::ostream& out,
                               std::size_t batch)
    : header_(std::move(header)),
      out_(out),
      batch_(std::max<std::size_t>(batch, 1)),
      width_(header_widths(header_)) {}

void StreamingTable::add(std::vector<std::string> row) {
  escape_cells(row);
  rows_.push_back(std::move(row));
  if (rows_.size() >= batch_) flush();
}

void StreamingTable::flush() {
  for (const auto& row : rows_) widen(width_, row);
  if (!header_printed_) print_row(out_, width_, header_, true);
  header_printed_ = true;
  for (const auto& row : rows_) print_row(out_, width_, row, false);
  rows_.clear();
}

void StreamingTable::finish() { flush(); }

}  // namespace rig::cli
