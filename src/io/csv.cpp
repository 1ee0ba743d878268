#include "io/csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>

#include "io/error.h"
#include "io/number.h"
#include "io/output.h"
#include "io/text_check.h"

namespace hevsim::io {

namespace {

// The cells of a line, as views into it: n commas give n + 1 cells.
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t begin = 0;
  for (std::size_t comma = line.find(','); comma != std::string_view::npos; comma = line.find(',', begin)) {
    cells.push_back(line.substr(begin, comma - begin));
    begin = comma + 1;
  }
  cells.push_back(line.substr(begin));
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// The message key of a cell, built only for an error.
std::string cell_key(std::size_t col, std::string_view name) {
  return "column " + std::to_string(col + 1) + (name.empty() ? "" : " (" + std::string(name) + ")");
}

double parse_cell(const std::filesystem::path& file, int line, std::size_t col, std::string_view name,
                  std::string_view raw) {
  // Plain decimals only (io/number.h): no hex floats, inf, nan or a leading '+'.
  if (const auto v = parse_plain_decimal(trim(raw))) return *v;
  return csv_number(file, line, cell_key(col, name), raw);  // the error, its key built only now
}

std::string fmt_rows(std::size_t n) {
  return "expected at least 2 rows of data below the header, found " + std::to_string(n);
}

// The lines that are not blank or comments, trimmed, as views into the file's text.
struct Lines {
  std::vector<std::string_view> text;
  std::vector<int> number;
};

std::string read_text(const std::filesystem::path& file) {
  return read_input_file(file, "an existing, readable CSV file");
}

Lines split_lines(const std::filesystem::path& file, std::string_view text) {
  refuse_byte_order_mark(file, text);  // as in TOML files
  Lines out;
  int n = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const auto newline = text.find('\n', begin);
    const auto end = newline == std::string_view::npos ? text.size() : newline;
    ++n;
    const std::string_view t = trim(text.substr(begin, end - begin));
    if (!t.empty() && t[0] != '#') {
      out.text.push_back(t);
      out.number.push_back(n);
    }
    begin = end + 1;
  }
  if (out.text.empty())
    fail(file, std::max(n, 1), "", "expected a header row and data rows, found an empty file (or only comments)");
  return out;
}

}  // namespace

CsvTable read_csv(const std::filesystem::path& file) { return parse_csv(read_text(file), file); }

CsvText read_csv_text(const std::filesystem::path& file) { return parse_csv_text(read_text(file), file); }

CsvText parse_csv_text(std::string_view text, const std::filesystem::path& file) {
  const Lines lines = split_lines(file, text);
  CsvText t;
  t.file = file;
  std::vector<std::string_view> cells;
  for (std::size_t i = 0; i < lines.text.size(); ++i) {
    split(lines.text[i], cells);
    auto& row = t.rows.emplace_back();
    for (const auto c : cells) row.emplace_back(trim(c));
    t.lines.push_back(lines.number[i]);
  }
  return t;
}

double csv_number(const std::filesystem::path& file, int line, const std::string& column, std::string_view cell) {
  const std::string_view s = trim(cell);
  if (s.empty()) fail(file, line, column, "expected a number, found an empty cell");
  const auto v = parse_plain_decimal(s);
  if (!v)
    fail(file, line, column,
         "expected a finite number written as a plain decimal (like 12.5, -3 or 1.2e-3), found \"" + std::string(s) + "\"");
  return *v;
}

