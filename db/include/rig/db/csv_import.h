// `rig import`: the CSV format of DESIGN.md (header names in any order, nT and degrees):
//   label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z
// or with ref_total in place of ref_x,ref_y,ref_z for scalar-only references.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rig/db/store.h"
#include "rig/solver/reading.h"

namespace rig::db {

// The most an import reads of one file (issue 24: `rig import /dev/zero` read until memory
// ran out). The import streams its file (issue 25), so this bounds the time an endless input
// takes, not the memory: 10^6 readings are about 100 MB of CSV.
inline constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 30;
// The longest line: a row of readings is a few hundred bytes (a label is at most 256).
inline constexpr std::size_t kMaxCsvLineBytes = std::size_t{1} << 20;

// A problem in an input file, reported as "file:line:column: what is wrong" (1-based; column
// counts fields, 0 when the whole line is at fault).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, int column, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_;
  int column_;
};

// The physical range a reading must lie in: a value outside it is a unit or typing mistake
// (a field in pT, an angle in millidegrees), refused at its line and column.
struct CsvLimits {
  double max_field_nT = 1e7;    // |component| and totals; the Earth's field is about 5e4 nT
  double max_angle_deg = 3600;  // ten turns either way
};

struct ParsedCsv {
  std::vector<solver::ReadingPair> pairs{};
  std::string sha256{};  // hex, of the file's bytes
};

// Parses and checks the whole file; throws InputError on the first problem. Besides the
// format: values within `limits`, labels valid UTF-8 and not repeated, and a last line
// without its newline must not look cut off (its last value may not have fewer digits than
// every other value of that column). Holds every pair (128 bytes each): for tests and small
// files; import_csv streams.
ParsedCsv parse_reading_csv(const std::filesystem::path& file, const CsvLimits& limits = {});

// The same for a file's bytes already in memory; `name` is what messages call the file.
ParsedCsv parse_reading_csv_bytes(std::string_view bytes, const std::string& name,
                                  const CsvLimits& limits = {});

struct ImportOptions {
  std::optional<std::string> sensor{};
  std::optional<std::string> notes{};
  std::string tool_version{};
  CsvLimits limits{};
};

struct ImportResult {
  int64_t session_id = 0;
  int readings = 0;
};

// Stores one session with the file's readings in a single transaction, streaming the file: each
// block of 1024 readings is parsed, written and its buffers reused, so that the import holds
// 16 bytes a reading (the labels' hashes and lines, for the repeated-label check) and one
// block, not the file nor its readings (issue 25). Every check of parse_reading_csv holds, with
// the same messages; a bad file throws InputError and the transaction rolls back (nothing is
// written), and the session's sha256 is set once the whole file is read.
ImportResult import_csv(Store& store, const std::filesystem::path& file,
                        const ImportOptions& options);

// The writing half of import_csv, for a caller that parses first: e.g. `rig import` can refuse
// a bad file before it opens (and so creates) the database. `file` is recorded as given.
ImportResult import_readings(Store& store, const std::filesystem::path& file,
                             const ParsedCsv& parsed, const ImportOptions& options);

}  // namespace rig::db
