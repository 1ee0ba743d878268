#pragma once
// Loaders: component parameter files (TOML naming CSV tables) into parameter structs.
//
// Each loader reads every key strictly (io::TomlReader: unknown keys, wrong types and values out
// of range are errors "file:line: key: expected ..., found ..."), reads the tables it names
// through io::read_csv / io::read_grid_csv, converts to SI and derives what the physics needs.
// The file formats are described in data/vehicles/reference-hev/*.toml.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "components/battery.h"
#include "components/body.h"
#include "components/engine.h"
#include "components/machine.h"
#include "io/toml_reader.h"

namespace hevsim::components {

EngineParams load_engine(const std::filesystem::path& file);
EngineParams load_engine(io::TomlReader& toml);
// The fuel rate at 0 N m of the least-squares line (Willans line) through the first n points of
// one fuel-map row (torques torque_nm[0..n), fuel rates fuel_g_s[0..n)).
double willans_line_at_zero_g_s(const std::vector<double>& torque_nm, const double* fuel_g_s, std::size_t n);

MachineParams load_machine(const std::filesystem::path& file);
MachineParams load_machine(io::TomlReader& toml);

BatteryParams load_battery(const std::filesystem::path& file);
BatteryParams load_battery(io::TomlReader& toml);

// The [body] table of a vehicle file.
BodyParams load_body(io::TomlReader& table);

}  // namespace hevsim::components
