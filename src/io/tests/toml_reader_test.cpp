#include <gtest/gtest.h>

#include "io/error.h"
#include "io/toml_reader.h"
#include "testing/test_files.h"

using hevsim::io::TomlReader;
using hevsim::testing::error_of;

TEST(TomlReader, ReadsValuesAndNestedTables) {
  auto r = TomlReader::parse("mass_kg = 1700\nname = \"car\"\n[body]\ncd = 0.29\nlist = [1, 2.5]\n", "v.toml");
  EXPECT_DOUBLE_EQ(r.number("mass_kg", hevsim::io::positive), 1700.0);
  EXPECT_EQ(r.string("name"), "car");
  auto b = r.table("body");
  EXPECT_DOUBLE_EQ(b.number("cd"), 0.29);
  EXPECT_EQ(b.numbers("list"), (std::vector<double>{1.0, 2.5}));
  EXPECT_NO_THROW(b.finish());
  EXPECT_NO_THROW(r.finish());
}

TEST(TomlReader, UnknownKeyIsNamedWithFileAndLine) {
  auto r = TomlReader::parse("mass_kg = 1700\nmas_kg = 3\n", "v.toml");
  r.number("mass_kg");
  EXPECT_EQ(error_of([&] { r.finish(); }),
            "v.toml:2: mas_kg: unknown key (not part of this file's format; check its spelling)");
}

TEST(TomlReader, OutOfRangeAndWrongTypeSayWhatWasExpectedAndFound) {
  auto r = TomlReader::parse("[vehicle]\nmass_kg = -5\nsoc = \"high\"\n", "v.toml");
  auto v = r.table("vehicle");
  EXPECT_EQ(error_of([&] { v.number("mass_kg", hevsim::io::positive); }),
            "v.toml:2: vehicle.mass_kg: expected a positive number, found the integer -5");
  EXPECT_EQ(error_of([&] { v.number("soc", hevsim::io::fraction); }),
            "v.toml:3: vehicle.soc: expected a number in [0, 1], found a string \"high\"");
  EXPECT_NE(error_of([&] { v.number("missing_kg"); }).find("vehicle.missing_kg: missing key"), std::string::npos);
}

TEST(TomlReader, NanIsRefused) {
  auto r = TomlReader::parse("x = nan\n", "v.toml");
  EXPECT_NE(error_of([&] { r.number("x"); }).find("v.toml:1: x: expected a finite number"), std::string::npos);
}

TEST(TomlReader, SyntaxErrorNamesLine) {
  const auto msg = error_of([] { TomlReader::parse("a = 1\nb = = 2\n", "bad.toml"); });
  EXPECT_EQ(msg.rfind("bad.toml:2: TOML syntax error", 0), 0u) << msg;
}


// toml++ is given the text without its comments: a '#' in a quoted string is the string's,
// a comment may hold anything printable (quotes, non-ASCII), and the lines and columns of what
// follows a comment are the file's.
TEST(TomlReader, CommentsAreRemovedWithoutMovingLinesOrTouchingStrings) {
  auto r = TomlReader::parse("# a \"quote and a ' in a comment, \xC3\xA9\n"
                             "name = \"a # b\" # why: \"x\"\n"
                             "tag = 'c # d'\n"
                             "esc = \"e \\\" # f\"  # g\n"
                             "list = [1, # one\n  2]\n",
                             "c.toml");
  EXPECT_EQ(r.string("name"), "a # b");
  EXPECT_EQ(r.string("tag"), "c # d");
  EXPECT_EQ(r.string("esc"), "e \" # f");
  EXPECT_EQ(r.numbers("list"), (std::vector<double>{1.0, 2.0}));
  EXPECT_NO_THROW(r.finish());
  const auto msg = error_of([] { TomlReader::parse("# one\na = 1 # two\n\n  # four\nb = = 2\n", "bad.toml"); });
  EXPECT_EQ(msg.rfind("bad.toml:5: TOML syntax error", 0), 0u) << msg;
  EXPECT_NE(msg.find("(column 5)"), std::string::npos) << msg;
  auto late = TomlReader::parse("# one\n\n# three\nx = 1\ny = 2 # six\n", "v.toml");
  late.number("x");
  EXPECT_EQ(error_of([&] { late.finish(); }),
            "v.toml:5: y: unknown key (not part of this file's format; check its spelling)");
}
TEST(TomlReader, MissingFileIsNamed) {
  const auto p = hevsim::testing::write("here.toml", "f = \"absent.csv\"\n");
  auto r = TomlReader::open(p);
  const auto msg = error_of([&] { r.file_path("f"); });
  EXPECT_NE(msg.find("f: expected the name of an existing file"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { TomlReader::open("/nonexistent/x.toml"); }).find("cannot open"), std::string::npos);
}

TEST(TomlReader, ChoiceListsTheAllowedValues) {
  auto r = TomlReader::parse("policy = \"wrap\"\n", "v.toml");
  EXPECT_EQ(error_of([&] { r.choice("policy", {"clamp", "linear"}); }),
            "v.toml:1: policy: expected one of \"clamp\", \"linear\", found \"wrap\"");
}

// The override layer (sweeps, dimensioning runs): numbers and booleans of a named file.
TEST(TomlOverrides, NumbersAndBooleansReplaceExistingKeysWhileTheScopeLives) {
  const auto f = hevsim::testing::write("machine.toml", "peak_kw = 50\n[limits]\nlifted = false\nratio = 0.5\n");
  EXPECT_DOUBLE_EQ(hevsim::io::number_at(f, "peak_kw"), 50.0);
  EXPECT_DOUBLE_EQ(hevsim::io::number_at(f, "limits.ratio"), 0.5);
  EXPECT_NE(error_of([&] { hevsim::io::number_at(f, "limits.lifted"); }).find("is not a number"), std::string::npos);
  EXPECT_EQ(hevsim::io::override_problem(f, "limits.lifted", true), "");
  EXPECT_NE(hevsim::io::override_problem(f, "peak_kw", true).find("is not true or false"), std::string::npos);
  EXPECT_NE(hevsim::io::override_problem(f, "limits.ratio", true).find("is not true or false"), std::string::npos);
  const std::vector<hevsim::io::TomlOverride> o{{f, "peak_kw", 200.0, std::nullopt}, {f, "limits.lifted", 0.0, true}};
  {
    const hevsim::io::ScopedTomlOverrides scope(o);
    auto r = TomlReader::open(f);
    EXPECT_DOUBLE_EQ(r.number("peak_kw"), 200.0);
    auto l = r.table("limits");
    EXPECT_TRUE(l.holds_boolean("lifted"));
    EXPECT_FALSE(l.holds_boolean("ratio"));
    EXPECT_TRUE(l.boolean("lifted"));
  }
  auto r = TomlReader::open(f);  // the scope is gone: the file's own values
  EXPECT_DOUBLE_EQ(r.number("peak_kw"), 50.0);
  EXPECT_FALSE(r.table("limits").boolean("lifted"));
}
