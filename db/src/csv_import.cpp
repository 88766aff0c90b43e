// `rig import`: the reading CSV of DESIGN.md, checked whole before anything is written.
//
// Practicalities accepted: a UTF-8 byte-order mark, CRLF line endings, whitespace around
// fields, blank lines, '#' comment lines, header names in any order and any case, a leading
// '+' on numbers. Refused: unknown columns (a typo would otherwise drop data silently),
// quoted fields (no label needs them; a half-supported CSV dialect is worse than none).
//
// Positions in InputError: lines are the file's physical lines (1-based, comments and blank
// lines counted); columns are 1-based field indices. A missing header column is reported on
// the header line with column 0 (the header as a whole is at fault). A row with too few or too
// many fields names the first missing or the first extra field. "No readings" is a problem of
// the whole file: line 0, and what() is then "file: what".
#include "rig/db/csv_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <system_error>

#include "labels.h"
#include "rig/db/label_rule.h"
#include "rig/solver/huge_pages.h"
#include "sha256.h"

namespace rig::db {
namespace {

enum Column {
  kLabel,
  kSet,
  kPhi,
  kGamma,
  kTheta,
  kRefX,
  kRefY,
  kRefZ,
  kRefTotal,
  kMeasX,
  kMeasY,
  kMeasZ,
  kColumnCount
};

constexpr std::array<std::string_view, kColumnCount> kColumnNames = {
    "label", "set",   "phi_deg",   "gamma_deg", "theta_deg", "ref_x",
    "ref_y", "ref_z", "ref_total", "meas_x",    "meas_y",    "meas_z"};

struct Line {
  int number = 0;  // 1-based physical line
  std::string_view text;
};

// Field index (0-based) of each column in the file, -1 when absent.
struct Header {
  std::array<int, kColumnCount> field{};
  std::vector<Column> column_at;  // inverse of `field`
  size_t count = 0;               // fields per row
  bool scalar = false;            // ref_total instead of ref_x, ref_y, ref_z
};

std::string_view trim(std::string_view s) {
  const auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string read_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(file.string(), 0, 0, "is a directory, not a CSV file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, 0, "cannot open file");
  // One read into a buffer of the file's size: a stringstream of the whole file copied it
  // twice (a quarter of an import of 10^6 readings). Then whatever is left: a pipe has no size,
  // and a file may grow while it is read.
  std::string bytes;
  const auto size = std::filesystem::file_size(file, ec);
  const std::string too_long = "is more than " + std::to_string(kMaxCsvBytes >> 20) +
                               " MiB, more than an import reads (10^6 readings are about 70 MB)";
  if (!ec && size > kMaxCsvBytes) throw InputError(file.string(), 0, 0, too_long);
  if (!ec && size > 0) {
    bytes.reserve(static_cast<std::size_t>(size));
    solver::advise_huge_pages(bytes.data(), bytes.capacity());
    bytes.resize(static_cast<std::size_t>(size));
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  }
  std::array<char, 1 << 16> piece;
  while (in.read(piece.data(), piece.size()) || in.gcount() > 0) {
    bytes.append(piece.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxCsvBytes) throw InputError(file.string(), 0, 0, too_long);
  }
  if (in.bad()) throw InputError(file.string(), 0, 0, "cannot read file");
  return bytes;
}

// The lines that carry data: without the BOM, line endings, blank lines and comments.
std::vector<Line> content_lines(std::string_view bytes) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (bytes.substr(0, kBom.size()) == kBom) bytes.remove_prefix(kBom.size());
  std::vector<Line> lines;
  // At most a line a newline; the bytes were read, so this reserves for the real count only.
  lines.reserve(static_cast<std::size_t>(std::count(bytes.begin(), bytes.end(), '\n')) + 1);
  solver::advise_huge_pages(lines.data(), lines.capacity() * sizeof(Line));
  int number = 0;
  while (!bytes.empty()) {
    const size_t end = bytes.find('\n');
    const std::string_view text = bytes.substr(0, end);
    bytes.remove_prefix(end == std::string_view::npos ? bytes.size() : end + 1);
    ++number;
    const std::string_view content = trim(text);  // also drops the '\r' of CRLF
    if (content.empty() || content.front() == '#') continue;
    lines.push_back({number, content});
  }
  return lines;
}

// Into `fields`, whose capacity is kept from row to row: a million rows, no allocation each.
void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  while (true) {
    const size_t comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  split_fields(line, fields);
  return fields;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// The labels in row order, as views into the file's bytes (which outlive the parse).
using Labels = std::vector<std::string_view>;

// Digits of a number's mantissa: what a file cut mid-number loses.
int mantissa_digits(std::string_view text) {
  int digits = 0;
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    digits += std::isdigit(static_cast<unsigned char>(c)) ? 1 : 0;
  }
  return digits;
}

bool is_angle(int column) { return column == kPhi || column == kGamma || column == kTheta; }

class Parser {
 public:
  Parser(std::string file, const CsvLimits& limits) : file_(std::move(file)), limits_(limits) {}

