#include "io/toml_reader.h"

#define TOML_HEADER_ONLY 0
#define TOML_IMPLEMENTATION
#define TOML_ENABLE_FORMATTERS 0
// Floats with std::from_chars (GCC 12 has it; toml++ assumes GCC does not and falls back to a
// string stream per number, most of the parse time of a data file).
#define TOML_FLOAT_CHARCONV 1
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "io/error.h"
#include "io/output.h"
#include "io/text_check.h"

namespace hevsim::io {

struct TomlReader::Impl {
  std::shared_ptr<toml::table> root;
  const toml::table* table = nullptr;
  std::filesystem::path file;
  std::string prefix;
  int line = 0;
  std::set<std::string, std::less<>> read;
};

namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string \"" + std::string(*n.value<std::string>()) + "\"";
    case toml::node_type::integer: return "the integer " + std::to_string(*n.value<int64_t>());
    case toml::node_type::floating_point: {
      std::ostringstream s;
      s << *n.value<double>();
      return "the number " + s.str();
    }
    case toml::node_type::boolean: return *n.value<bool>() ? "true" : "false";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

std::string range_text(Range r) {
  std::ostringstream s;
  const bool has_min = r.min > -1e299, has_max = r.max < 1e299;
  if (has_min && has_max) {
    s << "a number in " << (r.min_exclusive ? "(" : "[") << r.min << ", " << r.max
      << (r.max_exclusive ? ")" : "]");
  } else if (has_min) {
    if (r.min == 0.0) s << (r.min_exclusive ? "a positive number" : "a number >= 0");
    else s << "a number " << (r.min_exclusive ? "> " : ">= ") << r.min;
  } else if (has_max) {
    s << "a number " << (r.max_exclusive ? "< " : "<= ") << r.max;
  } else {
    s << "a finite number";
  }
  return s.str();
}

bool in_range(double v, Range r) {
  if (r.min_exclusive ? !(v > r.min) : !(v >= r.min)) return false;
  if (r.max_exclusive ? !(v < r.max) : !(v <= r.max)) return false;
  return true;
}

int node_line(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

}  // namespace

TomlReader::TomlReader(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
TomlReader::TomlReader(const TomlReader&) = default;
TomlReader& TomlReader::operator=(const TomlReader&) = default;
TomlReader::TomlReader(TomlReader&&) noexcept = default;
TomlReader& TomlReader::operator=(TomlReader&&) noexcept = default;
TomlReader::~TomlReader() = default;

TomlReader TomlReader::parse(std::string_view text, const std::filesystem::path& file) {
  auto impl = std::make_shared<Impl>();
  impl->file = file;
  // What toml++ cannot parse safely is refused before it sees the text.
  const std::string code = checked_toml_code(file, text);
  try {
    impl->root = std::make_shared<toml::table>(toml::parse(code, file.string()));
  } catch (const toml::parse_error& e) {
    io::fail(file, static_cast<int>(e.source().begin.line), "",
             "TOML syntax error: " + std::string(e.description()) + " (column " +
                 std::to_string(e.source().begin.column) + ")");
  }
  impl->table = impl->root.get();
  impl->line = 1;
  return TomlReader(std::move(impl));
}

namespace {
thread_local ScopedTomlOverrides* active_scope = nullptr;

std::filesystem::path canonical_or_same(const std::filesystem::path& p) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p : c;
}

// The node at a dotted path, or null: each part a plain key of a table, or a 0-based index
// into an array (arrays of tables such as [[drag]]: "drag.0.constant_nm").
toml::node* node_at(toml::table& root, const std::string& key) {
  toml::node* n = &root;
  std::size_t from = 0;
  while (true) {
    const auto dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (auto* t = n->as_table()) {
      n = t->get(part);
    } else if (auto* a = n->as_array()) {
      const bool index = !part.empty() && part.size() < 10 && part.find_first_not_of("0123456789") == std::string::npos;
      n = index ? a->get(std::stoul(part)) : nullptr;
    } else {
      return nullptr;
    }
    if (!n || dot == std::string::npos) return n;
    from = dot + 1;
  }
}

void apply_override(toml::table& root, const TomlOverride& o) {
  toml::node* n = node_at(root, o.key);
  if (o.boolean) {
    auto* b = n ? n->as_boolean() : nullptr;
    if (!b) io::fail(o.file, 0, o.key, "override of a key that is not true or false in this file");
    *b = *o.boolean;
    return;
  }
  if (!n || !(n->is_integer() || n->is_floating_point()))
    io::fail(o.file, 0, o.key, "override of a key that is not a number in this file");
  if (auto* i = n->as_integer(); i && std::floor(o.value) == o.value && std::abs(o.value) < 9e15) {
    *i = static_cast<int64_t>(o.value);
  } else if (auto* f = n->as_floating_point()) {
    *f = o.value;
  } else {
    // An integer key given a fraction: it becomes a float, and the loader reports the type.
    const auto dot = o.key.rfind('.');
    toml::node* parent = dot == std::string::npos ? &root : node_at(root, o.key.substr(0, dot));
    const std::string last = o.key.substr(dot == std::string::npos ? 0 : dot + 1);
    if (auto* t = parent->as_table()) t->insert_or_assign(last, o.value);
    else if (auto* a = parent->as_array()) a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(std::stoul(last)), o.value);
  }
}
}  // namespace

