#include "rig/drivers/profile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "rig/drivers/errors.h"

namespace rig::drivers {
namespace {

std::string default_text() { return load_default_profile().text; }

int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// Replaces the unique `from` by `to` in `text` (default: the default profile) and returns it.
std::string edited(const std::string& from, const std::string& to,
                   std::string text = default_text()) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "not unique: " << from;
  text.replace(pos, from.size(), to);
  return text;
}

// Parses and returns the error; fails the test when parsing succeeds.
ProfileError error_of(const std::string& text) {
  try {
    parse_profile(text, "lab.toml");
  } catch (const ProfileError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error";
  return ProfileError("", 0, "");
}

TEST(Profile, DefaultProfileParses) {
  const RigProfile p = load_default_profile();
  EXPECT_EQ(p.name, "rig-sim");
  const auto& tcp = std::get<TcpEndpoint>(p.connection.transport);
  EXPECT_EQ(tcp.host, "127.0.0.1");
  EXPECT_EQ(tcp.port, 1502);
  EXPECT_TRUE(p.turntable.limits[0].continuous);
  EXPECT_DOUBLE_EQ(p.turntable.limits[1].max_deg, 90.0);
  EXPECT_EQ(p.turntable.axes[2].target.address, 14);
  EXPECT_EQ(p.turntable.axes[2].target.format.order, WordOrder::kCdab);
  const auto& m = std::get<ModbusMagnetometerProfile>(p.magnetometer.kind);
  ASSERT_TRUE(m.sample_counter);
  EXPECT_DOUBLE_EQ(m.field[0].format.scale, 0.01);
  EXPECT_EQ(p.fixture.outputs.at("carrier"), 0);
  EXPECT_EQ(p.kinematics.links[0].axis, SensorAxis::kZ);
  EXPECT_EQ(p.kinematics.links[1].axis, SensorAxis::kX);
}

TEST(Profile, ShippedFileIsInstalledNextToTheBinaries) {
  EXPECT_TRUE(std::filesystem::exists(default_profile_path()));
}

TEST(Profile, UnknownKeyNamesFileAndLine) {
  const std::string text = edited("max_rate = 30.0", "max_rate = 30.0\nmax_speed = 3");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.file(), "lab.toml");
  EXPECT_EQ(e.line(), line_of(text, "max_speed"));
  EXPECT_NE(std::string(e.what()).find("unknown key 'turntable.axes.phi.max_speed'"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("lab.toml:" + std::to_string(e.line()) + ": ", 0), 0u);
}

TEST(Profile, WrongTypeNamesFileAndLine) {
  const std::string text = edited("unit_id = 1", "unit_id = \"one\"");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "unit_id = \"one\""));
  EXPECT_NE(e.message().find("connection.unit_id' must be an integer"), std::string::npos)
      << e.what();
}

TEST(Profile, OverlappingRegistersAreRefused) {
  // theta's position (float32 at input 14..15) moved onto gamma's (12..13): overlaps at 13.
  const std::string text = edited("position = { table = \"input\", address = 14,",
                                  "position = { table = \"input\", address = 13,");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "address = 13,"));
  EXPECT_NE(e.message().find("overlaps turntable.axes.gamma.position"), std::string::npos)
      << e.what();
}

TEST(Profile, MissingRequiredRegisterIsRefused) {
  const std::string text = edited(
      "position = { table = \"input\", address = 12, type = \"float32\", order = \"cdab\" }\n", "");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "[turntable.axes.gamma]"));
  EXPECT_NE(e.message().find("missing required table 'turntable.axes.gamma.position'"),
            std::string::npos)
      << e.what();
}

TEST(Profile, ImpossibleLimitIsRefused) {
  std::string text = edited(
      "min = -90.0\nmax = 90.0\nmax_rate = 20.0\nmax_acceleration = 40.0\n"
      "in_position = 0.01\ntarget   = { table = \"holding\", address = 14",
      "min = 10.0\nmax = 10.0\nmax_rate = 20.0\nmax_acceleration = 40.0\n"
      "in_position = 0.01\ntarget   = { table = \"holding\", address = 14");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "max = 10.0"));
  EXPECT_EQ(e.message(), "turntable.axes.theta.max must be > min (10 deg) (got 10)") << e.what();
  const ProfileError rate = error_of(edited("max_rate = 30.0", "max_rate = -1"));
  EXPECT_EQ(rate.message(), "turntable.axes.phi.max_rate must be > 0 deg/s (got -1)")
      << rate.what();
}

// Issue 10: max_rate = nan or inf reached the controller's rate register.
TEST(Profile, NanAndInfinityAreRefusedAtTheirLine) {
  for (const std::string value : {"nan", "inf", "-inf", "+nan"}) {
    const std::string text = edited("max_rate = 30.0", "max_rate = " + value);
    const ProfileError e = error_of(text);
    EXPECT_EQ(e.line(), line_of(text, "max_rate = " + value)) << value;
    EXPECT_NE(std::string(e.what()).find("must be a finite number"), std::string::npos) << e.what();
  }
}