  [[noreturn]] void fail(int line, int column, const std::string& what) const {
    throw InputError(file_, line, column, what);
  }

  // The line's fields, in a buffer reused from row to row (valid until the next call).
  const std::vector<std::string_view>& fields(const Line& line) const {
    split_fields(line.text, fields_);
    if (line.text.find('"') == std::string_view::npos) return fields_;
    for (size_t i = 0; i < fields_.size(); ++i) {
      if (fields_[i].find('"') != std::string_view::npos) {
        fail(line.number, static_cast<int>(i) + 1, "quoted fields are not supported");
      }
    }
    return fields_;
  }

  Header header(const Line& line) const {
    Header h;
    h.field.fill(-1);
    const std::vector<std::string_view> names = fields(line);
    h.count = names.size();
    h.column_at.resize(h.count);
    for (size_t i = 0; i < names.size(); ++i) {
      const int column = static_cast<int>(i) + 1;
      const std::string name = lower(names[i]);
      if (name.empty()) fail(line.number, column, "empty column name");
      const auto known = std::find(kColumnNames.begin(), kColumnNames.end(), name);
      if (known == kColumnNames.end()) {
        std::string accepted;  // what the header may name, so that a typo is fixed at once
        for (std::string_view known_name : kColumnNames)
          accepted += (accepted.empty() ? "" : ", ") + std::string(known_name);
        fail(line.number, column,
             "unknown column '" + std::string(names[i]) + "' (the columns: " + accepted + ")");
      }
      int& slot = h.field[static_cast<size_t>(known - kColumnNames.begin())];
      if (slot >= 0) {
        fail(line.number, column,
             "duplicate column '" + name + "' (first at column " + std::to_string(slot + 1) + ")");
      }
      slot = static_cast<int>(i);
    }
    check_columns(line, h);
    h.scalar = h.field[kRefTotal] >= 0;
    for (size_t c = 0; c < kColumnCount; ++c) {
      if (h.field[c] >= 0) h.column_at[static_cast<size_t>(h.field[c])] = static_cast<Column>(c);
    }
    return h;
  }

  // One reading; its label is added to `labels` when its field is reached. Fields are checked
  // left to right, so that the first problem reported is the leftmost one.
  solver::ReadingPair row(const Line& line, const Header& h, Labels& labels) const {
    const auto& values = fields(line);
    if (values.size() != h.count) {
      const int column = static_cast<int>(std::min(values.size(), h.count)) + 1;
      fail(line.number, column,
           "expected " + std::to_string(h.count) + " fields as in the header, found " +
               std::to_string(values.size()));
    }
    std::string label;
    solver::ReadingSet set = solver::ReadingSet::kFit;
    std::array<double, kColumnCount> number{};
    for (size_t i = 0; i < values.size(); ++i) {
      const int column = static_cast<int>(i) + 1;
      const Column c = h.column_at[i];
      if (c == kLabel) {
        label = check_label(line, column, values[i], labels);
      } else if (c == kSet) {
        set = check_set(line, column, values[i]);
      } else {
        number[c] = parse_number(line, column, c, values[i]);
      }
    }
    const solver::Attitude attitude{number[kPhi], number[kGamma], number[kTheta]};
    const solver::Vec3 measured(number[kMeasX], number[kMeasY], number[kMeasZ]);
    if (h.scalar) {
      if (number[kRefTotal] <= 0) {
        fail(line.number, h.field[kRefTotal] + 1, "ref_total must be positive");
      }
      return solver::make_scalar_pair(label, set, attitude, number[kRefTotal], measured);
    }
    const solver::Vec3 reference(number[kRefX], number[kRefY], number[kRefZ]);
    return solver::make_vector_pair(label, set, attitude, reference, measured);
  }

