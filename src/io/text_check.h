#pragma once
// Checks of a data file's bytes before any parser sees them, so that what a parser cannot
// handle is refused with the file and line instead of being mis-read.
#include <filesystem>
#include <string>
#include <string_view>

namespace hevsim::io {

// A UTF-8 byte-order mark at the start is refused alike in TOML and CSV files (io::fail,
// line 1): hevsim's files are plain UTF-8 (or ASCII) without one.
void refuse_byte_order_mark(const std::filesystem::path& file, std::string_view text);

// What a TOML file may hold before toml++ 3.3 parses it. Debian's toml++ 3.3.0 reaches
// __builtin_unreachable (undefined behaviour) on a non-ASCII character after a bare key and
// in some multi-line strings (fixed upstream after 3.3), so this refuses, with file:line:
//  - a byte-order mark;
//  - bytes that are not valid UTF-8 (anywhere);
//  - control characters other than tab, line feed and a carriage return before a line feed;
//  - non-ASCII characters outside comments and single-line quoted strings;
//  - multi-line strings (""" and '''): no hevsim file needs one.
// Returns the text without its comments, every line end kept so that toml++'s lines and
// columns are the file's: toml++ spends some 150 instructions a byte of comment, and the
// calibration files are two-thirds comment.
std::string checked_toml_code(const std::filesystem::path& file, std::string_view text);

}  // namespace hevsim::io