// fuzz_codec found that a subnormal scale cannot be inverted to encode a target.
TEST(Profile, AScaleNearZeroOrHugeIsRefused) {
  for (const std::string scale : {"0.0", "1e-310", "-1e-12", "1e12"}) {
    const std::string text = edited(
        "target   = { table = \"holding\", address = 10, type = \"float32\", order = \"cdab\" }",
        "target   = { table = \"holding\", address = 10, type = \"float32\", order = \"cdab\", "
        "scale = " +
            scale + " }");
    EXPECT_NE(std::string(error_of(text).what()).find("within 1e-9 .. 1e9"), std::string::npos)
        << scale;
  }
}

TEST(Profile, BadEnumerationsAreRefused) {
  EXPECT_NE(error_of(edited("type = \"uint16\" }\nstatus", "type = \"word\" }\nstatus"))
                .message()
                .find("must be int16, uint16"),
            std::string::npos);
  EXPECT_NE(error_of(edited("outer = \"+z\"", "outer = \"+w\"")).message().find("outer"),
            std::string::npos);
  EXPECT_NE(error_of(edited("transport = \"tcp\"", "transport = \"udp\"")).message().find("tcp"),
            std::string::npos);
}

TEST(Profile, SyntaxErrorHasALine) {
  const std::string text = edited("retries = 3", "retries = = 3");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "retries = = 3"));
}

// ---- Issue 10: physical ranges, each refused in words with the value that was given --------

// The message of the one problem `from` -> `to` causes.
std::string problem_of(const std::string& from, const std::string& to) {
  const ProfileError e = error_of(edited(from, to));
  EXPECT_EQ(e.problems().size(), 1u) << e.what();
  return e.message();
}

TEST(ProfileRanges, MaxRateMustBePositive) {
  EXPECT_EQ(problem_of("max_rate = 30.0", "max_rate = 0"),
            "turntable.axes.phi.max_rate must be > 0 deg/s (got 0)");
}

TEST(ProfileRanges, MaxRateIsBoundedAndAHugeOneIsShownAsWritten) {
  EXPECT_EQ(problem_of("max_rate = 30.0", "max_rate = 1e308"),
            "turntable.axes.phi.max_rate must be at most 3600 deg/s (got 1e+308)");
  EXPECT_NO_THROW(parse_profile(edited("max_rate = 30.0", "max_rate = 3600.0"), "lab.toml"));
}

TEST(ProfileRanges, MaxAccelerationMustBePositiveAndBounded) {
  EXPECT_EQ(problem_of("max_acceleration = 60.0", "max_acceleration = 0.0"),
            "turntable.axes.phi.max_acceleration must be > 0 deg/s^2 (got 0)");
  EXPECT_EQ(problem_of("max_acceleration = 60.0", "max_acceleration = 2e5"),
            "turntable.axes.phi.max_acceleration must be at most 100000 deg/s^2 (got 200000)");
}

TEST(ProfileRanges, MinMustBeBelowMaxOnALimitedAxis) {
  EXPECT_EQ(problem_of("min = -90.0\nmax = 90.0\nmax_rate = 20.0\nmax_acceleration = 40.0\n"
                       "in_position = 0.01\ntarget   = { table = \"holding\", address = 12",
                       "min = 20.0\nmax = -20.0\nmax_rate = 20.0\nmax_acceleration = 40.0\n"
                       "in_position = 0.01\ntarget   = { table = \"holding\", address = 12"),
            "turntable.axes.gamma.max must be > min (20 deg) (got -20)");
}

TEST(ProfileRanges, InPositionWindowMustBePositiveAndSane) {
  const std::string phi = "in_position = 0.01\ntarget   = { table = \"holding\", address = 10";
  const std::string rest = "\ntarget   = { table = \"holding\", address = 10";
  EXPECT_EQ(problem_of(phi, "in_position = 0" + rest),
            "turntable.axes.phi.in_position must be > 0 deg (got 0)");
  EXPECT_EQ(problem_of(phi, "in_position = 45.0" + rest),
            "turntable.axes.phi.in_position must be at most 10 deg (got 45)");
}

TEST(ProfileRanges, TimeoutsMustBePositiveAndBounded) {
  EXPECT_EQ(problem_of("response_timeout_ms = 500", "response_timeout_ms = 0"),
            "connection.response_timeout_ms must be > 0 ms and at most 600000 ms (got 0)");
  EXPECT_EQ(problem_of("sample_timeout_ms = 2000", "sample_timeout_ms = 1000000000"),
            "magnetometer.sample_timeout_ms must be > 0 ms and at most 600000 ms (got 1000000000)");
  EXPECT_EQ(problem_of("[turntable.registers]",
                       "[turntable]\nconfirm_timeout_ms = 0\n"
                       "[turntable.registers]"),
            "turntable.confirm_timeout_ms must be > 0 ms and at most 600000 ms (got 0)");
}

