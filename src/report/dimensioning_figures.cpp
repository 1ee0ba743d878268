// The dimensioning section: what the runs demand of the machines and the battery with their
// limits lifted (scenarios/dimensioning.h), over the real envelopes and limits.
#include <fmt/format.h>

#include "report/figures.h"
#include "report/plot.h"

namespace hevsim::report {
namespace {

using namespace plot;

std::string component_name(const std::string& c) { return c == "traction_motor" ? "traction motor" : c; }

}  // namespace

Table dimensioning_table(const scenarios::DimensioningResult& d) {
  Table t{"Dimensioning: the demand with the limits lifted, against the real limits",
          {"run", "component", "peak |torque| N m", "RMS torque N m", "peak motoring / discharge kW", "peak generating / charge kW",
           "RMS power kW", "peak current A", "real limits", "time beyond %", "energy beyond %", "time at the lifted limits s"},
          {}};
  for (const auto& run : d.runs)
    for (const auto& x : run.lifted_duty) {
      const std::string lim =
          x.machine ? fmt::format("{:.0f} N m, {:.0f} kW", x.limit_torque_nm, x.limit_motoring_kw)
                    : fmt::format("{:.0f} / {:.0f} kW, {:.0f} A", x.limit_motoring_kw, x.limit_generating_kw, x.limit_current_a);
      t.rows.push_back({run.title, component_name(x.component), x.machine ? num(x.peak_torque_nm, 0) : "-",
                        x.machine ? num(x.rms_torque_nm, 0) : "-", num(x.peak_motoring_kw, 1), num(x.peak_generating_kw, 1),
                        num(x.rms_power_kw, 1), x.machine ? "-" : num(x.peak_discharge_current_a, 0), lim,
                        num(100.0 * x.time_above_share, 1), num(100.0 * x.energy_above_share, 1),
                        x.machine ? num(x.time_at_run_limit_s, 1) : "-"});
    }
  return t;
}

void add_dimensioning(Report& r, const scenarios::DimensioningResult& d, const scenarios::DutyLimits& limits) {
  std::string lifted;
  for (const auto& o : d.overrides) lifted += (lifted.empty() ? "" : ", ") + o;
  r.sections.push_back(Section{
      "Duty for dimensioning: the runs with the limits lifted",
      fmt::format("The runs again with the machines' and the battery's limits lifted ({}: {}), so that the machines and the "
                  "battery deliver what the control asks for: what the drive demands, measured against the real limits. "
                  "Beyond: outside the real peak torque-speed envelope (machines) or the real power, current or voltage "
                  "limits (battery), as shares of the run's time and of its energy |P| dt. Time at the lifted limits: "
                  "where a machine still sat at its lifted envelope, its demand there is bounded by the factor, not "
                  "by the drive (typically an engine start, where the speed control takes what it gets).",
                  d.file.filename().string(), lifted),
      {dimensioning_table(d)},
      {}});
  for (const auto& run : d.runs) {
    Table outcome{"Outcome", {"figure", "real limits", "limits lifted"}, {}};
    for (const auto& o : run.outcome) outcome.rows.push_back({o.figure, num(o.real, 3), num(o.lifted, 3)});
    std::vector<std::pair<std::string, scenarios::ComponentDuty>> rows;
    for (std::size_t k = 0; k < run.real_duty.size(); ++k) {
      const auto name = component_name(run.real_duty[k].component);
      rows.emplace_back(name + ", real limits", run.real_duty[k]);
      rows.emplace_back(name + ", lifted", run.lifted_duty[k]);
    }
    Section sec{"Dimensioning: " + run.title, "", {outcome, duty_table("Duty with the real limits and lifted", rows)}, {}};
    const std::string p = "dim-" + run.id;
    const auto& a = run.real;
    const auto& b = run.lifted;

    json speed = json::array();
    if (run.trace)
      speed.push_back(series(col(a, "time_s"), col(a, "target_speed_kmh"), "cycle", {{"line", {{"dash", "dot"}, {"color", "black"}}}}));
    speed.push_back(series(col(a, "time_s"), col(a, "speed_kmh"), "real limits"));
    speed.push_back(series(col(b, "time_s"), col(b, "speed_kmh"), "limits lifted"));
    const char* thesis = run.id == "accel-0-100" ? " (thesis fig. 5.4)" : run.id == "accel-80-120" ? " (thesis fig. 5.6)" : "";
    sec.figures.push_back(figure(p + "-speed", std::string("Vehicle speed, real limits and lifted") + thesis, speed, "time, s",
                                 "speed, km/h"));

    auto envelope = [&](const char* id, const char* title, const components::MachineParams& m, std::string_view w, std::string_view t) {
      sec.figures.push_back(machine_envelope(p + id, title, m,
                                             {{"real limits", col(a, w), col(a, t), "royalblue"},
                                              {"limits lifted", col(b, w), col(b, t), "red"}}));
    };
    envelope("-generator-envelope", "Generator: demand with the limits lifted over its real envelope", limits.generator,
             "generator_speed_rpm", "generator_torque_nm");
    envelope("-traction-motor-envelope", "Traction motor: demand with the limits lifted over its real envelope",
             limits.traction_motor, "traction_motor_speed_rpm", "traction_motor_torque_nm");

    const double dis = limits.battery.max_discharge_power_w * 1e-3, chg = limits.battery.max_charge_power_w * 1e-3;
    auto bp = figure(p + "-battery-power", "Battery power, real limits and lifted (dashed: the real power limits)",
                     json::array({series(col(a, "time_s"), col(a, "battery_power_w", 1e-3), "real limits"),
                                  series(col(b, "time_s"), col(b, "battery_power_w", 1e-3), "limits lifted")}),
                     "time, s", "power, kW (> 0 discharge)");
    bp.layout["shapes"] = json::array({hline(dis, "red"), hline(-chg, "red")});
    sec.figures.push_back(std::move(bp));

    const auto dt = sample_dt(b);
    const double gk = limits.generator.peak_power_w * 1e-3, tk = limits.traction_motor.peak_power_w * 1e-3;
    sec.figures.push_back(power_histogram(p + "-generator-histogram", "Generator, limits lifted: time and energy per electric power",
                                          col(b, "generator_electric_power_w", 1e-3), dt, {-gk, gk}));
    sec.figures.push_back(power_histogram(p + "-traction-motor-histogram",
                                          "Traction motor, limits lifted: time and energy per electric power",
                                          col(b, "traction_motor_electric_power_w", 1e-3), dt, {-tk, tk}));
    sec.figures.push_back(power_histogram(p + "-battery-histogram", "Battery, limits lifted: time and energy per terminal power",
                                          col(b, "battery_power_w", 1e-3), dt, {-chg, dis}));
    r.sections.push_back(std::move(sec));
  }
}

}  // namespace hevsim::report
