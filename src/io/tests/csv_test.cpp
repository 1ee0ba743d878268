#include <gtest/gtest.h>

#include "io/csv.h"
#include "io/error.h"
#include "testing/test_files.h"

using hevsim::io::read_csv;
using hevsim::io::read_grid_csv;
using hevsim::testing::error_of;
using hevsim::testing::write;

TEST(Csv, ReadsColumnsByName) {
  const auto p = write("c.csv", "time_s,speed_kmh\n0,0\n1,3.5\n# comment\n2,7\n");
  const auto t = read_csv(p);
  EXPECT_EQ(t.column("speed_kmh"), (std::vector<double>{0, 3.5, 7}));
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 5}));
}

TEST(Csv, BadCellsNameFileLineAndColumn) {
  const auto p = write("c.csv", "time_s,speed_kmh\n0,0\n1,abc\n");
  EXPECT_EQ(error_of([&] { read_csv(p); }), p.string() + ":3: column 2 (speed_kmh): expected a finite number written as a plain decimal "
                                                   "(like 12.5, -3 or 1.2e-3), found \"abc\"");
  const auto q = write("d.csv", "time_s,speed_kmh\n0,\n");
  EXPECT_EQ(error_of([&] { read_csv(q); }), q.string() + ":2: column 2 (speed_kmh): expected a number, found an empty cell");
  const auto n = write("n.csv", "time_s,speed_kmh\n0,nan\n");
  EXPECT_NE(error_of([&] { read_csv(n); }).find(":2: column 2 (speed_kmh): expected a finite number"), std::string::npos);
  const auto r = write("r.csv", "time_s,speed_kmh\n0,1,2\n");
  EXPECT_NE(error_of([&] { read_csv(r); }).find(":2: expected 2 cells as in the header, found 3"), std::string::npos);
}

TEST(Csv, MissingColumnListsWhatWasFound) {
  const auto p = write("c.csv", "time_s,speed_mph\n0,0\n1,1\n");
  const auto t = read_csv(p);
  EXPECT_EQ(error_of([&] { t.column("speed_kmh"); }),
            p.string() + ":1: speed_kmh: missing column (expected a column named \"speed_kmh\", found time_s, speed_mph)");
}

TEST(CsvGrid, ReadsAxesAndValues) {
  const auto p = write("m.csv", "speed_rpm/torque_Nm,10,20\n1000,1,2\n2000,3,4\n");
  const auto g = read_grid_csv(p, "speed_rpm/torque_Nm");
  EXPECT_EQ(g.row_axis, (std::vector<double>{1000, 2000}));
  EXPECT_EQ(g.column_axis, (std::vector<double>{10, 20}));
  EXPECT_DOUBLE_EQ(g.table()(1500, 15), 2.5);
}

TEST(CsvGrid, NonMonotonicOrDuplicatedAxisIsRefused) {
  const auto p = write("m.csv", "speed_rpm/torque_Nm,10,20\n2000,1,2\n1000,3,4\n");
  EXPECT_NE(error_of([&] { read_grid_csv(p); }).find(":3: column 1: expected the row axis (speed_rpm) strictly increasing"),
            std::string::npos);
  const auto q = write("q.csv", "speed_rpm/torque_Nm,10,10\n1000,1,2\n2000,3,4\n");
  EXPECT_NE(error_of([&] { read_grid_csv(q); }).find("(duplicated value)"), std::string::npos);
  const auto w = write("w.csv", "speed_rpm/torque_Nm,10,20\n1000,1,2\n2000,3,4\n");
  EXPECT_NE(error_of([&] { read_grid_csv(w, "speed_rpm/power_W"); }).find("expected axes \"speed_rpm/power_W\""),
            std::string::npos);
}

TEST(WriteFileAtomic, ReplacesContentAndLeavesNoTemporary) {
  const auto dir = hevsim::testing::temp_dir();
  const auto p = dir / "out.txt";
  hevsim::io::write_file_atomic(p, "one");
  hevsim::io::write_file_atomic(p, "two");
  std::ifstream in(p);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "two");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}
