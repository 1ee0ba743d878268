// The checks that keep bad bytes and bad numbers away from the parsers, and the safe writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "io/csv.h"
#include "io/error.h"
#include "io/number.h"
#include "io/output.h"
#include "io/toml_reader.h"
#include "testing/test_files.h"

using hevsim::io::parse_plain_decimal;
using hevsim::io::TomlReader;
using hevsim::testing::error_of;
using hevsim::testing::write;

namespace {
std::string contents(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string toml_error(const std::string& text) {
  return error_of([&] { TomlReader::parse(text, "f.toml"); });
}
}  // namespace

TEST(PlainDecimal, AcceptsDecimalsOnly) {
  EXPECT_EQ(parse_plain_decimal("12.5"), 12.5);
  EXPECT_EQ(parse_plain_decimal("-3"), -3.0);
  EXPECT_EQ(parse_plain_decimal(".5"), 0.5);
  EXPECT_EQ(parse_plain_decimal("5."), 5.0);
  EXPECT_EQ(parse_plain_decimal("1.2e-3"), 1.2e-3);
  EXPECT_EQ(parse_plain_decimal("1E+3"), 1000.0);
  for (const char* bad : {"", "-", ".", "+1", "0x1p4", "0x10", "inf", "-inf", "nan", "NaN", "1e", "1e+", " 1", "1 ",
                          "1,5", "1.2.3", "e5", "1e400", "--1", "1f"})
    EXPECT_FALSE(parse_plain_decimal(bad)) << bad;
}

TEST(Csv, HexInfNanAndPlusAreNotNumbers) {
  for (const char* cell : {"0x1p4", "inf", "nan", "+5", "1e999"}) {
    const auto p = write("c.csv", std::string("time_s,speed_kmh\n0,") + cell + "\n1,2\n");
    EXPECT_NE(error_of([&] { hevsim::io::read_csv(p); })
                  .find(":2: column 2 (speed_kmh): expected a finite number written as a plain decimal"),
              std::string::npos)
        << cell;
  }
}

TEST(Csv, ByteOrderMarkIsRefusedAsInToml) {
  const auto p = write("bom.csv", "\xEF\xBB\xBFtime_s,speed_kmh\n0,0\n1,2\n");
  EXPECT_EQ(error_of([&] { hevsim::io::read_csv(p); }),
            p.string() + ":1: the file starts with a UTF-8 byte-order mark (expected plain UTF-8 or ASCII without one; "
                         "save the file without a BOM)");
  const auto t = write("bom.toml", "\xEF\xBB\xBFname = \"x\"\n");
  EXPECT_EQ(error_of([&] { TomlReader::open(t); }),
            t.string() + ":1: the file starts with a UTF-8 byte-order mark (expected plain UTF-8 or ASCII without one; "
                         "save the file without a BOM)");
}

TEST(Csv, EmptyHeaderOnlyAndOneRowFilesNameTheirLine) {
  const auto e = write("e.csv", "# only a comment\n");
  EXPECT_EQ(error_of([&] { hevsim::io::read_csv(e); }),
            e.string() + ":1: expected a header row and data rows, found an empty file (or only comments)");
  const auto h = write("h.csv", "# c\ntime_s,speed_kmh\n");
  EXPECT_EQ(error_of([&] { hevsim::io::read_csv(h); }), h.string() + ":2: expected data rows below the header, found none");
  const auto g = write("g.csv", "speed_rpm/torque_Nm,10,20\n1000,1,2\n");
  EXPECT_EQ(error_of([&] { hevsim::io::read_grid_csv(g); }),
            g.string() + ":2: expected at least 2 rows of data below the header, found 1");
  const auto one = write("one.csv", "x,y\n1,2\n");
  EXPECT_EQ(error_of([&] { hevsim::io::table_from_columns(hevsim::io::read_csv(one), "x", "y"); }),
            one.string() + ":2: x: expected at least 2 rows of data, found 1");
}

// toml++ 3.3.0 reaches __builtin_unreachable on these (the case: a non-ASCII byte in a
// bare key); the byte check refuses them first, naming the line.
TEST(TomlBytes, NonAsciiOutsideCommentsAndStringsIsRefused) {
  EXPECT_EQ(toml_error("a = 1\nmap_pe\xC3\xBF" "ak_torque_nm = 150.0\n"),
            "f.toml:2: a non-ASCII character outside a comment or a quoted string (keys and values must be ASCII; "
            "quote a key or put the text in a comment)");
  EXPECT_NE(toml_error("map_pe\xFF" "ak = 1\n").find("f.toml:1: invalid UTF-8 (byte 0xFF)"), std::string::npos);
  EXPECT_NE(toml_error("a = 1 # caf\xC3\xA9\nb = \"\xC3\x28\"\n").find("f.toml:2: invalid UTF-8"), std::string::npos);
  EXPECT_NE(toml_error("a = \"x\"\xC3\xA9\n").find("f.toml:1: a non-ASCII character"), std::string::npos);
  // Overlong forms and surrogates are not UTF-8.
  EXPECT_NE(toml_error("# \xC0\xAF\n").find("invalid UTF-8"), std::string::npos);
  EXPECT_NE(toml_error("# \xED\xA0\x80\n").find("invalid UTF-8"), std::string::npos);
  EXPECT_NE(toml_error("# \xE2\x82\n").find("invalid UTF-8"), std::string::npos);
}

TEST(TomlBytes, MultiLineStringsAndControlCharactersAreRefused) {
  EXPECT_EQ(toml_error("a = 1\nb = \"\"\"x\ny\"\"\"\n"),
            "f.toml:2: a multi-line string (\"\"\"): not used by hevsim's files (write the text on one line)");
  EXPECT_NE(toml_error("b = '''x'''\n").find("f.toml:1: a multi-line string (''')"), std::string::npos);
  EXPECT_NE(toml_error("a = 1\x01\n").find("f.toml:1: a control character (byte 0x01)"), std::string::npos);
  EXPECT_NE(toml_error("a = 1\rb = 2\n").find("f.toml:1: a carriage return not followed by a line feed"),
            std::string::npos);
}

TEST(TomlBytes, WhatTheFilesUseStillParses) {
  const auto r = TomlReader::parse(
      "# caf\xC3\xA9, 2 \xE2\x80\x93 3 \xC2\xB0" "C\r\nname = \"Tj\xC3\xA4rnberg \\\" # not a comment\" # \xE2\x82\xAC\n"
      "'quoted \xC3\xA9 key' = 'lit\xC3\xA9ral'\n\"k\" = 1 # \"\"\" in a comment\nempty = \"\"\n",
      "f.toml");
  auto t = r;
  EXPECT_EQ(t.string("name"), "Tj\xC3\xA4rnberg \" # not a comment");
  EXPECT_EQ(t.string("quoted \xC3\xA9 key"), "lit\xC3\xA9ral");
  EXPECT_EQ(t.number("k"), 1.0);
  EXPECT_EQ(t.string("empty"), "");
}

TEST(WriteFileAtomic, DoesNotFollowAPlantedLinkAndRefusesAFolder) {
  const auto dir = hevsim::testing::temp_dir();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "out");
  const auto victim = write("victim.txt", "keep");
  // The old temporary name, planted as a link to a file outside the folder: not followed.
  std::filesystem::create_symlink(victim, dir / "out" / (".report.html.tmp" + std::to_string(::getpid())));
  hevsim::io::write_file_atomic(dir / "out" / "report.html", "new");
  EXPECT_EQ(contents(victim), "keep");
  EXPECT_EQ(contents(dir / "out" / "report.html"), "new");
  // A link at the target itself is replaced, its target left alone.
  std::filesystem::create_symlink(victim, dir / "out" / "link.html");
  hevsim::io::write_file_atomic(dir / "out" / "link.html", "x");
  EXPECT_EQ(contents(victim), "keep");
  EXPECT_FALSE(std::filesystem::is_symlink(dir / "out" / "link.html"));
  EXPECT_EQ(error_of([&] { hevsim::io::write_file_atomic(dir / "out", "x"); }),
            (dir / "out").string() + ": is a folder (expected the name of a file to write)");
  // Only the outputs and the planted link are left: no temporary file.
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "out")) ++n;
  EXPECT_EQ(n, 3);
}

