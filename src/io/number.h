#pragma once
// One definition of a number as hevsim reads it from text (CSV cells, command-line options):
// a plain decimal, [-]digits[.digits][(e|E)[+|-]digits] or [-].digits[...]. Hex floats (0x1p4),
// inf, nan, a leading '+', blanks and trailing text are not numbers here: a data file or an
// option holding them is a mistake, not a value to guess at.
#include <optional>
#include <string_view>

namespace hevsim::io {

// The value of a plain decimal, or nothing when the text is not one or its value does not fit
// a finite double.
std::optional<double> parse_plain_decimal(std::string_view text);

}  // namespace hevsim::io