CsvTable parse_csv(std::string_view text, const std::filesystem::path& file) {
  const Lines lines = split_lines(file, text);
  CsvTable t;
  t.file = file;
  t.header_line = lines.number[0];
  std::vector<std::string_view> cells;
  split(lines.text[0], cells);
  for (const auto h : cells) t.header.emplace_back(trim(h));
  for (std::size_t j = 0; j < t.header.size(); ++j) {
    if (t.header[j].empty())
      fail(file, lines.number[0], "column " + std::to_string(j + 1), "expected a column name, found an empty cell");
    for (std::size_t k = 0; k < j; ++k)
      if (t.header[k] == t.header[j])
        fail(file, lines.number[0], t.header[j], "column name appears twice");
  }
  for (std::size_t i = 1; i < lines.text.size(); ++i) {
    split(lines.text[i], cells);
    if (cells.size() != t.header.size())
      fail(file, lines.number[i], "", "expected " + std::to_string(t.header.size()) + " cells as in the header, found " +
                                          std::to_string(cells.size()));
    std::vector<double> row;
    row.reserve(cells.size());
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
  fail(file, header_line, name, "missing column (expected a column named \"" + name + "\", found " + found + ")");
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
  if (xs.size() < 2) fail(csv.file, csv.lines.back(), x, "expected at least 2 rows of data, found 1");
  return numerics::Table1D(xs, ys, policy, csv.file.filename().string() + ":" + y);
}

CsvGrid read_grid_csv(const std::filesystem::path& file, const std::string& expected_axes) {
  return parse_grid_csv(read_text(file), file, expected_axes);
}

CsvGrid parse_grid_csv(std::string_view text, const std::filesystem::path& file, const std::string& expected_axes) {
  const Lines lines = split_lines(file, text);
  CsvGrid g;
  g.file = file;
  g.header_line = lines.number[0];
  std::vector<std::string_view> head, cells;
  split(lines.text[0], head);
  const std::string axes(trim(head[0]));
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
               std::string(trim(head[j])) + " after " + std::to_string(g.column_axis.back()) +
               (v == g.column_axis.back() ? " (duplicated value)" : ""));
    g.column_axis.push_back(v);
  }
  g.values.reserve((lines.text.size() - 1) * (head.size() - 1));
  for (std::size_t i = 1; i < lines.text.size(); ++i) {
    split(lines.text[i], cells);
    if (cells.size() != head.size())
      fail(file, lines.number[i], "", "expected " + std::to_string(head.size()) + " cells as in the header, found " +
                                          std::to_string(cells.size()));
    const double r = parse_cell(file, lines.number[i], 0, g.row_axis_name, cells[0]);
    if (!g.row_axis.empty() && !(r > g.row_axis.back()))
      fail(file, lines.number[i], "column 1",
           std::string("expected the row axis (") + g.row_axis_name + ") strictly increasing, found " + std::string(trim(cells[0])) +
               " after " + std::to_string(g.row_axis.back()) + (r == g.row_axis.back() ? " (duplicated value)" : ""));
    g.row_axis.push_back(r);
    g.lines.push_back(lines.number[i]);
    for (std::size_t j = 1; j < cells.size(); ++j) g.values.push_back(parse_cell(file, lines.number[i], j, "", cells[j]));
  }
  if (g.row_axis.size() < 2)
    fail(file, lines.number.back(), "", fmt_rows(g.row_axis.size()));
  return g;
}

numerics::Table2D CsvGrid::table(numerics::Extrapolation policy) const {
  return numerics::Table2D(row_axis, column_axis, values, policy, file.filename().string());
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  check_output_file(path);  // not onto a folder, not onto an input of the run
  std::filesystem::create_directories(dir, ec);
  // The temporary file is created exclusively under an unpredictable name (mkstemp: O_EXCL, so
  // no planted file or link is followed or reused) in the target's folder, then renamed over
  // the target (rename replaces a link itself, never its target). Removed when anything fails.
  // Registered while it exists: an interrupt removes it (install_interrupt_cleanup).
  std::string name = (dir / ("." + path.filename().string() + ".tmpXXXXXX")).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw DataError(path.string() + ": cannot create a file in " + dir.string() + ": " + std::strerror(errno));
  register_temporary(name);
  struct Unregister {
    const std::string& name;
    ~Unregister() { unregister_temporary(name); }
  } unregister{name};
  auto give_up = [&](const std::string& why) {
    ::close(fd);
    ::unlink(name.c_str());
    throw DataError(path.string() + ": " + why);
  };
  // mkstemp makes the file 0600; an output file gets the usual permissions (0666 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, static_cast<mode_t>(0666) & ~mask) != 0) give_up(std::string("cannot set permissions: ") + std::strerror(errno));
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) give_up(std::string("writing failed: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    ::unlink(name.c_str());
    throw DataError(path.string() + ": writing failed: " + std::strerror(errno));
  }
  if (::rename(name.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(name.c_str());
    throw DataError(path.string() + ": cannot replace the file: " + std::strerror(e));
  }
}

}  // namespace hevsim::io
