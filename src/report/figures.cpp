#include "report/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "numerics/units.h"
#include "report/plot.h"
#include "transmission/figures.h"

namespace hevsim::report {

namespace plot {

Figure machine_envelope(const std::string& id, const std::string& title, const components::MachineParams& real,
                        const std::vector<PointSet>& runs) {
  components::Machine m(real);
  m.set_limits_lifted(false);
  const double wmax = real.max_speed_rad_s;
  std::vector<double> w, tmax, tmin, cmax, cmin;
  for (int k = -100; k <= 100; ++k) {
    const double s = wmax * k / 100.0;
    w.push_back(s * rpm_per_rad_s);
    tmax.push_back(m.max_torque_nm(s));
    tmin.push_back(m.min_torque_nm(s));
    cmax.push_back(m.max_continuous_torque_nm(s));
    cmin.push_back(m.min_continuous_torque_nm(s));
  }
  json data = json::array({line(w, tmax, "peak torque", {{"line", {{"color", "black"}}}}),
                           line(w, tmin, "peak torque (generating)", {{"line", {{"color", "black"}}}}),
                           line(w, cmax, "continuous", {{"line", {{"color", "gray"}, {"dash", "dash"}}}}),
                           line(w, cmin, "continuous (generating)", {{"line", {{"color", "gray"}, {"dash", "dash"}}}})});
  for (const auto& r : runs)
    data.push_back(points(r.speed_rpm, r.torque_nm, r.name,
                          r.color.empty() ? json::object() : json{{"marker", {{"size", 3}, {"opacity", 0.5}, {"color", r.color}}}}));
  return figure(id, title, data, "speed, rpm", "torque, N m");
}

Figure power_histogram(const std::string& id, const std::string& title, const std::vector<double>& p_kw,
                       const std::vector<double>& dt, const std::vector<double>& limits_kw) {
  double lo = 0, hi = 0;
  for (double p : p_kw) lo = std::min(lo, p), hi = std::max(hi, p);
  const double width = std::max(1.0, std::ceil((hi - lo) / 40.0));
  const double start = std::floor(lo / width) * width;
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil((hi - start) / width + 1e-9)));
  std::vector<double> centers(n), time(n, 0.0), energy(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) centers[k] = start + (static_cast<double>(k) + 0.5) * width;
  for (std::size_t i = 0; i < p_kw.size(); ++i) {
    const auto k = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor((p_kw[i] - start) / width))));
    time[k] += dt[i];
    energy[k] += std::abs(p_kw[i]) * dt[i];
  }
  // Side by side on their two axes (offset groups; "group" alone does not group across axes).
  json data = json::array({{{"type", "bar"}, {"name", "time, s"}, {"x", centers}, {"y", time}, {"offsetgroup", 1}},
                           {{"type", "bar"}, {"name", "energy |P| dt, kJ"}, {"x", centers}, {"y", energy}, {"yaxis", "y2"},
                            {"offsetgroup", 2}}});
  auto f = figure(id, title, data, "electric power, kW (> 0 drawn from the bus)", "time, s");
  f.layout["barmode"] = "group";
  f.layout["yaxis2"] = {{"title", {{"text", "energy, kJ"}}}, {"overlaying", "y"}, {"side", "right"}};
  if (!limits_kw.empty()) {
    json shapes = json::array();
    for (double x : limits_kw) shapes.push_back(vline(x, "red"));
    f.layout["shapes"] = shapes;
    f.title += " (dashed: the real limits)";
  }
  return f;
}

Table duty_table(const std::string& title, const std::vector<std::pair<std::string, scenarios::ComponentDuty>>& rows) {
  Table t{title,
          {"", "peak |torque| N m", "RMS torque N m", "peak motoring kW", "peak generating kW", "RMS power kW",
           "real limits", "time beyond the limits %", "energy beyond %", "time beyond continuous %"},
          {}};
  auto pct = [](double share) { return num(100.0 * share, 1); };
  for (const auto& [label, d] : rows) {
    if (d.machine) {
      t.rows.push_back({label, num(d.peak_torque_nm, 1), num(d.rms_torque_nm, 1), num(d.peak_motoring_kw, 1),
                        num(d.peak_generating_kw, 1), num(d.rms_power_kw, 1),
                        fmt::format("{:.0f} N m, {:.0f} kW peak / {:.0f} kW continuous", d.limit_torque_nm, d.limit_motoring_kw,
                                    d.limit_continuous_kw),
                        pct(d.time_above_share), pct(d.energy_above_share), pct(d.time_above_continuous_share)});
    } else {
      t.rows.push_back({label + ": power (discharge > 0)", "-", "-", num(d.peak_motoring_kw, 1), num(d.peak_generating_kw, 1),
                        num(d.rms_power_kw, 1),
                        fmt::format("{:.0f} kW discharge / {:.0f} kW charge, {:.0f} A", d.limit_motoring_kw, d.limit_generating_kw,
                                    d.limit_current_a),
                        pct(d.time_above_share), pct(d.energy_above_share), "-"});
      t.rows.push_back({label + ": current A (discharge > 0)", "-", "-", num(d.peak_discharge_current_a, 1),
                        num(d.peak_charge_current_a, 1), num(d.rms_current_a, 1) + " (RMS A)", "-", "-", "-", "-"});
    }
  }
  return t;
}

