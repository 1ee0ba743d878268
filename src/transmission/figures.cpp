#include "transmission/figures.h"

#include <cctype>

#include "numerics/units.h"

namespace hevsim::transmission {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double figure(const std::vector<Figure>& figures, const std::string& key) {
  for (const auto& f : figures)
    if (f.key == key) return f.value;
  return nan;
}

std::vector<Figure> derived_figures(const Transmission& t, const FigureInputs& in) {
  std::vector<Figure> out;
  auto add = [&](const std::string& key, double v, const std::string& unit, const std::string& what) {
    if (std::isfinite(v)) out.push_back({key, v, unit, what});
  };
  const auto m1 = t.find_mode_role(ModeRole::input_split), m2 = t.find_mode_role(ModeRole::compound_split),
             m3 = t.find_mode_role(ModeRole::lockup);
  const auto ice = t.engine() != npos ? t.engine() : t.find_role(Role::engine);
  const auto out_w = t.find_role(Role::wheels);
  const auto pg = t.find_role(Role::generator);
  const auto tm = t.find_role(Role::traction_motor);
  const auto mem2 = t.member_with_symbol("2");
  const auto mem3 = t.member_with_symbol("3");
  if (ice == npos || out_w == npos) return out;

  double shift12 = nan, lockup = nan;
  if (m1 != npos && mem3 != npos) add("g", t.member_ratio(m1, out_w, mem3), "", "w_out / w3 (final drive from member 3)");
  if (m1 != npos && pg != npos) {
    shift12 = t.itot_at_rest(m1, pg);
    add("itot_shift_1_2", shift12, "", "Itot in mode 1 with the PG at rest (the 1->2 shift point)");
  }
  if (m1 != npos && m2 != npos)
    add("itot_sync_1_2", t.synchronous_itot(m1, m2), "", "Itot where the clutches engaged by 1->2 are exactly synchronous");
  if (m3 != npos) {
    lockup = t.member_ratio(m3, out_w, ice);
    add("itot_lockup", lockup, "", "Itot in mode 3 (fixed ratio)");
  }
  if (m2 != npos && m3 != npos)
    add("itot_sync_2_3", t.synchronous_itot(m2, m3), "", "Itot where the clutches engaged by 2->3 are synchronous");
  if (m1 != npos && tm != npos) add("tm_to_wheel_ratio_mode_1", t.member_ratio(m1, tm, out_w), "", "w_TM / w_out in mode 1");
  if (m1 != npos && m2 != npos && pg != npos) {
    // Slip of the clutch(es) engaged by 1->2, in mode 1 at PG standstill.
    try {
      TransmissionState s = t.make_state(m1, false, t.speeds_given(m1, false, {{pg, 0.0}, {ice, 100.0}}));
      const auto r = t.synchronous_slip(s, m2);
      for (const auto& c : r.slips()) {
        std::string name = t.clutches()[c.clutch].name;
        for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        add(name + "_slip_at_pg_standstill", c.relative, "1 (relative)",
            "(w_a - w_b) / max(|w_a|, |w_b|) of " + t.clutches()[c.clutch].name + " in mode 1 at w_PG = 0");
      }
    } catch (const std::invalid_argument&) {
    }
  }
  if (m2 != npos && tm != npos && mem2 != npos) add("tm_over_member2_mode_2", t.member_ratio(m2, tm, mem2), "", "w_TM / w2 in mode 2");
  if (m1 != npos && pg != npos) {
    try {
      const auto w = t.speeds_given(m1, false, {{out_w, 0.0}, {ice, 1.0}});
      add("pg_over_ice_at_standstill", w[static_cast<Eigen::Index>(pg)], "", "w_PG / w_ICE at vehicle standstill (mode 1)");
    } catch (const std::invalid_argument&) {
    }
  }
  if (m3 != npos && pg != npos) add("pg_over_ice_mode_3", t.member_ratio(m3, pg, ice), "", "w_PG / w_ICE in mode 3");
  if (std::isfinite(in.wheel_radius_m)) {
    add("vehicle_speed_at_shift_1_2_kmh",
        units::rpm(in.shift_engine_speed_rpm) * shift12 * in.wheel_radius_m * units::m_s_to_kmh, "km/h",
        "vehicle speed at the 1->2 shift with the engine at shift_engine_speed_rpm");
    add("engine_speed_mode_3_rpm", units::kmh(in.lockup_vehicle_speed_kmh) / in.wheel_radius_m / lockup * units::rad_s_to_rpm,
        "rpm", "engine speed in mode 3 at lockup_vehicle_speed_kmh");
  }
  return out;
}

std::vector<DiagramSeries> speed_ratio_diagram(const Transmission& t, int samples, double itot_max, double ivar_limit) {
  std::vector<DiagramSeries> out;
  const auto ice = t.engine() != npos ? t.engine() : t.role_index(Role::engine);
  const auto wheels = t.role_index(Role::wheels);
  const auto pg = static_cast<Eigen::Index>(t.role_index(Role::generator));
  const auto tm = static_cast<Eigen::Index>(t.role_index(Role::traction_motor));
  for (std::size_t m = 0; m < t.mode_count(); ++m) {
    DiagramSeries s;
    s.mode = t.description().modes[m].name;
    s.asymptote_itot = t.itot_at_rest(m, static_cast<std::size_t>(pg));
    try {
      if (t.has_one_way_clutch() && t.degrees_of_freedom(m, true) > 0) {
        const auto w = t.speeds_given(m, true, {{wheels, 1.0}});
        if (w[pg] != 0.0) s.electric_ivar = w[tm] / w[pg];
      }
    } catch (const std::invalid_argument&) {
    }
    if (t.degrees_of_freedom(m) == 1) {
      const auto w = t.speeds_given(m, false, {{ice, 1.0}});
      if (w[pg] != 0.0) s.points.push_back({w[tm] / w[pg], t.itot(w)});
    } else {
      for (int i = 0; i <= samples; ++i) {
        const double itot = itot_max * static_cast<double>(i) / static_cast<double>(samples);
        try {
          const auto w = t.speeds_given(m, false, {{wheels, itot}, {ice, 1.0}});
          if (w[pg] == 0.0) continue;
          const double ivar = w[tm] / w[pg];
          if (std::abs(ivar) <= ivar_limit) s.points.push_back({ivar, itot});
        } catch (const std::invalid_argument&) {
          break;
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

nlohmann::json transmission_json(const Transmission& t, const FigureInputs& in, bool diagram) {
  using nlohmann::json;
  const auto& d = t.description();
  json j;
  j["name"] = d.name;
  if (std::isfinite(in.wheel_radius_m)) j["wheel_radius_m"] = in.wheel_radius_m;
  j["shift_engine_speed_rpm"] = in.shift_engine_speed_rpm;
  j["lockup_vehicle_speed_kmh"] = in.lockup_vehicle_speed_kmh;
  for (const auto& f : derived_figures(t, in)) j[f.key] = f.value;

  // Modes with a fixed engine/wheels ratio (gears, lock-up).
  json fixed_ratios = json::array();
  if (t.find_role(Role::engine) != npos && t.wheels() != npos)
    for (std::size_t m = 0; m < t.mode_count(); ++m) {
      const double itot = t.member_ratio(m, t.wheels(), t.role_index(Role::engine));
      if (!std::isfinite(itot) || itot == 0.0) continue;
      json f = {{"mode", d.modes[m].name}, {"engine_over_wheels", 1.0 / itot}};
      if (std::isfinite(in.wheel_radius_m)) f["kmh_per_1000_rpm"] = units::rpm(1000.0) * itot * in.wheel_radius_m * units::m_s_to_kmh;
      fixed_ratios.push_back(f);
    }
  if (!fixed_ratios.empty()) j["fixed_ratio_modes"] = fixed_ratios;

  json members = json::array();
  for (const auto& m : d.members)
    members.push_back({{"name", m.name}, {"symbol", m.symbol}, {"inertia_kgm2", m.inertia_kgm2}, {"role", role_name(m.role)}});
  j["members"] = members;
  j["modes"] = json::array();
  for (std::size_t m = 0; m < t.mode_count(); ++m) {
    json engaged = json::array();
    for (auto c : t.engaged_clutches(m)) engaged.push_back(t.clutches()[c].name);
    json held = nullptr;
    if (t.has_one_way_clutch()) {
      json free_held = json::array();
      for (auto i : t.free_coordinates(m, true)) free_held.push_back(d.members[i].name);
      held = {{"degrees_of_freedom", t.degrees_of_freedom(m, true)}, {"free", free_held}};
    }
    j["modes"].push_back({{"name", d.modes[m].name},
                          {"description", d.modes[m].description},
                          {"engaged", engaged},
                          {"free", d.modes[m].free},
                          {"degrees_of_freedom", t.degrees_of_freedom(m)},
                          {"engine_held", held}});
  }
  if (diagram) {
    auto finite_or_null = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json series = json::array();
    for (const auto& s : speed_ratio_diagram(t)) {
      json pts = json::array();
      for (const auto& p : s.points) pts.push_back({{"ivar", p.ivar}, {"itot", p.itot}});
      series.push_back({{"mode", s.mode},
                        {"points", pts},
                        {"electric_ivar", finite_or_null(s.electric_ivar)},
                        {"asymptote_itot", finite_or_null(s.asymptote_itot)}});
    }
    j["diagram"] = {{"x", "ivar = w_traction_motor / w_generator"}, {"y", "itot = w_wheels / w_engine"}, {"series", series}};
  }
  return j;
}

}  // namespace hevsim::transmission
