#include <gtest/gtest.h>

#include <cmath>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

// Table 1 of Xu et al. (2012) fitted by an independent least-squares solution (issue 2).
constexpr double kPaperA[3][3] = {
    {0.96347, 0.00604, 0.02567}, {0.01575, 0.98501, 0.03390}, {0.04522, 0.00756, 1.05855}};
constexpr double kPaperB[3] = {17.89, 725.59, -445.55};
constexpr double kPaperBefore[8] = {749, 2004, 2815, 1249, -878, -377, -2307, 1174};

TEST_F(RigCommand, FitOfThePaperReproducesTheIndependentLeastSquares) {
  import_paper();
  const json report = rig_json({"fit", "1"});
  const json& r = report["result"];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r["A"][i][j].get<double>(), kPaperA[i][j], 1e-4);
    EXPECT_NEAR(r["b"][i].get<double>(), kPaperB[i], 0.05);
  }
  ASSERT_EQ(r["readings"].size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(r["readings"][k]["before_nT"].get<double>(), kPaperBefore[k], 1.0);
  }
}

TEST_F(RigCommand, FitPrintsTheWholeReportForPeople) {
  import_paper();
  const ProcessResult r = rig({"fit", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* part : {"A = ", "M = ", "K = ", "Fc = ", "std error", "before", "after",
                           "leave-one-out", "Outliers", "Solver"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << "missing '" << part << "' in\n" << r.out;
  }
}

TEST_F(RigCommand, ReportPrintsAStoredFitExactlyAsItWasMade) {
  import_paper();
  const json made = rig_json({"fit", "1"});
  ASSERT_EQ(rig({"fit", "1", "--loss", "huber", "--loss-scale", "50"}).status, 0);
  EXPECT_EQ(rig_json({"report", "1", "--fit", "1"}), made);
  const ProcessResult formatted = rig({"report", "1", "--fit", "1", "--format", "json"});
  EXPECT_EQ(json::parse(formatted.out), made);
  EXPECT_EQ(rig_json({"report", "1"})["result"]["loss"], "huber");  // latest by default
  EXPECT_EQ(rig({"report", "1", "--fit", "9"}).status, 2);
}

TEST_F(RigCommand, ScalarModelRefusesThePapersEightReadings) {
  import_paper();
  const ProcessResult r = rig({"fit", "1", "--model", "scalar"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("9"), std::string::npos) << r.err;
}

TEST_F(RigCommand, OrthogonalityFileEntersThePaperDecomposition) {
  import_paper();
  const auto c_file = dir_ / "c.toml";
  write_text(c_file, "C = [[1.0, 0.01, 0.0], [0.0, 1.0, 0.02], [0.0, 0.0, 1.0]]\n");
  const json report = rig_json({"fit", "1", "--orthogonality", c_file.string()});
  const json& d = report["result"]["decomposition"];
  EXPECT_NEAR(d["C"][0][1].get<double>(), 0.01, 1e-12);
  // K = A C^-1, so K C must give A back.
  const json& a = report["result"]["A"];
  const json& k = d["K"];
  const double c[3][3] = {{1.0, 0.01, 0.0}, {0.0, 1.0, 0.02}, {0.0, 0.0, 1.0}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double kc = 0;
      for (int m = 0; m < 3; ++m) kc += k[i][m].get<double>() * c[m][j];
      EXPECT_NEAR(kc, a[i][j].get<double>(), 1e-9);
    }
  }
  write_text(c_file, "C = [[1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n");
  const ProcessResult bad = rig({"fit", "1", "--orthogonality", c_file.string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find(c_file.string() + ":1:"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace rig::testing