 private:
  void check_columns(const Line& line, const Header& h) const {
    const bool any_vector = h.field[kRefX] >= 0 || h.field[kRefY] >= 0 || h.field[kRefZ] >= 0;
    if (any_vector && h.field[kRefTotal] >= 0) {
      fail(line.number, h.field[kRefTotal] + 1,
           "both ref_total and ref_x/ref_y/ref_z given; use one reference form");
    }
    for (int c = 0; c < kColumnCount; ++c) {
      if (h.field[static_cast<size_t>(c)] >= 0 || c == kRefTotal) continue;
      if (!any_vector && h.field[kRefTotal] >= 0 && (c == kRefX || c == kRefY || c == kRefZ)) {
        continue;
      }
      std::string what = "missing column " + std::string(kColumnNames[static_cast<size_t>(c)]);
      if (c == kRefX && !any_vector) what += " (or ref_total)";
      fail(line.number, 0, what);
    }
  }

  // Empty and invalid labels here; repeated ones by parse_reading_csv_bytes, over all of them.
  std::string check_label(const Line& line, int column, std::string_view text,
                          std::vector<std::string_view>& labels) const {
    if (const auto problem = label_problem(text)) fail(line.number, column, "label " + *problem);
    labels.push_back(text);
    return std::string(text);
  }

  solver::ReadingSet check_set(const Line& line, int column, std::string_view text) const {
    if (equal_ignoring_case(text, "fit")) return solver::ReadingSet::kFit;  // the common case
    const auto set = solver::reading_set_from_string(lower(text));
    if (!set) {
      fail(line.number, column, "unknown set '" + std::string(text) + "' (expected fit or test)");
    }
    return *set;
  }

  // The whole field must be a finite number.
  double parse_number(const Line& line, int column, Column c, std::string_view text) const {
    const std::string_view name = kColumnNames[static_cast<size_t>(c)];
    if (text.empty()) fail(line.number, column, std::string(name) + ": empty value");
    std::string_view digits = text;
    if (digits.front() == '+') digits.remove_prefix(1);  // from_chars refuses a leading '+'
    double value = 0;
    const char* end = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
    const bool sign_twice = digits.size() < text.size() && !digits.empty() &&
                            (digits.front() == '-' || digits.front() == '+');
    if (ec == std::errc::result_out_of_range) {
      fail(line.number, column,
           std::string(name) + ": '" + std::string(text) + "' is out of range");
    }
    if (ec != std::errc() || ptr != end || sign_twice) {
      fail(line.number, column,
           std::string(name) + ": '" + std::string(text) + "' is not a number");
    }
    if (!std::isfinite(value)) {
      fail(line.number, column, std::string(name) + ": '" + std::string(text) + "' is not finite");
    }
    const double limit = is_angle(c) ? limits_.max_angle_deg : limits_.max_field_nT;
    if (std::abs(value) > limit) {
      fail(line.number, column,
           std::string(name) + ": '" + std::string(text) + "' is outside +-" + format_limit(limit) +
               (is_angle(c) ? " degrees" : " nT") + " (a unit or typing mistake?)");
    }
    return value;
  }

  static std::string format_limit(double limit) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", limit);
    return text;
  }

