#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

// Issue 25: the import streams its file into blocks. It held the whole file and every parsed
// pair (128 bytes a reading besides the file's 94): about three times the file at its peak.
TEST_F(RigCommand, ImportHoldsNeitherTheFileNorItsReadings) {
#if RIG_UNDER_ASAN
  GTEST_SKIP() << "under AddressSanitizer the peak RSS is its shadow memory and quarantine";
#endif
  constexpr int kReadings = 400000;
  const auto file = dir_ / "large.csv";
  {
    std::ofstream out(file, std::ios::binary);
    out << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
    char row[160];
    for (int i = 0; i < kReadings; ++i) {
      const double a = 0.001 * i;
      std::snprintf(row, sizeof row, "r%07d,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", i,
                    i % 10 ? "fit" : "test", std::fmod(a * 7, 360.0), std::fmod(a * 3, 90.0),
                    std::fmod(a, 360.0), 20000 * std::cos(a), 20000 * std::sin(a),
                    40000 + 100 * std::sin(3 * a), 20100 * std::cos(a) + 500,
                    19900 * std::sin(a) - 200, 40100 + 100 * std::sin(3 * a));
      out << row;
    }
  }
  const long file_kib = static_cast<long>(std::filesystem::file_size(file) / 1024);
  ProcessResult r;
  const long peak_kib = peak_rss_kib({kRig, "--db", db_path(), "import", file.string()}, &r);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(peak_kib, file_kib) << "peak " << peak_kib << " KiB for a file of " << file_kib
                                << " KiB";
  const json sessions = rig_json({"sessions"});
  EXPECT_EQ(sessions["sessions"][0]["pairs"], kReadings);
}

