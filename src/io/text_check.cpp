#include "io/text_check.h"

#include <cstdio>
#include <string>

#include "io/error.h"

namespace hevsim::io {

namespace {

// The length of the well-formed UTF-8 sequence at s[i] (1 to 4), or 0 (RFC 3629: no overlong
// forms, no surrogates, nothing beyond U+10FFFF).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEC) n = 3;
  else if (c == 0xED) n = 3, hi = 0x9F;
  else if (c >= 0xEE && c <= 0xEF) n = 3;
  else if (c == 0xF0) n = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, hi = 0x8F;
  else return 0;
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

std::string byte_text(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(c));
  return buf;
}

}  // namespace

void refuse_byte_order_mark(const std::filesystem::path& file, std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF"))
    fail(file, 1, "", "the file starts with a UTF-8 byte-order mark (expected plain UTF-8 or ASCII without one; "
                      "save the file without a BOM)");
}

std::string checked_toml_code(const std::filesystem::path& file, std::string_view s) {
  refuse_byte_order_mark(file, s);
  std::string out;
  out.reserve(s.size());
  enum class In { code, comment, basic_string, literal_string } in = In::code;
  int line = 1;
  // A run of printable ASCII that changes no state (in a comment: any printable ASCII) is
  // copied or skipped whole: most of a file.
  const auto plain = [](unsigned char c) {
    return (c >= 0x20 && c < 0x7F && c != '#' && c != '"' && c != '\'' && c != '\\') || c == '\t';
  };
  const auto printable = [](unsigned char c) { return (c >= 0x20 && c < 0x7F) || c == '\t'; };
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    if (in == In::comment) {
      while (j < s.size() && printable(static_cast<unsigned char>(s[j]))) ++j;
    } else {
      while (j < s.size() && plain(static_cast<unsigned char>(s[j]))) ++j;
      out.append(s.substr(i, j - i));
    }
    i = j;
    if (i == s.size()) break;
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_length(s, i);
      if (n == 0) fail(file, line, "", "invalid UTF-8 (byte " + byte_text(c) + "): expected a UTF-8 text file");
      if (in == In::code)
        fail(file, line, "", "a non-ASCII character outside a comment or a quoted string (keys and values must be "
                             "ASCII; quote a key or put the text in a comment)");
      if (in != In::comment) out.append(s.substr(i, n));
      i += n;
      continue;
    }
    if (c == '\n') {
      ++line;
      if (in != In::code) in = In::code;  // comments and single-line strings end at the line
      out.push_back('\n');
      ++i;
      continue;
    }
    if (c == '\r' && !(i + 1 < s.size() && s[i + 1] == '\n'))
      fail(file, line, "", "a carriage return not followed by a line feed (expected LF or CR LF line ends)");
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F)
      fail(file, line, "", "a control character (byte " + byte_text(c) + "): expected printable text");
    switch (in) {
      case In::code:
        if (c == '#') {
          in = In::comment;
          break;
        } else if (c == '"' || c == '\'') {
          if (s.substr(i, 3) == std::string(3, static_cast<char>(c)))
            fail(file, line, "", "a multi-line string (" + std::string(3, static_cast<char>(c)) +
                                     "): not used by hevsim's files (write the text on one line)");
          in = c == '"' ? In::basic_string : In::literal_string;
        }
        break;
      case In::basic_string:
        if (c == '\\' && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) < 0x80 && s[i + 1] != '\n') {
          out.append(s.substr(i, 2));
          i += 2;  // an escaped ASCII character (\" does not end the string)
          continue;
        }
        if (c == '"') in = In::code;
        break;
      case In::literal_string:
        if (c == '\'') in = In::code;
        break;
      case In::comment: break;
    }
    if (in != In::comment) out.push_back(static_cast<char>(c));
    ++i;
  }
  return out;
}

}  // namespace hevsim::io