std::string override_problem(const std::filesystem::path& file, const std::string& key, bool boolean) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "cannot open " + file.string();
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    auto root = toml::parse(checked_toml_code(file, ss.str()), file.string());
    const toml::node* n = node_at(root, key);
    if (!n) return "no key \"" + key + "\" in " + file.string();
    if (boolean) return n->is_boolean() ? std::string() : "\"" + key + "\" in " + file.string() + " is not true or false";
    if (!(n->is_integer() || n->is_floating_point())) return "\"" + key + "\" in " + file.string() + " is not a number";
  } catch (const toml::parse_error& e) {
    return file.string() + ": TOML syntax error: " + std::string(e.description());
  }
  return {};
}

double number_at(const std::filesystem::path& file, const std::string& key) {
  if (const auto why = override_problem(file, key); !why.empty()) io::fail(file, 0, key, why);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  auto root = toml::parse(checked_toml_code(file, ss.str()), file.string());
  const toml::node* n = node_at(root, key);
  return n->is_integer() ? static_cast<double>(*n->value<int64_t>()) : *n->value<double>();
}

ScopedTomlOverrides::ScopedTomlOverrides(const std::vector<TomlOverride>& overrides)
    : overrides_(overrides), applied_(overrides.size(), false), previous_(active_scope) {
  active_scope = this;
}
ScopedTomlOverrides::~ScopedTomlOverrides() { active_scope = previous_; }

void ScopedTomlOverrides::require_all_applied() const {
  for (std::size_t i = 0; i < overrides_.size(); ++i)
    if (!applied_[i])
      io::fail(overrides_[i].file, 0, overrides_[i].key,
               "override of a file that the vehicle does not read (expected one of the files it names)");
}

TomlReader TomlReader::open(const std::filesystem::path& file) {
  // Remembered as an input: no output of this run may overwrite it.
  TomlReader r = parse(read_input_file(file, "an existing, readable TOML file"), file);
  if (active_scope && !active_scope->overrides_.empty()) {
    const auto me = canonical_or_same(file);
    for (std::size_t i = 0; i < active_scope->overrides_.size(); ++i)
      if (canonical_or_same(active_scope->overrides_[i].file) == me) {
        apply_override(*r.impl_->root, active_scope->overrides_[i]);
        active_scope->applied_[i] = true;
      }
  }
  return r;
}

const std::filesystem::path& TomlReader::file() const { return impl_->file; }
const std::string& TomlReader::prefix() const { return impl_->prefix; }
int TomlReader::line() const { return impl_->line; }

std::string TomlReader::key_path(std::string_view key) const {
  return impl_->prefix.empty() ? std::string(key) : impl_->prefix + "." + std::string(key);
}

int TomlReader::line_of(std::string_view key) const {
  const toml::node* n = impl_->table->get(key);
  return n ? node_line(*n) : impl_->line;
}

void TomlReader::fail(std::string_view key, std::string_view message) const {
  io::fail(impl_->file, line_of(key), key_path(key), message);
}

bool TomlReader::has(std::string_view key) const { return impl_->table->contains(key); }

bool TomlReader::holds_boolean(std::string_view key) const {
  const toml::node* n = impl_->table->get(key);
  return n && n->is_boolean();
}

void TomlReader::mark_read(std::string_view key) { impl_->read.emplace(key); }

std::vector<std::string> TomlReader::keys() const {
  std::vector<std::pair<int, std::string>> k;
  for (const auto& [name, node] : *impl_->table) k.emplace_back(node_line(node), std::string(name.str()));
  std::stable_sort(k.begin(), k.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& p : k) out.push_back(std::move(p.second));
  return out;
}

namespace {
// expected: what the key should hold, as text or as a callable making it (only for the error).
template <class Expected>
const toml::node& require(const TomlReader& r, const toml::table& t, std::string_view key, const Expected& expected) {
  const toml::node* n = t.get(key);
  if (!n) {
    if constexpr (std::is_invocable_v<Expected>) r.fail(key, "missing key (expected " + expected() + ")");
    else r.fail(key, std::string("missing key (expected ") + expected + ")");
  }
  return *n;
}
}  // namespace

double TomlReader::number(std::string_view key, Range range) {
  const toml::node& n = require(*this, *impl_->table, key, [&] { return range_text(range); });
  mark_read(key);
  std::optional<double> v;
  if (n.is_floating_point()) v = *n.value<double>();
  else if (n.is_integer()) v = static_cast<double>(*n.value<int64_t>());
  if (!v) fail(key, "expected " + range_text(range) + ", found " + type_name(n));
  if (!std::isfinite(*v)) fail(key, "expected " + range_text(range) + ", found " + type_name(n));
  if (!in_range(*v, range)) fail(key, "expected " + range_text(range) + ", found " + type_name(n));
  return *v;
}

