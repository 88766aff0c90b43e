// Issue 24: labels held to one rule at the CSV importer, stored text shown escaped on a
// terminal (and exact in JSON), empty or truncated database files refused by the reading
// commands, unbounded input files refused.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

const std::string kEdgeHeader =
    "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
const std::string kEdgeRow = ",fit,0,0,0,-17811,24485,35504,-16214,25628,36443\n";
const std::string kEdgeRow2 = ",fit,45,12,16,-7045,22012,40520,-5469,23690,42141\n";

// SQL on the rig's file as another program would run it: text rig's own commands refuse.
void sql_on_file(const std::string& db, const std::string& statement) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  const std::unique_ptr<sqlite3, int (*)(sqlite3*)> handle(raw, sqlite3_close);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(raw, statement.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
}

bool has_terminal_control(const std::string& text) {
  for (const char c : text)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == 0x7F) return true;
  return false;
}

TEST_F(RigCommand, CsvLabelsWithControlCharactersOrTooLongExitTwoWithLineAndColumn) {
  import_paper();
  const json before = rig_json({"sessions"});
  struct Case {
    std::string name, text, where, what;
  };
  const std::vector<Case> cases = {
      {"nul_first", kEdgeHeader + std::string("a\0b", 3) + kEdgeRow + "t2" + kEdgeRow2,
       ":2:1:", "label has control character U+0000 at byte 2"},
      {"nul_last", kEdgeHeader + "t1" + kEdgeRow + std::string("a\0b", 3) + kEdgeRow2,
       ":3:1:", "U+0000"},
      {"escape", kEdgeHeader + "t1\x1b]0;x\x07" + kEdgeRow + "t2" + kEdgeRow2,
       ":2:1:", "U+001B at byte 3"},
      {"c1",
       kEdgeHeader +
           "t1\xc2\x9b"
           "2J" +
           kEdgeRow + "t2" + kEdgeRow2,
       ":2:1:", "U+009B"},
      {"long", kEdgeHeader + std::string(257, 'w') + kEdgeRow + "t2" + kEdgeRow2,
       ":2:1:", "label is 257 bytes long, more than 256"},
  };
  for (const Case& c : cases) {
    const auto file = dir_ / (c.name + ".csv");
    write_text(file, c.text);
    const ProcessResult r = rig({"import", file.string()});
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(file.string() + c.where), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << c.name << ": " << r.err;
  }
  write_text(dir_ / "ok.csv",
             kEdgeHeader + std::string(256, 'w') + kEdgeRow + "t\xc3\xa9" + kEdgeRow2);
  EXPECT_EQ(rig({"import", (dir_ / "ok.csv").string()}).status, 0);  // 256 bytes, and UTF-8
  EXPECT_EQ(rig_json({"sessions"})["sessions"].size(), before["sessions"].size() + 1);
}

TEST_F(RigCommand, TextRenderersShowStoredControlCharactersEscapedAndJsonKeepsThem) {
  const std::string sensor = "FVM\x1b]0;pwned\x07", notes = "line\rover\x1b[2J";
  ASSERT_EQ(
      rig({"import", kData + "/paper-table1.csv", "--sensor", sensor, "--notes", notes}).status, 0);
  // A label and a tag stored by another program (or an older rig) with escape sequences.
  sql_on_file(db_path(),
              "INSERT INTO session_tags (session_id, tag, created) "
              "VALUES (1, 'red' || char(27) || '[31m', '2026-01-01T00:00:00Z')");
  sql_on_file(db_path(),
              "UPDATE reading_blocks SET labels = replace(labels, 't1', 't1' || char(27) || "
              "'[2J' || char(13))");
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  for (std::vector<std::string> command : {std::vector<std::string>{"show", "1"},
                                           {"sessions"},
                                           {"sessions", "--tag", "red"},
                                           {"fit", "1", "--dry-run"},
                                           {"report", "1"},
                                           {"fits", "1"},
                                           {"tag", "1", "x"}}) {
    const ProcessResult r = rig(command);
    ASSERT_EQ(r.status, 0) << command[0] << ": " << r.err;
    EXPECT_FALSE(has_terminal_control(r.out)) << command[0] << ":\n" << r.out;
  }
  const std::string shown = rig({"show", "1"}).out;
  EXPECT_NE(shown.find("FVM\\x1b]0;pwned\\x07"), std::string::npos) << shown;
  EXPECT_NE(shown.find("line\\rover\\x1b[2J"), std::string::npos) << shown;
  EXPECT_NE(shown.find("t1\\x1b[2J\\r"), std::string::npos) << shown;
  EXPECT_NE(rig({"report", "1"}).out.find("t1\\x1b[2J\\r"), std::string::npos);
  EXPECT_NE(rig({"sessions"}).out.find("red\\x1b[31m"), std::string::npos);
  const json exact = rig_json({"show", "1"});
  EXPECT_EQ(exact["sensor"], sensor);
  EXPECT_EQ(exact["notes"], notes);
  EXPECT_EQ(exact["steps"][0]["label"], "t1\x1b[2J\r");
}

