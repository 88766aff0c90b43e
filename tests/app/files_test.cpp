#include "rig/app/common/files.h"

#include <gtest/gtest.h>

#include "process.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

TEST(WriteFileAtomically, ReplacesTheFileWhole) {
  TempDir dir;
  const auto path = dir / "cal.csv";
  write_file_atomically(path, "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(rig::testing::read_text(path), "second\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "cal.csv.partial"));
}

TEST(WriteFileAtomically, ACannotNamesTheUsersPathAndTheSystemsReason) {
  TempDir dir;
  const auto path = dir / "missing" / "y.json";
  try {
    write_file_atomically(path, "{}");
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + path.string() + ": No such file or directory");
  }
}

}  // namespace
}  // namespace rig::app::testing
