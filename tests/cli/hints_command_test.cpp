// The hints a new user needs (issue 26, item 11): each error names what was tried and the next
// step, seen as the real command prints it.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A loopback port nothing listens on: bound by the kernel's choice, then closed.
int closed_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof address;
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), size), 0);
  EXPECT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size), 0);
  ::close(fd);
  return ntohs(address.sin_port);
}

TEST_F(RigCommand, ProbeWithNoRigNamesTheEndpointAndTheSimulator) {
  const std::string endpoint = "127.0.0.1:" + std::to_string(closed_port());
  const ProcessResult r = rig({"probe", "--endpoint", endpoint});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(
      has(r.err, "cannot connect to " + endpoint +
                     ": Connection refused (is `rig sim` "
                     "running? pass --endpoint HOST:PORT, or --rig PROFILE, for another rig)"))
      << r.err;
}

TEST_F(RigCommand, AcceptWithoutFitNamesTheSessionsFits) {
  import_paper();
  const ProcessResult none = rig({"accept", "1"});
  EXPECT_EQ(none.status, 2);
  EXPECT_TRUE(has(none.err, "rig: --fit is required, and session 1 has no fits yet (rig fit 1)"))
      << none.err;

  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const ProcessResult one = rig({"accept", "1"});
  EXPECT_EQ(one.status, 2);
  EXPECT_TRUE(has(one.err,
                  "rig: --fit is required: the session has one fit, 1: rig accept 1 "
                  "--fit 1\n"))
      << one.err;

  ASSERT_EQ(rig({"fit", "1", "--loss", "huber"}).status, 0);
  const ProcessResult two = rig({"accept", "1"});
  EXPECT_EQ(two.status, 2);
  EXPECT_TRUE(has(two.err,
                  "rig: --fit is required: session 1 has 2 fits, 1 (affine, candidate), "
                  "2 (affine, "))
      << two.err;
  EXPECT_TRUE(has(two.err, "): rig accept 1 --fit N (rig fits 1 compares them)")) << two.err;
  EXPECT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // named, it is accepted
}

TEST_F(RigCommand, AMistypedOptionGetsTheOptionItWasMeantToBe) {
  import_paper();
  const ProcessResult r = rig({"fit", "1", "--modle", "affine"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.err, "rig: unknown option '--modle'; did you mean '--model'?")) << r.err;
  const ProcessResult far = rig({"fit", "1", "--zzzzzzzz"});  // nothing close: CLI11's words
  EXPECT_EQ(far.status, 2);
  EXPECT_FALSE(has(far.err, "did you mean")) << far.err;
  const ProcessResult as_json = rig({"--json", "sessions", "--limt", "3"});
  EXPECT_EQ(as_json.status, 2);
  const std::string error = nlohmann::json::parse(as_json.out)["error"];
  EXPECT_TRUE(
      has(error, "not expected: 3 --limt; unknown option '--limt'; did you mean '--limit'?"))
      << error;
  const ProcessResult two = rig({"--json", "sessions", "--limt", "3", "--ofset", "1"});
  const std::string both = nlohmann::json::parse(two.out)["error"];
  EXPECT_TRUE(has(both,
                  "; unknown option '--limt'; did you mean '--limit'?; unknown option "
                  "'--ofset'; did you mean '--offset'?"))
      << both;
  EXPECT_FALSE(has(both, "\n")) << both;
}

TEST_F(RigCommand, AnUnknownImportColumnListsTheColumns) {
  write_text(dir_ / "table2.csv", "label,set,meas_total\nt1,test,48000\n");
  const ProcessResult r = rig({"import", (dir_ / "table2.csv").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.err,
                  "table2.csv:1:3: unknown column 'meas_total' (the columns: label, set, "
                  "phi_deg, gamma_deg, theta_deg, ref_x, ref_y, ref_z, ref_total, meas_x, "
                  "meas_y, meas_z)"))
      << r.err;
}

TEST_F(RigCommand, OneOfAThingIsSaidInTheSingular) {
  write_text(dir_ / "one.csv",
             "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"
             "a,fit,0,0,0,1,2,3,4,5,6\n");
  const ProcessResult r = rig({"import", (dir_ / "one.csv").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.err, "imported 1 reading from ")) << r.err;
}

TEST_F(RigCommand, AMissingDatabaseIsNamedAndPassDbOnlyWhenItWasNotPassed) {
  const ProcessResult given = rig({"sessions"});
  EXPECT_EQ(given.status, 2);
  EXPECT_TRUE(
      has(given.err, "rig: no database at " + db_path() + " (import or run a session first)\n"))
      << given.err;
  const std::string folder = dir_.path().string();
  const ProcessResult by_default =
      run_process({"/bin/sh", "-c", "cd '" + folder + "' && exec '" + kRig + "' sessions"});
  EXPECT_EQ(by_default.status, 2);
  EXPECT_TRUE(has(by_default.err, "rig: no database at " + folder +
                                      "/rig.db (import or run a session first, or pass --db FILE)"))
      << by_default.err;
}

// Issue 26, item 12: on the paper's 8 attitudes b1 = 17.89 +- 402.50 nT. It is said, as a
// warning (the fit still passes its gates), wherever the fit is read.
TEST_F(RigCommand, AParameterTheReadingsDoNotDetermineIsSaidWhereverTheFitIsRead) {
  import_paper();
  const std::string warning = "b1: not determined by these readings (17.89 +- 402.50 nT)";
  const ProcessResult fit = rig({"fit", "1"});
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_TRUE(has(fit.err, "rig: warning: " + warning + "\n")) << fit.err;
  EXPECT_TRUE(has(fit.out,
                  "Verdict: candidate (passed the quality gates; not accepted yet)\n"
                  "  Warning: " +
                      warning + "\n"))
      << fit.out;
  EXPECT_FALSE(has(fit.out, "b2: not determined")) << fit.out;  // 725.59 +- 402.50

  const nlohmann::json report = rig_json({"report", "1"});
  EXPECT_EQ(report["status"], "candidate");
  EXPECT_EQ(report["warnings"], nlohmann::json::array({warning}));
  EXPECT_TRUE(report["reasons"].empty());

  const std::string page = (dir_ / "report.html").string();
  ASSERT_EQ(rig({"report", "1", "--format", "html", "-o", page}).status, 0);
  EXPECT_TRUE(has(read_text(page), "<p class=\"warning\">Warning: " + warning + "</p>"));
}

}  // namespace
}  // namespace rig::testing
