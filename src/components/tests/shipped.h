#pragma once
// Test helpers: the shipped reference-hev component files, optionally edited, in a temp folder.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "testing/test_files.h"

namespace hevsim::testing {

inline std::filesystem::path data_path(const std::string& relative) {
  return std::filesystem::path(HEVSIM_TEST_DATA_DIR) / relative;
}

// The shipped component file `name` (engine.toml, ...) with its CSV paths made absolute and each
// (from, to) replacement applied once (the test fails loudly if `from` is absent), written to the
// test's temp folder.
inline std::filesystem::path edited_component(const std::string& name,
                                              const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  std::string text = read_text(data_path("vehicles/reference-hev/" + name));
  const std::string rel = "\"../../components/";
  const std::string abs = "\"" + data_path("components").string() + "/";
  for (auto at = text.find(rel); at != std::string::npos; at = text.find(rel, at + abs.size()))
    text.replace(at, rel.size(), abs);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("edit not applicable: " + from);
    text.replace(at, from.size(), to);
  }
  return write(name, text);
}

// Line number (1-based) of the first line of `file` containing `needle`.
inline int line_of(const std::filesystem::path& file, const std::string& needle) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return 0;
}

}  // namespace hevsim::testing
