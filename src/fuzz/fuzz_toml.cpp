// libFuzzer target: the strict TOML reader (byte pre-check, toml++, then every key read as
// each kind). Any input must end in a value or an io::DataError, never in a crash or UB.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/error.h"
#include "io/toml_reader.h"

namespace {
void walk(hevsim::io::TomlReader& t, int depth) {
  if (depth > 8) return;
  for (const auto& k : t.keys()) {
    try { (void)t.number(k); } catch (const hevsim::io::DataError&) {}
    try { (void)t.integer(k, -1000, 1000); } catch (const hevsim::io::DataError&) {}
    try { (void)t.string(k); } catch (const hevsim::io::DataError&) {}
    try { (void)t.numbers(k); } catch (const hevsim::io::DataError&) {}
    try { (void)t.strings(k); } catch (const hevsim::io::DataError&) {}
    try { (void)t.boolean(k); } catch (const hevsim::io::DataError&) {}
    try {
      auto sub = t.table(k);
      walk(sub, depth + 1);
    } catch (const hevsim::io::DataError&) {}
    try {
      for (auto& sub : t.tables(k)) walk(sub, depth + 1);
    } catch (const hevsim::io::DataError&) {}
  }
  try { t.finish(); } catch (const hevsim::io::DataError&) {}
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto t = hevsim::io::TomlReader::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    walk(t, 0);
  } catch (const hevsim::io::DataError&) {
  }
  return 0;
}
