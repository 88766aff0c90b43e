// One export as its front ends ask for it (`rig export`'s options, the review page's download
// form): the fit, the format and the options as given, turned into the file, its warnings and
// the name to save it under in one place, so that the CLI and the browser give the same bytes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/export/export_formats.h"
#include "rig/app/export/export_options.h"
#include "rig/db/store.h"

namespace rig::app {

// The names of every format, in the order `rig export --format` lists them.
inline constexpr ExportFormat kExportFormats[] = {ExportFormat::kJson, ExportFormat::kCsv,
                                                  ExportFormat::kCHeader, ExportFormat::kArdupilot,
                                                  ExportFormat::kPx4};

struct ExportRequest {
  std::optional<int64_t> fit;  // none: choose_export_fit's default
  std::string format;          // json, csv, c-header, ardupilot, px4
  bool force = false;
  std::optional<int> instance;
  std::optional<std::string> units;
  std::optional<double> lsb_per_gauss;
  std::optional<std::string> symbol_prefix;
  std::optional<std::string> c_type;  // float, double
  std::optional<std::string> orientation;
  std::optional<int> vehicle_id;
};

// The format and the options, checked against each other before any store is opened (a usage
// error): std::invalid_argument naming the option otherwise.
struct ExportPlan {
  ExportFormat format = ExportFormat::kJson;
  ExportOptions options;
};
ExportPlan plan_export(const ExportRequest& request);

struct ExportFile {
  int64_t session = 0, fit = 0;
  ExportFormat format = ExportFormat::kJson;
  std::string text;
  std::vector<std::string> warnings;  // choose_export_fit's, then the format's
  std::string file_name;              // export_file_name()
};

// The file of `plan` for the fit choose_export_fit gives (its refusals as they are).
ExportFile make_export(const db::Store& store, int64_t session_id, const ExportRequest& request,
                       const ExportPlan& plan);

// The name to save an export under: "<sensor>-session-<id>-fit-<id>.<ext>" (no sensor part
// when none is recorded), the serial's characters other than letters, digits, '.', '-' and
// '_' as '_'; .json, .csv, .h, .param (ArduPilot: Mission Planner and MAVProxy load .param)
// or .params (QGroundControl saves and loads .params).
std::string export_file_name(const db::SessionRecord& session, int64_t fit_id, ExportFormat format);

}  // namespace rig::app
