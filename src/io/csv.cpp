#include "io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "io/error.h"

namespace hevsim::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

double parse_cell(const std::filesystem::path& file, int line, std::size_t col, const std::string& name,
                  const std::string& raw) {
  const std::string s = trim(raw);
  const std::string key = "column " + std::to_string(col + 1) + (name.empty() ? "" : " (" + name + ")");
  if (s.empty()) fail(file, line, key, "expected a number, found an empty cell");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE)
    fail(file, line, key, "expected a number, found \"" + s + "\"");
  if (!std::isfinite(v)) fail(file, line, key, "expected a finite number, found \"" + s + "\"");
  return v;
}

struct Lines {
  std::vector<std::string> text;
  std::vector<int> number;
};

Lines read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail(file, 0, "", "cannot open the file (expected an existing, readable CSV file)");
  Lines out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    out.text.push_back(t);
    out.number.push_back(n);
  }
  if (out.text.empty()) fail(file, 0, "", "expected a header row and data rows, found an empty file");
  return out;
}

}  // namespace

CsvTable read_csv(const std::filesystem::path& file) {
  const Lines lines = read_lines(file);
  CsvTable t;
  t.file = file;
  for (auto& h : split(lines.text[0])) t.header.push_back(trim(h));
  for (std::size_t j = 0; j < t.header.size(); ++j) {
    if (t.header[j].empty())
      fail(file, lines.number[0], "column " + std::to_string(j + 1), "expected a column name, found an empty cell");
    for (std::size_t k = 0; k < j; ++k)
      if (t.header[k] == t.header[j])
        fail(file, lines.number[0], t.header[j], "column name appears twice");
  }
  for (std::size_t i = 1; i < lines.text.size(); ++i) {
    const auto cells = split(lines.text[i]);
    if (cells.size() != t.header.size())
      fail(file, lines.number[i], "", "expected " + std::to_string(t.header.size()) + " cells as in the header, found " +
                                          std::to_string(cells.size()));
    std::vector<double> row;
    for (std::size_t j = 0; j < cells.size(); ++j) row.push_back(parse_cell(file, lines.number[i], j, t.header[j], cells[j]));
    t.rows.push_back(std::move(row));
    t.lines.push_back(lines.number[i]);
  }
  if (t.rows.empty()) fail(file, lines.number[0], "", "expected data rows below the header, found none");
  return t;
}

bool CsvTable::has_column(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

std::size_t CsvTable::column_index(const std::string& name) const {
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return j;
  std::string found;
  for (const auto& h : header) found += (found.empty() ? "" : ", ") + h;
  fail(file, 1, name, "missing column (expected a column named \"" + name + "\", found " + found + ")");
}

std::vector<double> CsvTable::column(const std::string& name) const {
  const std::size_t j = column_index(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[j]);
  return out;
}

numerics::Table1D table_from_columns(const CsvTable& csv, const std::string& x, const std::string& y,
                                     numerics::Extrapolation policy) {
  const auto xs = csv.column(x);
  const auto ys = csv.column(y);
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (!(xs[i] > xs[i - 1]))
      fail(csv.file, csv.lines[i], x,
           "expected strictly increasing values, found " + std::to_string(xs[i]) + " after " + std::to_string(xs[i - 1]));
  if (xs.size() < 2) fail(csv.file, 0, x, "expected at least 2 rows");
  return numerics::Table1D(xs, ys, policy, csv.file.filename().string() + ":" + y);
}

CsvGrid read_grid_csv(const std::filesystem::path& file, const std::string& expected_axes) {
  const Lines lines = read_lines(file);
  CsvGrid g;
  g.file = file;
  const auto head = split(lines.text[0]);
  const std::string axes = trim(head[0]);
  const auto slash = axes.find('/');
  if (slash == std::string::npos)
    fail(file, lines.number[0], "column 1",
         "expected the axes named as \"row_axis/column_axis\" (e.g. speed_rpm/torque_Nm), found \"" + axes + "\"");
  if (!expected_axes.empty() && axes != expected_axes)
    fail(file, lines.number[0], "column 1", "expected axes \"" + expected_axes + "\", found \"" + axes + "\"");
  g.row_axis_name = axes.substr(0, slash);
  g.column_axis_name = axes.substr(slash + 1);
  if (head.size() < 3) fail(file, lines.number[0], "", "expected at least 2 column-axis values in the header");
  for (std::size_t j = 1; j < head.size(); ++j) {
    const double v = parse_cell(file, lines.number[0], j, g.column_axis_name, head[j]);
    if (!g.column_axis.empty() && !(v > g.column_axis.back()))
      fail(file, lines.number[0], "column " + std::to_string(j + 1),
           std::string("expected the column axis (") + g.column_axis_name + ") strictly increasing, found " +
               trim(head[j]) + " after " + std::to_string(g.column_axis.back()) +
               (v == g.column_axis.back() ? " (duplicated value)" : ""));
    g.column_axis.push_back(v);
  }
  for (std::size_t i = 1; i < lines.text.size(); ++i) {
    const auto cells = split(lines.text[i]);
    if (cells.size() != head.size())
      fail(file, lines.number[i], "", "expected " + std::to_string(head.size()) + " cells as in the header, found " +
                                          std::to_string(cells.size()));
    const double r = parse_cell(file, lines.number[i], 0, g.row_axis_name, cells[0]);
    if (!g.row_axis.empty() && !(r > g.row_axis.back()))
      fail(file, lines.number[i], "column 1",
           std::string("expected the row axis (") + g.row_axis_name + ") strictly increasing, found " + trim(cells[0]) +
               " after " + std::to_string(g.row_axis.back()) + (r == g.row_axis.back() ? " (duplicated value)" : ""));
    g.row_axis.push_back(r);
    for (std::size_t j = 1; j < cells.size(); ++j) g.values.push_back(parse_cell(file, lines.number[i], j, "", cells[j]));
  }
  if (g.row_axis.size() < 2) fail(file, 0, "", "expected at least 2 rows of data");
  return g;
}

numerics::Table2D CsvGrid::table(numerics::Extrapolation policy) const {
  return numerics::Table2D(row_axis, column_axis, values, policy, file.filename().string());
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const auto tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw DataError(path.string() + ": cannot write the file (folder not writable?)");
    out << text;
    out.flush();
    if (!out) throw DataError(path.string() + ": writing failed (disk full?)");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw DataError(path.string() + ": cannot replace the file: " + ec.message());
  }
}

}  // namespace hevsim::io
