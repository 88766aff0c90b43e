// check_toml_shape: the limits before toml++ parses (issue 10: a 40 000-segment dotted header
// overflowed its stack), and nothing a real rig file contains is refused.
#include "rig/drivers/toml_guard.h"

#include <gtest/gtest.h>

#include <string>

#include "rig/drivers/errors.h"
#include "rig/drivers/profile.h"

namespace rig::drivers {
namespace {

std::string dotted(int segments) {
  std::string key = "a";
  for (int i = 1; i < segments; ++i) key += ".a";
  return key;
}

std::string nested_array(int depth) {
  return "x = " + std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']') + "\n";
}

TEST(TomlShape, ADottedHeaderOfFortyThousandSegmentsIsRefusedAtItsLine) {
  const auto problem = check_toml_shape("name = \"x\"\n[" + dotted(40000) + "]\n");
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->line, 2);
  EXPECT_NE(problem->message.find("dotted parts"), std::string::npos) << problem->message;
}

TEST(TomlShape, LongDottedKeysAreRefusedWhereverAKeyStands) {
  EXPECT_TRUE(check_toml_shape(dotted(33) + " = 1\n"));
  EXPECT_TRUE(check_toml_shape("[[" + dotted(40) + "]]\n"));
  EXPECT_TRUE(check_toml_shape("t = { b = 1, " + dotted(40) + " = 2 }\n"));
  EXPECT_FALSE(check_toml_shape(dotted(32) + " = 1\n[" + dotted(32) + "]\n"));
}

TEST(TomlShape, DeepNestingIsRefused) {
  EXPECT_FALSE(check_toml_shape(nested_array(32)));
  const auto problem = check_toml_shape("a = 1\n" + nested_array(5000));
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->line, 2);
  EXPECT_NE(problem->message.find("nested"), std::string::npos);
}

TEST(TomlShape, DotsInValuesStringsAndCommentsAreNotKeyParts) {
  std::string floats = "v = [";
  for (int i = 0; i < 200; ++i) floats += "1.5, ";
  floats += "2.5]\n";
  const std::string text = floats +
                           "s = \"" + dotted(100) + "\"\n"
                           "'" + dotted(100) + "' = 1\n"
                           "a.\"b.c.d.e.f\".g = 2\n"
                           "# " + dotted(100) + "\n"
                           "m = \"\"\"\n" + dotted(100) + " = 3\n\"\"\"\"\n"
                           "w = [\n  1.25,\n  2.5,\n]\n"
                           "t = 1979-05-27T07:32:00.999Z\n";
  EXPECT_FALSE(check_toml_shape(text)) << check_toml_shape(text)->message;
}

TEST(TomlShape, LinesAreCountedThroughMultiLineStrings) {
  const auto problem = check_toml_shape("a = '''\n\n\n'''\n" + dotted(50) + " = 1\n");
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->line, 5);
}

TEST(TomlShape, AFileOfMoreThanFourMiBIsRefusedWhole) {
  const auto problem = check_toml_shape(std::string(kMaxTomlBytes + 1, '#'));
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->line, 0);
}

TEST(TomlShape, TheShippedProfileIsAccepted) {
  const std::string text = load_default_profile().text;
  ASSERT_FALSE(text.empty());
  EXPECT_FALSE(check_toml_shape(text));
}

TEST(TomlShape, AProfileWithAHugeHeaderIsAProfileErrorNotACrash) {
  try {
    parse_profile("[" + dotted(40000) + "]\n", "deep.toml");
    FAIL() << "parsed";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("deep.toml:1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rig::drivers