json engine_map_traces(const components::Engine& e) {
  const auto& p = e.params();
  constexpr int n = 60;
  std::vector<double> speed_rpm, torque;
  for (int i = 0; i <= n; ++i)
    speed_rpm.push_back((p.idle_speed_rad_s + (p.max_speed_rad_s - p.idle_speed_rad_s) * i / n) * rpm_per_rad_s);
  for (int j = 0; j <= n; ++j) torque.push_back(p.peak_torque_nm * (0.02 + 0.98 * j / n));
  // BSFC, g/kWh, inside the full-load line only.
  json z = json::array();
  double bmin = 1e9;
  for (double T : torque) {
    json row = json::array();
    for (double n_rpm : speed_rpm) {
      const double w = n_rpm / rpm_per_rad_s;
      if (T > e.max_torque_nm(w) * 1.001) {
        row.push_back(nullptr);
        continue;
      }
      const double b = e.fuel_rate_hot_g_s(w, T) * 3.6e6 / (w * T);
      bmin = std::min(bmin, b);
      row.push_back(b);
    }
    z.push_back(row);
  }
  std::vector<double> fl;
  for (double n_rpm : speed_rpm) fl.push_back(e.max_torque_nm(n_rpm / rpm_per_rad_s));
  return json::array(
      {{{"type", "contour"}, {"name", "BSFC, g/kWh"}, {"x", speed_rpm}, {"y", torque}, {"z", z}, {"colorscale", "Viridis"},
        {"reversescale", true}, {"contours", {{"start", std::floor(bmin / 5) * 5}, {"end", std::floor(bmin / 5) * 5 + 250}, {"size", 10},
                                              {"showlabels", true}, {"coloring", "lines"}}},
        {"colorbar", {{"title", {{"text", "g/kWh"}}}}}},
       line(speed_rpm, fl, "full load", {{"line", {{"color", "black"}, {"width", 3}}}})});
}

std::pair<std::vector<double>, std::vector<double>> engine_running_points(const sim::TimeSeries& ts) {
  std::vector<double> on_speed, on_torque;
  for (const auto& s : ts.rows<hybrid::Sample>())
    if (s.engine_state == 2 && s.engine_torque_nm > 0)
      on_speed.push_back(s.engine_operating_speed_rpm), on_torque.push_back(s.engine_torque_nm);
  return {std::move(on_speed), std::move(on_torque)};
}

}  // namespace plot