double TomlReader::number_or(std::string_view key, double fallback, Range range) {
  return has(key) ? number(key, range) : fallback;
}

long long TomlReader::integer(std::string_view key, long long min, long long max) {
  const auto expected = [&] { return "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]"; };
  const toml::node& n = require(*this, *impl_->table, key, expected);
  mark_read(key);
  if (!n.is_integer()) fail(key, "expected " + expected() + ", found " + type_name(n));
  const auto v = *n.value<int64_t>();
  if (v < min || v > max) fail(key, "expected " + expected() + ", found " + type_name(n));
  return v;
}

bool TomlReader::boolean(std::string_view key) {
  const toml::node& n = require(*this, *impl_->table, key, "true or false");
  mark_read(key);
  if (!n.is_boolean()) fail(key, "expected true or false, found " + type_name(n));
  return *n.value<bool>();
}

bool TomlReader::boolean_or(std::string_view key, bool fallback) { return has(key) ? boolean(key) : fallback; }

std::string TomlReader::string(std::string_view key) {
  const toml::node& n = require(*this, *impl_->table, key, "a string");
  mark_read(key);
  if (!n.is_string()) fail(key, "expected a string, found " + type_name(n));
  return std::string(*n.value<std::string>());
}

std::string TomlReader::string_or(std::string_view key, std::string fallback) {
  return has(key) ? string(key) : fallback;
}

std::string TomlReader::choice(std::string_view key, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  const std::string v = string(key);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(key, "expected one of " + list + ", found \"" + v + "\"");
  return v;
}

std::vector<double> TomlReader::numbers(std::string_view key, Range range) {
  const auto expected = [&] { return "an array of numbers (" + range_text(range) + " each)"; };
  const toml::node& n = require(*this, *impl_->table, key, expected);
  mark_read(key);
  const toml::array* a = n.as_array();
  if (!a) fail(key, "expected " + expected() + ", found " + type_name(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    std::optional<double> v;
    if (e.is_floating_point()) v = *e.value<double>();
    else if (e.is_integer()) v = static_cast<double>(*e.value<int64_t>());
    if (!v || !std::isfinite(*v) || !in_range(*v, range))
      io::fail(impl_->file, node_line(e), key_path(key) + "[" + std::to_string(i) + "]",
               "expected " + range_text(range) + ", found " + type_name(e));
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> TomlReader::strings(std::string_view key) {
  const toml::node& n = require(*this, *impl_->table, key, "an array of strings");
  mark_read(key);
  const toml::array* a = n.as_array();
  if (!a) fail(key, "expected an array of strings, found " + type_name(n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_string())
      io::fail(impl_->file, node_line(e), key_path(key) + "[" + std::to_string(i) + "]",
               "expected a string, found " + type_name(e));
    out.emplace_back(*e.value<std::string>());
  }
  return out;
}

std::filesystem::path TomlReader::file_path(std::string_view key) {
  const std::string name = string(key);
  std::filesystem::path p = name;
  if (p.is_relative()) p = impl_->file.parent_path() / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    fail(key, "expected the name of an existing file (relative to this file's folder), found \"" + name +
                  "\" (no file at " + p.string() + ")");
  return p;
}

TomlReader TomlReader::table(std::string_view key) {
  const toml::node& n = require(*this, *impl_->table, key, "a table");
  mark_read(key);
  const toml::table* t = n.as_table();
  if (!t) fail(key, "expected a table, found " + type_name(n));
  auto impl = std::make_shared<Impl>();
  impl->root = impl_->root;
  impl->table = t;
  impl->file = impl_->file;
  impl->prefix = key_path(key);
  impl->line = node_line(n);
  return TomlReader(std::move(impl));
}

std::optional<TomlReader> TomlReader::optional_table(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<TomlReader> TomlReader::tables(std::string_view key) {
  const toml::node& n = require(*this, *impl_->table, key, "an array of tables");
  mark_read(key);
  const toml::array* a = n.as_array();
  if (!a) fail(key, "expected an array of tables ([[" + key_path(key) + "]]), found " + type_name(n));
  std::vector<TomlReader> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const toml::table* t = e.as_table();
    const std::string path = key_path(key) + "[" + std::to_string(i) + "]";
    if (!t) io::fail(impl_->file, node_line(e), path, "expected a table, found " + type_name(e));
    auto impl = std::make_shared<Impl>();
    impl->root = impl_->root;
    impl->table = t;
    impl->file = impl_->file;
    impl->prefix = path;
    impl->line = node_line(e);
    out.push_back(TomlReader(std::move(impl)));
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [name, node] : *impl_->table) {
    if (!impl_->read.contains(name.str()))
      io::fail(impl_->file, node_line(node), key_path(name.str()),
               "unknown key (not part of this file's format; check its spelling)");
  }
}

}  // namespace hevsim::io
