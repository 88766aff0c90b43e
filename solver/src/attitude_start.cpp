// fit_attitude_from_start() (fit.h): the lab field when the run began, estimated with the
// attitude model (issue 28). A reading i sees F_i = R_i^T (B + v_i): v_i the drift since the
// run's first reference sample (or revisit), B the field then. The site's field B_site (a survey,
// the profile's [site]) is B less whatever the field did between the survey and that first
// sample, dB: unknown to the reference, which logs variation only, and on the simulator the walk
// between its start and the run's (which a slow build, ASan, makes minutes). Fitted with B_site,
// dB stays in every reference and in the fit. With A and b fixed the readings give B linearly:
//   R_i M (Fm_i - b) - v_i = B + e_i,   so   B = mean over the fit set of R_i M (Fm_i - b) - v_i;
// (the least-squares B when A is a rotation; within the few 1e-2 of a sensor's scale and
// non-orthogonality, nearly so); with B fixed, A and b are fit_attitude()'s. Alternating the
// two is a block coordinate descent of the joint problem (B enters it bilinearly with A);
// started from B_site, tens of nT off, it converges in a handful of rounds.
// The component of dB along B is not determined (it scales A, fit.h): |B| stays |B_site|.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>

#include "rig/solver/fit.h"

namespace rig::solver {
namespace {

constexpr int kMaxRounds = 50;
constexpr double kConverged_nT = 1e-3;

std::string nt(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

// B given A and b (the header's formula), over the fit set's readings that are not outliers.
Vec3 field_given(const std::vector<OrientedReading>& readings, const FitResult& fit) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const OrientedReading& r = readings[i];
    if (r.set != ReadingSet::kFit) continue;
    if (i < fit.readings.size() && fit.readings[i].outlier) continue;
    sum += r.rotation * (fit.M * (r.measured_nT - fit.b)) - r.lab_variation_nT;
    ++n;
  }
  return n > 0 ? Vec3(sum / n) : Vec3::Zero();
}

}  // namespace

FitResult fit_attitude_from_start(const std::vector<OrientedReading>& readings,
                                  const FitOptions& options, const std::string& chain) {
  if (!options.lab_field) return fit_attitude(readings, options, chain);  // refused there
  const LabField site = *options.lab_field;
  const double magnitude = site.field_nT.norm();
  FitOptions round = options;
  round.cross_validate = false;  // the rounds need A and b only; the last fit has it all
  Vec3 field = site.field_nT;
  int rounds = 0;
  for (; rounds < kMaxRounds; ++rounds) {
    round.lab_field->field_nT = field;
    const Vec3 next = field_given(readings, fit_attitude(readings, round, chain));
    if (!(next.norm() > 0)) break;
    const Vec3 kept = next.normalized() * magnitude;
    const bool done = (kept - field).norm() < kConverged_nT;
    field = kept;
    if (done) break;
  }
  FitOptions last = options;
  last.lab_field->field_nT = field;
  last.lab_field->source = site.source +
                           ", its direction at the run's start estimated with "
                           "the fit (" +
                           nt((field - site.field_nT).norm()) + " nT from it)";
  FitResult result = fit_attitude(readings, last, chain);
  result.warnings.push_back("lab field at the run's start: estimated with the fit from " +
                            site.source + " in " + std::to_string(rounds + 1) + " rounds, " +
                            nt((field - site.field_nT).norm()) +
                            " nT from it (its direction; |B| is kept, as it only scales A)");
  return result;
}

}  // namespace rig::solver
