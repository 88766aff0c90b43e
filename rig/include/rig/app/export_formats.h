// `rig export`: coefficients for deployed sensors.
//   json      the versioned contract "rig-calibration" format_version 1 (docs/export-format.md)
//   csv       name,value rows of M, b (and A for affine)
//   c-header  M and b as constants with an inline function that applies F^ = M (Fm - b)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "rig/db/store.h"

namespace rig::cli {

inline constexpr int kExportFormatVersion = 1;

nlohmann::json export_json(const db::SessionRecord& session, const db::FitRecord& fit);
std::string export_csv(const db::SessionRecord& session, const db::FitRecord& fit);
std::string export_c_header(const db::SessionRecord& session, const db::FitRecord& fit);

}  // namespace rig::cli
