#include "rig/app/export/export_request.h"

#include <cctype>
#include <stdexcept>

#include "rig/app/fit/fits.h"

namespace rig::app {

ExportPlan plan_export(const ExportRequest& request) {
  const std::optional<ExportFormat> format = export_format_from_string(request.format);
  if (!format)
    throw std::invalid_argument("--format: expected json, csv, c-header, ardupilot or px4");
  ExportPlan plan{*format, {}};
  ExportOptions& options = plan.options;
  options.instance = request.instance;
  if (request.units || request.lsb_per_gauss)
    options.units = output_units(request.units, request.lsb_per_gauss);
  options.symbol_prefix = request.symbol_prefix;
  if (request.symbol_prefix) check_symbol_prefix(*request.symbol_prefix);
  if (request.c_type) {
    if (*request.c_type != "float" && *request.c_type != "double")
      throw std::invalid_argument("--type: expected float or double, got '" + *request.c_type +
                                  "'");
    options.c_type = *request.c_type == "float" ? CType::kFloat : CType::kDouble;
  }
  options.orientation = request.orientation;
  options.vehicle_id = request.vehicle_id;
  check_export_options(plan.format, options);
  return plan;
}

ExportFile make_export(const db::Store& store, int64_t session_id, const ExportRequest& request,
                       const ExportPlan& plan) {
  const ExportChoice choice =
      choose_export_fit(store, session_id, request.fit, request.force, plan.format);
  const Report& report = choice.report;
  ExportText rendered =
      render_export(report, plan.format, plan.options, raw_readings(store, report));
  ExportFile file{report.session.id,
                  report.fit.id,
                  plan.format,
                  std::move(rendered.text),
                  {},
                  export_file_name(report.session, report.fit.id, plan.format)};
  if (choice.warning) file.warnings.push_back(*choice.warning);
  for (auto& w : rendered.warnings) file.warnings.push_back(std::move(w));
  return file;
}

std::string export_file_name(const db::SessionRecord& session, int64_t fit_id,
                             ExportFormat format) {
  std::string name;
  if (session.sensor && !session.sensor->empty()) {
    for (const char ch : *session.sensor) {
      const auto c = static_cast<unsigned char>(ch);
      name += c < 0x80 && (std::isalnum(c) || c == '.' || c == '-' || c == '_') ? ch : '_';
    }
    name += '-';
  }
  name += "session-" + std::to_string(session.id) + "-fit-" + std::to_string(fit_id);
  switch (format) {
    case ExportFormat::kJson:
      return name + ".json";
    case ExportFormat::kCsv:
      return name + ".csv";
    case ExportFormat::kCHeader:
      return name + ".h";
    case ExportFormat::kArdupilot:
      return name + ".param";
    case ExportFormat::kPx4:
      return name + ".params";
  }
  return name;
}

}  // namespace rig::app