namespace {

using namespace plot;

// The thesis' figure of the same plot for the EC city and EC highway entries of the matrix.
std::string thesis_figure(const std::string& entry, const char* city, const char* highway) {
  if (entry == "ec-city") return fmt::format(" (thesis fig. {})", city);
  if (entry == "ec-highway") return fmt::format(" (thesis fig. {})", highway);
  return "";
}

Figure engine_map(const std::string& id, const components::Engine& e, const sim::TimeSeries& ts) {
  json data = engine_map_traces(e);
  const auto [on_speed, on_torque] = engine_running_points(ts);
  data.push_back(points(on_speed, on_torque, "operating points (hot map, running)",
                        {{"marker", {{"size", 4}, {"color", "red"}, {"opacity", 0.4}}}}));
  auto f = figure(id, "Engine operating points on the fuel map (BSFC contours, full-load line)", data, "engine speed, rpm",
                  "engine torque, N m");
  f.layout["legend"] = {{"orientation", "h"}, {"y", -0.2}};  // clear of the colour bar
  return f;
}

Figure variogram(const std::string& id, const hybrid::HybridVehicle& v, double r, const sim::TimeSeries& ts) {
  const auto& t = v.variogram.lines();
  json data = json::array();
  for (std::size_t i = 0; i < t.x().size(); ++i) {
    std::vector<double> kmh, rpm;
    for (std::size_t j = 0; j < t.y().size(); ++j) {
      kmh.push_back(t.y()[j] * r * units::m_s_to_kmh);
      rpm.push_back(t.value(i, j) * rpm_per_rad_s);
    }
    data.push_back(line(kmh, rpm, fmt::format("pedal {:.2f}", t.x()[i])));
  }
  std::vector<double> sp, en;
  for (const auto& s : ts.rows<hybrid::Sample>())
    if (s.engine_state == 2) sp.push_back(s.speed_kmh), en.push_back(s.engine_speed_rpm);
  data.push_back(points(sp, en, "run (engine running)", {{"marker", {{"size", 3}, {"color", "red"}, {"opacity", 0.3}}}}));
  return figure(id, "Variogram: engine speed set point per pedal against vehicle speed, with the run (thesis fig. 4.3)", data,
                "vehicle speed, km/h (wheel speed x dynamic radius)", "engine speed, rpm");
}

// The thesis' fig. 3.3: overall ratio Itot = w_wheels / w_engine against the variator ratio
// Ivar = w_TM / w_PG for each mode, from the transmission solver, with the run's points.
Figure speed_ratio(const std::string& id, const hybrid::HybridVehicle& v, double r, const sim::TimeSeries& ts) {
  json data = json::array();
  for (const auto& series : transmission::speed_ratio_diagram(v.transmission)) {
    std::vector<double> ivar, itot;
    for (const auto& pt : series.points) ivar.push_back(pt.ivar), itot.push_back(pt.itot);
    data.push_back(line(ivar, itot, series.mode));
  }
  std::vector<double> ivar, itot;
  for (const auto& s : ts.rows<hybrid::Sample>()) {
    if (s.engine_state != 2 || std::abs(s.generator_speed_rpm) < 1.0 || s.engine_speed_rpm < 1.0) continue;
    const double w_wheels = s.speed_kmh * units::kmh_to_m_s / r;
    ivar.push_back(s.traction_motor_speed_rpm / s.generator_speed_rpm);
    itot.push_back(w_wheels / (s.engine_speed_rpm / rpm_per_rad_s));
  }
  data.push_back(points(ivar, itot, "run (engine running)", {{"marker", {{"size", 3}, {"color", "red"}, {"opacity", 0.3}}}}));
  auto f = figure(id, "Speed ratios: Itot (wheels / engine) against the variator ratio (TM / PG), per mode (thesis fig. 3.3)",
                  data, "variator ratio w_TM / w_PG", "overall ratio Itot = w_wheels / w_engine");
  f.layout["xaxis"]["range"] = {-20, 20};
  f.layout["yaxis"]["range"] = {0, 1};
  return f;
}

void add_socogram(Section& sec, const std::string& p, const hybrid::HybridVehicle& v, const sim::TimeSeries& ts) {
  const char* names[3] = {"hybrid mode 1", "hybrid mode 2", "lock-up"};
  const auto& sg = v.calibration.socogram;
  for (std::size_t m = 0; m < 3; ++m) {
    const auto& t = sg.power_w[m];  // (pedal, soc)
    json data = json::array();
    for (std::size_t i = 0; i < t.x().size(); ++i) {
      std::vector<double> soc, kw;
      for (std::size_t j = 0; j < t.y().size(); ++j) soc.push_back(t.y()[j]), kw.push_back(t.value(i, j) * 1e-3);
      data.push_back(line(soc, kw, fmt::format("pedal {:.2f}", t.x()[i])));
    }
    std::vector<double> rs, rk;
    for (std::size_t j = 0; j < sg.regen_power_w.x().size(); ++j)
      rs.push_back(sg.regen_power_w.x()[j]), rk.push_back(sg.regen_power_w.y()[j] * 1e-3);
    data.push_back(line(rs, rk, "regenerative braking", {{"line", {{"dash", "dash"}, {"color", "gray"}}}}));
    std::vector<double> s_run, p_run;
    const int mode_value = 2 + static_cast<int>(m);  // operating modes 2, 3, 4
    for (const auto& s : ts.rows<hybrid::Sample>())
      if (s.operating_mode == mode_value) s_run.push_back(s.soc), p_run.push_back(s.battery_power_set_w * 1e-3);
    data.push_back(points(s_run, p_run, "run's set point in this mode", {{"marker", {{"size", 4}, {"color", "red"}}}}));
    sec.figures.push_back(figure(fmt::format("{}-socogram-{}", p, m + 1),
                                 fmt::format("SOCogram, {}: battery power set point ({})", names[m],
                                             m == 0 ? "thesis fig. 4.10" : "thesis fig. 4.10 shows hybrid mode 1's"),
                                 data, "SOC, -", "battery power set point, kW (> 0 discharge)"));
  }
}

void add_audit(Section& sec, const std::string& p, const sim::EnergyAudit& a) {
  sec.tables.push_back(audit_table("Energy audit: where the energy went (the flows of the Sankey below)", {{"", &a}}));

  // Sankey: sources -> powertrain -> sinks (the audit balances up to its residual).
  std::vector<std::string> labels;
  std::vector<int> src, dst;
  std::vector<double> val;
  auto node = [&](const std::string& n) {
    const auto it = std::find(labels.begin(), labels.end(), n);
    if (it != labels.end()) return static_cast<int>(it - labels.begin());
    labels.push_back(n);
    return static_cast<int>(labels.size() - 1);
  };
  for (const auto& f : energy_flows(a)) {
    if (f.j <= 0) continue;
    src.push_back(node(f.from));
    dst.push_back(node(f.to));
    val.push_back(f.j / 1000.0);
  }
  json sankey = {{"type", "sankey"},
                 {"valueformat", ".0f"},
                 {"valuesuffix", " kJ"},
                 {"node", {{"label", labels}, {"pad", 15}}},
                 {"link", {{"source", src}, {"target", dst}, {"value", val}}}};
  Figure f{p + "-energy-flow", "Energy flow, kJ (fuel and battery to where it went)", json::array({sankey}), json::object()};
  sec.figures.push_back(std::move(f));
}

}  // namespace

