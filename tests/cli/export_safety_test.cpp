// Issue 10: exports that wiped the database, followed planted symlinks, reset permissions,
// replaced FIFOs, and let a sensor serial break out of the C header's comment.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class ExportSafety : public RigCommand {
 protected:
  void SetUp() override {
    import_paper();
    ASSERT_EQ(rig({"fit", "1"}).status, 0);
    ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  }
  ProcessResult export_to(const fs::path& target, const std::string& format = "json") const {
    return rig({"export", "1", "--format", format, "-o", target.string()});
  }
};

TEST_F(ExportSafety, RefusesTheDatabaseItselfAndItsWalAndLeavesThemWhole) {
  for (const std::string& target : {db_path(), db_path() + "-wal",
                                    (dir_.path() / "." / "rig.db").string()}) {
    const ProcessResult r = export_to(target);
    EXPECT_EQ(r.status, 2) << target << ": " << r.err;
    EXPECT_NE(r.err.find("part of the database"), std::string::npos) << r.err;
  }
  const ProcessResult sessions = rig({"sessions"});
  EXPECT_EQ(sessions.status, 0) << sessions.err;
  EXPECT_NE(sessions.out.find("FVM-400"), std::string::npos) << sessions.out;
}

TEST_F(ExportSafety, APlantedPartialSymlinkIsNeverFollowed) {
  const fs::path victim = dir_ / "victim.txt";
  write_text(victim, "precious\n");
  const fs::path out = dir_ / "cal.json";
  fs::create_symlink(victim, out.string() + ".partial");
  ASSERT_EQ(export_to(out).status, 0);
  EXPECT_EQ(read_text(victim), "precious\n");
  EXPECT_NE(read_text(out).find("rig-calibration"), std::string::npos);
}

TEST_F(ExportSafety, ATargetThatIsASymlinkIsRefused) {
  const fs::path victim = dir_ / "victim.txt";
  write_text(victim, "precious\n");
  const fs::path out = dir_ / "cal.json";
  fs::create_symlink(victim, out);
  const ProcessResult r = export_to(out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(victim), "precious\n");
}

TEST_F(ExportSafety, AnExistingTargetKeepsItsPermissions) {
  const fs::path out = dir_ / "cal.h";
  write_text(out, "old\n");
  ASSERT_EQ(::chmod(out.c_str(), 0640), 0);
  ASSERT_EQ(export_to(out, "c-header").status, 0);
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_NE(read_text(out).find("rig_calibration_M"), std::string::npos);
}

TEST_F(ExportSafety, AFifoOrADirectoryIsRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const ProcessResult r = export_to(fifo);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(export_to(dir_.path()).status, 2);
}

TEST_F(ExportSafety, AMissingFolderNamesTheUsersPathAndTheReason) {
  const fs::path out = dir_ / "no-such-folder" / "cal.json";
  const ProcessResult r = export_to(out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot write " + out.string() + ": No such file or directory"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find(".partial"), std::string::npos) << r.err;
}

TEST_F(RigCommand, ASensorSerialCannotBreakOutOfTheCHeadersComment) {
  const std::string serial = "X*/\n#include \"evil.h\"\n/*";
  ASSERT_EQ(rig({"import", kData + "/paper-table1.csv", "--sensor", serial}).status, 0);
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  ASSERT_EQ(rig({"accept", "1", "--fit", "1"}).status, 0);  // a firmware export takes it
  const fs::path header = dir_ / "rig_calibration.h";
  ASSERT_EQ(rig({"export", "1", "--format", "c-header", "-o", header.string()}).status, 0);
  const std::string text = read_text(header);
  EXPECT_NE(text.find("X* /\\x0A#include \"evil.h\"\\x0A/ *"), std::string::npos) << text;
  const fs::path program = dir_ / "use.c";
  write_text(program, "#include \"rig_calibration.h\"\n"
                      "int main(void) {\n"
                      "  double in[3] = {0, 0, 0}, out[3];\n"
                      "  rig_calibration_apply(in, out);\n"
                      "  return out[0] != out[0];\n"
                      "}\n");
  const ProcessResult cc = run_process({"/usr/bin/cc", "-std=c89", "-pedantic", "-Wall", "-Werror",
                                        "-o", (dir_ / "use").string(), program.string()});
  EXPECT_EQ(cc.status, 0) << cc.err;
}

TEST_F(RigCommand, ASensorSerialOfInvalidUtf8IsRefusedAtImport) {
  const ProcessResult r = rig({"import", kData + "/paper-table1.csv", "--sensor", "bad\xff"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not valid UTF-8"), std::string::npos) << r.err;
}

TEST_F(RigCommand, DatabasesThatKeepNothingAreRefused) {
  for (const std::string& db : {std::string(""), std::string(":memory:")}) {
    const ProcessResult r =
        run_process({kRig, "--db", db, "import", kData + "/paper-table1.csv"});
    EXPECT_EQ(r.status, 2) << "--db '" << db << "': " << r.err;
  }
}

}  // namespace
}  // namespace rig::testing