TEST(ProfileRanges, LatencyMayBeZeroButNotNegative) {
  EXPECT_EQ(problem_of("[turntable.registers]",
                       "[turntable]\nstatus_latency_ms = -1\n"
                       "[turntable.registers]"),
            "turntable.status_latency_ms must be >= 0 ms and at most 60000 ms (got -1)");
  EXPECT_EQ(problem_of("retry_backoff_ms = 20", "retry_backoff_ms = -5"),
            "connection.retry_backoff_ms must be >= 0 ms and at most 60000 ms (got -5)");
}

TEST(ProfileRanges, StopTimeoutDefaultsToFiveSecondsAndIsBounded) {
  EXPECT_EQ(load_default_profile().turntable.stop_timeout, std::chrono::milliseconds(5000));
  const RigProfile p = parse_profile(
      edited("[turntable.registers]", "[turntable]\nstop_timeout_ms = 750\n[turntable.registers]"),
      "lab.toml");
  EXPECT_EQ(p.turntable.stop_timeout, std::chrono::milliseconds(750));
  EXPECT_EQ(problem_of("[turntable.registers]",
                       "[turntable]\nstop_timeout_ms = 0\n"
                       "[turntable.registers]"),
            "turntable.stop_timeout_ms must be > 0 ms and at most 600000 ms (got 0)");
  EXPECT_EQ(problem_of("[turntable.registers]",
                       "[turntable]\nstop_timeout_ms = 600001\n"
                       "[turntable.registers]"),
            "turntable.stop_timeout_ms must be > 0 ms and at most 600000 ms (got 600001)");
}

TEST(ProfileRanges, EveryRangeProblemIsReportedAtOnce) {
  std::string text = edited("max_rate = 30.0", "max_rate = 0");
  text.replace(text.find("in_position = 0.01"), 18, "in_position = 50.0");
  text.replace(text.find("max_acceleration = 60.0"), 23, "max_acceleration = -1");
  const ProfileError e = error_of(text);
  ASSERT_EQ(e.problems().size(), 3u) << e.what();
  EXPECT_EQ(e.problems()[0].line(), line_of(text, "max_rate = 0"));
  EXPECT_EQ(e.problems()[1].line(), line_of(text, "max_acceleration = -1"));
  EXPECT_EQ(e.problems()[2].line(), line_of(text, "in_position = 50.0"));
}

// ---- Issue 10: the controller's watchdog ----------------------------------------------------

TEST(ProfileWatchdog, TheDefaultProfileHasOne) {
  const RigProfile p = load_default_profile();
  ASSERT_TRUE(p.turntable.watchdog);
  EXPECT_EQ(p.turntable.watchdog->counter.table, Table::kHolding);
  EXPECT_EQ(p.turntable.watchdog->counter.address, 30);
  EXPECT_EQ(p.turntable.watchdog->period, std::chrono::milliseconds(1000));
  EXPECT_EQ(p.turntable.watchdog->counter.name, "turntable.watchdog.register");
  const auto regs = p.all_registers();
  EXPECT_NE(std::find(regs.begin(), regs.end(), &p.turntable.watchdog->counter), regs.end());
}

TEST(ProfileWatchdog, IsOptional) {
  const std::string text = edited(
      "[turntable.watchdog]\nregister = { table = \"holding\", address = 30, type = \"uint16\" }\n"
      "period_ms = 1000\n",
      "");
  EXPECT_FALSE(parse_profile(text, "lab.toml").turntable.watchdog);
}

TEST(ProfileWatchdog, PeriodIsBounded) {
  EXPECT_EQ(problem_of("period_ms = 1000", "period_ms = 5"),
            "turntable.watchdog.period_ms must be >= 20 ms and at most 60000 ms (got 5)");
  EXPECT_EQ(problem_of("period_ms = 1000", "period_ms = 3600000"),
            "turntable.watchdog.period_ms must be >= 20 ms and at most 60000 ms (got 3600000)");
  EXPECT_EQ(problem_of("period_ms = 1000\n", ""),
            "missing required key 'turntable.watchdog.period_ms'");
}

