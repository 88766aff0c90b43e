#include "rig/app/export/export_options.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rig::app {

namespace {
// 1 G = 1e-4 T = 1e5 nT; 1 mG = 100 nT; 1 uT = 1000 nT.
constexpr double kNanoteslaPerGauss = 1e5;
}  // namespace

std::optional<FieldUnit> field_unit_from_string(std::string_view name) {
  if (name == "nT") return FieldUnit::kNanotesla;
  if (name == "uT") return FieldUnit::kMicrotesla;
  if (name == "mG") return FieldUnit::kMilligauss;
  if (name == "G") return FieldUnit::kGauss;
  if (name == "LSB") return FieldUnit::kLsb;
  return std::nullopt;
}

std::string_view to_string(FieldUnit unit) {
  switch (unit) {
    case FieldUnit::kNanotesla:
      return "nT";
    case FieldUnit::kMicrotesla:
      return "uT";
    case FieldUnit::kMilligauss:
      return "mG";
    case FieldUnit::kGauss:
      return "G";
    case FieldUnit::kLsb:
      return "LSB";
  }
  return "?";
}

double OutputUnits::nT_per_unit() const {
  switch (unit) {
    case FieldUnit::kNanotesla:
      return 1.0;
    case FieldUnit::kMicrotesla:
      return 1e3;
    case FieldUnit::kMilligauss:
      return 1e2;
    case FieldUnit::kGauss:
      return kNanoteslaPerGauss;
    case FieldUnit::kLsb:
      return kNanoteslaPerGauss / lsb_per_gauss;
  }
  return 1.0;
}

std::string OutputUnits::label() const {
  if (unit != FieldUnit::kLsb) return std::string(to_string(unit));
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "LSB (%.17g LSB/G, so 1 LSB = %.17g nT)", lsb_per_gauss,
                nT_per_unit());
  return buffer;
}

OutputUnits output_units(const std::optional<std::string>& units,
                         const std::optional<double>& lsb_per_gauss) {
  OutputUnits out;
  if (units) {
    const auto unit = field_unit_from_string(*units);
    if (!unit)
      throw std::invalid_argument("--units: expected nT, uT, mG, G or LSB, got '" + *units + "'");
    out.unit = *unit;
  }
  if (out.unit == FieldUnit::kLsb) {
    if (!lsb_per_gauss)
      throw std::invalid_argument(
          "--units LSB needs --lsb-per-unit X: the sensor's counts per gauss");
    if (!std::isfinite(*lsb_per_gauss) || !(*lsb_per_gauss > 0))
      throw std::invalid_argument("--lsb-per-unit: expected a positive number of LSB per gauss");
    out.lsb_per_gauss = *lsb_per_gauss;
  } else if (lsb_per_gauss) {
    throw std::invalid_argument("--lsb-per-unit applies only with --units LSB");
  }
  return out;
}

}  // namespace rig::app
