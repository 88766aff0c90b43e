// Fit benchmarks: affine (l2 and huber) and scalar on 10^3, 10^5 and 10^6 simulated readings,
// the fit alone (cross_validate = false, the figure that matters) and with cross-validation.
// Built in CI, never run there: see docs/benchmarks.md for the figures and the command.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rig/solver/fit.h"

namespace {

using rig::solver::FitOptions;
using rig::solver::Loss;
using rig::solver::Mat3;
using rig::solver::Model;
using rig::solver::ReadingPair;
using rig::solver::ReadingSet;
using rig::solver::Vec3;

// Uniformly spread attitudes, Fm = A F + b + 10 nT noise per axis (as tests/solver).
std::vector<ReadingPair> simulate(int n, bool vector_reference) {
  std::mt19937 rng(2012);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 10.0);
  Mat3 A;
  A << 1.021, 0.012, -0.008, 0.015, 0.987, 0.011, -0.006, 0.018, 1.034;
  const Vec3 b(350, -220, 480);
  const Vec3 site(19500, 1200, 44600);
  std::vector<ReadingPair> readings;
  readings.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const rig::solver::Attitude attitude{
        180 + 180 * unit(rng), std::asin(unit(rng)) * 180 / std::numbers::pi, 180 * unit(rng)};
    const double k = std::numbers::pi / 180;
    const Mat3 R = (Eigen::AngleAxisd(attitude.phi_deg * k, Vec3::UnitZ()) *
                    Eigen::AngleAxisd(attitude.gamma_deg * k, Vec3::UnitY()) *
                    Eigen::AngleAxisd(attitude.theta_deg * k, Vec3::UnitX()))
                       .toRotationMatrix();
    const Vec3 F = R.transpose() * site;
    const Vec3 Fm = A * F + b + Vec3(noise(rng), noise(rng), noise(rng));
    const std::string label = "r" + std::to_string(i);
    readings.push_back(
        vector_reference
            ? rig::solver::make_vector_pair(label, ReadingSet::kFit, attitude, F, Fm)
            : rig::solver::make_scalar_pair(label, ReadingSet::kFit, attitude, F.norm(), Fm));
  }
  return readings;
}

// Simulated once per size and kind, outside the timed loop.
const std::vector<ReadingPair>& readings(int n, bool vector_reference) {
  static std::map<std::pair<int, bool>, std::vector<ReadingPair>> cache;
  auto [it, inserted] = cache.try_emplace({n, vector_reference});
  if (inserted) it->second = simulate(n, vector_reference);
  return it->second;
}

void run(benchmark::State& state, Model model, Loss loss, bool cross_validate) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<ReadingPair>& data = readings(n, model == Model::kAffine);
  FitOptions options;
  options.model = model;
  options.loss = loss;
  // The fixed 100 nT the figures in docs/benchmarks.md were taken with (the default is now the
  // automatic scale, which adds a few IRLS steps).
  if (loss != Loss::kL2) options.loss_scale_nT = 100;
  options.cross_validate = cross_validate;
  int evaluations = 0;
  for (auto _ : state) {
    const rig::solver::FitResult result = rig::solver::fit(data, options);
    evaluations = result.summary.iterations;
    benchmark::DoNotOptimize(result.b.data());
  }
  state.counters["evaluations"] = evaluations;
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_AffineL2(benchmark::State& s) { run(s, Model::kAffine, Loss::kL2, false); }
void BM_AffineHuber(benchmark::State& s) { run(s, Model::kAffine, Loss::kHuber, false); }
void BM_ScalarL2(benchmark::State& s) { run(s, Model::kScalar, Loss::kL2, false); }
void BM_AffineL2_CrossValidated(benchmark::State& s) { run(s, Model::kAffine, Loss::kL2, true); }
void BM_AffineHuber_CrossValidated(benchmark::State& s) {
  run(s, Model::kAffine, Loss::kHuber, true);
}
void BM_ScalarL2_CrossValidated(benchmark::State& s) { run(s, Model::kScalar, Loss::kL2, true); }

// The floor fit() cannot go below: building FitResult::readings (one ReadingResult with its
// label per reading), as evaluate_readings does, and nothing else.
void BM_ResultsOnly(benchmark::State& state) {
  const std::vector<ReadingPair>& data = readings(static_cast<int>(state.range(0)), true);
  for (auto _ : state) {
    std::vector<rig::solver::ReadingResult> results;
    results.reserve(data.size());
    for (const ReadingPair& reading : data) {
      rig::solver::ReadingResult out;
      out.label = reading.label;
      out.after_nT = reading.measured_nT.norm();
      results.push_back(std::move(out));
    }
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

#define RIG_SIZES ->Arg(1000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_AffineL2) RIG_SIZES;
BENCHMARK(BM_AffineHuber) RIG_SIZES;
BENCHMARK(BM_ScalarL2) RIG_SIZES;
BENCHMARK(BM_AffineL2_CrossValidated) RIG_SIZES;
BENCHMARK(BM_AffineHuber_CrossValidated) RIG_SIZES;
BENCHMARK(BM_ScalarL2_CrossValidated) RIG_SIZES;
BENCHMARK(BM_ResultsOnly) RIG_SIZES;

}  // namespace

// --warm-heap: keep freed memory in the process (glibc: no mmap, no trim) so that repeated
// fits reuse pages instead of faulting fresh ones in. The default measures a cold heap, as a
// single `rig fit` sees it: at 10^6 readings a fit touches ~200 MB of new pages (most of it
// FitResult::readings), which on a VM can cost more than the fit's arithmetic.
int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--warm-heap") == 0) {
      mallopt(M_MMAP_MAX, 0);
      mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
