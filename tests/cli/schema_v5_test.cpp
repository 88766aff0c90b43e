// A database that rig wrote at schema v5 (tests/data/schema-v5, made by make.sh there with
// rig at 97bbee9): today's rig migrates it to v6 and shows, reports and lists it as that rig
// did, and a new import into it is stored in the v6 layout beside the old steps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_util.h"

namespace rig::testing {
namespace {

using nlohmann::json;

json fixture_json(const std::string& name) {
  std::ifstream in(kData + "/schema-v5/" + name);
  return json::parse(in);
}

// A session's JSON without what rig added after v5: its tags (schema v7, issue 14), which
// every session of the fixture has none of, and its UUID and origin (schema v8, issue 16): a
// UUID the migration gave it, and no origin (it was made here, not pushed).
json as_v5_printed(json session) {
  EXPECT_EQ(session["tags"], json::array());
  EXPECT_TRUE(session["uuid"].is_string() && session["uuid"].get<std::string>().size() == 36)
      << session["uuid"];
  EXPECT_TRUE(session["origin"].is_null());
  // "fit" and "newer_candidate": the session's accepted fit, else its latest (issue 23).
  for (const char* added : {"tags", "uuid", "origin", "fit", "newer_candidate"})
    session.erase(added);
  return session;
}

TEST_F(RigCommand, ADatabaseOfSchemaV5IsMigratedAndReadsAsItDid) {
  std::filesystem::copy_file(kData + "/schema-v5/v5.db", db_path());
  json sessions = rig_json({"sessions"});
  ASSERT_EQ(sessions["sessions"].size(), 2u);
  EXPECT_NE(sessions["sessions"][0]["uuid"], sessions["sessions"][1]["uuid"]);
  for (auto& session : sessions["sessions"]) session = as_v5_printed(session);
  EXPECT_EQ(sessions, fixture_json("sessions.json"));
  for (const std::string id : {"1", "2"}) {
    EXPECT_EQ(as_v5_printed(rig_json({"show", id})), fixture_json("show-" + id + ".json"))
        << "session " << id;
    json report = rig_json({"report", id});
    // Added since: the standing (issue 23), the verdict's warnings (issue 26), the predicted
    // beside achieved standard errors (issue 27: a v5 session has no noise model to predict
    // from, and says so).
    EXPECT_TRUE(report["uncertainty"]["missing"].is_string()) << "session " << id;
    for (const char* added :
         {"standing", "standing_text", "newer_candidate", "warnings", "uncertainty"})
      report.erase(added);
    EXPECT_EQ(report, fixture_json("report-" + id + ".json")) << "session " << id;
  }

  // The old sessions keep their step rows; a new import has none of its own.
  ASSERT_EQ(rig({"import", kData + "/paper-table1.csv"}).status, 0);
  const json old_steps = rig_json({"show", "1"})["steps"];
  const json new_steps = rig_json({"show", "3"})["steps"];
  ASSERT_EQ(new_steps.size(), old_steps.size());
  for (std::size_t i = 0; i < new_steps.size(); ++i) {
    EXPECT_TRUE(old_steps[i]["id"].is_number_integer());
    EXPECT_TRUE(new_steps[i]["id"].is_null());
    json same = new_steps[i];
    same["id"] = old_steps[i]["id"];
    EXPECT_EQ(same, old_steps[i]) << "step " << i;  // the same reading, stored either way
  }
  // Fitted alike: the same parameters from either layout.
  ASSERT_EQ(rig({"fit", "3"}).status, 0);
  EXPECT_EQ(rig_json({"report", "3"})["result"]["parameters"],
            rig_json({"report", "1"})["result"]["parameters"]);
}

}  // namespace
}  // namespace rig::testing
