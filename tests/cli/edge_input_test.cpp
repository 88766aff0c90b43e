// Issue 24: labels held to one rule at the CSV importer, stored text shown escaped on a
// terminal (and exact in JSON), empty or truncated database files refused by the reading
// commands, unbounded input files refused.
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

}  // namespace
}  // namespace rig::testing
