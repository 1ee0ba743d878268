// Battery data: module tables "quantity,temp_C,soc=0,soc=0.1,..." (ADVISOR per-module export).
// The rows of data_temp_c are used; voc_V, r_discharge_ohm and r_charge_ohm are required.
#include <algorithm>
#include <cmath>
#include <map>

#include "components/load.h"
#include "io/csv.h"
#include "io/error.h"

namespace hevsim::components {

namespace {

struct ModuleTables {
  std::vector<double> soc;
  std::map<std::string, std::vector<double>> rows;
};

ModuleTables read_module_csv(const std::filesystem::path& file, double temp_c) {
  const io::CsvText csv = io::read_csv_text(file);
  ModuleTables out;
  const auto& head = csv.rows[0];
  const int header_line = csv.lines[0];
  if (head.size() < 4 || head[0] != "quantity" || head[1] != "temp_C") {
    std::string found;
    for (const auto& c : head) found += (found.empty() ? "" : ",") + c;
    io::fail(file, header_line, "", "expected the header \"quantity,temp_C,soc=0,...,soc=1\", found \"" + found + "\"");
  }
  for (std::size_t j = 2; j < head.size(); ++j) {
    const std::string column = "column " + std::to_string(j + 1);
    if (head[j].rfind("soc=", 0) != 0) io::fail(file, header_line, column, "expected \"soc=<fraction>\", found \"" + head[j] + "\"");
    const double s = io::csv_number(file, header_line, column, std::string_view(head[j]).substr(4));
    if (s < 0 || s > 1 || (!out.soc.empty() && !(s > out.soc.back())))
      io::fail(file, header_line, column, "expected SOC values in [0, 1], strictly increasing, found " + head[j]);
    out.soc.push_back(s);
  }
  for (std::size_t i = 1; i < csv.rows.size(); ++i) {
    const auto& cells = csv.rows[i];
    const int n = csv.lines[i];
    if (cells.size() != head.size())
      io::fail(file, n, "", "expected " + std::to_string(head.size()) + " cells as in the header, found " +
                                std::to_string(cells.size()));
    const double t = io::csv_number(file, n, "column 2 (temp_C)", cells[1]);
    if (t != temp_c) continue;
    const std::string& q = cells[0];
    if (out.rows.contains(q)) io::fail(file, n, q, "appears twice for temp_C = " + std::to_string(temp_c));
    std::vector<double> values;
    for (std::size_t j = 2; j < cells.size(); ++j)
      values.push_back(io::csv_number(file, n, "column " + std::to_string(j + 1) + " (" + head[j] + ")", cells[j]));
    // Positive, and bounded: a module's voltage up to 1 kV, its resistance up to 100 ohm.
    const double bound = q.starts_with("r_") ? 100.0 : 1000.0;
    for (double v : values)
      if (!(v > 0 && v <= bound))
        io::fail(file, n, q, "expected values in (0, " + std::to_string(static_cast<int>(bound)) + "], found " + std::to_string(v));
    out.rows[q] = std::move(values);
  }
  for (const char* q : {"voc_V", "r_discharge_ohm", "r_charge_ohm"})
    if (!out.rows.contains(q))
      io::fail(file, header_line, q, "missing row (expected a row \"" + std::string(q) + "\" at temp_C = " + std::to_string(temp_c) + ")");
  return out;
}

}  // namespace

BatteryParams load_battery(const std::filesystem::path& file) {
  auto toml = io::TomlReader::open(file);
  return load_battery(toml);
}

BatteryParams load_battery(io::TomlReader& t) {
  BatteryParams p;
  p.name = t.string("name");
  const auto module_file = t.file_path("module_data");
  const double temp_c = t.number("data_temp_c", io::between(-40, 80));
  p.modules_in_series = static_cast<int>(t.integer("modules_in_series", 1, 10000));
  p.parallel_strings = static_cast<int>(t.integer("parallel_strings", 1, 1000));
  // Plausibility ranges: a module is a cell to a 1 kV pack; currents (1 ... 5000 A) and powers
  // (0.1 ... 2000 kW) of any road vehicle's battery.
  p.module_capacity_ah = t.number("module_capacity_ah", io::between(0.1, 2000));
  p.module_nominal_voltage_v = t.number("module_nominal_voltage_v", io::Range{0, 1000, true, false});
  p.coulombic_efficiency_charge = t.number("coulombic_efficiency_charge", io::Range{0.5, 1, false, false});
  p.module_min_voltage_v = t.number("module_min_voltage_v", io::between(0, 1000));
  p.module_max_voltage_v = t.number("module_max_voltage_v", io::Range{p.module_min_voltage_v, 1000, true, false});
  p.max_discharge_current_per_string_a = t.number("max_discharge_current_per_string_a", io::between(1, 5000));
  p.max_charge_current_per_string_a = t.number("max_charge_current_per_string_a", io::between(1, 5000));
  p.max_discharge_power_w = t.number("max_discharge_power_kw", io::between(0.1, 2000)) * 1e3;
  p.max_charge_power_w = t.number("max_charge_power_kw", io::between(0.1, 2000)) * 1e3;
  p.soc_min = t.number("soc_min", io::fraction);
  p.soc_max = t.number("soc_max", io::Range{p.soc_min, 1, true, false});
  t.finish();

  const ModuleTables m = read_module_csv(module_file, temp_c);
  auto table = [&](const char* q) {
    return numerics::Table1D(m.soc, m.rows.at(q), numerics::Extrapolation::clamp, module_file.filename().string() + ":" + q);
  };
  p.module_ocv_v = table("voc_V");
  p.module_r_discharge_ohm = table("r_discharge_ohm");
  p.module_r_charge_ohm = table("r_charge_ohm");
  return p;
}

}  // namespace hevsim::components
