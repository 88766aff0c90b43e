#include <gtest/gtest.h>

#include "app_test_util.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

TEST(OpenStore, ReadingAMissingDatabaseNamesItAndCreatesNothing) {
  TempDir dir;
  const auto path = dir / "rig.db";
  for (const StoreAccess access : {StoreAccess::kRead, StoreAccess::kWrite}) {
    try {
      open_store(path, access);
      FAIL() << "opened a missing database";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("no database at " + path.string()), std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
  }
}

TEST(OpenStore, CreatingInAMissingFolderSaysWhichFolderAndWhy) {
  TempDir dir;
  const auto path = dir / "missing" / "rig.db";
  try {
    open_store(path, StoreAccess::kCreate);
    FAIL() << "created a database in a missing folder";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "cannot create database " + path.string() + ": " +
                                         (dir / "missing").string() +
                                         ": No such file or directory");
  }
}

TEST(OpenStore, ReadsWhatAWriterStoredAndRefusesToWriteThroughAReadOpen) {
  TempDir dir;
  const auto path = dir / "rig.db";
  {
    db::Store store = open_store(path, StoreAccess::kCreate);
    import_paper(store);
  }
  db::Store reader = open_store(path, StoreAccess::kRead);
  ASSERT_EQ(reader.sessions().size(), 1u);
  EXPECT_THROW(import_paper(reader), db::Error);
}

// What a read-only folder forces (SQLite cannot create the -shm there): the file opened as
// immutable still reads every session and step.
TEST(OpenStore, AnArchiveOpenReadsAClosedDatabaseWithoutItsWalFiles) {
  TempDir dir;
  const auto path = dir / "rig.db";
  {
    db::Store store = open_store(path, StoreAccess::kCreate);
    import_paper(store);
  }
  std::filesystem::remove(dir / "rig.db-wal");
  std::filesystem::remove(dir / "rig.db-shm");
  const db::Store archive(path, db::Database::Mode::kArchive);
  ASSERT_EQ(archive.sessions().size(), 1u);
  EXPECT_EQ(archive.steps(1).size(), 16u);
  EXPECT_FALSE(std::filesystem::exists(dir / "rig.db-shm"));
}

TEST(OpenStore, AFileThatIsNoDatabaseNamesThePathAndNoStatement) {
  TempDir dir;
  const auto path = dir / "notes.txt";
  rig::testing::write_text(path, std::string(4096, 'x'));
  try {
    open_store(path, StoreAccess::kRead);
    FAIL() << "opened a text file";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    // Issue 10: a file that is no database is the user's to fix (DatabaseRefused, exit 2).
    EXPECT_NE(dynamic_cast<const db::DatabaseRefused*>(&e), nullptr) << what;
    EXPECT_EQ(what, "database " + path.string() + " is not an SQLite database file");
    EXPECT_EQ(what.find("PRAGMA"), std::string::npos) << what;
    EXPECT_EQ(what.find("SELECT"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rig::app::testing