TEST(ProfileWatchdog, RegisterIsARawHoldingCounter) {
  const std::string reg = "register = { table = \"holding\", address = 30, type = \"uint16\" }";
  EXPECT_NE(problem_of(reg, "register = { table = \"input\", address = 30, type = \"uint16\" }")
                .find("turntable.watchdog.register: must be in the holding table"),
            std::string::npos);
  EXPECT_NE(problem_of(reg, "register = { table = \"holding\", address = 30, type = \"int16\" }")
                .find("must be uint16, uint32 or int32"),
            std::string::npos);
  EXPECT_NE(problem_of(reg,
                       "register = { table = \"holding\", address = 30, type = \"uint16\", "
                       "scale = 2.0 }")
                .find("no scale or offset"),
            std::string::npos);
  EXPECT_NE(problem_of(reg, "register = { table = \"holding\", address = 0, type = \"uint16\" }")
                .find("overlaps turntable.registers.command"),
            std::string::npos);
  EXPECT_EQ(problem_of("period_ms = 1000", "perod_ms = 1000"),
            "unknown key 'turntable.watchdog.perod_ms'; did you mean "
            "'turntable.watchdog.period_ms'?");
}

// ---- Issue 11: TOML syntax errors in plain words, at line and column -------------------------

// "lab.toml:LINE:COLUMN: message" for the text's one syntax error.
std::string syntax_error_of(const std::string& text) {
  const ProfileError e = error_of(text);
  EXPECT_GT(e.column(), 0) << e.what();
  const std::string what = e.what();
  EXPECT_EQ(what.find("Error while parsing"), std::string::npos) << what;
  return what;
}

TEST(ProfileSyntax, AnUnclosedTableHeaderSaysWhatIsMissing) {
  const std::string text = edited("[turntable.commands]", "[turntable.commands");
  EXPECT_EQ(syntax_error_of(text),
            "lab.toml:" + std::to_string(line_of(text, "[turntable.commands")) +
                ":20: expected ']' to close the table header");
}

TEST(ProfileSyntax, ABareWordIsNotAValue) {
  const std::string text = edited("retries = 3", "retries = three");
  const ProfileError e = error_of(text);
  // toml++ stops inside the word (after trying `true`); the word is quoted whole all the same.
  EXPECT_GE(e.column(), 11);
  EXPECT_LE(e.column(), 15);
  EXPECT_EQ(syntax_error_of(text),
            "lab.toml:" + std::to_string(line_of(text, "retries = three")) + ":" +
                std::to_string(e.column()) +
                ": 'three' is not a value: text needs quotes (\"three\"); numbers, true and "
                "false do not");
}

TEST(ProfileSyntax, ADuplicateKeyIsNamed) {
  const std::string text = edited("retries = 3", "retries = 3\nretries = 4");
  EXPECT_EQ(syntax_error_of(text), "lab.toml:" + std::to_string(line_of(text, "retries = 4")) +
                                       ":11: duplicate key 'retries': it is already set above");
}

TEST(ProfileSyntax, ADuplicateTableIsNamed) {
  const std::string text = edited("[fixture.outputs]", "[site]\n[fixture.outputs]");
  EXPECT_EQ(syntax_error_of(text),
            "lab.toml:" + std::to_string(line_of(text, "[site]\nlab_field")) +
                ":1: table [site] is defined twice");
}

TEST(ProfileSyntax, AMalformedNumberAndAnUnclosedStringAreSaidPlainly) {
  EXPECT_NE(syntax_error_of(edited("retries = 3", "retries = 3.0.1"))
                .find("'3.0.1' is not a valid number"),
            std::string::npos);
  EXPECT_NE(syntax_error_of(edited("name = \"rig-sim\"", "name = \"rig-sim"))
                .find("the string is not closed: its closing \" is missing on this line"),
            std::string::npos);
}

TEST(ProfileSyntax, TextAfterATableHeaderIsNamed) {
  const std::string text = edited("[fixture.outputs]", "[fixture.outputs] carrier = 0");
  EXPECT_EQ(syntax_error_of(text),
            "lab.toml:" + std::to_string(line_of(text, "[fixture.outputs]")) +
                ":19: unexpected 'c' after the table header: only a comment may follow its ']'");
}

TEST(ProfileSyntax, AnUnknownKeySuggestsTheNearestOne) {
  const std::string text = edited("max_rate = 30.0", "max_rat = 30.0");
  const ProfileError e = error_of(text);
  EXPECT_NE(
      std::string(e.what()).find("lab.toml:" + std::to_string(line_of(text, "max_rat = 30.0")) +
                                 ": unknown key 'turntable.axes.phi.max_rat'; did you mean "
                                 "'turntable.axes.phi.max_rate'?"),
      std::string::npos)
      << e.what();
}

