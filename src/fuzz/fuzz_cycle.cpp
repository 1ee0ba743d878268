// libFuzzer target: the drive-cycle loader (CSV reader, then the cycle's own checks) and a
// lookup along the cycle. Any input must end in a cycle or an io::DataError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cycle/drive_cycle.h"
#include "io/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto c = hevsim::cycle::parse_cycle(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    hevsim::cycle::TraceLookup lookup(c);
    for (double t = 0; t <= c.duration_s() && t < 100; t += 0.7) (void)lookup.speed_at(t);
  } catch (const hevsim::io::DataError&) {
  }
  return 0;
}
