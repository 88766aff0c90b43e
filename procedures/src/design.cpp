#include "rig/procedures/design.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "design_check.h"
#include "design_order.h"
#include "design_search.h"
#include "rig/solver/data_error.h"

namespace rig::procedures {

namespace {

std::string design_number(double value, const char* format = "%.3g") {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// The procedure the design writes: explicit attitudes, the planner's shortest-time order, the
// paired models' two phases (the carrier slid in by the profile's `carrier` output when it has
// one), the attitude model's one.
Procedure make_procedure(const DesignRequest& request, const drivers::RigProfile& profile,
                         std::vector<PlannedAttitude> attitudes, int samples) {
  Procedure p;
  p.name = request.name;
  p.source = request.name;
  p.ordering = Ordering::kShortestTime;
  p.fit.model = request.model;
  p.sampling = request.sampling;
  p.sampling.samples_per_attitude = samples;
  const bool slide = profile.fixture.outputs.contains("carrier");
  if (request.model != solver::Model::kAttitude)
    p.phases.push_back(
        {"reference",
         slide ? std::map<std::string, bool>{{"carrier", false}} : std::map<std::string, bool>{},
         std::nullopt, 0});
  p.phases.push_back(
      {"carrier",
       slide ? std::map<std::string, bool>{{"carrier", true}} : std::map<std::string, bool>{},
       std::nullopt, 0});
  p.attitudes = std::move(attitudes);
  return p;
}

std::vector<PlannedAttitude> labelled(const std::vector<internal::DesignCandidate>& candidates,
                                      const std::vector<std::size_t>& fit,
                                      const std::vector<std::size_t>& test) {
  std::vector<PlannedAttitude> out;
  const auto add = [&](const std::vector<std::size_t>& which, const char* prefix,
                       solver::ReadingSet set) {
    for (std::size_t k = 0; k < which.size(); ++k) {
      char label[32];
      std::snprintf(label, sizeof label, "%s%02zu", prefix, k + 1);
      out.push_back({label, set, candidates[which[k]].attitude, 0});
    }
  };
  add(fit, "d", solver::ReadingSet::kFit);
  add(test, "t", solver::ReadingSet::kTest);
  return out;
}

struct Planned {
  Procedure procedure;
  Plan plan;
  double worst_offset_nT = 0;
  double worst_matrix_ppm = 0;
};

// check_plan() of the design at `samples`: the planner's own times and prediction, in the
// faster phase order (design_order.cpp).
std::optional<Planned> planned(const DesignRequest& request, const drivers::RigProfile& profile,
                               const std::vector<PlannedAttitude>& attitudes, int samples) {
  Planned out{make_procedure(request, profile, attitudes, samples), {}, 0, 0};
  std::optional<Plan> plan = internal::faster_order(out.procedure, profile);
  if (!plan) return std::nullopt;
  out.plan = std::move(*plan);
  for (const solver::Parameter& q : out.plan.design.prediction->parameters) {
    if (q.name.front() == 'b')
      out.worst_offset_nT = std::max(out.worst_offset_nT, q.std_error);
    else
      out.worst_matrix_ppm = std::max(out.worst_matrix_ppm, q.std_error * 1e6);
  }
  return out;
}

bool meets(const Planned& p, const DesignTarget& target) {
  return (!target.offset_nT || p.worst_offset_nT <= *target.offset_nT) &&
         (!target.matrix_ppm || p.worst_matrix_ppm <= *target.matrix_ppm);
}

// The field error of the worst parameter, nT (design.h, DesignTarget::minutes).
double field_error_nT(const Planned& p, double field_nT) {
  return std::max(p.worst_offset_nT, p.worst_matrix_ppm * 1e-6 * field_nT);
}

// The samples per attitude for one attitude set, planned for real: the fewest that meet the
// target (the prediction falls as samples grow), or the most the minutes allow.
std::optional<Planned> choose_samples(const DesignRequest& request,
                                      const drivers::RigProfile& profile,
                                      const std::vector<PlannedAttitude>& attitudes,
                                      int max_samples) {
  if (request.target.minutes) {
    const std::optional<Planned> one = planned(request, profile, attitudes, 1);
    if (!one) return std::nullopt;
    const TimeEstimate& t = one->plan.total;
    const double budget_s = *request.target.minutes * 60.0;
    if (t.total_s() > budget_s) return std::nullopt;
    const int samples = std::min(
        max_samples, 1 + static_cast<int>(std::floor((budget_s - t.total_s()) / t.sample_s)));
    return planned(request, profile, attitudes, samples);
  }
  std::optional<Planned> best = planned(request, profile, attitudes, max_samples);
  if (!best || !meets(*best, request.target)) return std::nullopt;
  int low = 0, high = max_samples;  // meets at `high`, not known at or below `low`
  while (high - low > 1) {
    const int mid = (low + high) / 2;
    std::optional<Planned> p = planned(request, profile, attitudes, mid);
    if (p && meets(*p, request.target)) {
      high = mid;
      best = std::move(p);
    } else {
      low = mid;
    }
  }
  return best;
}

// Samples beyond the averaging floor's crossover (white^2 / n = floor^2) stop helping.
int max_samples(const drivers::MagnetometerProfile& sensor) {
  double limit = kDesignMaxSamples;
  for (int k = 0; k < 3; ++k) {
    const double floor = sensor.averaging_floor_nT(k);
    if (floor > 0) limit = std::min(limit, std::ceil(std::pow((*sensor.noise_nT)(k) / floor, 2)));
  }
  return std::max(1, static_cast<int>(limit));
}

std::string target_text(const DesignTarget& target) {
  if (target.minutes) return "within " + design_number(*target.minutes) + " minutes";
  std::string out;
  if (target.offset_nT) out += "b " + design_number(*target.offset_nT) + " nT";
  if (target.matrix_ppm)
    out += std::string(out.empty() ? "" : ", ") + "matrix " + design_number(*target.matrix_ppm) +
           " ppm";
  return out;
}

void check_request(const DesignRequest& request, const drivers::RigProfile& profile) {
  if (request.model == solver::Model::kOrthogonality)
    throw std::invalid_argument(
        "--model: rig design designs for affine, scalar or attitude; a plane scan "
        "(orthogonality) has its own generator");
  const DesignTarget& t = request.target;
  if (!t.minutes && !t.offset_nT && !t.matrix_ppm)
    throw std::invalid_argument("--target or --minutes: the design needs one of them");
  if (!profile.magnetometer.noise_nT)
    throw std::invalid_argument(
        "rig '" + profile.name +
        "': its [magnetometer] has no noise_nT, so no design can be predicted; measure it with "
        "`rig probe --noise` and add it to the profile");
  if (request.test_attitudes < 0) throw std::invalid_argument("--test: must be >= 0");
}

}  // namespace

Design design_procedure(const DesignRequest& request, const drivers::RigProfile& profile) {
  check_request(request, profile);
  Procedure probe = make_procedure(request, profile, {}, 1);
  std::string basis;
  const Eigen::Vector3d field = internal::prediction_field(probe, profile, basis);
  const solver::DesignNoise noise = prediction_noise(request.model, profile);
  const internal::DesignSearch search(request, profile, field, noise,
                                      max_samples(profile.magnetometer));
  const int minimum = (request.model == solver::Model::kScalar ? 9 : 4) + 4;

  Design out;
  out.candidates = static_cast<int>(search.candidates().size());
  std::optional<Planned> best;
  int since_best = 0;
  for (int n = minimum; n <= minimum + kDesignExtraAttitudes && since_best < kDesignPatience; ++n) {
    const std::vector<std::size_t> fit = search.select(n);
    const std::vector<std::size_t> test = search.test_set(fit, request.test_attitudes);
    const std::vector<PlannedAttitude> attitudes = labelled(search.candidates(), fit, test);
    std::optional<Planned> p =
        choose_samples(request, profile, attitudes, max_samples(profile.magnetometer));
    DesignTrial trial{n, 0, 0, 0, 0};
    if (p) {
      trial = {n, p->procedure.sampling.samples_per_attitude, p->plan.total.total_s(),
               p->worst_offset_nT, p->worst_matrix_ppm};
      const bool better =
          !best || (request.target.minutes
                        ? field_error_nT(*p, field.norm()) < field_error_nT(*best, field.norm())
                        : p->plan.total.total_s() < best->plan.total.total_s());
      if (better) {
        best = std::move(p);
        since_best = -1;
      }
    }
    if (best) ++since_best;
    out.trials.push_back(trial);
  }
  if (!best) {
    const std::vector<std::size_t> fit = search.select(minimum + kDesignExtraAttitudes);
    const std::optional<Planned> most =
        planned(request, profile, labelled(search.candidates(), fit, {}),
                max_samples(profile.magnetometer));
    throw std::invalid_argument(
        std::string(request.target.minutes ? "--minutes" : "--target") +
        ": no design within the limits of rig '" + profile.name + "' reaches " +
        target_text(request.target) + " with up to " +
        std::to_string(minimum + kDesignExtraAttitudes) + " fit attitudes and " +
        std::to_string(max_samples(profile.magnetometer)) + " samples an attitude" +
        (most ? "; the most it reaches is b " + design_number(most->worst_offset_nT) +
                    " nT, matrix " + design_number(most->worst_matrix_ppm) + " ppm in " +
                    format_duration(most->plan.total.total_s())
              : std::string()));
  }
  out.procedure = std::move(best->procedure);
  out.plan = std::move(best->plan);
  out.order_reason = internal::order_reason(out.procedure, profile);
  return out;
}

}  // namespace rig::procedures
