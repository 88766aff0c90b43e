// Issue 25: `rig fit` of a large import holds each reading's fields once, as the store's
// columns (solver::ReadingColumns): it held every reading as a 128-byte ReadingPair and then a
// 64-byte copy of the fit set's fields, besides the 112-byte per-reading results every fit
// reports and its 8-byte cross-validated errors (c723bc9: about 330 bytes a reading at the peak).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

TEST_F(RigCommand, FitHoldsEachReadingOnce) {
#if RIG_UNDER_ASAN
  GTEST_SKIP() << "under AddressSanitizer the peak RSS is its shadow memory and quarantine";
#endif
  constexpr int kReadings = 300000;
  const auto file = dir_ / "large.csv";
  {
    std::ofstream out(file, std::ios::binary);
    out << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
    char row[200];
    for (int i = 0; i < kReadings; ++i) {  // a golden-angle spiral over the sphere, all fit
      const double z = 1 - 2 * (i + 0.5) / kReadings, r = std::sqrt(1 - z * z), a = 2.399963 * i;
      const double fx = 50000 * r * std::cos(a), fy = 50000 * r * std::sin(a), fz = 50000 * z;
      std::snprintf(row, sizeof row, "r%07d,fit,%.2f,%.2f,0,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", i,
                    std::fmod(a * 57.29577951, 360.0), std::asin(z) * 57.29577951, fx, fy, fz,
                    1.02 * fx + 0.01 * fy + 300 + std::sin(7.0 * i), 0.99 * fy - 100,
                    1.01 * fz + 0.02 * fx + 50 + std::cos(5.0 * i));
      out << row;
    }
  }
  ASSERT_EQ(rig({"import", file.string()}).status, 0);
  ASSERT_EQ(rig({"import", kData + "/paper-table1.csv"}).status, 0);
  ProcessResult r;
  // What a fit costs beyond the readings: the binary, SQLite's cache, the paper's 8 readings.
  const long base_kib = peak_rss_kib({kRig, "--db", db_path(), "fit", "2"}, &r);
  ASSERT_EQ(r.status, 0) << r.err;
  const long peak_kib = peak_rss_kib({kRig, "--db", db_path(), "fit", "1"}, &r);
  ASSERT_EQ(r.status, 0) << r.err;
  const double bytes_per_reading = 1024.0 * static_cast<double>(peak_kib - base_kib) / kReadings;
  // Today about 250: the columns' 100, the results' 112, the cross-validated errors' 8 and the
  // fit set's index. 270 leaves room for the allocator, and none for a second copy of the fields.
  EXPECT_LT(bytes_per_reading, 270)
      << "peak " << peak_kib << " KiB, " << base_kib << " KiB for 8 readings";
  std::printf("fit of %d readings: peak %ld KiB, %.0f bytes a reading beyond %ld KiB\n", kReadings,
              peak_kib, bytes_per_reading, base_kib);
}

}  // namespace
}  // namespace rig::testing