std::vector<EnergyFlow> energy_flows(const sim::EnergyAudit& a) {
  const std::string hub = "powertrain";
  auto gain = [](double change) { return std::max(0.0, change); };
  auto given_back = [](double change) { return std::max(0.0, -change); };
  return {{"fuel", "engine losses", "engine losses", a.engine_loss_j()},
          {"fuel", hub, "engine work (crankshaft)", a.engine_work_j},
          {"battery (stored energy drawn)", hub, "battery (stored energy drawn)", given_back(a.battery_stored_change_j)},
          {"kinetic energy given back", hub, "kinetic energy given back", given_back(a.kinetic_change_j)},
          {"potential energy given back", hub, "potential energy given back", given_back(a.potential_change_j)},
          {hub, "battery (stored)", "battery (stored)", gain(a.battery_stored_change_j)},
          {hub, "kinetic energy gained", "kinetic energy gained", gain(a.kinetic_change_j)},
          {hub, "potential energy gained", "potential energy gained", gain(a.potential_change_j)},
          // A conventional car books its alternator's losses as the generator's.
          {hub, "generator losses", "generator losses (conventional car: alternator)", a.generator_loss_j},
          {hub, "traction-motor losses", "traction-motor losses", a.traction_motor_loss_j},
          {hub, "battery resistive", "battery resistive", a.battery_resistive_loss_j},
          {hub, "battery coulombic", "battery coulombic", a.battery_coulombic_loss_j},
          {hub, "auxiliaries", "auxiliaries", a.auxiliary_j},
          {hub, "transmission drag", "transmission drag", a.transmission_drag_j},
          {hub, "friction brakes", "friction brakes", a.friction_brake_j},
          {hub, "aerodynamic drag", "aerodynamic drag", a.aerodynamic_j},
          {hub, "rolling resistance", "rolling resistance", a.rolling_j},
          {hub, "clutch engagement", "clutch engagement", a.engagement_loss_j}};
}

Table audit_table(const std::string& title, const std::vector<std::pair<std::string, const sim::EnergyAudit*>>& runs) {
  Table t{title, {"flow", "from -> to"}, {}};
  for (const auto& [label, a] : runs) {
    const std::string at = label.empty() ? "" : label + ": ";
    t.header.push_back(at + "kJ");
    t.header.push_back(at + "% of the fuel energy");
  }
  if (runs.empty()) return t;
  auto share = [](double j, const sim::EnergyAudit& a) { return a.fuel_j > 0 ? num(100.0 * j / a.fuel_j, 1) : std::string("-"); };
  const auto first = energy_flows(*runs.front().second);
  for (std::size_t k = 0; k < first.size(); ++k) {
    std::vector<std::string> row{first[k].name, first[k].from + " -> " + first[k].to};
    for (const auto& [label, a] : runs) {
      const double j = energy_flows(*a)[k].j;
      row.push_back(j == 0.0 ? "-" : num(j / 1000.0, 1));
      row.push_back(j == 0.0 ? "-" : share(j, *a));
    }
    t.rows.push_back(std::move(row));
  }
  auto total = [&](const std::string& name, const std::string& what, auto value) {
    std::vector<std::string> row{name, what};
    for (const auto& [label, a] : runs) {
      const double j = value(*a);
      row.push_back(num(j / 1000.0, 1));
      row.push_back(share(j, *a));
    }
    t.rows.push_back(std::move(row));
  };
  total("battery at its terminals (net, > 0 delivered)", "", [](const sim::EnergyAudit& a) { return a.battery_terminal_j; });
  total("sources", "fuel, battery drawn, motion given back", [](const sim::EnergyAudit& a) { return a.sources_j(); });
  total("sinks", "losses, stored, motion gained", [](const sim::EnergyAudit& a) { return a.sinks_j(); });
  std::vector<std::string> res{"residual (sources - sinks) / turnover", ""};
  for (const auto& [label, a] : runs) res.push_back(fmt::format("{:.2e}", a->residual_relative())), res.push_back("");
  t.rows.push_back(std::move(res));
  return t;
}

