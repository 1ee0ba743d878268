#pragma once
// Where shipped data lives, and how names of shipped vehicles and cycles resolve.
//
// The data folder is $HEVSIM_DATA when set, else the repository's data/ folder.
// A vehicle argument is either a path (to a vehicle.toml or a folder holding one) or
// the name of a folder under data/vehicles/. A cycle argument is a path to a CSV or
// the name of a file under data/cycles/ without its .csv.
#include <filesystem>
#include <string>
#include <vector>

namespace hevsim::io {

std::filesystem::path data_dir();
std::filesystem::path resolve_vehicle(const std::string& name_or_path);
std::filesystem::path resolve_cycle(const std::string& name_or_path);
std::vector<std::string> shipped_vehicles();
std::vector<std::string> shipped_cycles();

}  // namespace hevsim::io
