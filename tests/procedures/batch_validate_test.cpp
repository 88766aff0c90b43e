// `rig validate` on a profile of several magnetometers (issue 29): how long a step's sampling
// takes with every sensor read at each tick, and a warning when the reads outlast a tick.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "batch_profile.h"
#include "procedure_test_util.h"
#include "process.h"

namespace rig::procedures {
namespace {

using rig::testing::ProcessResult;
using rig::testing::run_process;

class BatchValidate : public ::testing::Test {
 protected:
  // quick6 (5 samples at 10 Hz) against the default profile with `magnetometers`, its
  // connection's transport, host and port replaced by `transport`.
  ProcessResult validate(const std::string& magnetometers, const std::string& transport,
                         bool json) {
    std::string text =
        rig::testing::with_magnetometers(drivers::load_default_profile().text, magnetometers);
    const std::string tcp =
        "transport = \"tcp\"          # \"tcp\" (host, port) or \"rtu\" (device, baud, parity, "
        "data_bits, stop_bits)\nhost = \"127.0.0.1\"\nport = 1502";
    text.replace(text.find(tcp), tcp.size(), transport);
    const auto file = dir_.path() / "batch.toml";
    std::ofstream(file) << text;
    std::vector<std::string> args{RIG_BINARY, "validate", testing::kExamples + "/quick6.toml",
                                  "--rig", file.string()};
    if (json) args.insert(args.begin() + 1, "--json");
    return run_process(args);
  }
  rig::testing::TempDir dir_;
};

TEST_F(BatchValidate, SaysHowLongAStepsSamplingTakesForTheBatch) {
  // Three sensors behind one multiplexer board, their registers contiguous: one request.
  const std::string mux = rig::testing::multiplexer_magnetometers_toml(3, 9);
  const ProcessResult text = validate(mux, "transport = \"tcp\"\nport = 1502", false);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("batch: 3 magnetometers read each sample in 1 request, about 2.0 ms of "
                          "100.0 ms between samples; a step's sampling 0.50 s (window 0.50 s)"),
            std::string::npos)
      << text.out;
  EXPECT_EQ(text.err.find("warning"), std::string::npos) << text.err;

  const ProcessResult r = validate(mux, "transport = \"tcp\"\nport = 1502", true);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto b = nlohmann::json::parse(r.out).at("batch_sampling");
  EXPECT_EQ(b.at("sensors"), 3);
  EXPECT_EQ(b.at("modbus_requests"), 1);
  EXPECT_DOUBLE_EQ(b.at("sampling_s").get<double>(), 0.5);
}

TEST_F(BatchValidate, WarnsWhenTheBatchsReadsOutlastTheTimeBetweenSamples) {
  // Eight sensors apart on a 9600 Bd line: 8 requests of 9 registers, 38 characters of 10 bits
  // each (39.6 ms), then their 8 counters again, 2 registers each (24 characters, 25.0 ms):
  // 516.7 ms a tick against 100 ms at 10 Hz.
  const ProcessResult r =
      validate(rig::testing::multiplexer_magnetometers_toml(8, 100),
               "transport = \"rtu\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 9600", false);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("batch: 8 magnetometers read each sample in 16 requests, about 516.7 ms"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("quick6.toml:12: the batch's 8 magnetometers take 16 requests a sample, "
                       "about 516.7 ms, longer than the 100.0 ms between samples at rate_hz: a "
                       "step's sampling takes about 2583.3 ms, not its window of 500.0 ms"),
            std::string::npos)
      << r.err;
}

TEST_F(BatchValidate, AProfileOfOneMagnetometerHasNoBatchSampling) {
  const ProcessResult r = validate(rig::testing::multiplexer_magnetometers_toml(1, 9),
                                   "transport = \"tcp\"\nport = 1502", true);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("batch_sampling"));
}

}  // namespace
}  // namespace rig::procedures