void add_time_series(Section& sec, const sim::TimeSeries& ts, const std::string& p, const SeriesPlots& o) {
  const auto t = col(ts, "time_s");
  auto add = [&](std::string id, std::string title, std::string ylabel, json data) {
    auto f = figure(p + "-" + id, std::move(title), std::move(data), "time, s", ylabel);
    f.layout["xaxis"]["matches"] = nullptr;
    sec.figures.push_back(std::move(f));
    return sec.figures.size() - 1;
  };
  json speed = json::array();
  if (o.trace)
    speed.push_back(series(t, col(ts, "target_speed_kmh"), o.trace_name, {{"line", {{"dash", "dot"}, {"color", "black"}}}}));
  speed.push_back(series(t, col(ts, "speed_kmh"), o.others.empty() ? "vehicle" : "vehicle (this run)"));
  for (const auto& [name, other] : o.others) speed.push_back(series(col(*other, "time_s"), col(*other, "speed_kmh"), name));
  const auto k = add("speed", o.speed_title, "speed, km/h", speed);
  if (!o.speed_lines_kmh.empty()) {
    json shapes = json::array();
    for (double v : o.speed_lines_kmh) shapes.push_back(hline(v));
    sec.figures[k].layout["shapes"] = shapes;
  }
  add("pedal", "Pedals: accelerator, brake, and the effective pedal the control unit uses", "pedal, -",
      {series(t, col(ts, "pedal"), "accelerator"), series(t, col(ts, "brake"), "brake"),
       series(t, col(ts, "effective_pedal"), "effective pedal", {{"line", {{"dash", "dot"}}}})});
  add("mode", "Operating mode (0 el 1, 1 el 2, 2 hybrid 1, 3 hybrid 2, 4 lock-up) and transmission mode", "mode",
      {steps(t, col(ts, "operating_mode"), "operating mode"),
       steps(t, col(ts, "transmission_mode"), "transmission mode", {{"dash", "dot"}}),
       steps(t, col(ts, "engine_state"), "engine state (0 off, 1 crank, 2 run, 3 stop)")});
  add("engine-speed", "Engine speed and set point", "speed, rpm",
      {series(t, col(ts, "engine_speed_rpm"), "engine speed"),
       series(t, col(ts, "engine_set_point_rpm"), "set point", {{"line", {{"dash", "dash"}}}}),
       series(t, col(ts, "engine_raw_set_point_rpm"), "variogram set point (pedal)", {{"line", {{"dash", "dot"}}}})});
  add("machine-torque", "Machine and engine torques", "torque, N m",
      {series(t, col(ts, "generator_torque_nm"), "generator"), series(t, col(ts, "traction_motor_torque_nm"), "traction motor"),
       series(t, col(ts, "engine_torque_nm"), "engine")});
  add("machine-power", "Machine electric powers (> 0 drawn from the bus)", "power, kW",
      {series(t, col(ts, "generator_electric_power_w", 1e-3), "generator"),
       series(t, col(ts, "traction_motor_electric_power_w", 1e-3), "traction motor")});
  add("battery-power", "Battery power (> 0 discharge) and the SOCogram set point", "power, kW",
      {series(t, col(ts, "battery_power_w", 1e-3), "battery"),
       series(t, col(ts, "battery_power_set_w", 1e-3), "set point", {{"line", {{"dash", "dot"}}}})});
  add("soc", "Battery state of charge", "SOC, -", {series(t, col(ts, "soc"), "SOC")});
}

void add_operating_maps(Section& sec, const sim::TimeSeries& ts, const VehicleView& v, const std::string& p, bool socogram) {
  if (v.engine) sec.figures.push_back(engine_map(p + "-engine-map", *v.engine, ts));
  if (!v.hybrid) return;
  sec.figures.push_back(variogram(p + "-variogram", *v.hybrid, v.wheel_radius_m, ts));
  sec.figures.push_back(speed_ratio(p + "-speed-ratio", *v.hybrid, v.wheel_radius_m, ts));
  if (socogram) add_socogram(sec, p, *v.hybrid, ts);
}