// Issue 24, finding 9: a reading command refuses an empty or cut-off file, exit 2, and leaves
// it as it was; only import, run and demo make a database of a missing or empty file.
TEST_F(RigCommand, AnEmptyOrTruncatedDatabaseIsRefusedUnchangedByEveryReadingCommand) {
  const std::string empty = (dir_ / "empty.db").string();
  write_text(empty, "");
  import_paper();
  const auto whole = std::filesystem::file_size(db_path());
  const std::string cut = (dir_ / "cut.db").string();
  {
    std::ifstream in(db_path(), std::ios::binary);
    std::string bytes(static_cast<std::size_t>(whole / 2), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    write_text(cut, bytes);
  }
  for (const std::string& db : {empty, cut}) {
    const auto size = std::filesystem::file_size(db);
    for (std::vector<std::string> command : {std::vector<std::string>{"sessions"},
                                             {"show", "1"},
                                             {"fits", "1"},
                                             {"report", "1"},
                                             {"fit", "1"},
                                             {"export", "1", "--format", "json"},
                                             {"tag", "1", "x"},
                                             {"note", "1", "n"},
                                             {"delete", "1", "--yes"}}) {
      command.insert(command.begin(), {kRig, "--db", db});
      const ProcessResult r = run_process(command);
      EXPECT_EQ(r.status, 2) << command[3] << " on " << db << ": " << r.err;
      EXPECT_NE(r.err.find("not a rig database: " + std::to_string(size) + " bytes"),
                std::string::npos)
          << command[3] << ": " << r.err;
      EXPECT_EQ(std::filesystem::file_size(db), size) << command[3];
      EXPECT_FALSE(std::filesystem::exists(db + "-wal")) << command[3];
    }
  }
  const ProcessResult made =
      run_process({kRig, "--db", empty, "import", kData + "/paper-table1.csv"});
  EXPECT_EQ(made.status, 0) << made.err;
  EXPECT_EQ(run_process({kRig, "--db", empty, "show", "1"}).status, 0);
}

// Issue 24, finding 6: a deleted session's id is never given again, so that a stale page, a
// script or the central store's origin id never names another session.
TEST_F(RigCommand, TheIdOfADeletedSessionIsNeverGivenAgain) {
  EXPECT_EQ(import_paper(), "1");
  EXPECT_EQ(import_paper(), "2");
  ASSERT_EQ(rig({"delete", "2", "--yes"}).status, 0);
  EXPECT_EQ(import_paper(), "3");
  ASSERT_EQ(rig({"delete", "3", "--yes"}).status, 0);
  ASSERT_EQ(rig({"delete", "1", "--yes"}).status, 0);
  EXPECT_EQ(import_paper(), "4");
}

// Issue 24, finding 10: an input that never ends is refused with a clear error, not read until
// memory runs out.
TEST_F(RigCommand, AnImportOfAnEndlessInputIsRefusedWithExitTwo) {
  const ProcessResult r = rig({"import", "/dev/zero"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/zero"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rig::testing
