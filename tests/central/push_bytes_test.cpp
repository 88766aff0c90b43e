// Issue 24, finding 1: the central copy of a session holds, and reads back, the rig's bytes.
#include <fstream>

#include "central_fixture.h"
#include "rig/db/database.h"

namespace rig::testing {
namespace {

using nlohmann::json;

// The paper's 8 readings with labels that PostgreSQL's bytea escapes would change: a
// backslash, an octal escape and the escape of a newline.
std::string backslash_csv(const TempDir& dir) {
  const std::string path = (dir / "backslash.csv").string();
  std::ifstream in(kData + "/paper-table1.csv");
  std::ofstream out(path);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  const char* labels[] = {"back\\slash", "oct\\101b", "\\012", "t\\\\4"};
  for (int k = 0; std::getline(in, line); ++k) {
    if (k < 4) line = labels[k] + line.substr(line.find(','));
    out << line << "\n";
  }
  return path;
}

TEST_F(CentralStore, LabelsWithBackslashesReadBackCentrallyAsTheRigStoredThem) {
  const std::string local = rig_db("rig-a");
  const ProcessResult imported = rig(local, {"import", backslash_csv(dir_), "--sensor", "BS"});
  ASSERT_EQ(imported.status, 0) << imported.err;
  const json pushed = push(local);
  ASSERT_EQ(pushed["pushed"].size(), 1u);
  const std::string there = std::to_string(pushed["pushed"][0]["central_id"].get<int64_t>());

  const json here_shown = rig_json(local, {"show", "1"});
  const json there_shown = rig_json(central_, {"show", there});
  ASSERT_EQ(here_shown["steps"].size(), 16u);
  EXPECT_EQ(here_shown["steps"][0]["label"], "back\\slash");
  EXPECT_EQ(without_ids(there_shown), without_ids(here_shown));
  const ProcessResult fit = rig(central_, {"fit", there, "--dry-run"});
  EXPECT_EQ(fit.status, 0) << fit.err;
  const ProcessResult a = rig(local, {"export", "1", "--format", "csv"});
  const ProcessResult b = rig(central_, {"export", there, "--format", "csv"});
  EXPECT_EQ(b.status, a.status) << b.err;
  EXPECT_EQ(b.out, a.out);
  EXPECT_EQ(push(local)["pushed"][0]["outcome"], "unchanged");
}

// A push reads back what it wrote before it commits: a central store that changes a label on
// the way in (here a trigger) makes the push fail, naming the session, and keeps nothing.
TEST_F(CentralStore, APushWhoseCentralCopyReadsBackDifferentlyFailsAndCommitsNothing) {
  const std::string local = rig_db("rig-a");
  import_paper(local, "MAG-T");
  const json first = push(local);  // makes the central schema
  const std::string central_db = "central";
  ASSERT_EQ(
      rig(central_,
          {"delete", std::to_string(first["pushed"][0]["central_id"].get<int64_t>()), "--yes"})
          .status,
      0);
  cluster_.query(central_db,
                 "CREATE FUNCTION bend() RETURNS trigger AS $$ BEGIN "
                 "NEW.labels := replace(NEW.labels, 't1', 'tX'); RETURN NEW; END $$ "
                 "LANGUAGE plpgsql; CREATE TRIGGER bend BEFORE INSERT ON reading_blocks "
                 "FOR EACH ROW EXECUTE FUNCTION bend()");
  const ProcessResult r = rig(local, {"push", "--to", central_});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  const std::string uuid = rig_json(local, {"show", "1"})["uuid"];
  EXPECT_NE(r.err.find("session 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(uuid), std::string::npos) << r.err;
  EXPECT_EQ(cluster_.query(central_db, "SELECT count(*) FROM sessions"), "0");
}

// A label that breaks the rule of every way in (label_rule.h), stored by an older rig or
// another program, is refused before anything is written centrally, exit 2, naming the
// session and the step.
TEST_F(CentralStore, APushOfALabelWithAControlCharacterIsRefusedBeforeAnythingIsWritten) {
  const std::string local = rig_db("rig-a");
  import_paper(local, "MAG-C");
  {
    db::Database file(local);
    file.execute("UPDATE reading_blocks SET labels = replace(labels, 't2', 't' || char(1) || '2')");
  }
  const ProcessResult r = rig(local, {"push", "--to", central_});
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("session 1 ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot be pushed: step 1 of phase reference: label has control "
                       "character U+0001 at byte 2"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(cluster_.query("central", "SELECT count(*) FROM sessions"), "0");
}

}  // namespace
}  // namespace rig::testing