TEST(Profile, ReadsAnRtuConnectionAndASerialMagnetometer) {
  std::string text = edited(
      "transport = \"tcp\"          # \"tcp\" (host, port) or \"rtu\" "
      "(device, baud, parity, data_bits, stop_bits)\nhost = \"127.0.0.1\"\n"
      "port = 1502\n",
      "transport = \"rtu\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 115200\n"
      "parity = \"E\"\nstop_bits = 2\n");
  const auto start = text.find("[magnetometer]");
  const auto end = text.find("[fixture.outputs]");
  text.replace(start, end - start,
               "[magnetometer]\nkind = \"serial\"\ndevice = \"/dev/ttyS1\"\nbaud = 9600\n"
               "pattern = '^(?<x>-?[0-9.]+),(?<y>-?[0-9.]+),(?<z>-?[0-9.]+)$'\nscale = 0.1\n\n");
  const RigProfile p = parse_profile(text, "rtu.toml");
  const auto& line = std::get<RtuLine>(p.connection.transport);
  EXPECT_EQ(line.device, "/dev/ttyUSB0");
  EXPECT_EQ(line.baud, 115200);
  EXPECT_EQ(line.parity, 'E');
  EXPECT_EQ(line.stop_bits, 2);
  const auto& serial = std::get<SerialLineMagnetometerProfile>(p.magnetometer.kind);
  EXPECT_EQ(serial.line.device, "/dev/ttyS1");
  EXPECT_DOUBLE_EQ(serial.scale, 0.1);
}

TEST(Profile, SiteFieldIsTheSimulatorsField) {
  const RigProfile p = load_default_profile();
  ASSERT_TRUE(p.site);
  EXPECT_EQ(p.site->lab_field_nT, Eigen::Vector3d(-17811.0, 24485.0, 35504.0));
  EXPECT_EQ(p.site->uncertainty_nT, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.site->line, line_of(default_text(), "lab_field = ["));
}

TEST(Profile, SiteUncertaintyIsOneNumberOrOnePerAxis) {
  const std::string base = "lab_field_uncertainty = 0.0";
  const auto one = parse_profile(edited(base, "lab_field_uncertainty = 3"), "lab.toml");
  EXPECT_EQ(one.site->uncertainty_nT, Eigen::Vector3d(3, 3, 3));
  const auto each =
      parse_profile(edited(base, "lab_field_uncertainty = [1.0, 2.0, 4.5]"), "lab.toml");
  EXPECT_EQ(each.site->uncertainty_nT, Eigen::Vector3d(1, 2, 4.5));
}

TEST(Profile, SiteErrorsNameTheLine) {
  const std::string negative = edited("lab_field_uncertainty = 0.0", "lab_field_uncertainty = -1");
  ProfileError e = error_of(negative);
  EXPECT_EQ(e.line(), line_of(negative, "lab_field_uncertainty = -1"));
  EXPECT_NE(std::string(e.what()).find("zero or positive"), std::string::npos) << e.what();

  const std::string microtesla =
      edited("lab_field = [-17811.0, 24485.0, 35504.0]", "lab_field = [-17.8, 24.5, 35.5]");
  e = error_of(microtesla);
  EXPECT_EQ(e.line(), line_of(microtesla, "lab_field = [-17.8"));
  EXPECT_NE(std::string(e.what()).find("nT"), std::string::npos) << e.what();

  const std::string two =
      edited("lab_field = [-17811.0, 24485.0, 35504.0]", "lab_field = [1.0, 2.0]");
  EXPECT_EQ(error_of(two).line(), line_of(two, "lab_field = [1.0"));

  const std::string missing = edited("lab_field = [-17811.0, 24485.0, 35504.0]", "");
  EXPECT_NE(std::string(error_of(missing).what()).find("site.lab_field"), std::string::npos);
}

TEST(Profile, EndpointOverridesTheTransport) {
  RigProfile p = load_default_profile();
  apply_endpoint(p, "localhost:15020");
  EXPECT_EQ(std::get<TcpEndpoint>(p.connection.transport).port, 15020);
  EXPECT_THROW(apply_endpoint(p, "localhost"), ProfileError);
  EXPECT_THROW(apply_endpoint(p, "host:99999"), ProfileError);
}

}  // namespace
}  // namespace rig::drivers

