// Coefficients for deployed sensors (`rig export`, and the web front end's downloads).
//   json      the versioned contract "rig-calibration" format_version 1 (docs/export-format.md)
//   csv       name,value rows of M, b (and A for affine)
//   c-header  M and b as constants with an inline function that applies F^ = M (Fm - b)
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "rig/app/report.h"

namespace rig::app {

inline constexpr int kExportFormatVersion = 1;

enum class ExportFormat { kJson, kCsv, kCHeader };
std::optional<ExportFormat> export_format_from_string(std::string_view name);
std::string_view to_string(ExportFormat format);

// The file's text. An orthogonality fit has no correction: csv and c-header throw
// std::invalid_argument saying so.
std::string render_export(const Report& report, ExportFormat format);

nlohmann::json export_json(const Report& report);
std::string export_csv(const Report& report);
std::string export_c_header(const Report& report);

}  // namespace rig::app