TEST_F(RigCommand, ImportPrintsTheNewSessionId) {
  const ProcessResult r = rig({"import", kData + "/paper-table1.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "1\n");
  const json again = rig_json({"import", kData + "/paper-table1.csv", "--sensor", "S-2"});
  EXPECT_EQ(again, json({{"session", 2}, {"readings", 8}}));
}

TEST_F(RigCommand, SessionsListsImportsWithTheirLatestFit) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const json sessions = rig_json({"sessions"});
  ASSERT_EQ(sessions["sessions"].size(), 1u);
  const json& s = sessions["sessions"][0];
  EXPECT_EQ(s["source"], "import");
  EXPECT_EQ(s["sensor"], "FVM-400");
  EXPECT_EQ(s["steps"], 16);     // 8 attitudes, each without and with the carrier
  EXPECT_EQ(s["readings"], 16);
  EXPECT_EQ(s["pairs"], 8);
  EXPECT_EQ(s["latest_fit"], 1);
  EXPECT_LT(s["latest_fit_after_rms_nT"].get<double>(), 200.0);
  const ProcessResult text = rig({"sessions"});
  EXPECT_NE(text.out.find("FVM-400"), std::string::npos);
}

TEST_F(RigCommand, ShowListsBothPhasesOfEveryReading) {
  import_paper();
  const json shown = rig_json({"show", "1"});
  ASSERT_EQ(shown["steps"].size(), 16u);
  int reference = 0;
  for (const auto& step : shown["steps"]) reference += step["phase"] == "reference";
  EXPECT_EQ(reference, 8);
  EXPECT_EQ(shown["source_sha256"].get<std::string>().size(), 64u);
}

TEST_F(RigCommand, ShowAndReportPageTheirRowsWithOffsetAndLimit) {
  import_paper();
  const json page = rig_json({"show", "1", "--offset", "3", "--limit", "5"});
  ASSERT_EQ(page["steps"].size(), 5u);
  const json all = rig_json({"show", "1"});
  EXPECT_EQ(page["steps"][0], all["steps"][3]);
  EXPECT_EQ(page["pairs"], 8);  // the summary is of the whole session
  const ProcessResult text = rig({"show", "1", "--limit", "2"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("steps 1 to 2 of 16 shown"), std::string::npos) << text.out;
  EXPECT_EQ(rig_json({"show", "1", "--offset", "99"})["steps"].size(), 0u);
  EXPECT_EQ(rig({"show", "1", "--limit", "-1"}).status, 2);

  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const ProcessResult report = rig({"report", "1", "--offset", "6", "--limit", "10"});
  ASSERT_EQ(report.status, 0) << report.err;
  EXPECT_NE(report.out.find("readings 7 to 8 of 8 shown"), std::string::npos) << report.out;
  EXPECT_NE(report.out.find("leave-one-out"), std::string::npos);  // the summary is of all
}

// An imported archive of 1200 readings: the text report lists the first 1000 by default and
// says so; --all-readings lists every one.
TEST_F(RigCommand, TheTextReportListsAThousandReadingsUnlessAskedForAll) {
  const auto csv = std::filesystem::path(db_path()).parent_path() / "archive.csv";
  {
    std::ofstream out(csv);
    out << "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
    for (int i = 0; i < 1200; ++i) {  // the field over a sphere of attitudes, A = 1.01 I
      const double phi = 0.3 * i, gamma = (i * 37) % 170 - 85.0;
      const double x = 48000 * std::cos(gamma * M_PI / 180) * std::cos(phi * M_PI / 180);
      const double y = 48000 * std::cos(gamma * M_PI / 180) * std::sin(phi * M_PI / 180);
      const double z = 48000 * std::sin(gamma * M_PI / 180);
      out << "r" << i << ",fit," << phi << ',' << gamma << ",0," << x << ',' << y << ',' << z
          << ',' << 1.01 * x + 120 << ',' << 1.01 * y - 80 << ',' << 1.01 * z + 40 << '\n';
    }
  }
  ASSERT_EQ(rig({"import", csv.string()}).status, 0);
  const ProcessResult fit = rig({"fit", "1"});
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_NE(fit.out.find("readings 1 to 1000 of 1200 shown (--offset, --limit, --all-readings)"),
            std::string::npos)
      << fit.out;
  EXPECT_NE(fit.out.find("\nr999 "), std::string::npos);
  EXPECT_EQ(fit.out.find("\nr1000 "), std::string::npos);
  const ProcessResult all = rig({"report", "1", "--all-readings"});
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_NE(all.out.find("\nr1199 "), std::string::npos);
  EXPECT_EQ(all.out.find(" shown (--offset"), std::string::npos);
  EXPECT_EQ(rig({"report", "1", "--all-readings", "--limit", "5"}).status, 2);
}

struct BadFile {
  const char* name;
  const char* text;
  const char* where;  // ":line:column:" expected in the message
  const char* what;   // a word the message must contain
};

class BadImport : public RigCommand, public ::testing::WithParamInterface<BadFile> {};

constexpr const char* kHeader =
    "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";

TEST_P(BadImport, ExitsTwoWithLineAndColumnAndWritesNothing) {
  import_paper();  // the database has one good session already
  const BadFile& bad = GetParam();
  const auto file = dir_ / (std::string(bad.name) + ".csv");
  write_text(file, bad.text);
  const auto before = rig_json({"sessions"});

  const ProcessResult r = rig({"import", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(file.string() + bad.where), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bad.what), std::string::npos) << r.err;
  EXPECT_EQ(rig_json({"sessions"}), before);
}

const std::string kGoodRow = "t1,fit,0,0,0,-17811,24485,35504,-16214,25628,36443\n";

INSTANTIATE_TEST_SUITE_P(
    EveryCase, BadImport,
    ::testing::Values(
        BadFile{"missing_column", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y\n"
                                  "t1,fit,0,0,0,1,2,3,4,5\n", ":1:", "meas_z"},
        BadFile{"non_numeric", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"
                               "t1,fit,0,0,0,-17811,24485,35504,-16214,2x5628,36443\n", ":2:10:", "number"},
        BadFile{"non_finite", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"
                              "t1,fit,0,0,0,-17811,24485,35504,-16214,25628,36443\n"
                              "t2,fit,45,12,16,nan,22012,40520,-5469,23690,42141\n", ":3:6:", "finite"},
        BadFile{"duplicate_label", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"
                                   "t1,fit,0,0,0,-17811,24485,35504,-16214,25628,36443\n"
                                   "t1,fit,45,12,16,-7045,22012,40520,-5469,23690,42141\n", ":3:1:", "t1"},
        BadFile{"unknown_set", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"
                               "t1,train,0,0,0,-17811,24485,35504,-16214,25628,36443\n", ":2:2:", "train"},
        BadFile{"empty_file", "", ": ", "empty"},
        BadFile{"header_only", "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n",
                ": ", "no readings"}),
    [](const ::testing::TestParamInfo<BadFile>& param_info) { return std::string(param_info.param.name); });

TEST_F(RigCommand, ImportOfAMissingFileExitsTwo) {
  const ProcessResult r = rig({"import", (dir_ / "nope.csv").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(db_path()));
}

TEST_F(RigCommand, UsageErrorsExitTwoAndVersionExitsZero) {
  EXPECT_EQ(rig({"frobnicate"}).status, 2);
  EXPECT_EQ(rig({"fit"}).status, 2);
  EXPECT_EQ(rig({"fit", "1", "--loss", "l3"}).status, 2);
  const ProcessResult version = run_process({kRig, "--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("rig "), std::string::npos);
}

TEST_F(RigCommand, UnknownSessionExitsTwoWithAMessage) {
  import_paper();
  const ProcessResult r = rig({"fit", "42"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("42"), std::string::npos) << r.err;
  EXPECT_EQ(rig({"report", "1"}).status, 2);  // session exists, has no fit yet
}

TEST_F(RigCommand, ReadingCommandsOnAMissingDatabaseExitTwoAndCreateNothing) {
  EXPECT_EQ(rig({"sessions"}).status, 2);
  EXPECT_FALSE(std::filesystem::exists(db_path()));
}

TEST_F(RigCommand, DatabaseComesFromTheEnvironmentWhenNotGiven) {
  const std::string env_db = (dir_ / "from-env.db").string();
  const ProcessResult r =
      run_process({kRig, "import", kData + "/paper-table1.csv"}, {"RIG_DB=" + env_db});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(env_db));
}

}  // namespace
}  // namespace rig::testing