  std::string file_;
  CsvLimits limits_;
  mutable std::vector<std::string_view> fields_;
};

// A file that ends without a newline may have been cut mid-number (a copy or download that
// stopped): the last row then still parses, with a shorter last value. Refused when that value
// has fewer digits than every other value of its column; a complete one only needs the newline.
void check_not_cut_off(const std::string& name, std::string_view bytes,
                       const std::vector<Line>& lines, const Header& header) {
  if (bytes.empty() || bytes.back() == '\n' || lines.size() < 3) return;
  const Line& last = lines.back();
  const std::size_t after =
      static_cast<std::size_t>(last.text.data() - bytes.data()) + last.text.size();
  if (bytes.substr(after).find('\n') != std::string_view::npos) return;  // a comment came last
  const std::size_t field = header.count - 1;
  const Column column = header.column_at[field];
  if (column == kLabel || column == kSet) return;
  int fewest = std::numeric_limits<int>::max();
  std::vector<std::string_view> fields;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    split_fields(lines[i].text, fields);
    fewest = std::min(fewest, mantissa_digits(fields[field]));
  }
  const std::string_view value = split_fields(last.text)[field];
  const int digits = mantissa_digits(value);
  if (digits >= fewest) return;
  throw InputError(name, last.number, static_cast<int>(field) + 1,
                   "the file ends without a newline, and its last value '" + std::string(value) +
                       "' has " + std::to_string(digits) + " digits where every other " +
                       std::string(kColumnNames[column]) + " has at least " +
                       std::to_string(fewest) +
                       ": the file looks cut off; if the value is complete, end the file with a "
                       "newline");
}

}  // namespace

InputError::InputError(std::string file, int line, int column, const std::string& what)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": " + what
                                  : file + ": " + what),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

ParsedCsv parse_reading_csv(const std::filesystem::path& file, const CsvLimits& limits) {
  return parse_reading_csv_bytes(read_bytes(file), file.string(), limits);
}

ParsedCsv parse_reading_csv_bytes(std::string_view bytes, const std::string& name,
                                  const CsvLimits& limits) {
  const std::vector<Line> lines = content_lines(bytes);
  if (lines.empty()) throw InputError(name, 0, 0, "no readings (the file is empty)");
  const Parser parser(name, limits);
  const Header header = parser.header(lines.front());
  if (lines.size() == 1) throw InputError(name, 0, 0, "no readings (only a header)");
  ParsedCsv parsed;
  Labels labels;
  labels.reserve(lines.size() - 1);
  parsed.pairs.reserve(lines.size() - 1);
  solver::advise_huge_pages(parsed.pairs.data(),
                            parsed.pairs.capacity() * sizeof(solver::ReadingPair));
  // A repeated label is reported where it is reached, as any other problem: before a later
  // problem, and before one further right on its own row.
  const auto refuse_repeated_label = [&] {
    const auto repeat = first_repeated_label(labels);
    if (!repeat) return;
    throw InputError(name, lines[repeat->at + 1].number, header.field[kLabel] + 1,
                     "duplicate label '" + std::string(labels[repeat->at]) + "' (first on line " +
                         std::to_string(lines[repeat->first + 1].number) + ")");
  };
  try {
    for (size_t i = 1; i < lines.size(); ++i)
      parsed.pairs.push_back(parser.row(lines[i], header, labels));
  } catch (const InputError&) {
    refuse_repeated_label();  // the labels reached before the problem
    throw;
  }
  refuse_repeated_label();
  check_not_cut_off(name, bytes, lines, header);  // after the rows: they are well-formed
  parsed.sha256 = sha256_hex(bytes);
  return parsed;
}

ImportResult import_csv(Store& store, const std::filesystem::path& file,
                        const ImportOptions& options) {
  const ParsedCsv parsed =
      parse_reading_csv(file, options.limits);  // throws before anything is written
  return import_readings(store, file, parsed, options);
}

ImportResult import_readings(Store& store, const std::filesystem::path& file,
                             const ParsedCsv& parsed, const ImportOptions& options) {
  Transaction transaction(store.database());  // the whole file or nothing
  NewSession session;
  session.source = "import";
  session.sensor = options.sensor;
  session.notes = options.notes;
  session.source_file = file.string();
  session.source_sha256 = parsed.sha256;
  session.tool_version = options.tool_version;
  const int64_t id = store.create_session(session);
  store.add_readings(id, parsed.pairs);  // compactly (schema v6): rig shows them as steps
  store.set_session_status(id, SessionStatus::kCompleted);
  transaction.commit();
  return {id, static_cast<int>(parsed.pairs.size())};
}

}  // namespace rig::db
