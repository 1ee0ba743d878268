#pragma once
// CSV readers for hevsim's numeric data files.
//
// Two shapes are read:
//  - a column table: a header of names with units (time_s,speed_kmh) and numeric rows;
//  - a grid (map): the first header cell names both axes as "row_axis/column_axis"
//    (speed_rpm/torque_Nm), the rest of the header is the column axis, the first cell
//    of each row the row axis value; axes must be strictly increasing.
// Every cell must be a plain decimal number (io/number.h: [-]digits[.digits][e[+-]digits];
// blanks around a cell are ignored; hex floats, inf, nan, a leading '+' are not numbers); an
// empty cell, a ragged row or a duplicated axis value is an error that names the file, line
// and column. A UTF-8 byte-order mark is refused (as in TOML files).
// Lines that are empty or start with '#' are comments.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "numerics/table.h"

namespace hevsim::io {

struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // rows[i][j]: row i, column j
  std::vector<int> lines;                 // file line of each row
  int header_line = 1;

  // The named column; a missing column is an error naming the file and the columns found.
  std::vector<double> column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  std::size_t column_index(const std::string& name) const;
};

CsvTable read_csv(const std::filesystem::path& file);
// The same from text already read (file names it in messages).
CsvTable parse_csv(std::string_view text, const std::filesystem::path& file);

struct CsvGrid {
  std::filesystem::path file;
  std::string row_axis_name, column_axis_name;
  std::vector<double> row_axis, column_axis;
  std::vector<double> values;  // row-major
  std::vector<int> lines;      // file line of each row
  int header_line = 1;

  numerics::Table2D table(numerics::Extrapolation policy = numerics::Extrapolation::clamp) const;
};

// expected_axes ("speed_rpm/torque_Nm"), when not empty, must equal the first header cell.
CsvGrid read_grid_csv(const std::filesystem::path& file, const std::string& expected_axes = "");
CsvGrid parse_grid_csv(std::string_view text, const std::filesystem::path& file, const std::string& expected_axes = "");

// A table whose cells are not all numbers (the battery's module tables: a quantity's name, then
// numbers): every line that is not blank or a comment, split into trimmed cells, with the same
// file checks as the readers above. csv_number() reads a cell as they do.
struct CsvText {
  std::filesystem::path file;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // file line of each row
};
CsvText read_csv_text(const std::filesystem::path& file);
CsvText parse_csv_text(std::string_view text, const std::filesystem::path& file);
// A plain decimal number, or an error naming the file, the line and `column`.
double csv_number(const std::filesystem::path& file, int line, const std::string& column, std::string_view cell);

// A 1-D table from two columns of a column table; x must be strictly increasing.
numerics::Table1D table_from_columns(const CsvTable& csv, const std::string& x, const std::string& y,
                                     numerics::Extrapolation policy = numerics::Extrapolation::clamp);

// Writes text to path atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace hevsim::io
