#pragma once
// The one check of every numeric command-line option: a plain decimal number (io/number.h: no
// NaN, no inf, no hex) within the option's range, refused at parse time, naming the option,
// before anything is loaded or run. CLI11's own Range lets NaN through (every comparison
// with NaN is false), so the commands use this instead.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <string>

#include "components/body.h"
#include "io/number.h"
#include "hybrid/simulation.h"

namespace hevsim::cli {

inline CLI::Validator number_in(double lo, double hi, std::string unit = "") {
  const std::string range = fmt::format("{} .. {}{}", lo, hi, unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = io::parse_plain_decimal(text);
        if (!v) return fmt::format("expected a plain decimal number in {}, found \"{}\"", range, text);
        if (*v < lo || *v > hi) return fmt::format("expected a number in {}, found {}", range, text);
        return {};
      },
      "NUMBER in " + range, "number_in");
}

// Whole numbers (counts): the same, and no fraction.
inline CLI::Validator count_in(long long lo, long long hi) {
  const std::string range = fmt::format("{} .. {}", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() < 19 &&
                            text.find_first_not_of("0123456789", text[0] == '-' ? 1 : 0) == std::string::npos &&
                            text != "-";
        if (!digits) return fmt::format("expected a whole number in {}, found \"{}\"", range, text);
        const long long v = std::stoll(text);
        if (v < lo || v > hi) return fmt::format("expected a whole number in {}, found {}", range, text);
        return {};
      },
      "INTEGER in " + range, "count_in");
}

}  // namespace hevsim::cli
