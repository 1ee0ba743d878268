#pragma once
// MATLAB .mat (level 5) export through libmatio: one double vector per time-series column,
// named as the column, and a struct for a summary, so that a Simulink user can load() the
// file and overlay the results on their own.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/time_series.h"

namespace hevsim::report {

// Loads libmatio (on first use; HEVSIM_MATIO_LIBRARY names another file): a clear DataError
// when it is missing, so that a command can fail before its run rather than after it.
void require_matio();

// A MATLAB identifier from any name: letters, digits and '_', starting with a letter,
// at most 63 characters.
std::string mat_name(const std::string& name);

class MatFile {
 public:
  // A column vector of doubles.
  void add_vector(const std::string& name, std::vector<double> values);
  // Every column of the series as its own vector (time_s, speed_kmh, ...).
  void add_series(const sim::TimeSeries& series, const std::string& prefix = "");
  // A JSON document as a struct: numbers and booleans become doubles, strings char arrays,
  // arrays of numbers vectors, arrays of arrays of numbers matrices, objects structs,
  // arrays of objects struct arrays, null an empty matrix.
  void add_struct(const std::string& name, const nlohmann::json& value);
  // Written to a temporary file beside it, then renamed (no half-written file on failure).
  void write(const std::filesystem::path& file) const;

 private:
  struct Entry {
    std::string name;
    bool is_vector = false;
    std::vector<double> vector;
    nlohmann::json value;
  };
  std::vector<Entry> entries_;
};

}  // namespace hevsim::report