void add_duty(Section& sec, const sim::TimeSeries& ts, const scenarios::DutyLimits& limits, const std::string& p) {
  const auto d = scenarios::duty_of(ts, limits);
  sec.tables.push_back(duty_table("Duty for dimensioning (peak and RMS over the run; beyond: outside the real limits)",
                                  {{"generator", d[0]}, {"traction motor", d[1]}, {"battery", d[2]}}));
  const auto dt = sample_dt(ts);
  sec.figures.push_back(machine_envelope(p + "-generator-envelope", "Generator operating points over its torque-speed envelope",
                                         limits.generator,
                                         {{"operating points", col(ts, "generator_speed_rpm"), col(ts, "generator_torque_nm"), ""}}));
  sec.figures.push_back(machine_envelope(
      p + "-traction-motor-envelope", "Traction-motor operating points over its torque-speed envelope", limits.traction_motor,
      {{"operating points", col(ts, "traction_motor_speed_rpm"), col(ts, "traction_motor_torque_nm"), ""}}));
  const double gk = limits.generator.peak_power_w * 1e-3, tk = limits.traction_motor.peak_power_w * 1e-3;
  sec.figures.push_back(power_histogram(p + "-generator-histogram", "Generator: time and energy per electric power",
                                        col(ts, "generator_electric_power_w", 1e-3), dt, {-gk, gk}));
  sec.figures.push_back(power_histogram(p + "-traction-motor-histogram", "Traction motor: time and energy per electric power",
                                        col(ts, "traction_motor_electric_power_w", 1e-3), dt, {-tk, tk}));
  sec.figures.push_back(power_histogram(p + "-battery-histogram", "Battery: time and energy per terminal power (> 0 discharge)",
                                        col(ts, "battery_power_w", 1e-3), dt,
                                        {-limits.battery.max_charge_power_w * 1e-3, limits.battery.max_discharge_power_w * 1e-3}));
}

Table run_key_figures(const sim::RunSummary& s) {
  Table t{"Key figures", {"figure", "value"}, {}};
  auto add = [&](std::string k, std::string v) { t.rows.push_back({std::move(k), std::move(v)}); };
  add("vehicle / cycle", s.vehicle + " / " + s.cycle);
  add("distance, km", num(s.distance_m / 1000.0, 2));
  add("fuel, l/100 km (uncorrected)", num(s.fuel_l_per_100km, 3));
  add("CO2, g/km (uncorrected)", num(s.co2_g_per_km, 1));
  add("SOC start -> end", num(s.soc_start, 3) + " -> " + num(s.soc_end, 3));
  add("battery energy change, kJ", num(s.battery_energy_change_kj, 0));
  add("trace error max / rms, km/h", num(s.trace_error_max_kmh, 2) + " / " + num(s.trace_error_rms_kmh, 2));
  add("time outside +-2 km/h, s", num(s.missed_s, 1));
  add("engine starts", std::to_string(s.engine_starts));
  add("mode shifts", std::to_string(s.mode_shifts));
  for (const auto& [mode, time_s] : s.mode_time_s) add(fmt::format("time in {}, s", mode), num(time_s, 0));
  add("energy balance residual", fmt::format("{:.2e}", s.audit.residual_relative()));
  return t;
}

Table run_drivability(const sim::RunSummary& s) {
  const auto& d = s.drivability;
  Table t{"Drivability", {"figure", "value"}, {}};
  auto add = [&](std::string k, std::string v) { t.rows.push_back({std::move(k), std::move(v)}); };
  auto count = [](const std::optional<int>& n) { return n ? std::to_string(*n) : std::string("-"); };
  auto value = [](const std::optional<double>& x, int digits) { return x ? num(*x, digits) : std::string("-"); };
  add("engine starts / stops", std::to_string(d.engine_starts) + " / " + count(d.engine_stops));
  add("stalls (stop within the minimum run time)", count(d.stalls));
  add("traction reversals under pedal", std::to_string(d.traction_reversals));
  add("jerk rms / p99 / max, m/s3", num(d.jerk_rms_m_s3, 2) + " / " + num(d.jerk_p99_m_s3, 2) + " / " + num(d.jerk_max_m_s3, 1));
  add("lock-up engagements", count(d.lockup_engagements));
  add("engine speed error rms / max, rpm",
      value(d.engine_speed_error_rms_rpm, 0) + " / " + value(d.engine_speed_error_max_rpm, 0));
  add(fmt::format("time outside the battery power set point +-{:.0f} kW, s", sim::battery_band_w / 1000.0),
      value(d.battery_outside_band_s, 1));
  return t;
}

