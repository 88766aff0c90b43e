// The central store's schema v9 (packed reading blocks): a push packs a block's doubles
// ('decimal') and reads them back bit for bit; a store that rig at v8 made is migrated by the
// next writing rig, and its blocks stay doubles ('f64') that read as before.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "central_fixture.h"

namespace rig::testing {
namespace {

using nlohmann::json;

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// What `rig show` gives of a session's readings (as its steps), without either store's ids.
json readings_of(const CentralStore& t, const std::string& db, int64_t id) {
  json shown = t.rig_json(db, {"show", std::to_string(id)});
  return without_ids(shown["steps"]);
}

TEST_F(CentralStore, APushPacksImportedReadingsAndTheyReadBackAsOnTheRig) {
  const std::string a = rig_db("rig-a");
  const std::string csv = kData + "/schema-v8/readings-2500.csv";
  ASSERT_EQ(rig(a, {"import", csv}).status, 0);
  push(a);
  const std::string blocks =
      cluster_.query("central",
                     "SELECT encoding, count(*), sum(count), sum(octet_length(fields)) "
                     "FROM reading_blocks GROUP BY encoding");
  // 2500 readings of 9 doubles are 180 000 bytes as doubles; packed, 0.0001 degree and 0.001 nT
  // steps take 22 and 27 bits.
  ASSERT_EQ(blocks.substr(0, blocks.find('|')), "decimal") << blocks;
  std::istringstream row(blocks.substr(blocks.find('|') + 1));
  int64_t rows = 0, readings = 0, bytes = 0;
  char bar = 0;
  row >> rows >> bar >> readings >> bar >> bytes;
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(readings, 2500);
  EXPECT_LT(bytes, 180000 / 2);
  const int64_t id = central_id(rig_json(a, {"sessions"})["sessions"][0]["uuid"]);
  EXPECT_EQ(readings_of(*this, central_, id), readings_of(*this, a, 1));
  ASSERT_EQ(rig(central_, {"fit", std::to_string(id)}).status, 0);
  ASSERT_EQ(rig(a, {"fit", "1"}).status, 0);
  const json here = rig_json(a, {"export", "1", "--format", "json"});
  const json there = rig_json(central_, {"export", std::to_string(id), "--format", "json"});
  EXPECT_EQ(here["correction"], there["correction"]);
}

TEST_F(CentralStore, AStoreMadeByRigAtV8IsMigratedAndItsDoublesReadAsBefore) {
  const std::string old = cluster_.create_database("v8");
  const std::filesystem::path fixture = kData + "/schema-v8";
  cluster_.query("v8", file_text(fixture / "central-v8.sql"));
  ASSERT_EQ(cluster_.query("v8", "SELECT max(version) FROM rig_schema"), "8");

  // The first reading command migrates it, as it does a rig's file.
  EXPECT_EQ(rig_json(old, {"sessions"})["sessions"].size(), 1u);
  EXPECT_EQ(cluster_.query("v8", "SELECT max(version) FROM rig_schema"), "15");

  // The rig at v8 pushed session 1 of v8.db; the same file's session 2 arrives now, packed.
  const std::string rig_file = rig_db("v8");
  std::filesystem::copy_file(fixture / "v8.db", rig_file);
  const json pushed = rig_json(rig_file, {"push", "--to", old});
  ASSERT_EQ(pushed["pushed"].size(), 2u);
  EXPECT_EQ(pushed["pushed"][0]["outcome"], "unchanged");  // the same content hash as at v8
  EXPECT_EQ(pushed["pushed"][1]["outcome"], "added");
  EXPECT_EQ(cluster_.query("v8",
                           "SELECT session_id, encoding FROM reading_blocks "
                           "ORDER BY session_id, first_idx"),
            "1|f64\n2|decimal\n2|decimal\n2|decimal");
  for (const auto& p : pushed["pushed"]) {
    const int64_t local = p["session"].get<int64_t>(), central = p["central_id"].get<int64_t>();
    EXPECT_EQ(readings_of(*this, old, central), readings_of(*this, rig_file, local));
    const json here = rig_json(rig_file, {"fits", std::to_string(local)});
    const json there = rig_json(old, {"fits", std::to_string(central)});
    EXPECT_EQ(without_ids(here), without_ids(there));
  }
  // The v8 length check still holds for 'f64' blocks, not for packed ones.
  EXPECT_THROW(cluster_.query("v8",
                              "UPDATE reading_blocks SET fields = '\\x00' "
                              "WHERE session_id = 1"),
               std::runtime_error);
  EXPECT_THROW(cluster_.query("v8", "UPDATE reading_blocks SET encoding = 'zstd'"),
               std::runtime_error);
}

}  // namespace
}  // namespace rig::testing
