// libFuzzer target: the sweep-spec loader (its TOML, the paths into the reference vehicle's
// files, the variant count). The input is written to a file (load_sweep reads a path); any
// input must end in a spec or an io::DataError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/error.h"
#include "scenarios/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("hevsim-fuzz-sweep-" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)hevsim::scenarios::load_sweep(file);
  } catch (const hevsim::io::DataError&) {
  }
  return 0;
}