TEST(WriteFileAtomic, RefusesToOverwriteAnInputFile) {
  const auto in = write("vehicle.toml", "name = \"x\"\n");
  (void)TomlReader::open(in);
  EXPECT_EQ(error_of([&] { hevsim::io::write_file_atomic(in, "<html>"); }),
            in.string() + ": is an input file of this run (refusing to write over it; choose another output name)");
  EXPECT_EQ(contents(in), "name = \"x\"\n");
  // Through another spelling of the same file, too.
  const auto link = in.parent_path() / "alias.toml";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(in, link);
  EXPECT_NE(error_of([&] { hevsim::io::write_file_atomic(link, "x"); }).find("is an input file of this run"),
            std::string::npos);
  const auto csv = write("cycle.csv", "time_s,speed_kmh\n0,0\n1,1\n");
  (void)hevsim::io::read_csv(csv);
  EXPECT_NE(error_of([&] { hevsim::io::check_output_file(csv); }).find("is an input file of this run"), std::string::npos);
}

TEST(StagedFolder, ReplacesAnEarlierRunWholeOrLeavesIt) {
  const auto dir = hevsim::testing::temp_dir();
  std::filesystem::remove_all(dir);
  const auto target = dir / "study";
  {
    hevsim::io::StagedFolder f(target, "study.json");
    hevsim::io::write_file_atomic(f.staging() / "study.json", "1");
    hevsim::io::write_file_atomic(f.staging() / "old_only.csv", "1");
    f.commit();
  }
  EXPECT_EQ(contents(target / "study.json"), "1");
  {
    // Interrupted (no commit): the earlier run stays whole, the staging folder goes.
    hevsim::io::StagedFolder f(target, "study.json");
    hevsim::io::write_file_atomic(f.staging() / "study.json", "2");
  }
  EXPECT_EQ(contents(target / "study.json"), "1");
  {
    hevsim::io::StagedFolder f(target, "study.json");
    hevsim::io::write_file_atomic(f.staging() / "study.json", "3");
    f.commit();
  }
  EXPECT_EQ(contents(target / "study.json"), "3");
  EXPECT_FALSE(std::filesystem::exists(target / "old_only.csv"));  // no mix of two runs
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1);  // no staging or old folder left beside it
  // A folder that holds something else is not replaced.
  std::filesystem::create_directories(dir / "home");
  std::ofstream(dir / "home" / "notes.txt") << "mine";
  EXPECT_NE(error_of([&] { hevsim::io::StagedFolder f(dir / "home", "study.json"); }).find("holds no earlier run"),
            std::string::npos);
}
