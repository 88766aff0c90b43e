// The command line as git and cargo users expect it (issue 11, part 2).
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

TEST_F(RigCommand, GlobalOptionsAreAcceptedAfterTheSubcommand) {
  const ProcessResult imported =
      run_process({kRig, "import", kData + "/paper-table1.csv", "--json", "--db", db_path()});
  ASSERT_EQ(imported.status, 0) << imported.err;
  EXPECT_EQ(json::parse(imported.out)["session"], 1);
  const ProcessResult sessions = run_process({kRig, "sessions", "--db", db_path()});
  ASSERT_EQ(sessions.status, 0) << sessions.err;
  const ProcessResult fit = run_process({kRig, "fit", "1", "--db", db_path(), "--json"});
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_EQ(json::parse(fit.out)["fit"], 1);
}

TEST_F(RigCommand, EverySubcommandsHelpListsTheGlobalOptions) {
  for (const char* command : {"import", "sessions", "fit", "export", "run", "demo", "stop"}) {
    const ProcessResult help = rig({command, "--help"});
    EXPECT_EQ(help.status, 0) << command;
    for (const char* option : {"--db", "--json", "--rig", "--endpoint"})
      EXPECT_NE(help.out.find(option), std::string::npos) << command << " " << option;
  }
  const ProcessResult help_fit = rig({"help", "fit"});
  ASSERT_EQ(help_fit.status, 0);
  EXPECT_EQ(help_fit.out, rig({"fit", "--help"}).out);
}

TEST_F(RigCommand, AMistypedSubcommandGetsASuggestion) {
  const ProcessResult r = rig({"sesions"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "rig: unknown subcommand 'sesions'; did you mean 'sessions'?\n");
  const ProcessResult help = rig({"help", "exprot"});
  EXPECT_EQ(help.status, 2);
  EXPECT_NE(help.err.find("did you mean 'export'?"), std::string::npos) << help.err;
}

TEST_F(RigCommand, WithJsonErrorsAreJsonOnStdout) {
  import_paper();
  const ProcessResult missing = rig({"--json", "show", "9"});
  EXPECT_EQ(missing.status, 2);
  const json error = json::parse(missing.out);
  EXPECT_EQ(error["exit"], 2);
  EXPECT_NE(error["error"].get<std::string>().find("9"), std::string::npos);
  const ProcessResult usage = rig({"--json", "fit"});
  EXPECT_EQ(usage.status, 2);
  EXPECT_EQ(json::parse(usage.out)["exit"], 2);
}

TEST_F(RigCommand, OnlyImportRunAndDemoCreateADatabase) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"fit", "1"}, {"resume", "1"}, {"sessions"}, {"show", "1"},
        {"export", "1", "--format", "csv"}}) {
    const ProcessResult r = rig(args);
    EXPECT_EQ(r.status, 2) << args[0];
    EXPECT_NE(r.err.find("no database at " + db_path()), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(db_path())) << args[0];
  }
}

TEST_F(RigCommand, ExportAsCsvWithJsonIsOneJsonObject) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const json out = rig_json({"export", "1", "--format", "csv"});
  EXPECT_EQ(out["format"], "csv");
  EXPECT_EQ(out["text"].get<std::string>().rfind("name,value\n", 0), 0u);
}

TEST_F(RigCommand, ErrorsNameTheUsersPathAndTheReasonAndNoInternals) {
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // else export warns it takes the latest
  const std::string target = (dir_ / "missing" / "y.json").string();
  const ProcessResult r = rig({"export", "1", "--format", "json", "-o", target});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "rig: cannot write " + target + ": No such file or directory\n");

  const ProcessResult negative = rig({"fit", "1", "--loss", "huber", "--loss-scale", "-1"});
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find("must be > 0"), std::string::npos) << negative.err;
  EXPECT_EQ(negative.err.find("1797693"), std::string::npos) << negative.err;

  write_text(dir_ / "junk.db", std::string(4096, 'x'));
  const ProcessResult junk = run_process({kRig, "--db", (dir_ / "junk.db").string(), "sessions"});
  EXPECT_EQ(junk.status, 2);  // issue 10: not a database is the user's to fix
  EXPECT_EQ(junk.err.find("PRAGMA"), std::string::npos) << junk.err;
  EXPECT_NE(junk.err.find((dir_ / "junk.db").string()), std::string::npos) << junk.err;
}

TEST_F(RigCommand, AConnectionFailureNamesTheEndpoint) {
  // Port 1 (tcpmux) has no listener on a test machine: the connection is refused at once.
  const ProcessResult r = rig({"probe", "--endpoint", "127.0.0.1:1"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("127.0.0.1:1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rig::testing
