#include "io/error.h"

namespace hevsim::io {

std::string where(const std::filesystem::path& file, int line, std::string_view key) {
  std::string s = file.string();
  if (line > 0) s += ":" + std::to_string(line);
  if (!key.empty()) {
    s += ": ";
    s += key;
  }
  return s;
}

void fail(const std::filesystem::path& file, int line, std::string_view key, std::string_view message) {
  throw DataError(where(file, line, key) + ": " + std::string(message));
}

}  // namespace hevsim::io
