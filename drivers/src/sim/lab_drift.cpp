// The lab field's drift (lab_drift.h) and the simulated reference magnetometer's samples.
#include "rig/drivers/lab_drift.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "lab_reference.h"
#include "rig/drivers/errors.h"

namespace rig::drivers {

namespace {

[[noreturn]] void bad_disturbance(std::string_view spec, const std::string& why) {
  throw ProfileError("--disturbance", 0,
                     "'" + std::string(spec) + "': " + why +
                         " (expected T0:DURATION:DX,DY,DZ in seconds and nT, e.g. 300:60:20,0,0)");
}

double disturbance_number(std::string_view spec, std::string_view text, const char* what) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    bad_disturbance(spec, std::string("bad ") + what + " '" + std::string(text) + "'");
  }
  return value;
}

// The next field of `rest` up to `sep` (or the end), taken off `rest`.
std::string_view take(std::string_view& rest, char sep) {
  const auto at = rest.find(sep);
  const std::string_view field = rest.substr(0, at);
  rest = at == std::string_view::npos ? std::string_view{} : rest.substr(at + 1);
  return field;
}

// A seed of its own for each random part, so that adding one does not change another.
constexpr std::uint64_t kDriftSeedSalt = 0x6c61622d64726966ULL;      // "lab-drif"
constexpr std::uint64_t kReferenceSeedSalt = 0x7265662d6e6f6973ULL;  // "ref-nois"

}  // namespace

Disturbance parse_disturbance(std::string_view spec) {
  std::string_view rest = spec;
  Disturbance d;
  d.t0_s = disturbance_number(spec, take(rest, ':'), "start time");
  d.duration_s = disturbance_number(spec, take(rest, ':'), "duration");
  if (d.t0_s < 0.0) bad_disturbance(spec, "the start time must be 0 or later");
  if (!(d.duration_s > 0.0)) bad_disturbance(spec, "the duration must be above 0");
  for (Eigen::Index k = 0; k < 3; ++k) {
    if (rest.empty()) bad_disturbance(spec, "needs three components DX,DY,DZ");
    d.step_nt(k) = disturbance_number(spec, take(rest, ','), "component");
  }
  if (!rest.empty()) bad_disturbance(spec, "more than three components");
  return d;
}

LabDrift::LabDrift(LabDriftOptions options, std::uint64_t seed)
    : options_(std::move(options)), rng_(seed ^ kDriftSeedSalt) {
  phase_ = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(rng_);
}

Eigen::Vector3d LabDrift::at(double t_s) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  if (!(t_s > 0.0)) return d;
  if (options_.walk_nt_per_sqrt_min > 0.0) {
    const double steps = t_s / kStepS;
    const auto k = static_cast<std::size_t>(std::floor(steps));
    const double sigma = options_.walk_nt_per_sqrt_min * std::sqrt(kStepS / 60.0);
    // Drawn in time order whoever asks first, so the series depends on the seed alone.
    while (walk_.size() < k + 2) {
      Eigen::Vector3d next = walk_.back();
      for (Eigen::Index i = 0; i < 3; ++i) next(i) += sigma * unit_(rng_);
      walk_.push_back(next);
    }
    const double f = steps - static_cast<double>(k);
    d += (1.0 - f) * walk_[k] + f * walk_[k + 1];
  }
  if (options_.diurnal_nt > 0.0) {
    const Eigen::Vector3d u(0.6, 0.0, 0.8);
    const double w = 2.0 * std::numbers::pi * t_s / kDiurnalPeriodS;
    d += options_.diurnal_nt * (std::sin(w + phase_) - std::sin(phase_)) * u;
  }
  for (const Disturbance& s : options_.disturbances) {
    if (t_s >= s.t0_s && t_s < s.t0_s + s.duration_s) d += s.step_nt;
  }
  return d;
}

namespace sim {

LabReference::LabReference(const ReferenceTruth& truth, const Eigen::Vector3d& lab_field_nt,
                           std::uint64_t seed)
    : truth_(truth), lab_field_nt_(lab_field_nt), rng_(seed ^ kReferenceSeedSalt) {}

const LabReference::Sample& LabReference::sample(double now, LabDrift& drift) {
  const auto counter = static_cast<std::uint64_t>(std::floor(now * truth_.sample_rate_hz));
  if (!sampled_ || counter != sample_.counter) {
    // The same series at the same clock as the table's sensor (SimRig::sample).
    Eigen::Vector3d field = lab_field_nt_ + truth_.gradient * drift.at(now);
    for (Eigen::Index k = 0; k < 3; ++k) field(k) += truth_.noise_nt * unit_(rng_);
    sample_.counter = counter;
    sample_.field_nt = field;
    sampled_ = true;
  }
  return sample_;
}

}  // namespace sim

}  // namespace rig::drivers
