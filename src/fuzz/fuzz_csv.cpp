// libFuzzer target: the CSV column-table and grid readers, and a 1-D and a 2-D table made of
// what they read. Any input must end in a table or an io::DataError.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "io/csv.h"
#include "io/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto t = hevsim::io::parse_csv(text, "fuzz.csv");
    if (t.header.size() >= 2) (void)hevsim::io::table_from_columns(t, t.header[0], t.header[1])(0.5);
  } catch (const hevsim::io::DataError&) {
  }
  try {
    const auto g = hevsim::io::parse_grid_csv(text, "fuzz.csv");
    (void)g.table()(g.row_axis.front(), g.column_axis.back());
  } catch (const hevsim::io::DataError&) {
  } catch (const std::invalid_argument&) {
    // Table2D refuses what the grid reader let through only with a plain message: a finding.
    __builtin_trap();
  }
  return 0;
}
