// A slot's mounting in the attitude model's fit (issue 29): the sensor in slot2 is mounted at
// 90 degrees of yaw; its fit takes that as its nominal installation and recovers only the small
// error relative to it, as the sensor in slot1 (mounted as the table) does.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "batch_profile.h"
#include "engine_fixture.h"

namespace rig::testing {
namespace {

class BatchMounting : public EngineOnSimulator {
 protected:
  void SetUp() override {
    std::string text = batch_profile_text(drivers::load_default_profile().text, 2);
    text.replace(text.find("name = \"slot2\""), 14, "name = \"slot2\"\nmounting_deg = [90, 0, 0]");
    std::ofstream(profile_file_) << text;
    SimDevice device;
    device.profile_file = profile_file_.string();
    start_simulator({}, drivers::default_truth(), device);
  }
  ProcessResult rig(std::vector<std::string> args) const {
    std::vector<std::string> argv{RIG_BINARY,   "--json",
                                  "--db",       db_file_.string(),
                                  "--rig",      profile_file_.string(),
                                  "--endpoint", "127.0.0.1:" + std::to_string(sim_->port())};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv);
  }
  // The attitude model of a new fit of `session` (`rig fit`).
  nlohmann::json attitude_of(int session) const {
    const ProcessResult r = rig({"fit", std::to_string(session)});
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out).at("result").at("attitude");
  }

  TempDir dir_;
  std::filesystem::path db_file_ = dir_ / "run.db";
  std::filesystem::path profile_file_ = dir_ / "mounted.toml";
};

TEST_F(BatchMounting, TheAttitudeFitTakesTheSlotsMountingAsItsNominalInstallation) {
  const ProcessResult run =
      rig({"run", std::string(RIG_PROCEDURES_DIR) + "/quick6.toml", "--yes", "--time-scale",
           std::to_string(kSpeed), "--sensors", "slot1=SN-A,slot2=SN-B"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json as_table = attitude_of(1);
  const nlohmann::json turned = attitude_of(2);
  // Without the mounting the fit would find the sensor frame turned by 90 degrees.
  EXPECT_LT(turned.at("frame").at("angle_deg").get<double>(), 1.0) << turned.dump();
  EXPECT_LT(as_table.at("frame").at("angle_deg").get<double>(), 1.0) << as_table.dump();
  EXPECT_NE(turned.at("chain").get<std::string>().find("mounted as slot2's mounting_deg"),
            std::string::npos)
      << turned.dump();
  EXPECT_EQ(as_table.at("chain").get<std::string>().find("mounted"), std::string::npos);
}

}  // namespace
}  // namespace rig::testing
