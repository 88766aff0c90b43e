// A session of any size for the tests of reports at scale (issue 25): n reading pairs of a
// carrier with hard and soft iron (b, A) over directions spread on the sphere (a golden-angle
// spiral, each at an attitude of its own), with a small deterministic noise, every tenth held out
// as a test reading. The same n always gives the same pairs.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "rig/app/fit/fit_request.h"
#include "rig/db/store.h"
#include "rig/solver/reading.h"

namespace rig::testing {

inline std::vector<solver::ReadingPair> generated_pairs(std::size_t n) {
  solver::Mat3 A;
  A << 1.02, 0.01, -0.004, 0.006, 0.985, 0.012, -0.008, 0.003, 1.01;
  const solver::Vec3 b(320, -180, 95);
  uint64_t state = 0x9e3779b97f4a7c15ull;
  const auto noise = [&state] {  // splitmix64 to [-1, 1)
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) / 4503599627370496.0 - 1;
  };
  std::vector<solver::ReadingPair> pairs;
  pairs.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - 2 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double phi = static_cast<double>(i) * std::numbers::pi * (3 - std::sqrt(5.0));
    const double r = std::sqrt(1 - z * z);
    const solver::Vec3 reference = 48000 * solver::Vec3(r * std::cos(phi), r * std::sin(phi), z);
    const solver::Vec3 measured = A * reference + b + 20 * solver::Vec3(noise(), noise(), noise());
    pairs.push_back(solver::make_vector_pair(
        "g" + std::to_string(i), i % 10 == 9 ? solver::ReadingSet::kTest : solver::ReadingSet::kFit,
        {static_cast<double>(i % 360), static_cast<double>(i / 360 % 90), 0}, reference, measured));
  }
  return pairs;
}

// An imported session of n generated readings, fitted with the defaults and stored; its id.
// (For the tests that link rig::app.)
inline int64_t import_generated(db::Store& store, std::size_t n) {
  db::NewSession session;
  session.source = "import";
  const int64_t id = store.create_session(session);
  store.add_readings(id, generated_pairs(n));
  app::fit_and_store(store, id, app::fit_request({}, store.session(id)));
  return id;
}

}  // namespace rig::testing
