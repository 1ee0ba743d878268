#pragma once
// Strict reader for hevsim's TOML data files.
//
// Every getter names the key it reads; after reading a table, finish() rejects any key
// that was not read (a misspelt key is an error, never silently ignored). Numbers are
// checked finite and against the stated range. Errors read
//   file:line: key: expected <what>, found <what>
// where key is the full dotted path (for example "battery.capacity_ah").
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hevsim::io {

struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_exclusive = false;
  bool max_exclusive = false;
};
inline constexpr Range any_number{};
inline constexpr Range positive{0.0, 1e300, true, false};
inline constexpr Range non_negative{0.0, 1e300, false, false};
inline constexpr Range fraction{0.0, 1.0, false, false};
constexpr Range between(double lo, double hi) { return Range{lo, hi, false, false}; }

class TomlReader {
 public:
  // Parses the file; a syntax error is reported with its line and column.
  static TomlReader open(const std::filesystem::path& file);
  // Parses text as if it came from `file` (for tests and overrides).
  static TomlReader parse(std::string_view text, const std::filesystem::path& file);

  TomlReader(const TomlReader&);
  TomlReader& operator=(const TomlReader&);
  TomlReader(TomlReader&&) noexcept;
  TomlReader& operator=(TomlReader&&) noexcept;
  ~TomlReader();

  bool has(std::string_view key) const;
  bool holds_boolean(std::string_view key) const;  // the key exists and is true or false
  double number(std::string_view key, Range range = any_number);
  double number_or(std::string_view key, double fallback, Range range = any_number);
  long long integer(std::string_view key, long long min = 0, long long max = 1LL << 53);
  bool boolean(std::string_view key);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  // One of `allowed`; the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed);
  std::vector<double> numbers(std::string_view key, Range range = any_number);
  std::vector<std::string> strings(std::string_view key);
  // A file named relative to this file's folder; it must exist.
  std::filesystem::path file_path(std::string_view key);
  TomlReader table(std::string_view key);
  std::optional<TomlReader> optional_table(std::string_view key);
  std::vector<TomlReader> tables(std::string_view key);  // array of tables
  // Keys of this table in file order (for tables whose keys are names, e.g. members).
  std::vector<std::string> keys() const;
  void mark_read(std::string_view key);

  // Rejects keys not read. Call once when a table has been read completely.
  void finish() const;

  const std::filesystem::path& file() const;
  const std::string& prefix() const;  // dotted path of this table, "" at the root
  int line() const;                   // line where this table starts
  int line_of(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

 private:
  struct Impl;
  explicit TomlReader(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

// Override layer for parameter sweeps and dimensioning runs: values that replace existing
// keys of named data files (numbers, or true/false for a boolean key). While a
// ScopedTomlOverrides lives, TomlReader::open() on this thread applies the overrides of the
// file it opens (thread-local, so each worker loads its own variant; the loaders stay strict:
// their range checks see the overridden value). vehicle::load_vehicle() is the one user: it
// reads every file of a vehicle inside one scope and then requires every override applied.
struct TomlOverride {
  std::filesystem::path file;   // the data file (compared after weakly_canonical)
  std::string key;              // dotted path inside it, e.g. "electric_propulsion.soc_min"
  double value = 0;             // written as an integer if the key holds one and it is integral
  std::optional<bool> boolean;  // set: the key holds true/false and takes this value (value unused)
};

// Empty if `key` names an existing number (integer or float; with boolean, an existing
// true/false) in `file`, else why not.
std::string override_problem(const std::filesystem::path& file, const std::string& key, bool boolean = false);

// The number at a dotted path of a data file (to scale a key by a factor); a DataError naming
// the file and the key when there is no number there.
double number_at(const std::filesystem::path& file, const std::string& key);

class ScopedTomlOverrides {
 public:
  explicit ScopedTomlOverrides(const std::vector<TomlOverride>& overrides);
  ~ScopedTomlOverrides();
  ScopedTomlOverrides(const ScopedTomlOverrides&) = delete;
  ScopedTomlOverrides& operator=(const ScopedTomlOverrides&) = delete;

  // A DataError naming the first override whose file was never opened in this scope.
  void require_all_applied() const;

 private:
  friend class TomlReader;  // open() applies the overrides and marks them applied
  const std::vector<TomlOverride>& overrides_;
  std::vector<bool> applied_;
  ScopedTomlOverrides* previous_;
};

}  // namespace hevsim::io