namespace rig::drivers {
namespace {

const std::string kCommandWordFile = std::string(RIG_PROFILES_DIR) + "/command-word.toml";

TEST(Profile, CommandWordTableReadsEveryAxisFromTheTableStatusWord) {
  const RigProfile p = load_profile(kCommandWordFile);
  EXPECT_EQ(p.connection.unit_id, 7);
  const TurntableProfile& t = p.turntable;
  ASSERT_EQ(t.status_words.size(), 1u);  // one word for the whole table
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(t.axes[i].rate) << i;
    EXPECT_FALSE(t.axes[i].status) << i;
    EXPECT_EQ(t.axis_status[i].moving.word, 0u);
    EXPECT_EQ(t.axis_status[i].moving.bit, 2);
    EXPECT_EQ(t.axis_status[i].in_position.bit, 3);
    EXPECT_EQ(t.axes[i].target.format.type, ValueType::kInt32);
    EXPECT_EQ(t.axes[i].target.format.order, WordOrder::kCdab);
  }
  EXPECT_EQ(t.command_of(TableCommand::kMove).code, 16);
  EXPECT_EQ(t.timing.latency, std::chrono::milliseconds(25));
  EXPECT_EQ(t.timing.confirm_timeout, std::chrono::milliseconds(1000));
  const auto& m = std::get<ModbusMagnetometerProfile>(p.magnetometer.kind);
  EXPECT_EQ(m.field[0].format.order, WordOrder::kBadc);
  EXPECT_EQ(m.sample_counter->format.type, ValueType::kUInt16);
  EXPECT_EQ(p.magnetometer.max_sample_std_nT, 50.0);
}

TEST(Profile, PerAxisBitsInASharedWordAreReadFromThatWord) {
  std::string text = default_text();
  // Every axis' status in input register 2, each axis with bits of its own.
  for (const auto& [from, bits] :
       {std::pair{std::string("status   = { table = \"input\", address = 2, type = \"uint16\" }"),
                  std::string("moving = 0, in_position = 1, homed = 2, limit = 3")},
        {"status   = { table = \"input\", address = 3, type = \"uint16\" }",
         "moving = 4, in_position = 5, homed = 6, limit = 7"},
        {"status   = { table = \"input\", address = 4, type = \"uint16\" }",
         "moving = 8, in_position = 9, homed = 10, limit = 11"}}) {
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(),
                 "status   = { table = \"input\", address = 2, type = \"uint16\" }\n"
                 "status_bits = { " +
                     bits + " }");
  }
  const RigProfile p = parse_profile(text, "lab.toml");
  ASSERT_EQ(p.turntable.status_words.size(), 2u);  // the table's, and the shared one
  EXPECT_EQ(p.turntable.axis_status[2].moving.word, 1u);
  EXPECT_EQ(p.turntable.axis_status[2].moving.bit, 8);
  EXPECT_EQ(p.turntable.axis_status[1].homed.bit, 6);
}

TEST(Profile, ABitMeaningTwoThingsIsRefused) {
  std::string text = default_text();
  const std::string from = "status   = { table = \"input\", address = 3, type = \"uint16\" }";
  text.replace(text.find(from), from.size(),
               "status   = { table = \"input\", address = 2, type = \"uint16\" }\n"
               "status_bits = { moving = 1, in_position = 0, homed = 2, limit = 3 }");
  const ProfileError e = error_of(text);
  EXPECT_NE(e.message().find("turntable.axes.gamma: moving is bit 1"), std::string::npos)
      << e.what();
}

TEST(Profile, EveryProblemIsReportedAtOnceWithItsLine) {
  std::string text = edited("max_rate = 30.0", "max_rate = -30.0");
  const std::string from = "unit_id = 1";
  text.replace(text.find(from), from.size(), "unit_id = 999");
  text.replace(text.find("max_acceleration = 40.0"), 23, "max_acceleration = \"fast\"");
  const ProfileError e = error_of(text);
  ASSERT_EQ(e.problems().size(), 3u) << e.what();
  EXPECT_EQ(e.problems()[0].line(), line_of(text, "unit_id = 999"));
  EXPECT_EQ(e.problems()[1].line(), line_of(text, "max_rate = -30.0"));
  EXPECT_EQ(e.problems()[2].line(), line_of(text, "max_acceleration = \"fast\""));
  const std::string what = e.what();
  EXPECT_NE(what.find("lab.toml:" + std::to_string(line_of(text, "max_rate = -30.0")) + ": "),
            std::string::npos)
      << what;
  EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 2) << what;
}

}  // namespace
}  // namespace rig::drivers