void add_run(Report& r, const sim::RunSummary& s, const sim::TimeSeries& ts, const VehicleView& v, const std::string& p) {
  Section sec{fmt::format("{} on {}", s.vehicle, s.cycle), "", {run_key_figures(s), run_drivability(s)}, {}};
  add_time_series(sec, ts, p);
  add_operating_maps(sec, ts, v, p, true);
  if (v.hybrid) add_duty(sec, ts, v.limits ? *v.limits : scenarios::DutyLimits::of(v.hybrid->spec()), p);
  add_audit(sec, p, s.audit);
  r.sections.push_back(std::move(sec));
}

Table fuel_table(const std::vector<scenarios::CycleFuelResult>& entries, const std::vector<scenarios::CombinedFuelResult>& combined) {
  Table t{"Fuel test matrix (l/100 km, corrected to zero battery balance)",
          {"name", "cycle", "T0 C", "regression", "R^2", "R101", "multicycle settled", "multicycle first", "balanced", "CO2 g/km"},
          {}};
  for (const auto& e : entries) {
    std::vector<std::string> row{e.name, e.cycle, num(e.engine_temp_c, 0)};
    if (e.regression) {
      row.insert(row.end(), {num(e.regression->corrected_l_per_100km, 3), num(e.regression->vs_delta_soc.r2, 3),
                             e.regression->r101.valid ? "valid" : "NOT"});
    } else row.insert(row.end(), {"-", "-", "-"});
    row.push_back(e.multicycle ? num(e.multicycle->settled_l_per_100km, 3) : "-");
    row.push_back(e.multicycle ? num(e.multicycle->first_l_per_100km, 3) : "-");
    row.push_back(e.balanced && e.balanced->found ? num(e.balanced->point.fuel_l_per_100km, 3) : "-");
    row.push_back(e.regression ? num(e.regression->corrected_co2_g_per_km, 1) : "-");
    t.rows.push_back(std::move(row));
  }
  for (const auto& c : combined) {
    const std::string co2 =
        c.regression_l_per_100km ? num(scenarios::co2_g_per_km(*c.regression_l_per_100km, c.co2_kg_per_l), 1) : std::string("-");
    t.rows.push_back({c.name, "derived", "-", opt(c.regression_l_per_100km, 3), "-", c.r101_valid ? "valid" : "NOT",
                      opt(c.multicycle_settled_l_per_100km, 3), opt(c.multicycle_first_l_per_100km, 3), opt(c.balanced_l_per_100km, 3),
                      co2});
  }
  return t;
}

void add_fuel(Report& r, const std::vector<scenarios::CycleFuelResult>& entries,
              const std::vector<scenarios::CombinedFuelResult>& combined) {
  Section sec{"Fuel consumption", "Regression: l/100 km against delta SOC (end - start, > 0 charging) over the start SOCs, read at 0.",
              {fuel_table(entries, combined)}, {}};
  for (const auto& e : entries) {
    if (!e.regression) continue;
    const auto& g = *e.regression;
    std::vector<double> x, y;
    for (const auto& p : g.points) x.push_back(p.delta_soc), y.push_back(p.fuel_l_per_100km);
    double lo = 0.0, hi = 0.0;  // the fit drawn from delta SOC 0 to the runs
    for (double v : x) lo = std::min(lo, v), hi = std::max(hi, v);
    json data = json::array({{{"type", "scatter"}, {"mode", "markers"}, {"name", "runs"}, {"x", x}, {"y", y}, {"marker", {{"size", 8}}}},
                             line({lo, hi}, {g.vs_delta_soc.at(lo), g.vs_delta_soc.at(hi)},
                                  fmt::format("fit, R^2 {:.3f}", g.vs_delta_soc.r2)),
                             {{"type", "scatter"}, {"mode", "markers"}, {"name", fmt::format("corrected {:.3f}", g.corrected_l_per_100km)},
                              {"x", json::array({0.0})}, {"y", json::array({g.corrected_l_per_100km})},
                              {"marker", {{"size", 12}, {"symbol", "star"}}}}});
    sec.figures.push_back(figure("fuel-regression-" + e.name, fmt::format("{}: fuel against delta SOC (R101 {}){}", e.name,
                                                                           g.r101.valid ? "valid" : "NOT valid",
                                                                           thesis_figure(e.name, "5.9", "5.11")),
                                 data, "delta SOC (end - start), -", "fuel, l/100 km"));
  }
  // The multicycle runs: SOC at every cycle boundary (the thesis marks each new cycle).
  for (const auto& e : entries) {
    if (!e.multicycle || e.multicycle->repetitions.empty()) continue;
    const auto& m = *e.multicycle;
    std::vector<double> k{0.0}, soc{m.repetitions.front().soc_start}, fuel;
    std::vector<double> kr;
    for (std::size_t i = 0; i < m.repetitions.size(); ++i) {
      k.push_back(static_cast<double>(i + 1));
      soc.push_back(m.repetitions[i].soc_end);
      kr.push_back(static_cast<double>(i) + 0.5);
      fuel.push_back(m.repetitions[i].fuel_l_per_100km);
    }
    auto f = figure("fuel-multicycle-" + e.name,
                    fmt::format("{}: SOC at each cycle boundary of the multicycle run ({}){}", e.name,
                                m.settled ? fmt::format("settled from repetition {}", m.settled_from + 1) : "not settled",
                                thesis_figure(e.name, "5.10", "5.12")),
                    json::array({{{"type", "scatter"}, {"mode", "lines+markers"}, {"name", "SOC"}, {"x", k}, {"y", soc},
                                  {"marker", {{"size", 8}, {"color", "red"}}}},
                                 {{"type", "bar"}, {"name", "fuel per repetition, l/100 km"}, {"x", kr}, {"y", fuel},
                                  {"yaxis", "y2"}, {"opacity", 0.3}, {"width", 0.8}}}),
                    "repetitions of the cycle", "SOC, -");
    f.layout["yaxis2"] = {{"title", {{"text", "fuel, l/100 km"}}}, {"overlaying", "y"}, {"side", "right"}, {"rangemode", "tozero"}};
    f.layout["legend"] = {{"orientation", "h"}, {"y", -0.25}};  // clear of the right axis
    sec.figures.push_back(std::move(f));
  }
  r.sections.push_back(std::move(sec));
}

