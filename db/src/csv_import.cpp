// `rig import`: the reading CSV of DESIGN.md, streamed (csv_lines.h) and checked whole, in the
// import's one transaction: a bad file rolls back, so that nothing is written.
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
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>

#include "csv_lines.h"
#include "labels.h"
#include "reading_blocks.h"
#include "rig/db/label_rule.h"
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

// One parsed reading: its label (a view into its line), its set, and its doubles in the order
// of the block layout (reading_blocks.h): phi, gamma, theta, the reference, the measured field.
struct ParsedRow {
  std::string_view label;
  solver::ReadingSet set = solver::ReadingSet::kFit;
  std::array<double, 9> values{};
  std::size_t stride = 0;  // 9 (a reference vector) or 7 (ref_total)
};
using RowSink = std::function<void(const ParsedRow&)>;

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

// ASCII only, as the C locale's tolower, without its call per byte (a set field per reading).
char ascii_lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return ascii_lower(x) == ascii_lower(y);
         });
}

// The labels in row order, by hash and line: all a stream of a file keeps of them (labels.h).
// A source that cannot be read again (a pipe, a device) keeps their texts too.
struct Labels {
  std::vector<LabelKey> keys;
  bool keep_texts = false;
  std::string texts;              // when kept: every label, one after the other
  std::vector<std::size_t> ends;  // where each ends in `texts`

