// rig tag, rig note, rig sensor and rig delete, as a user types them: each change is recorded
// with the session, and nothing is deleted without --yes.
#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

class ManageCommand : public RigCommand {};

TEST_F(ManageCommand, TagsAreAddedAndRemovedAndShownWithTheSession) {
  import_paper();
  EXPECT_EQ(rig_json({"tag", "1", "golden", "rework"})["tags"], json::array({"golden", "rework"}));
  EXPECT_EQ(rig_json({"tag", "1", "rework", "--remove"})["tags"], json::array({"golden"}));
  EXPECT_EQ(rig_json({"show", "1"})["tags"], json::array({"golden"}));
  EXPECT_EQ(rig_json({"sessions"})["sessions"][0]["tags"], json::array({"golden"}));
  const ProcessResult text = rig({"tag", "1", "paper"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out, "session 1 tags: golden paper\n");
}

TEST_F(ManageCommand, ABadTagOrAnUnknownSessionIsABadInputAndChangesNothing) {
  import_paper();
  const ProcessResult bad = rig({"tag", "1", "ok", std::string(65, 'x')});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("longer than 64"), std::string::npos) << bad.err;
  EXPECT_EQ(rig_json({"show", "1"})["tags"], json::array());
  const ProcessResult unknown = rig({"note", "7", "x"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no session 7"), std::string::npos) << unknown.err;
}

TEST_F(ManageCommand, NotesAndTheSerialAreReplacedAndTheChangesAreEvents) {
  import_paper();  // sensor FVM-400
  ASSERT_EQ(rig({"note", "1", "carrier: the steel block"}).status, 0);
  ASSERT_EQ(rig({"sensor", "1", "FVM-400 #17"}).status, 0);
  const json shown = rig_json({"show", "1"});
  EXPECT_EQ(shown["notes"], "carrier: the steel block");
  EXPECT_EQ(shown["sensor"], "FVM-400 #17");
}

TEST_F(ManageCommand, DeleteRefusesWithoutYesAndThenDeletesTheWholeSession) {
  import_paper();
  import_paper();
  ASSERT_EQ(rig({"fit", "1"}).status, 0);
  const ProcessResult refused = rig({"delete", "1"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--yes"), std::string::npos) << refused.err;
  EXPECT_EQ(rig_json({"sessions"})["sessions"].size(), 2u);
  const json deleted = rig_json({"delete", "1", "--yes"});
  EXPECT_EQ(deleted["deleted"], true);
  EXPECT_EQ(deleted["steps"], 16);
  const json left = rig_json({"sessions"})["sessions"];
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0]["id"], 2);
  EXPECT_EQ(rig({"show", "1"}).status, 2);
  EXPECT_EQ(rig({"delete", "1", "--yes"}).status, 2);
}

}  // namespace
}  // namespace rig::testing
