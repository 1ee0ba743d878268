#pragma once
// Errors in user input carry their place: "file:line: key: expected ..., found ...".
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hevsim::io {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Formats "file:line: key: message" (line 0 and an empty key are left out) and throws.
[[noreturn]] void fail(const std::filesystem::path& file, int line, std::string_view key,
                       std::string_view message);

std::string where(const std::filesystem::path& file, int line, std::string_view key);

}  // namespace hevsim::io
