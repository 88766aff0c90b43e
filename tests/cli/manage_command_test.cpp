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

// The list's filters and pages, as rig serve's list has them: newest first, with the total.
TEST_F(ManageCommand, SessionsAreFilteredAndPagedOnTheCommandLine) {
  for (const char* serial : {"A-1", "A-2", "B-1"})
    ASSERT_EQ(rig({"import", kData + "/paper-table1.csv", "--sensor", serial}).status, 0);
  ASSERT_EQ(rig({"tag", "1", "golden"}).status, 0);
  const json a = rig_json({"sessions", "--sensor", "A-"});
  EXPECT_EQ(a["total"], 2);
  ASSERT_EQ(a["sessions"].size(), 2u);
  EXPECT_EQ(a["sessions"][0]["id"], 2);  // newest first
  EXPECT_EQ(a["sessions"][1]["id"], 1);
  const json golden = rig_json({"sessions", "--tag", "golden"});
  ASSERT_EQ(golden["sessions"].size(), 1u);
  EXPECT_EQ(golden["sessions"][0]["sensor"], "A-1");
  const json page = rig_json({"sessions", "--offset", "1", "--limit", "1"});
  EXPECT_EQ(page["total"], 3);
  ASSERT_EQ(page["sessions"].size(), 1u);
  EXPECT_EQ(page["sessions"][0]["id"], 2);
  EXPECT_EQ(rig_json({"sessions", "--status", "failed"})["total"], 0);
  // Without a filter or a page: every session, oldest first, as before.
  const json all = rig_json({"sessions"});
  ASSERT_EQ(all["sessions"].size(), 3u);
  EXPECT_EQ(all["sessions"][0]["id"], 1);
  EXPECT_FALSE(all.contains("total"));

  const ProcessResult text = rig({"sessions", "--sensor", "B"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("B-1"), std::string::npos);
  EXPECT_EQ(text.out.find("A-1"), std::string::npos);
  EXPECT_NE(text.out.find("sessions 1 to 1 of 1 that match"), std::string::npos) << text.out;
  const ProcessResult bad = rig({"sessions", "--status", "done"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("status"), std::string::npos) << bad.err;
  EXPECT_EQ(rig({"sessions", "--from", "16/12/2026"}).status, 2);
  EXPECT_EQ(rig({"sessions", "--limit", "5000"}).status, 2);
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
