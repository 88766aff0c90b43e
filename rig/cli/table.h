// A plain text table for people: columns padded to their widest cell, numbers right-aligned.
// Every cell is shown as app::terminal_text() makes it: a stored label or serial cannot send
// a terminal an escape sequence (issue 24).
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace rig::cli {

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row);  // each cell through app::terminal_text
  void print(std::ostream& out) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// The same table printed as it goes, for listings of any length (`rig show` of 10^6 steps):
// the widths come from the first `batch` rows, and a wider cell later widens its column from
// there on, so that memory is that of `batch` rows.
class StreamingTable {
 public:
  StreamingTable(std::vector<std::string> header, std::ostream& out, std::size_t batch = 1000);
  void add(std::vector<std::string> row);
  void finish();  // the rows left (and the header of a table without rows)

 private:
  void flush();
  std::vector<std::string> header_;
  std::ostream& out_;
  std::size_t batch_;
  std::vector<std::size_t> width_;
  bool header_printed_ = false;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace rig::cli