Table performance_table(const std::vector<scenarios::SummaryRow>& rows) {
  Table t{"Performance summary", {"mass", "kg", "SOC start", "0-100 km/h s", "80-120 km/h s", "top speed km/h", "grade at 90 km/h %", "take-off grade %"}, {}};
  for (const auto& r : rows)
    t.rows.push_back({r.mass_selector, num(r.mass_kg, 0), num(r.soc_start, 2), opt(r.accel_0_100_s, 1), opt(r.accel_80_120_s, 1),
                      opt(r.top_speed_kmh, 1), opt(r.grade_at_90_percent, 1), opt(r.takeoff_grade_percent, 1)});
  return t;
}

void add_performance(Report& r, const std::vector<scenarios::SummaryRow>& rows, const scenarios::TractionResult* traction) {
  Section sec{"Performance", "", {}, {}};
  if (!rows.empty()) sec.tables.push_back(performance_table(rows));
  if (traction) {
    auto road = [&](json& data) {
      for (const auto& rl : traction->road_load) {
        std::vector<double> x, y;
        for (const auto& [s, f] : rl.points) x.push_back(s), y.push_back(f);
        data.push_back(line(x, y, fmt::format("road load {:.0f} %", rl.grade_percent), {{"line", {{"dash", "dot"}, {"color", "gray"}}}}));
      }
    };
    auto curves = [&](const std::vector<scenarios::TractionCurve>& cs, bool by_soc) {
      json data = json::array();
      for (const auto& c : cs) {
        std::vector<double> x, y;
        for (const auto& p : c.points) x.push_back(p.speed_kmh), y.push_back(p.traction_force_n);
        data.push_back(line(x, y, by_soc ? fmt::format("SOC {:.2f}", c.soc_start) : fmt::format("pedal {:.2f}", c.pedal)));
      }
      road(data);
      return data;
    };
    sec.figures.push_back(figure("traction-pedal",
                                 fmt::format("Traction force per pedal, {:.0f} kg, SOC {:.2f}, with road load (thesis fig. 5.1: "
                                             "1700 kg, SOC 0.75)",
                                             traction->mass_kg, traction->soc_start),
                                 curves(traction->pedal_curves, false), "speed, km/h", "traction force, N"));
    if (!traction->soc_curves.empty())
      sec.figures.push_back(figure("traction-soc",
                                   fmt::format("Traction force at full pedal per start SOC, {:.0f} kg, with road load (thesis "
                                               "figs. 5.2 at 1700 kg and 5.3 at the gross mass)",
                                               traction->mass_kg),
                                   curves(traction->soc_curves, true),
                                   "speed, km/h", "traction force, N"));
  }
  r.sections.push_back(std::move(sec));
}

std::string table_csv(const Table& t) {
  auto cell = [](const std::string& s) {
    return s.find_first_of(",\"\n") == std::string::npos ? s : "\"" + s + "\"";  // names with commas stay one cell
  };
  std::string out;
  for (std::size_t j = 0; j < t.header.size(); ++j) out += (j ? "," : "") + cell(t.header[j]);
  out += "\n";
  for (const auto& r : t.rows) {
    for (std::size_t j = 0; j < r.size(); ++j) out += (j ? "," : "") + cell(r[j]);
    out += "\n";
  }
  return out;
}

}  // namespace hevsim::report