// A PLC-driven table (issue 32): commands are coils, flags discrete inputs.
namespace rig::drivers {
namespace {

const std::string kPlcFile = std::string(RIG_PROFILES_DIR) + "/plc-coils.toml";

std::string plc_text() { return load_profile(kPlcFile).text; }

std::string plc_edited(const std::string& from, const std::string& to) {
  return edited(from, to, plc_text());
}

TEST(PlcProfile, CommandsAreCoilsAndFlagsDiscreteInputs) {
  const RigProfile p = load_profile(kPlcFile);
  const TurntableProfile& t = p.turntable;
  EXPECT_FALSE(t.command);
  EXPECT_FALSE(t.status);
  const CommandWrite& enable = t.command_of(TableCommand::kEnable);
  EXPECT_EQ(enable.kind, CommandWrite::Kind::kLevel);
  EXPECT_EQ(enable.output.table, Table::kCoil);
  EXPECT_TRUE(enable.on);
  // Disable is the enable coil set to 0.
  const CommandWrite& disable = t.command_of(TableCommand::kDisable);
  EXPECT_EQ(disable.kind, CommandWrite::Kind::kLevel);
  EXPECT_EQ(disable.output.address, enable.output.address);
  EXPECT_FALSE(disable.on);
  for (const auto& [c, coil] : {std::pair{TableCommand::kHome, 1},
                                {TableCommand::kMove, 2},
                                {TableCommand::kStop, 3},
                                {TableCommand::kReset, 4}}) {
    const CommandWrite& w = t.command_of(c);
    EXPECT_EQ(w.kind, CommandWrite::Kind::kPulse);
    EXPECT_EQ(w.output.address, coil);
    EXPECT_FALSE(w.pulse);  // the PLC clears it
  }
  const auto sources = status_sources(t);
  const auto source_of = [&](const std::string& flag) {
    for (const auto& s : sources) {
      if (s.flag == flag) return s.source;
    }
    return std::string("(none)");
  };
  EXPECT_EQ(source_of("enabled"), "discrete input 0");
  EXPECT_EQ(source_of("estop"), "discrete input 5");
  EXPECT_EQ(source_of("phi homed"), "discrete input 1");  // one input for every axis
  EXPECT_EQ(source_of("theta homed"), "discrete input 1");
  EXPECT_EQ(source_of("gamma moving"), "discrete input 12");
  EXPECT_EQ(source_of("theta in_position"), "discrete input 15");
  EXPECT_EQ(source_of("phi limit"), "(none)");  // no limit switch reported
  const auto& m = std::get<ModbusMagnetometerProfile>(p.magnetometer.kind);
  EXPECT_EQ(m.sample_counter->format.type, ValueType::kUInt32);
  EXPECT_EQ(m.field[2].format.type, ValueType::kFloat64);
  EXPECT_EQ(m.field[2].format.order, WordOrder::kDcba);
}

TEST(PlcProfile, ACommandRegisterOnACoilSaysWhereCoilsGo) {
  const std::string text =
      plc_edited("[turntable.registers]\n",
                 "[turntable.registers]\ncommand = { table = \"coil\", address = 8 }\n");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "command = { table = \"coil\", address = 8 }"));
  EXPECT_NE(e.message().find("turntable.registers.command: must be in the holding table; a "
                             "table whose commands are coils gives each in [turntable.commands]"),
            std::string::npos)
      << e.what();
}

TEST(PlcProfile, TheCommandWordTablesSourcesAreBitsOfItsWord) {
  const auto sources =
      status_sources(load_profile(std::string(RIG_PROFILES_DIR) + "/command-word.toml").turntable);
  ASSERT_FALSE(sources.empty());
  EXPECT_EQ(sources[0].flag, "enabled");
  EXPECT_EQ(sources[0].source, "bit 0 of input register 0");
}

TEST(PlcProfile, APulseClearedByRigAfterPulseMs) {
  const RigProfile p = parse_profile(
      plc_edited(
          "reset  = { table = \"coil\", address = 4 }",
          "reset  = { table = \"holding\", address = 30, type = \"uint16\", pulse_ms = 50 }"),
      "lab.toml");
  const CommandWrite& w = p.turntable.command_of(TableCommand::kReset);
  EXPECT_EQ(w.kind, CommandWrite::Kind::kPulse);
  EXPECT_EQ(w.output.table, Table::kHolding);
  EXPECT_EQ(w.pulse, std::chrono::milliseconds(50));
}

TEST(PlcProfile, ACodeWithoutACommandRegisterIsRefusedAtItsLine) {
  const std::string text = plc_edited("home   = { table = \"coil\", address = 1 }", "home   = 64");
  const ProfileError e = error_of(text);
  ASSERT_EQ(e.problems().size(), 1u) << e.what();
  EXPECT_EQ(e.problems()[0].line(), line_of(text, "home   = 64"));
  EXPECT_NE(e.message().find("turntable.commands.home: a command code needs "
                             "turntable.registers.command"),
            std::string::npos)
      << e.what();
}

TEST(PlcProfile, ABitWithoutAStatusWordIsRefusedAtItsLine) {
  const std::string text =
      plc_edited("fault   = { table = \"discrete\", address = 4 }", "fault   = 4");
  const ProfileError e = error_of(text);
  EXPECT_EQ(e.line(), line_of(text, "fault   = 4"));
  EXPECT_NE(e.message().find("turntable.status_bits.fault: bit 4 of a status word, but the "
                             "profile has none"),
            std::string::npos)
      << e.what();
}

TEST(PlcProfile, OneInputForTwoFlagsIsRefused) {
  const std::string text = plc_edited("in_position = { table = \"discrete\", address = 13 }",
                                      "in_position = { table = \"discrete\", address = 12 }");
  const ProfileError e = error_of(text);
  EXPECT_NE(
      e.message().find("turntable.axes.gamma: in_position is discrete input 12, which is already "
                       "turntable.axes.gamma moving"),
      std::string::npos)
      << e.what();
}

