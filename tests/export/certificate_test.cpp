// The certificate's model: what it refuses, and that its uncertainties are the covariance
// propagated correctly (against the analytic Jacobian of M = A^-1).
#include "rig/app/export/certificate.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "export_test_util.h"
#include "rig/app/common/store_access.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/fit/fits.h"
#include "rig/db/csv_import.h"
#include "rig/db/fit_json.h"

namespace rig::app {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using rig::testing::TempDir;

class CertificateModel : public ::testing::Test {
 protected:
  int64_t import_csv(const std::string& csv) {
    const auto file = dir_.path() / ("s" + std::to_string(++files_) + ".csv");
    rig::testing::write_text(file, csv);
    db::ImportOptions options;
    options.sensor = "MAG-" + std::to_string(files_);
    return db::import_readings(store_, file.string(), db::parse_reading_csv(file.string()), options)
        .session_id;
  }
  int64_t fit(int64_t session) {
    return fit_and_store(store_, session, fit_request({}, store_.session(session))).fit.id;
  }

  TempDir dir_;
  db::Store store_ = open_store(dir_.path() / "rig.db", StoreAccess::kCreate);
  int files_ = 0;
};

TEST_F(CertificateModel, IsRefusedWithoutAnAcceptedFit) {
  const int64_t id = import_csv(rig::testing::read_text(rig::testing::kData + "/paper-table1.csv"));
  fit(id);
  try {
    make_certificate(store_, id, "test");
    FAIL() << "no accepted fit, yet a certificate";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no accepted fit"), std::string::npos) << e.what();
  }
}

// The case: a fit REJECTED by its gates, accepted with --force. The certificate is
// refused until it is asked for with --force, and then its heading says so, with the reasons
// and who overrode them (issue 23).
TEST_F(CertificateModel, OfAFitThatFailedItsGatesIsRefusedAndWithForceStampedInTheHeading) {
  const int64_t id = import_csv(rig::testing::read_text(rig::testing::kData + "/paper-table1.csv"));
  FitRequest request = fit_request({}, store_.session(id));
  request.acceptance.max_after_rms_nT = 10.0;  // the paper's fit has 155.9 nT
  const db::FitRecord rejected = fit_and_store(store_, id, request).fit;
  ASSERT_EQ(rejected.status, db::FitStatus::kRejected);
  const auto refused = [&](const CertificateChoice& choice) {
    try {
      make_certificate(store_, id, "test", choice);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(issued)");
  };
  EXPECT_NE(refused({rejected.id, false}).find("failed its quality gates"), std::string::npos);
  accept_fit(store_, id, rejected.id, "ana", true, "released for a test");
  const std::string why = refused({});
  EXPECT_NE(why.find("failed its quality gates (after RMS on the fit set 155.9 nT"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("give --force"), std::string::npos) << why;

  const Certificate c = make_certificate(store_, id, "test", {std::nullopt, true});
  ASSERT_TRUE(c.gates_overridden);
  EXPECT_EQ(c.gates_overridden->by, "ana");
  EXPECT_EQ(c.gates_overridden->reasons, rejected.reasons);
  EXPECT_FALSE(c.not_accepted_issued_by);  // it is the accepted fit
  const std::string html = render_certificate_html(c);
  const std::string heading = html.substr(0, html.find("</header>"));
  EXPECT_NE(heading.find("quality gates overridden"), std::string::npos) << heading;
  EXPECT_NE(heading.find("overridden by ana at " + c.accepted_at), std::string::npos) << heading;
  EXPECT_NE(heading.find("<span class=\"reason\">after RMS on the fit set 155.9 nT is above the"),
            std::string::npos)
      << heading;
  EXPECT_NE(html.find("<dd>accepted, quality gates overridden</dd>"), std::string::npos);

  // A certificate of a fit that passed its gates has no stamp.
  const int64_t good = fit(id);
  accept_fit(store_, id, good, "bo", false);
  const std::string plain = render_certificate_html(make_certificate(store_, id, "test"));
  EXPECT_EQ(plain.find("quality gates overridden"), std::string::npos);
  EXPECT_EQ(plain.find("class=\"stamp\""), std::string::npos);
}

TEST_F(CertificateModel, IsRefusedForAFitStoredWithoutTheCovariance) {
  const int64_t id = import_csv(rig::testing::read_text(rig::testing::kData + "/paper-table1.csv"));
  const int64_t fit_id = fit(id);
  store_.accept_fit(id, fit_id, "a. person");
  // A fit stored before the covariance was kept: its JSON has no "covariance" key.
  store_.database().execute("UPDATE fits SET result = json_remove(result, '$.covariance')");
  EXPECT_FALSE(store_.fit(id, fit_id).result.covariance.has_value());
  EXPECT_THROW(make_certificate(store_, id, "test"), std::invalid_argument);
}

// U of M by the certificate's numerical propagation equals the analytic one: dM = -M dA M.
TEST_F(CertificateModel, PropagatesTheCovarianceToTheDeployedCorrection) {
  const Matrix3d A = rig::testing::rotation_deg(2, Vector3d(1, 0, 1)) *
                     (Matrix3d() << 1.02, 0.01, 0, 0.01, 0.98, 0.02, 0, 0.02, 1.01).finished();
  const int64_t id = import_csv(rig::testing::synthetic_csv(A, Vector3d(500, -200, 100), 24, 20));
  const int64_t fit_id = fit(id);
  store_.accept_fit(id, fit_id, "a. person");
  const Certificate c = make_certificate(store_, id, "test");
  const solver::FitResult r = store_.fit(id, fit_id).result;
  ASSERT_TRUE(r.covariance);
  const Matrix3d M = r.M;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(12, 12);  // d(M, b)/d(A, b)
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) J(3 * i + j, 3 * k + l) = -M(i, k) * M(l, j);
  J.bottomRightCorner<3, 3>().setIdentity();
  const Eigen::VectorXd u = (J * *r.covariance * J.transpose()).diagonal().cwiseSqrt();
  ASSERT_EQ(c.correction.size(), 12u);
  for (int k = 0; k < 12; ++k) {
    EXPECT_NEAR(c.correction[k].value, k < 9 ? M(k / 3, k % 3) : r.b(k - 9),
                1e-12 * (1 + std::abs(r.b.norm())));
    EXPECT_NEAR(c.correction[k].expanded_uncertainty, 2 * u(k), 1e-5 * 2 * u(k))
        << c.correction[k].name;
  }
  // The fit and the held-out test set, each with an uncertainty of its RMS after error.
  ASSERT_EQ(c.results.size(), 2u);
  EXPECT_EQ(c.results[0].set, "fit");
  EXPECT_EQ(c.results[1].set, "test (held out)");
  EXPECT_EQ(c.results[1].n, 6);
  EXPECT_NEAR(c.results[0].after_rms_nT, r.fit_set.after.rms, 1e-6);
  EXPECT_NEAR(c.results[1].after_rms_nT, r.test_set->after.rms, 1e-6);
  for (const auto& result : c.results) {
    EXPECT_GT(result.after_rms_U_nT, 0);
    EXPECT_GT(result.field_U_max_nT, 0);
  }
  EXPECT_EQ(c.sensor, "MAG-1");
  EXPECT_EQ(c.accepted_by, "a. person");
  EXPECT_EQ(c.operator_name, "not recorded");
  EXPECT_EQ(c.profile_sha256, "not recorded");  // an import has no profile
}

// The scalar model's parameters are M's upper triangle and b themselves: U is twice their
// standard errors, and M's lower triangle is exactly 0 with U = 0.
TEST_F(CertificateModel, OfAScalarFitGivesTwiceTheStandardErrors) {
  const Matrix3d A = (Matrix3d() << 1.02, 0.01, 0, 0.01, 0.98, 0.02, 0, 0.02, 1.01).finished();
  const int64_t id = import_csv(rig::testing::synthetic_csv(A, Vector3d(500, -200, 100), 40, 20));
  FitChoices choices;
  choices.model = "scalar";
  const Report report = fit_and_store(store_, id, fit_request(choices, store_.session(id)));
  store_.accept_fit(id, report.fit.id, "a. person");
  const Certificate c = make_certificate(store_, id, "test");
  const solver::FitResult r = store_.fit(id, report.fit.id).result;
  ASSERT_EQ(r.parameters.size(), 9u);
  ASSERT_TRUE(r.covariance);
  std::map<std::string, double> sigma;
  for (const auto& p : r.parameters) sigma[p.name] = p.std_error;
  for (const auto& p : c.correction) {
    const double expected = sigma.count(p.name) ? 2 * sigma[p.name] : 0.0;
    EXPECT_NEAR(p.expanded_uncertainty, expected, 1e-6 * (1 + expected)) << p.name;
  }
}

// A stored fit's JSON keeps the covariance, and one written before it reads as none.
TEST(StoredCovariance, RoundTripsAndIsAbsentInOldFits) {
  solver::FitResult r;
  r.parameters = {{"M11", 1, 0.1}, {"b1", 2, 0.2}};
  r.covariance = (Eigen::MatrixXd(2, 2) << 0.01, 0.002, 0.002, 0.04).finished();
  nlohmann::json j = db::to_json(r, true);
  EXPECT_EQ(*db::fit_result_from_json(j).covariance, *r.covariance);
  j.erase("covariance");
  EXPECT_FALSE(db::fit_result_from_json(j).covariance.has_value());
  j["covariance"] = nlohmann::json::array({nlohmann::json::array({1.0})});  // not 2 x 2
  EXPECT_THROW(db::fit_result_from_json(j), std::exception);
}

}  // namespace
}  // namespace rig::app
