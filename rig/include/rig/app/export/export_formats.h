// Coefficients for deployed sensors (`rig export`, and the web front end's downloads).
//   json       the versioned contract "rig-calibration" format_version 1 (docs/export-format.md)
//   csv        name,value rows of M, b (and A for affine)
//   c-header   M and b as constants with an inline function that applies F^ = M (Fm - b)
//   ardupilot  a Mission Planner / MAVProxy parameter file (COMPASS_OFS, _DIA, _ODI)
//   px4        a QGroundControl parameter file (CAL_MAGn_XOFF, _XSCALE, _XODIAG, ...)
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "rig/app/export/export_options.h"
#include "rig/app/review/report.h"

namespace rig::app {

inline constexpr int kExportFormatVersion = 1;

enum class ExportFormat { kJson, kCsv, kCHeader, kArdupilot, kPx4 };
std::optional<ExportFormat> export_format_from_string(std::string_view name);
std::string_view to_string(ExportFormat format);

struct ExportText {
  std::string text;
  std::vector<std::string> warnings;  // for the person exporting (also comments in the file)
};

// The raw reading Fm behind each of the fit's readings, by label (a session's labels are
// unique): the carrier phase's step, or the only phase's. What a composed fit's per-reading
// figures and the PX4 file's prediction of what the vehicle applies are computed from.
using RawReadings = std::unordered_map<std::string, solver::Vec3>;
RawReadings raw_readings(const db::Store& store, const Report& report);

// The file's text. An orthogonality fit has no correction: every format but json throws
// std::invalid_argument saying so; so does an option the format does not take, and a value
// the autopilot would reject (autopilot_export.h).
ExportText render_export(const Report& report, ExportFormat format, const ExportOptions& options,
                         const RawReadings& raw);
std::string render_export(const Report& report, ExportFormat format, const RawReadings& raw);

nlohmann::json export_json(const Report& report, const RawReadings& raw);
std::string export_csv(const Report& report, const OutputUnits& units = {});
std::string export_c_header(const Report& report, const ExportOptions& options = {});

// Throws std::invalid_argument when `options` holds one that `format` does not take.
void check_export_options(ExportFormat format, const ExportOptions& options);

// A valid C identifier prefix ([A-Za-z_][A-Za-z0-9_]*), else std::invalid_argument.
void check_symbol_prefix(const std::string& prefix);

}  // namespace rig::app