  void add(std::string_view text, int line) {
    keys.push_back(
        {label_hash(text), static_cast<uint32_t>(keys.size()), static_cast<uint32_t>(line)});
    if (!keep_texts) return;
    texts += text;
    ends.push_back(texts.size());
  }
  std::string text(uint32_t at) const {
    const std::size_t begin = at ? ends[at - 1] : 0;
    return texts.substr(begin, ends[at] - begin);
  }
};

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

  // One reading into `out`; its label is added to `labels` when its field is reached. Fields
  // are checked left to right, so that the first problem reported is the leftmost one.
  void row(const Line& line, const Header& h, Labels& labels, ParsedRow* out) const {
    const auto& values = fields(line);
    if (values.size() != h.count) {
      const int column = static_cast<int>(std::min(values.size(), h.count)) + 1;
      fail(line.number, column,
           "expected " + std::to_string(h.count) + " fields as in the header, found " +
               std::to_string(values.size()));
    }
    out->set = solver::ReadingSet::kFit;
    std::array<double, kColumnCount> number{};
    for (size_t i = 0; i < values.size(); ++i) {
      const int column = static_cast<int>(i) + 1;
      const Column c = h.column_at[i];
      if (c == kLabel) {
        out->label = check_label(line, column, values[i], labels);
      } else if (c == kSet) {
        out->set = check_set(line, column, values[i]);
      } else {
        number[c] = parse_number(line, column, c, values[i]);
      }
    }
    if (h.scalar && number[kRefTotal] <= 0)
      fail(line.number, h.field[kRefTotal] + 1, "ref_total must be positive");
    // The block layout's order (reading_blocks.h): attitude, reference, measured.
    std::size_t n = 0;
    const auto put = [&](Column c) { out->values[n++] = number[c]; };
    for (const Column c : {kPhi, kGamma, kTheta}) put(c);
    if (h.scalar) {
      put(kRefTotal);
    } else {
      for (const Column c : {kRefX, kRefY, kRefZ}) put(c);
    }
    for (const Column c : {kMeasX, kMeasY, kMeasZ}) put(c);
    out->stride = n;
  }

  // The last field of the line last given to row() (valid until the next line).
  std::string_view last_field() const { return fields_.back(); }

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

  // Empty and invalid labels here; repeated ones by stream_reading_csv, over all of them.
  std::string_view check_label(const Line& line, int column, std::string_view text,
                               Labels& labels) const {
    if (const auto problem = label_problem(text)) fail(line.number, column, "label " + *problem);
    labels.add(text, line.number);
    return text;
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
// Fed row by row, so that nothing but the fewest digits so far is kept.
class CutOffCheck {
 public:
  explicit CutOffCheck(const Header& header)
      : field_(header.count - 1), column_(header.column_at[field_]) {}

  // After each well-formed row; `last` when the file ends on it without a newline.
  void row(const Line& line, std::string_view value, bool last) {
    if (column_ == kLabel || column_ == kSet) return;
    const int digits = mantissa_digits(value);
    if (last && rows_ >= 1 && digits < fewest_) {
      problem_.emplace(line.number, static_cast<int>(field_) + 1,
                       "the file ends without a newline, and its last value '" +
                           std::string(value) + "' has " + std::to_string(digits) +
                           " digits where every other " + std::string(kColumnNames[column_]) +
                           " has at least " + std::to_string(fewest_) +
                           ": the file looks cut off; if the value is complete, end the file "
                           "with a newline");
    }
    fewest_ = std::min(fewest_, digits);
    ++rows_;
  }
  // What the last row showed, once every other check has passed.
  void refuse(const std::string& name) const {
    if (problem_) throw InputError(name, problem_->line, problem_->column, problem_->what);
  }

 private:
  struct Problem {
    Problem(int l, int c, std::string w) : line(l), column(c), what(std::move(w)) {}
    int line, column;
    std::string what;
  };
  std::size_t field_;
  Column column_;
  int fewest_ = std::numeric_limits<int>::max();
  int rows_ = 0;
  std::optional<Problem> problem_;
};

// The next line that carries data (not blank, not a comment), trimmed; false at the end.
bool next_content(LineReader& reader, Line* line) {
  std::string_view text;
  while (reader.next(&text)) {
    const std::string_view content = trim(text);  // also drops the '\r' of CRLF
    if (content.empty() || content.front() == '#') continue;
    *line = {reader.number(), content};
    return true;
  }
  return false;
}

// The texts of the labels `keys` name (in line order): kept, or read back from the source (a
// label the stream of a file saw is known afterwards by its hash and line only).
std::unordered_map<uint32_t, std::string> label_texts(const OpenSource& open,
                                                      const std::string& name, const Header& header,
                                                      const Labels& labels,
                                                      const std::vector<LabelKey>& keys) {
  std::unordered_map<uint32_t, std::string> texts;
  if (labels.keep_texts) {
    for (const LabelKey& key : keys) texts.emplace(key.at, labels.text(key.at));
    return texts;
  }
  LineReader reader(open(), name);
  std::vector<std::string_view> fields;
  std::string_view text;
  std::size_t next = 0;
  while (next < keys.size() && reader.next(&text)) {
    if (static_cast<uint32_t>(reader.number()) != keys[next].line) continue;
    split_fields(trim(text), fields);
    texts.emplace(keys[next++].at,
                  std::string(fields.at(static_cast<std::size_t>(header.field[kLabel]))));
  }
  if (next < keys.size())
    throw InputError(name, 0, 0, "changed while it was read (its labels are no longer there)");
  return texts;
}

// A repeated label is reported where it is reached, as any other problem: before a later
// problem, and before one further right on its own row.
void refuse_repeated_label(const OpenSource& open, const std::string& name, const Header& header,
                           Labels& labels) {
  const std::vector<LabelKey> shared = keys_sharing_a_hash(labels.keys);
  if (shared.empty()) return;
  const auto texts = label_texts(open, name, header, labels, shared);
  const auto repeat = first_repeated_label(
      labels.keys, [&](uint32_t a, uint32_t b) { return texts.at(a) == texts.at(b); });
  if (!repeat) return;
  const auto line_of = [&](std::size_t at) {
    return std::find_if(shared.begin(), shared.end(), [&](const LabelKey& k) { return k.at == at; })
        ->line;
  };
  throw InputError(name, static_cast<int>(line_of(repeat->at)), header.field[kLabel] + 1,
                   "duplicate label '" + texts.at(static_cast<uint32_t>(repeat->at)) +
                       "' (first on line " + std::to_string(line_of(repeat->first)) + ")");
}

struct StreamedCsv {
  std::string sha256;  // hex, of the file's bytes
  std::size_t readings = 0;
};

// Parses and checks the whole file, one line at a time through a fixed buffer, giving each
// reading to `sink` as it is parsed; throws InputError on the first problem (a sink that
// writes must be inside a transaction its caller rolls back). Keeps 16 bytes a reading (the
// labels' hashes and lines), not the file nor its readings.
StreamedCsv stream_reading_csv(const OpenSource& open, const std::string& name,
                               const CsvLimits& limits, const RowSink& sink) {
  Sha256 digest;
  std::unique_ptr<ByteSource> source = open();
  Labels labels;
  labels.keep_texts = !source->reopens();
  LineReader reader(std::move(source), name, &digest);
  Line line;
  if (!next_content(reader, &line)) throw InputError(name, 0, 0, "no readings (the file is empty)");
  const Parser parser(name, limits);
  const Header header = parser.header(line);
  CutOffCheck cut_off(header);
  ParsedRow row;
  StreamedCsv streamed;
  try {
    while (next_content(reader, &line)) {
      parser.row(line, header, labels, &row);
      // A content line that did not end with its newline is the file's last.
      cut_off.row(line, parser.last_field(), !reader.terminated());
      sink(row);
      ++streamed.readings;
    }
  } catch (const InputError&) {
    refuse_repeated_label(open, name, header, labels);  // those reached before
    throw;
  }
  if (streamed.readings == 0) throw InputError(name, 0, 0, "no readings (only a header)");
  refuse_repeated_label(open, name, header, labels);
  cut_off.refuse(name);  // after the rows: they are well-formed
  streamed.sha256 = digest.hex();
  return streamed;
}

ParsedCsv parse_all(const OpenSource& open, const std::string& name, const CsvLimits& limits) {
  ParsedCsv parsed;
  parsed.sha256 =
      stream_reading_csv(open, name, limits, [&](const ParsedRow& row) {
        const auto& v = row.values;
        const solver::Attitude attitude{v[0], v[1], v[2]};
        if (row.stride == 7) {
          parsed.pairs.push_back(solver::make_scalar_pair(std::string(row.label), row.set, attitude,
                                                          v[3], solver::Vec3(v[4], v[5], v[6])));
        } else {
          parsed.pairs.push_back(solver::make_vector_pair(std::string(row.label), row.set, attitude,
                                                          solver::Vec3(v[3], v[4], v[5]),
                                                          solver::Vec3(v[6], v[7], v[8])));
        }
      }).sha256;
  return parsed;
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
  return parse_all(file_source(file), file.string(), limits);
}

ParsedCsv parse_reading_csv_bytes(std::string_view bytes, const std::string& name,
                                  const CsvLimits& limits) {
  return parse_all(memory_source(bytes), name, limits);
}

namespace {

NewSession imported_session(const std::filesystem::path& file, const ImportOptions& options) {
  NewSession session;
  session.source = "import";
  session.sensor = options.sensor;
  session.notes = options.notes;
  session.source_file = file.string();
  session.tool_version = options.tool_version;
  return session;
}

}  // namespace

ImportResult import_csv(Store& store, const std::filesystem::path& file,
                        const ImportOptions& options) {
  const OpenSource open = file_source(file);  // a missing file: before anything is written
  Transaction transaction(store.database());  // the whole file or nothing
  const int64_t id = store.create_session(imported_session(file, options));
  store.begin_readings(id);
  // One block's buffers, written and reused a block at a time: the import holds no reading
  // beyond the block it is filling (schema v6's layout, reading_blocks.h).
  blocks::EncodedBlock block;
  int64_t first = 0;
  const auto write = [&] {
    store.add_reading_block(id, first, block);
    first += static_cast<int64_t>(block.count);
    blocks::clear(&block);
  };
  const StreamedCsv streamed =
      stream_reading_csv(open, file.string(), options.limits, [&](const ParsedRow& row) {
        block.reference = row.stride == 7 ? blocks::Reference::kTotal : blocks::Reference::kVector;
        blocks::append(&block, row.label, row.set, std::span(row.values.data(), row.stride));
        if (block.count == blocks::kReadingsPerBlock) write();
      });
  if (block.count > 0) write();
  store.finish_readings(id, first);
  store.set_source_sha256(id, streamed.sha256);
  store.set_session_status(id, SessionStatus::kCompleted);
  transaction.commit();
  return {id, static_cast<int>(first)};
}

ImportResult import_readings(Store& store, const std::filesystem::path& file,
                             const ParsedCsv& parsed, const ImportOptions& options) {
  Transaction transaction(store.database());  // the whole file or nothing
  NewSession session = imported_session(file, options);
  session.source_sha256 = parsed.sha256;
  const int64_t id = store.create_session(session);
  store.add_readings(id, parsed.pairs);  // compactly (schema v6): rig shows them as steps
  store.set_session_status(id, SessionStatus::kCompleted);
  transaction.commit();
  return {id, static_cast<int>(parsed.pairs.size())};
}

}  // namespace rig::db