TEST(PlcProfile, AStatusInputOnACommandCoilIsAnOverlap) {
  const std::string text = plc_edited("estop   = { table = \"discrete\", address = 5 }",
                                      "estop   = { table = \"coil\", address = 3 }");
  const ProfileError e = error_of(text);
  EXPECT_NE(e.message().find("overlaps"), std::string::npos) << e.what();
}

TEST(PlcProfile, EveryCommandMistakeIsReportedAtOnceWithItsLine) {
  std::string text = plc_text();
  const auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("home   = { table = \"coil\", address = 1 }",
          "home   = { table = \"coil\", address = 1, mode = \"level\" }");
  replace("stop   = { table = \"coil\", address = 3 }",
          "stop   = { table = \"input\", address = 3, type = \"uint16\" }\ndisable = 2");
  replace("move   = { table = \"coil\", address = 2 }",
          "move   = { table = \"coil\", address = 2, pulse_ms = 0 }");
  const ProfileError e = error_of(text);
  ASSERT_EQ(e.problems().size(), 4u) << e.what();
  EXPECT_EQ(e.problems()[0].line(), line_of(text, "address = 1, mode"));
  EXPECT_NE(e.problems()[0].message().find("\"level\" is for enable only"), std::string::npos);
  EXPECT_EQ(e.problems()[1].line(), line_of(text, "pulse_ms = 0"));
  EXPECT_EQ(e.problems()[2].line(), line_of(text, "stop   = { table = \"input\""));
  EXPECT_NE(e.problems()[2].message().find("must be in the coil or holding table"),
            std::string::npos);
  EXPECT_EQ(e.problems()[3].line(), line_of(text, "disable = 2"));
  EXPECT_NE(e.problems()[3].message().find("leave it out"), std::string::npos);
}

}  // namespace
}  // namespace rig::drivers

namespace rig::drivers {
namespace {

// Issue 27: the sensor's noise model, per axis or one number for all three.
TEST(Profile, TheMagnetometersNoiseModelIsPerAxisOrOneNumber) {
  const RigProfile shipped = load_default_profile();
  ASSERT_TRUE(shipped.magnetometer.noise_nT);
  EXPECT_EQ(*shipped.magnetometer.noise_nT, Eigen::Vector3d(1.5, 1.5, 1.5));
  EXPECT_EQ(shipped.magnetometer.averaging_floor_nT, Eigen::Vector3d::Zero());
  const RigProfile axes = parse_profile(
      edited("noise_nT = 1.5", "noise_nT = [1.0, 2.0, 3.0]\naveraging_floor_nT = 0.2"), "lab.toml");
  EXPECT_EQ(*axes.magnetometer.noise_nT, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(axes.magnetometer.averaging_floor_nT, Eigen::Vector3d(0.2, 0.2, 0.2));
  EXPECT_FALSE(parse_profile(edited("noise_nT = 1.5\n", ""), "lab.toml").magnetometer.noise_nT);

  const std::string zero = edited("noise_nT = 1.5", "noise_nT = [1.0, 0.0, 1.0]");
  const ProfileError e = error_of(zero);
  EXPECT_EQ(e.line(), line_of(zero, "noise_nT = [1.0"));
  EXPECT_NE(e.message().find("noise_nT: must be above 0 on every axis"), std::string::npos)
      << e.what();
  const ProfileError lone = error_of(edited("noise_nT = 1.5", "averaging_floor_nT = 0.1"));
  EXPECT_NE(lone.message().find("needs noise_nT"), std::string::npos) << lone.what();
  const ProfileError negative =
      error_of(edited("noise_nT = 1.5", "noise_nT = 1.5\naveraging_floor_nT = -0.1"));
  EXPECT_NE(negative.message().find("zero or positive"), std::string::npos) << negative.what();
}

}  // namespace
}  // namespace rig::drivers

namespace rig::drivers {
namespace {

// `[fixture] switch_s` (issue 27): absent means a manual fixture; a bad value names its line.
TEST(Profile, FixtureSwitchTimeIsOptionalAndChecked) {
  EXPECT_FALSE(load_default_profile().fixture.switch_s);
  const std::string with =
      edited("[fixture.outputs]", "[fixture]\nswitch_s = 2.5\n\n[fixture.outputs]");
  const RigProfile p = parse_profile(with, "lab.toml");
  ASSERT_TRUE(p.fixture.switch_s);
  EXPECT_DOUBLE_EQ(*p.fixture.switch_s, 2.5);
  EXPECT_EQ(p.fixture.switch_line, line_of(with, "switch_s = 2.5"));

  const std::string bad =
      edited("[fixture.outputs]", "[fixture]\nswitch_s = -1\n\n[fixture.outputs]");
  const ProfileError e = error_of(bad);
  EXPECT_EQ(e.line(), line_of(bad, "switch_s = -1"));
  EXPECT_NE(std::string(e.what()).find("fixture.switch_s"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace rig::drivers
