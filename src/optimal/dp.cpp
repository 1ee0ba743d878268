#include "optimal/dp.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <thread>

#include "components/body.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::optimal {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
using Index = Eigen::Index;
using transmission::DofMatrix;
using transmission::DofVector;
using transmission::KinematicMap;
using transmission::MemberVector;

// A landing this far below the boundary line counts as on it (the bisection's and the
// forward pass's rounding; SOC units).
constexpr double boundary_tolerance = 1e-9;
// The most grid values (stages x SOC nodes) a solve keeps (8 bytes each: 1.6 GB).
constexpr double max_grid_values = 2e8;
// The most engine-speed bins of the DP's state (GridSettings::engine_speed_bins).
constexpr int max_speed_bins = 31;
constexpr int max_layers = 2 * (max_speed_bins + 1);

double d(std::size_t v) { return static_cast<double>(v); }

}  // namespace

// ------------------------------------------------------------------------------- the grid

nlohmann::json GridSettings::to_json() const {
  return {{"soc_min", soc_min},
          {"soc_max", soc_max},
          {"soc_step", soc_step},
          {"engine_speed_points", engine_speed_points},
          {"engine_torque_points", engine_torque_points},
          {"split_points", split_points},
          {"brake_fraction_points", brake_fraction_points},
          {"engine_start_g", engine_start_g},
          {"engine_speed_bins", engine_speed_bins},
          {"inertia_efficiency", inertia_efficiency},
          {"file", file.string()}};
}

namespace {
GridSettings read_grid(io::TomlReader r) {
  GridSettings g;
  auto soc = r.table("soc");
  g.soc_min = soc.number("min", io::fraction);
  g.soc_max = soc.number("max", io::fraction);
  if (!(g.soc_max > g.soc_min)) soc.fail("max", fmt::format("expected a SOC above soc.min = {}, found {}", g.soc_min, g.soc_max));
  g.soc_step = soc.number("step", io::between(1e-4, 0.1));
  if (g.soc_step > g.soc_max - g.soc_min)
    soc.fail("step", fmt::format("expected a step within the range soc.max - soc.min = {}, found {}", g.soc_max - g.soc_min, g.soc_step));
  soc.finish();
  auto engine = r.table("engine");
  g.engine_speed_points = static_cast<int>(engine.integer("speed_points", 2, 2000));
  g.engine_torque_points = static_cast<int>(engine.integer("torque_points", 2, 2000));
  engine.finish();
  auto machines = r.table("machines");
  g.split_points = static_cast<int>(machines.integer("split_points", 3, 2000));
  machines.finish();
  auto brake = r.table("brake");
  g.brake_fraction_points = static_cast<int>(brake.integer("fraction_points", 1, 100));
  brake.finish();
  auto cost = r.table("cost");
  g.engine_start_g = cost.number("engine_start_g", io::between(0.0, 100.0));
  g.engine_speed_bins = static_cast<int>(cost.integer("engine_speed_bins", 0, max_speed_bins));
  g.inertia_efficiency = cost.number("inertia_efficiency", io::between(0.5, 1.0));
  cost.finish();
  r.finish();
  g.file = r.file();
  return g;
}
}  // namespace

GridSettings load_grid(const std::filesystem::path& file) { return read_grid(io::TomlReader::open(file)); }
GridSettings parse_grid(const std::string& text, const std::filesystem::path& file) {
  return read_grid(io::TomlReader::parse(text, file));
}
std::filesystem::path default_grid_file() { return io::data_dir() / "optimal" / "default.toml"; }

// ------------------------------------------------------------------------------- stages

std::vector<Stage> stages_of(const cycle::DriveCycle& c) {
  std::vector<Stage> out;
  const std::size_t n = c.time_s.size();
  if (n < 2) return out;
  out.reserve(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    Stage s;
    s.time_s = c.time_s[k];
    s.dt_s = c.time_s[k + 1] - c.time_s[k];
    const double v0 = c.speed_m_s[k], v1 = c.speed_m_s[k + 1];
    s.speed_m_s = 0.5 * (v0 + v1);
    s.accel_m_s2 = (v1 - v0) / s.dt_s;
    s.grade = c.grade.empty() ? 0.0 : 0.5 * (c.grade[k] + c.grade[k + 1]);
    s.at_rest = v0 == 0.0 && v1 == 0.0;
    out.push_back(s);
  }
  return out;
}

// ------------------------------------------------------------------------------- controls

struct ControlSet::Variant {
  control::OperatingMode op = control::OperatingMode::electric_1;
  std::size_t mode = 0;
  bool held = false;
  KinematicMap T;
  DofMatrix M;
  Index cw = -1, ce = -1;  // columns of the wheels' and the engine's coordinates (-1: none)
  // Electric modes: the free variant, for the one-way clutch's reaction.
  KinematicMap Tf;
  DofMatrix Mf;
  Index fcw = -1, fce = -1;
};

ControlSet::~ControlSet() = default;

namespace {
Index column_of(std::span<const std::size_t> free, std::size_t member) {
  for (std::size_t j = 0; j < free.size(); ++j)
    if (free[j] == member) return static_cast<Index>(j);
  return -1;
}
}  // namespace

void ControlSet::add_variant(control::OperatingMode op, std::size_t mode, bool held) {
  const auto& t = v_.transmission;
  Variant var;
  var.op = op;
  var.mode = mode;
  var.held = held;
  var.T = t.kinematic_map(mode, held);
  var.M = t.reflected_inertia(mode, held);
  const auto free = t.free_coordinates(mode, held);
  var.cw = column_of(free, v_.m_wheels);
  var.ce = column_of(free, v_.m_engine);
  const std::string where = fmt::format("optimal: transmission mode {} ({})", t.description().modes[mode].name, control::name(op));
  if (var.cw < 0) throw io::DataError(where + ": the DP needs the wheels as a free coordinate");
  if (free.size() > 2) throw io::DataError(where + ": the DP handles modes of at most two degrees of freedom");
  if (free.size() == 2 && var.ce < 0) throw io::DataError(where + ": a two-degree-of-freedom mode needs the engine as a free coordinate");
  if (held) {
    var.Tf = t.kinematic_map(mode, false);
    var.Mf = t.reflected_inertia(mode, false);
    const auto ff = t.free_coordinates(mode, false);
    var.fcw = column_of(ff, v_.m_wheels);
    var.fce = column_of(ff, v_.m_engine);
    if (var.fcw < 0 || var.fce < 0) throw io::DataError(where + ": the electric mode's free variant needs the wheels and the engine as free coordinates");
  }
  variants_.push_back(std::move(var));
}

ControlSet::ControlSet(const hybrid::HybridVehicle& vehicle, const GridSettings& grid) : v_(vehicle), grid_(grid) {
  using control::OperatingMode;
  add_variant(OperatingMode::electric_1, v_.mode_index[0], true);
  add_variant(OperatingMode::electric_2, v_.mode_index[1], true);
  add_variant(OperatingMode::hybrid_1, v_.mode_index[0], false);
  add_variant(OperatingMode::hybrid_2, v_.mode_index[1], false);
  add_variant(OperatingMode::lockup, v_.mode_index[2], false);
}

void ControlSet::controls(const Stage& s, std::vector<Control>& out) const {
  out.clear();
  for (const auto& var : variants_) controls_of(var, s, out);
}

namespace {

// The one equation a_g T_g + a_t T_tm = rhs with both machines: the pair within the limits
// (and the caller's check) drawing the least electric power.
struct Split {
  bool ok = false;
  double tg = 0, tt = 0, pg = 0, pt = 0;
};

struct Machines {
  const components::Machine& gen;
  const components::Machine& tm;
  components::Machine::Lookup& gm;
  components::Machine::Lookup& tmm;
  int split_points;

  static double span(const components::Machine& m, double w) {
    const double t = m.max_torque_nm(w);
    return std::isfinite(t) ? t : 10.0 * m.params().peak_torque_nm;  // lifted limits: a finite grid
  }
  bool within(double tg, double wg, double tt, double wt) const {
    return std::abs(tg) <= gen.max_torque_nm(wg) && std::abs(tt) <= tm.max_torque_nm(wt);
  }
  template <class Check>
  Split split(double a_g, double a_t, double rhs, double wg, double wt, const Check& check) const {
    Split best;
    double best_p = inf;
    auto consider = [&](double tg, double tt) {
      if (!within(tg, wg, tt, wt) || !check(tg, tt)) return;
      const double pg = gen.electric_power_w(wg, tg, gm), pt = tm.electric_power_w(wt, tt, tmm);
      if (pg + pt < best_p) {
        best_p = pg + pt;
        best = {true, tg, tt, pg, pt};
      }
    };
    const double scale = std::abs(a_g) + std::abs(a_t);
    constexpr double eps = 1e-12;
    if (scale < eps) {
      if (std::abs(rhs) <= 1e-9) consider(0.0, 0.0);
      return best;
    }
    if (std::abs(a_t) <= eps * scale) {
      consider(rhs / a_g, 0.0);
      return best;
    }
    if (std::abs(a_g) <= eps * scale) {
      consider(0.0, rhs / a_t);
      return best;
    }
    const double g_span = span(gen, wg);
    auto with_tg = [&](double tg) { consider(tg, (rhs - a_g * tg) / a_t); };
    with_tg(0.0);
    with_tg(rhs / a_g);  // the traction motor idle
    for (int i = 0; i < split_points; ++i) with_tg(-g_span + 2.0 * g_span * i / (split_points - 1));
    return best;
  }
};

}  // namespace

void ControlSet::controls_of(const Variant& var, const Stage& s, std::vector<Control>& out) const {
  const auto& t = v_.transmission;
  const auto& body = v_.body();
  const double r = body.wheel_radius_m;
  const double ww = s.speed_m_s / r, aw = s.accel_m_s2 / r;
  const double road_nm = components::road_load_force_n(body, s.speed_m_s, s.grade, v_.mass_kg()) * r;
  const auto ie = static_cast<Index>(v_.m_engine), ig = static_cast<Index>(v_.m_generator),
             it = static_cast<Index>(v_.m_traction_motor), iw = static_cast<Index>(v_.m_wheels);
  const auto& ep = v_.engine.params();
  const double aux = body.auxiliary_load_w;
  const double gen_max_w = v_.generator.params().max_speed_rad_s, tm_max_w = v_.traction_motor.params().max_speed_rad_s;
  components::Machine::Lookup gm, tmm;
  const Machines mach{v_.generator, v_.traction_motor, gm, tmm, grid_.split_points};
  const Index dof = var.T.cols();

  // Speeds, drag and the balance's right-hand sides at free coordinates q (wheels, engine).
  struct Point {
    MemberVector w, drag;
    double rhs_w = 0, rhs_e = 0;  // generalised torque the engine and machines must supply
  };
  auto point_at = [&](double w_engine) -> std::optional<Point> {
    DofVector q = DofVector::Zero(dof), qdot = DofVector::Zero(dof);
    q[var.cw] = ww;
    qdot[var.cw] = aw;
    if (var.ce >= 0) q[var.ce] = w_engine;
    Point p;
    p.w = var.T * q;
    if (std::abs(p.w[ig]) > gen_max_w || std::abs(p.w[it]) > tm_max_w) return std::nullopt;
    p.drag = t.drag_nm(p.w);
    const DofVector inertial = var.M * qdot;
    p.rhs_w = inertial[var.cw] - var.T.col(var.cw).dot(p.drag) + var.T(iw, var.cw) * road_nm;
    if (var.ce >= 0) p.rhs_e = inertial[var.ce] - var.T.col(var.ce).dot(p.drag) + var.T(iw, var.ce) * road_nm;
    return p;
  };
  auto emit = [&](const Point& p, const Split& sp, double te, double fuel, bool fuel_on, double brake) {
    Control c;
    c.mode = var.op;
    c.fuel_on = fuel_on;
    c.fuel_g_s = fuel;
    c.engine_speed_rad_s = p.w[ie];
    c.engine_torque_nm = te;
    c.generator_speed_rad_s = p.w[ig];
    c.generator_torque_nm = sp.tg;
    c.traction_motor_speed_rad_s = p.w[it];
    c.traction_motor_torque_nm = sp.tt;
    c.generator_electric_w = sp.pg;
    c.traction_motor_electric_w = sp.pt;
    c.brake_nm = brake;
    c.battery_power_w = sp.pg + sp.pt + aux;
    out.push_back(c);
  };
  // Brake shares of a deceleration the sources need not take (engine off only).
  const int nf = grid_.brake_fraction_points;
  auto fraction = [nf](int j) { return nf == 1 ? 0.0 : static_cast<double>(j) / (nf - 1); };
  auto no_check = [](double, double) { return true; };

  if (var.held) {  // electric: engine at rest, held by the one-way clutch
    const double te = v_.engine.motoring_torque_nm(0.0);
    if (s.at_rest) {
      const auto p = point_at(0.0);
      if (!p) return;
      emit(*p, {true, 0.0, 0.0, v_.generator.electric_power_w(0.0, 0.0), v_.traction_motor.electric_power_w(0.0, 0.0)}, te,
           0.0, false, 0.0);
      return;
    }
    const auto p = point_at(0.0);
    if (!p) return;
    // The free variant's engine equation: the one-way clutch holds while it would turn the
    // engine backwards (its reaction >= 0).
    DofVector qf_dot = DofVector::Zero(var.Tf.cols());
    qf_dot[var.fcw] = aw;
    const double inertial_e = (var.Mf * qf_dot)[var.fce];
    const auto col = var.Tf.col(var.fce);
    for (int j = 0; j < (p->rhs_w < 0 ? nf : 1); ++j) {
      const double brake = p->rhs_w < 0 ? fraction(j) * -p->rhs_w / var.T(iw, var.cw) : 0.0;
      const double rhs = p->rhs_w + var.T(iw, var.cw) * brake;
      const double base = col[ie] * te + col[iw] * (-road_nm - brake) + col.dot(p->drag) - inertial_e;
      auto owc = [&](double tg, double tt) { return base + col[ig] * tg + col[it] * tt <= 1e-9; };
      const Split sp = mach.split(var.T(ig, var.cw), var.T(it, var.cw), rhs, p->w[ig], p->w[it], owc);
      if (sp.ok) emit(*p, sp, te, 0.0, false, brake);
    }
    return;
  }

  if (var.ce >= 0) {  // power split: engine speed free
    const int ns = grid_.engine_speed_points, nt = grid_.engine_torque_points;
    const double w_lo = ep.idle_speed_rad_s, w_hi = ep.max_speed_rad_s;
    const double det = var.T(ig, var.cw) * var.T(it, var.ce) - var.T(it, var.cw) * var.T(ig, var.ce);
    for (int i = 0; i < ns; ++i) {
      const double we = w_lo + (w_hi - w_lo) * i / (ns - 1);
      const auto p = point_at(we);
      if (!p) continue;
      const double t_max = v_.engine.max_torque_nm(we);
      for (int j = 0; j < nt; ++j) {
        const double te = t_max * j / (nt - 1);
        const double rw = p->rhs_w - var.T(ie, var.cw) * te, re = p->rhs_e - var.T(ie, var.ce) * te;
        Split sp;
        if (s.at_rest) {  // the brake holds the wheels: the engine's equation alone
          sp = mach.split(var.T(ig, var.ce), var.T(it, var.ce), re, p->w[ig], p->w[it], no_check);
        } else {
          if (std::abs(det) < 1e-12) break;
          const double tg = (rw * var.T(it, var.ce) - var.T(it, var.cw) * re) / det;
          const double tt = (var.T(ig, var.cw) * re - var.T(ig, var.ce) * rw) / det;
          if (!mach.within(tg, p->w[ig], tt, p->w[it])) continue;
          sp = {true, tg, tt, v_.generator.electric_power_w(p->w[ig], tg, gm), v_.traction_motor.electric_power_w(p->w[it], tt, tmm)};
        }
        if (sp.ok) emit(*p, sp, te, v_.engine.fuel_rate_hot_g_s(we, te), true, 0.0);
      }
    }
    return;
  }

  // Fixed ratio (lock-up): the engine turns with the wheels.
  if (s.at_rest) return;
  const double we = var.T(ie, var.cw) * ww;
  if (!(we >= ep.idle_speed_rad_s && we <= ep.max_speed_rad_s)) return;
  const auto p = point_at(0.0);
  if (!p) return;
  const double a_e = var.T(ie, var.cw), a_g = var.T(ig, var.cw), a_t = var.T(it, var.cw);
  {  // without fuel: dragged at the closed-throttle torque; the brake may take a share
    const double te = v_.engine.motoring_torque_nm(we);
    const double rw = p->rhs_w - a_e * te;
    for (int j = 0; j < (rw < 0 ? nf : 1); ++j) {
      const double brake = rw < 0 ? fraction(j) * -rw / var.T(iw, var.cw) : 0.0;
      const Split sp = mach.split(a_g, a_t, rw + var.T(iw, var.cw) * brake, p->w[ig], p->w[it], no_check);
      if (sp.ok) emit(*p, sp, te, 0.0, false, brake);
    }
  }
  const int nt = grid_.engine_torque_points;
  const double t_max = v_.engine.max_torque_nm(we);
  for (int j = 0; j < nt; ++j) {
    const double te = t_max * j / (nt - 1);
    const Split sp = mach.split(a_g, a_t, p->rhs_w - a_e * te, p->w[ig], p->w[it], no_check);
    if (sp.ok) emit(*p, sp, te, v_.engine.fuel_rate_hot_g_s(we, te), true, 0.0);
  }
}

// ------------------------------------------------------------------------------- the DP

namespace {

constexpr std::array<double, max_layers> filled(double x) {
  std::array<double, max_layers> a{};
  for (auto& v : a) v = x;
  return a;
}

struct Boundary {
  bool on = false;
  double soc = 0;
  std::array<double, max_layers> cost = filled(inf);  // per layer of the state (Solver::layer)
  std::size_t first_node = 0;  // the first node at or above it
};

class Solver {
 public:
  Solver(const hybrid::HybridVehicle& v, const cycle::DriveCycle& c, double soc0, const GridSettings& g, const SolveOptions& o)
      : v_(v), bat_(v.battery), cycle_(c), soc0_(soc0), grid_(g), opt_(o), set_(v, g), stages_(stages_of(c)) {
    const auto& bp = bat_.params();
    if (!(g.soc_min >= bp.soc_min && g.soc_max <= bp.soc_max))
      throw io::DataError(fmt::format("{}: soc: expected the grid [{}, {}] within the battery's SOC window [{}, {}]",
                                      g.file.empty() ? std::string("optimal grid") : g.file.string(), g.soc_min, g.soc_max,
                                      bp.soc_min, bp.soc_max));
    if (!(soc0 >= g.soc_min && soc0 <= g.soc_max))
      throw io::DataError(fmt::format("optimal: --soc-start: expected a SOC within the grid [{}, {}], found {}", g.soc_min,
                                      g.soc_max, soc0));
    if (stages_.empty()) throw io::DataError("optimal: the cycle has no stage (fewer than two samples)");
    n_ = static_cast<std::size_t>(std::llround((g.soc_max - g.soc_min) / g.soc_step)) + 1;
    n_ = std::max<std::size_t>(n_, 2);
    h_ = (g.soc_max - g.soc_min) / d(n_ - 1);
    inv_h_ = 1.0 / h_;
    engine_layers_ = g.engine_speed_bins > 0 ? g.engine_speed_bins + 1 : g.engine_start_g > 0 ? 2 : 1;
    layers_ = 2 * engine_layers_;
    if (d(n_) * d(stages_.size() + 1) * layers_ > max_grid_values)
      throw io::DataError(fmt::format("optimal: {} stages x {} SOC nodes exceed the {:g} grid values a solve may keep: "
                                      "a coarser soc.step or a shorter cycle",
                                      stages_.size(), n_, max_grid_values));
    inv_q_ = 1.0 / (bp.module_capacity_ah * bp.parallel_strings * units::ah_to_c);
    eta_ = bp.coulombic_efficiency_charge;
    nodes_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const double s = i + 1 == n_ ? g.soc_max : g.soc_min + h_ * d(i);
      nodes_[i] = bat_.state_at(s);
    }
    // The charge bound every pruned set may rely on: the least over the nodes that can charge
    // at all (nodes below it, at the top of the window, use the full sets).
    charge_threshold_ = inf;
    for (const auto& b : nodes_) {
      if (b.charge.power_w > 0) charge_threshold_ = std::min(charge_threshold_, b.charge.power_w);
      max_charge_ = std::max(max_charge_, b.charge.power_w);
      max_discharge_ = std::max(max_discharge_, b.discharge.power_w);
    }
    if (!std::isfinite(charge_threshold_)) charge_threshold_ = 0.0;
    wheel_radius_m_ = v.body().wheel_radius_m;
    sync_itot_ = v.transmission.synchronous_itot(v.mode_index[0], v.mode_index[1]);
    const auto& ep = v.engine.params();
    engine_speed_step_ = (ep.max_speed_rad_s - ep.idle_speed_rad_s) / (g.engine_speed_points - 1);
    bins_ = g.engine_speed_bins;
    bin_w_lo_ = ep.idle_speed_rad_s;
    bin_width_ = (ep.max_speed_rad_s - ep.idle_speed_rad_s) / std::max(1, bins_);
    if (bins_ > 0) {
      // The engine coordinate's reflected inertia and its coupling with the wheels' in the
      // power-split modes of each clutch (mode 1's, mode 2's; lock-up is mode 2's clutch).
      for (std::size_t cl = 0; cl < 2; ++cl) {
        const std::size_t mode = v.mode_index[cl];
        const auto M = v.transmission.reflected_inertia(mode, false);
        const auto free = v.transmission.free_coordinates(mode, false);
        Index cw = -1, ce = -1;
        for (std::size_t j = 0; j < free.size(); ++j) {
          if (free[j] == v.m_wheels) cw = static_cast<Index>(j);
          if (free[j] == v.m_engine) ce = static_cast<Index>(j);
        }
        if (cw < 0 || ce < 0) throw io::DataError("optimal: cost.engine_speed_bins needs the engine and the wheels free in the power-split modes");
        inertia_engine_[cl] = M(ce, ce);
        inertia_coupling_[cl] = M(ce, cw);
      }
      g_per_j_ = 1.0 / (engine_best_point(v.engine).efficiency * ep.fuel_lhv_j_per_g);
    }
    threads_ = o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
    threads_ = static_cast<unsigned>(std::min<std::size_t>(threads_, n_));
  }

  Result run() {
    const auto t0 = std::chrono::steady_clock::now();
    build_controls();
    tabulate_transitions();
    backward();
    Result res = forward();
    res.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }

 private:
  const hybrid::HybridVehicle& v_;
  const components::Battery& bat_;
  const cycle::DriveCycle& cycle_;
  double soc0_;
  GridSettings grid_;
  SolveOptions opt_;
  ControlSet set_;
  std::vector<Stage> stages_;
  std::size_t n_ = 0;
  double h_ = 0, inv_h_ = 0, inv_q_ = 0, eta_ = 1;
  std::vector<components::BatteryState> nodes_;
  double charge_threshold_ = 0, max_charge_ = 0, max_discharge_ = 0;
  unsigned threads_ = 1;
  double wheel_radius_m_ = 0, sync_itot_ = 0, engine_speed_step_ = 0;  // the 1-2 shift's synchronous point
  int engine_layers_ = 1;  // engine states in the DP's state: 2 with a start cost, bins + 1 with speed bins
  int layers_ = 2;         // engine states x the two mode clutches (Solver::layer)
  int bins_ = 0;           // the engine's speed bins (GridSettings::engine_speed_bins)
  double bin_w_lo_ = 0, bin_width_ = 1;
  double inertia_engine_[2] = {0, 0}, inertia_coupling_[2] = {0, 0};  // per clutch, kg m2
  double g_per_j_ = 0;     // fuel per joule at the engine's best efficiency
  std::vector<double> trans_;  // per stage, layers x layers: the cost of the layer change, g
  std::vector<std::vector<Control>> kept_;  // per stage, sorted by battery power
  double generated_ = 0;
  std::vector<double> J_;                   // (stages + 1) x nodes
  std::vector<Boundary> bound_;
  std::vector<double> floor_;               // layers x nodes: the stage ahead's (tabulate_floor)
  std::array<double, max_layers> floor_margin_ = filled(0.0);

  double node_soc(std::size_t i) const { return nodes_[i].soc; }
  // The layers of the state beside the SOC: layer = 2 x engine + clutch. engine: 0 the engine
  // was off in the stage before, 1 fuelled (always 0 when starts are free); clutch: the mode
  // clutch the stage before left engaged, 0 mode 1's (electric 1, hybrid 1), 1 mode 2's
  // (electric 2, hybrid 2, lock-up: mode 2's clutch with the lay shaft grounded). The 1-2 shift
  // needs its synchronous point, the engine at the wheels' speed over the transmission's
  // synchronous ratio: a moving car in an electric mode (engine at rest) keeps the clutch it
  // had; a power-split stage changes it only with the engine there (within a step of the
  // engine-speed grid); lock-up is reached from mode 2 only. At rest the clutches are free.
  static int clutch_of(control::OperatingMode m) {
    using control::OperatingMode;
    return m == OperatingMode::electric_1 || m == OperatingMode::hybrid_1 ? 0 : 1;
  }
  // Which clutch a control needs engaged before it: -1 either, else that clutch.
  int needs_clutch(const Stage& st, const Control& c) const {
    using control::OperatingMode;
    if (st.at_rest) return -1;
    if (c.mode == OperatingMode::hybrid_1 || c.mode == OperatingMode::hybrid_2) {
      const double w_sync = st.speed_m_s / wheel_radius_m_ / sync_itot_;
      return std::abs(c.engine_speed_rad_s - w_sync) <= engine_speed_step_ ? -1 : clutch_of(c.mode);
    }
    return clutch_of(c.mode);  // electric: its own; lock-up: mode 2's
  }
  bool allowed(const Stage& st, int e, const Control& c) const {
    const int need = needs_clutch(st, c);
    return need < 0 || need == e % 2;
  }
  // The cost-to-go of stage k, layer e.
  double* row(std::size_t k, int e = 0) { return J_.data() + (k * layers_ + static_cast<std::size_t>(e)) * n_; }
  const double* row(std::size_t k, int e = 0) const {
    return J_.data() + (k * layers_ + static_cast<std::size_t>(e)) * n_;
  }
  // The engine's state a control leaves: with speed bins 0 at rest, 1 + its speed's bin while it
  // turns (fuelled or dragged); else 1 fuelled with a start cost, 0 otherwise.
  int engine_state_of(const Control& c) const {
    if (bins_ > 0) {
      if (!(c.engine_speed_rad_s > 0)) return 0;
      const int b = static_cast<int>(std::floor((c.engine_speed_rad_s - bin_w_lo_) / bin_width_));
      return 1 + std::clamp(b, 0, bins_ - 1);
    }
    return engine_layers_ == 2 && c.fuel_on ? 1 : 0;
  }
  int next_layer(const Control& c) const { return 2 * engine_state_of(c) + clutch_of(c.mode); }
  // The kinetic energy of the engine coordinate and its coupling with the wheels' at wheel speed
  // ww in layer e (its bin's centre speed; 0 at rest), J.
  double kinetic_j(int e, double ww) const {
    const int es = e / 2, c = e % 2;
    if (es == 0) return 0.0;
    const double w = bin_w_lo_ + (es - 0.5) * bin_width_;
    return 0.5 * inertia_engine_[c] * w * w + inertia_coupling_[c] * ww * w;
  }
  // The cost of going from layer `from` to layer `to` at the start of stage k, g: the start cost
  // from an engine at rest (or unfuelled, without bins), and with bins the kinetic energy change
  // at the wheels' speed there through the machines, drawn / efficiency or returned x efficiency.
  double inertia_cost_g(std::size_t k, int from, int to) const {
    if (bins_ == 0) return 0.0;
    const Stage& st = stages_[k];
    const double ww = std::max(0.0, st.speed_m_s - 0.5 * st.accel_m_s2 * st.dt_s) / wheel_radius_m_;
    const double de = kinetic_j(to, ww) - kinetic_j(from, ww);
    const double eta = grid_.inertia_efficiency;
    // A stop lets the engine down on its own friction: what it would give back is lost.
    if (to / 2 == 0 && de < 0) return 0.0;
    return (de > 0 ? de / eta : de * eta) * g_per_j_;
  }
  double start_part_g(int from, int to) const {
    return engine_layers_ >= 2 && grid_.engine_start_g > 0 && from / 2 == 0 && to / 2 >= 1 ? grid_.engine_start_g : 0.0;
  }
  void tabulate_transitions() {
    const auto L = static_cast<std::size_t>(layers_);
    trans_.assign(stages_.size() * L * L, 0.0);
    for (std::size_t k = 0; k < stages_.size(); ++k)
      for (int a = 0; a < layers_; ++a)
        for (int b = 0; b < layers_; ++b)
          trans_[(k * L + static_cast<std::size_t>(a)) * L + static_cast<std::size_t>(b)] =
              start_part_g(a, b) + inertia_cost_g(k, a, b);
  }
  double trans(std::size_t k, int from, int to) const {
    const auto L = static_cast<std::size_t>(layers_);
    return trans_[(k * L + static_cast<std::size_t>(from)) * L + static_cast<std::size_t>(to)];
  }

  // The SOC after a stage at terminal power p (Battery::solve, then Battery::advance's step).
  double next_soc(const components::BatteryState& b, double p, double dt) const {
    const auto o = bat_.solve(b, p);
    const double i_eff = o.current_a >= 0 ? o.current_a : eta_ * o.current_a;
    return b.soc - i_eff * dt * inv_q_;
  }
  static bool feasible(const components::BatteryState& b, double p) {
    return p <= b.discharge.power_w && -p <= b.charge.power_w;
  }
  bool prunable_at(const components::BatteryState& b) const { return b.charge.power_w >= charge_threshold_; }

  // The cost-to-go of stage k at SOC s (linear between nodes, the boundary line below the first
  // feasible node, +inf outside).
  double interp(std::size_t k, int e, double s) const {
    const double* J = row(k, e);
    const Boundary& b = bound_[k];
    if (b.on) {
      if (s < b.soc - boundary_tolerance) return inf;
      if (b.first_node >= n_) return b.cost[e];
      const double s1 = node_soc(b.first_node);
      if (s < s1) {
        if (s <= b.soc) return b.cost[e];
        return b.cost[e] + (J[b.first_node] - b.cost[e]) * (s - b.soc) / (s1 - b.soc);
      }
    } else if (s < nodes_[0].soc) {
      return inf;
    }
    // Above the top node: the top node's cost (more charge is never worth less; the grid's top
    // is a computational edge, the battery's own SOC window is in its charge bound).
    if (s >= nodes_[n_ - 1].soc) return J[n_ - 1];
    const double x = (s - nodes_[0].soc) * inv_h_;
    std::size_t i = static_cast<std::size_t>(x);
    if (i >= n_ - 1) i = n_ - 2;
    const double f = x - d(i);
    const double a = J[i], c = J[i + 1];
    if (f <= 0.0) return a;
    if (f >= 1.0) return c;
    if (a == inf || c == inf) return inf;
    return a + f * (c - a);
  }

  // The best control at SOC state b in stage k (its cost and index into `list`; -1: none).
  std::pair<double, std::ptrdiff_t> best(std::size_t k, int e, const components::BatteryState& b,
                                         const std::vector<Control>& list) const {
    const double dt = stages_[k].dt_s;
    double best_cost = inf;
    std::ptrdiff_t best_i = -1;
    for (std::size_t u = 0; u < list.size(); ++u) {
      const Control& c = list[u];
      if (!feasible(b, c.battery_power_w) || !allowed(stages_[k], e, c)) continue;
      const int next = next_layer(c);
      const double cost = c.fuel_g_s * dt + trans(k, e, next) + interp(k + 1, next, next_soc(b, c.battery_power_w, dt));
      if (cost < best_cost) {
        best_cost = cost;
        best_i = static_cast<std::ptrdiff_t>(u);
      }
    }
    return {best_cost, best_i};
  }

  // One stage's controls laid out for the node loop. A control's plant cost and its next SOC do
  // not depend on the layer it is taken from; the layer only decides whether it is allowed (the
  // clutch it needs) and what the change of layer costs (trans: the layer before and the next).
  struct StageTable {
    std::vector<double> power;     // battery power, W
    std::vector<double> charge_w;  // the power the SOC sees at the open-circuit voltage: x the coulombic efficiency when charging
    std::vector<double> cost;      // fuel x dt
    std::vector<int> next;         // the next layer
    std::vector<int> need;         // the clutch needed before it + 1 (0: either)
  };
  void tabulate(std::size_t k, const std::vector<Control>& list, StageTable& t) const {
    const double dt = stages_[k].dt_s;
    t.power.clear();
    t.charge_w.clear();
    t.cost.clear();
    t.next.clear();
    t.need.clear();
    for (const auto& c : list) {
      t.power.push_back(c.battery_power_w);
      t.charge_w.push_back(c.battery_power_w >= 0 ? c.battery_power_w : eta_ * c.battery_power_w);
      t.cost.push_back(c.fuel_g_s * dt);
      t.next.push_back(next_layer(c));
      t.need.push_back(needs_clutch(stages_[k], c) + 1);
    }
  }
  // A lower bound on interp(k, e, s) for every s up to node j's SOC: floor_[e x n + j], the
  // least of the boundary's cost and the nodes' costs up to j, less a margin above the
  // interpolation's rounding (floor_margin_[e]). Only to skip controls that cannot be the least.
  void tabulate_floor(std::size_t k) {
    const Boundary& bd = bound_[k];
    for (int e = 0; e < layers_; ++e) {
      const double* J = row(k, e);
      double largest = bd.on && std::isfinite(bd.cost[e]) ? std::abs(bd.cost[e]) : 0.0;
      for (std::size_t i = 0; i < n_; ++i)
        if (std::isfinite(J[i])) largest = std::max(largest, std::abs(J[i]));
      const double margin = 1e-9 * (1.0 + largest);
      double* F = floor_.data() + static_cast<std::size_t>(e) * n_;
      double least = bd.on ? bd.cost[e] : inf;
      for (std::size_t i = 0; i < n_; ++i) {
        least = std::min(least, J[i]);
        F[i] = least - margin;
      }
      floor_margin_[e] = margin;
    }
  }
  // best(k, e, b, list).first for every layer e at once (out[e]): each control evaluated once,
  // the minimum taken per layer over the controls the layer allows. A control is skipped when
  // its fuel plus the floor of the cost-to-go below the highest SOC it can reach (the current
  // at the open-circuit voltage bounds the pack's from below when discharging, from above when
  // charging) is no lower than the least found: the minimum is the same, bit for bit. The
  // controls least at the node before (hint) are tried first.
  // Per node: the least of fuel x dt + the cost-to-go over the controls of each next layer and
  // needed clutch (lowest, arg: [next layer x 3 + needed clutch + 1]); a layer's value is then the
  // least over the next layers it may reach of the change's cost plus that.
  // threshold: per bucket, what a control must stay below to lower some layer's value (from the
  // values the hints reach; +inf before them).
  struct NodeScratch {
    std::vector<double> lowest, threshold, upper;
    std::vector<std::ptrdiff_t> arg, hint;
    std::array<double, max_layers> either_0{}, either_1{}, most_0{}, most_1{};
    std::array<std::size_t, max_layers> filled_next{};
    void reset(int layers) {
      lowest.assign(static_cast<std::size_t>(layers) * 3, inf);
      threshold.assign(lowest.size(), inf);
      upper.assign(static_cast<std::size_t>(layers), inf);
      arg.assign(lowest.size(), -1);
      if (hint.size() != lowest.size()) hint.assign(lowest.size(), -1);
    }
  };
  // The layers' values from the buckets: out[e] = min over next layers n of the change's cost
  // plus the least of the bucket needing either clutch and the one needing e's.
  void layer_values(const double* tr, const double* lowest, double* out, NodeScratch& ns) const {
    const auto L = static_cast<std::size_t>(layers_);
    std::size_t m = 0;  // the next layers some control reaches, with their least per clutch before
    for (std::size_t n = 0; n < L; ++n) {
      const double a = std::min(lowest[n * 3], lowest[n * 3 + 1]), b = std::min(lowest[n * 3], lowest[n * 3 + 2]);
      if (a < inf || b < inf) {
        ns.filled_next[m] = n;
        ns.either_0[m] = a;
        ns.either_1[m] = b;
        ++m;
      }
    }
    for (std::size_t e = 0; e < L; ++e) {
      const double* g = e % 2 == 0 ? ns.either_0.data() : ns.either_1.data();
      const double* row = tr + e * L;
      double v = inf;
      for (std::size_t j = 0; j < m; ++j) v = std::min(v, row[ns.filled_next[j]] + g[j]);
      out[e] = v;
    }
  }
  void best_all(std::size_t k, const components::BatteryState& b, const StageTable& t, double* out,
                NodeScratch& ns) const {
    const double dt = stages_[k].dt_s;
    ns.reset(layers_);
    double* lowest = ns.lowest.data();
    std::ptrdiff_t* arg = ns.arg.data();
    const double soc_per_w = dt * inv_q_ / b.voc_v, x0 = (b.soc - nodes_[0].soc) * inv_h_;
    const double x_per_w = soc_per_w * inv_h_, top = d(n_ - 1);
    const std::size_t first_ahead = bound_[k + 1].on ? bound_[k + 1].first_node : 0;
    auto visit = [&](std::size_t u) {
      const double p = t.power[u];
      if (!feasible(b, p)) return;
      const int need = t.need[u];
      // Below the highest SOC the control reaches (x, in nodes), the cost-to-go is no lower than
      // the floor at the node below it and the line from that node to x (the grid's
      // interpolation), or, within the boundary's segment, the floor at its first node.
      const double x = std::max(x0 - t.charge_w[u] * x_per_w + 1e-6, 0.0);
      const std::size_t next = static_cast<std::size_t>(t.next[u]);
      const double* F = floor_.data() + next * n_;
      double ahead_floor;
      if (x >= top) {
        ahead_floor = F[n_ - 1];
      } else {
        const std::size_t j = static_cast<std::size_t>(x);
        if (j < first_ahead) {
          ahead_floor = F[std::min(j + 1, n_ - 1)];
        } else {
          const double* J = row(k + 1, static_cast<int>(next));
          const double line = J[j] + (x - d(j)) * (J[j + 1] - J[j]) - floor_margin_[next];
          ahead_floor = line < F[j] ? line : F[j];  // F[j] when the line is NaN (a node at inf)
        }
      }
      const std::size_t bucket = next * 3 + static_cast<std::size_t>(need);
      double& best_here = lowest[bucket];
      const double least = t.cost[u] + ahead_floor;
      if (least >= best_here || least >= ns.threshold[bucket]) return;
      const double v = t.cost[u] + interp(k + 1, t.next[u], next_soc(b, p, dt));
      if (v < best_here) {
        best_here = v;
        arg[bucket] = static_cast<std::ptrdiff_t>(u);
      }
    };
    for (const auto u : ns.hint)
      if (u >= 0 && static_cast<std::size_t>(u) < t.power.size()) visit(static_cast<std::size_t>(u));
    const auto L = static_cast<std::size_t>(layers_);
    const double* tr = trans_.data() + k * L * L;
    if (L > 2) {
      // A control into next layer n lowers layer e's value only below upper[e] - tr[e][n] (the
      // value the hints reach): the bucket's threshold is the largest of that over the layers
      // it is allowed from (needing either clutch: all; else those of its clutch).
      layer_values(tr, lowest, ns.upper.data(), ns);
      ns.most_0.fill(-inf);
      ns.most_1.fill(-inf);
      for (std::size_t e = 0; e < L; ++e) {
        double* most = e % 2 == 0 ? ns.most_0.data() : ns.most_1.data();
        const double* row = tr + e * L;
        const double up = ns.upper[e];
        for (std::size_t n = 0; n < L; ++n) most[n] = std::max(most[n], up - row[n]);
      }
      for (std::size_t n = 0; n < L; ++n) {
        ns.threshold[n * 3] = std::max(ns.most_0[n], ns.most_1[n]);
        ns.threshold[n * 3 + 1] = ns.most_0[n];
        ns.threshold[n * 3 + 2] = ns.most_1[n];
      }
    }
    for (std::size_t u = 0; u < t.power.size(); ++u) visit(u);
    layer_values(tr, lowest, out, ns);
    ns.hint.swap(ns.arg);
  }

  // Per stage, the controls kept: dominated ones dropped (fuel and battery power both no
  // lower than a control feasible wherever the dropped one is: at every node, from every layer
  // the dropped one is allowed from, into the same next layer), sorted by battery power.
  std::vector<Control> prune(const Stage& st, std::vector<Control> all) const {
    std::vector<Control> in;
    in.reserve(all.size());
    for (const auto& c : all)
      if (c.battery_power_w <= max_discharge_ && -c.battery_power_w <= max_charge_) in.push_back(c);
    std::vector<std::size_t> order(in.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (in[a].battery_power_w != in[b].battery_power_w) return in[a].battery_power_w < in[b].battery_power_w;
      return in[a].fuel_g_s < in[b].fuel_g_s;
    });
    std::vector<Control> out;
    // A control is compared with those of the same next layer that are allowed wherever it is:
    // those allowed from either clutch, and those needing the same clutch as it.
    std::array<double, max_layers> lowest_any = filled(inf);
    std::array<double, 2 * max_layers> lowest_needing{};
    lowest_needing.fill(inf);
    for (const auto i : order) {
      const Control& c = in[i];
      if (!opt_.prune) {
        out.push_back(c);
        continue;
      }
      const auto next = static_cast<std::size_t>(next_layer(c));
      const int need = needs_clutch(st, c);
      double& lowest = need < 0 ? lowest_any[next] : lowest_needing[2 * next + static_cast<std::size_t>(need)];
      if (-c.battery_power_w > charge_threshold_) {  // not feasible at every node: kept
        out.push_back(c);
      } else if (c.fuel_g_s < std::min(lowest, lowest_any[next])) {
        lowest = c.fuel_g_s;
        out.push_back(c);
      }
    }
    return out;
  }

  template <class F>
  void parallel(std::size_t count, F&& f) const {
    if (threads_ <= 1 || count < 2) {
      for (std::size_t i = 0; i < count; ++i) f(i, 0u);
      return;
    }
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex m;
    for (unsigned t = 0; t < threads_; ++t)
      pool.emplace_back([&, t] {
        try {
          for (std::size_t i = t; i < count; i += threads_) f(i, t);
        } catch (...) {
          std::lock_guard lock(m);
          if (!error) error = std::current_exception();
        }
      });
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
  }

  void build_controls() {
    kept_.assign(stages_.size(), {});
    std::vector<double> counts(stages_.size(), 0.0);
    std::vector<std::vector<Control>> scratch(threads_);
    parallel(stages_.size(), [&](std::size_t k, unsigned t) {
      set_.controls(stages_[k], scratch[t]);
      counts[k] = d(scratch[t].size());
      kept_[k] = prune(stages_[k], scratch[t]);
    });
    generated_ = std::accumulate(counts.begin(), counts.end(), 0.0);
  }

  // The stage's full set (for the nodes where the pruned one is not exact).
  std::vector<Control> full(std::size_t k) const {
    std::vector<Control> all;
    set_.controls(stages_[k], all);
    std::vector<Control> out;
    for (const auto& c : all)
      if (c.battery_power_w <= max_discharge_ && -c.battery_power_w <= max_charge_) out.push_back(c);
    return out;
  }

  // The highest SOC reachable at the stage's end from SOC s (the most charging feasible control).
  template <class ListFor>
  double reach(std::size_t k, double s, const ListFor& list_for) const {
    const auto b = bat_.state_at(s);
    double top = -inf;
    for (const auto& c : list_for(b))
      if (feasible(b, c.battery_power_w)) top = std::max(top, next_soc(b, c.battery_power_w, stages_[k].dt_s));
    return top;
  }

  void boundary(std::size_t k) {
    Boundary& b = bound_[k];
    const double target = bound_[k + 1].on ? bound_[k + 1].soc : nodes_[0].soc;
    const double lo_soc = nodes_[0].soc, hi_soc = nodes_[n_ - 1].soc;
    std::optional<std::vector<Control>> full_cache;
    auto list_for = [&](const components::BatteryState& st) -> const std::vector<Control>& {
      if (prunable_at(st)) return kept_[k];
      if (!full_cache) full_cache = full(k);
      return *full_cache;
    };
    if (reach(k, lo_soc, list_for) >= target) {
      b.on = false;
      return;
    }
    if (!(reach(k, hi_soc, list_for) >= target))
      throw io::DataError(fmt::format("optimal: no SOC within the grid [{}, {}] reaches SOC {} at the end "
                                      "(stage at t = {} s): a wider grid or another start SOC",
                                      lo_soc, hi_soc, soc0_, stages_[k].time_s));
    double lo = lo_soc, hi = hi_soc;
    for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (reach(k, mid, list_for) >= target) hi = mid;
      else lo = mid;
    }
    b.on = true;
    b.soc = hi;
    const auto st = bat_.state_at(hi);
    for (int e = 0; e < layers_; ++e) b.cost[e] = best(k, e, st, list_for(st)).first;
    b.first_node = static_cast<std::size_t>(std::max(0.0, std::ceil((hi - lo_soc) * inv_h_)));
    b.first_node = std::min(b.first_node, n_);
    while (b.first_node < n_ && node_soc(b.first_node) < hi) ++b.first_node;
    while (b.first_node > 0 && node_soc(b.first_node - 1) >= hi) --b.first_node;
  }

  void backward() {
    const std::size_t N = stages_.size();
    J_.assign((N + 1) * layers_ * n_, inf);
    floor_.assign(static_cast<std::size_t>(layers_) * n_, inf);
    bound_.assign(N + 1, {});
    // Terminal set: SOC_N >= SOC_0 (any layer).
    for (int e = 0; e < layers_; ++e)
      for (std::size_t i = 0; i < n_; ++i) row(N, e)[i] = node_soc(i) >= soc0_ ? 0.0 : inf;
    bound_[N].on = soc0_ > nodes_[0].soc;
    bound_[N].soc = soc0_;
    for (int e = 0; e < layers_; ++e) bound_[N].cost[e] = 0.0;
    while (bound_[N].first_node < n_ && node_soc(bound_[N].first_node) < soc0_) ++bound_[N].first_node;

    const unsigned T = threads_;
    std::exception_ptr error;
    std::atomic<bool> failed{false};
    std::barrier sync(static_cast<std::ptrdiff_t>(T));
    auto work = [&](unsigned t) {
      const std::size_t lo = n_ * t / T, hi = n_ * (t + 1) / T;
      std::vector<Control> full_list;
      StageTable kept_table, full_table;
      std::array<double, max_layers> costs{};
      NodeScratch scratch;
      for (std::size_t k = N; k-- > 0;) {
        if (t == 0) {
          try {
            tabulate_floor(k + 1);
            boundary(k);
          } catch (...) {
            error = std::current_exception();
            failed = true;
          }
        }
        sync.arrive_and_wait();
        if (failed) return;
        bool have_full = false;
        tabulate(k, kept_[k], kept_table);
        scratch.hint.assign(static_cast<std::size_t>(layers_) * 3, -1);
        for (std::size_t i = lo; i < hi; ++i) {
          if (bound_[k].on && node_soc(i) < bound_[k].soc) {
            for (int e = 0; e < layers_; ++e) row(k, e)[i] = inf;
            continue;
          }
          const auto& b = nodes_[i];
          if (!prunable_at(b) && !have_full) {
            full_list = full(k);
            tabulate(k, full_list, full_table);
            have_full = true;
          }
          best_all(k, b, prunable_at(b) ? kept_table : full_table, costs.data(), scratch);
          for (int e = 0; e < layers_; ++e) row(k, e)[i] = costs[e];
        }
        sync.arrive_and_wait();
      }
    };
    if (T == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (unsigned t = 0; t < T; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    if (error) std::rethrow_exception(error);
  }

  Result forward() {
    Result res;
    res.vehicle = v_.spec().name;
    res.cycle = cycle_.name;
    res.grid = grid_;
    res.soc_nodes = n_;
    res.stages = stages_.size();
    res.soc_step = h_;
    res.soc_start = soc0_;
    res.threads = threads_;
    res.cost_to_go_g = interp(0, 0, soc0_);  // the engine off and mode 1's clutch engaged at the start
    res.cost_to_go_start.assign(row(0), row(0) + n_);
    if (!std::isfinite(res.cost_to_go_g))
      throw io::DataError(fmt::format("optimal: no control sequence from SOC {} ends at SOC {} within the grid [{}, {}]",
                                      soc0_, soc0_, grid_.soc_min, grid_.soc_max));
    double s = soc0_, fuel = 0, kept = 0, inertia = 0;
    int e = 0;
    bool was_on = false;
    for (std::size_t k = 0; k < stages_.size(); ++k) {
      auto b = bat_.state_at(s);
      std::vector<Control> full_list;
      if (!prunable_at(b)) full_list = full(k);
      const auto& list = prunable_at(b) ? kept_[k] : full_list;
      const auto [cost, u] = best(k, e, b, list);
      if (u < 0 || !std::isfinite(cost))
        throw std::logic_error(fmt::format("optimal: no feasible control at t = {} s, SOC {}", stages_[k].time_s, s));
      const Control& c = list[static_cast<std::size_t>(u)];
      const double next = next_soc(b, c.battery_power_w, stages_[k].dt_s);
      res.trajectory.push_back({stages_[k], c, s, next});
      fuel += c.fuel_g_s * stages_[k].dt_s;
      if (c.fuel_on && !was_on) ++res.engine_starts;
      was_on = c.fuel_on;
      const int next_e = next_layer(c);
      inertia += inertia_cost_g(k, e, next_e);
      e = next_e;
      kept += d(kept_[k].size());
      s = next;
    }
    res.soc_end = s;
    res.start_cost_g = grid_.engine_start_g * res.engine_starts;
    res.inertia_cost_g = inertia;
    res.fuel_g = fuel + res.start_cost_g + res.inertia_cost_g;
    res.mean_controls = generated_ / d(stages_.size());
    res.mean_kept = kept / d(stages_.size());
    res.distance_m = cycle_.distance_m();
    const auto& ep = v_.engine.params();
    res.fuel_l_per_100km = res.distance_m > 0 ? res.fuel_g / ep.fuel_density_g_per_l / (res.distance_m / 1000.0) * 100.0 : 0.0;
    res.co2_g_per_km = res.fuel_l_per_100km * ep.co2_kg_per_l * 10.0;
    const auto mid = bat_.state_at(0.5 * (soc0_ + s));
    res.battery_energy_change_kj = (s - soc0_) * mid.voc_v / inv_q_ / 1000.0;
    res.floor_g = floor_fuel_g(v_, cycle_);
    return res;
  }
};

}  // namespace

Result solve(const hybrid::HybridVehicle& vehicle, const cycle::DriveCycle& cycle, double soc_start, const GridSettings& grid,
             const SolveOptions& options) {
  Solver s(vehicle, cycle, soc_start, grid, options);
  return s.run();
}

// ------------------------------------------------------------------------------- the floor

BestPoint engine_best_point(const components::Engine& engine) {
  const auto& p = engine.params();
  BestPoint best;
  constexpr int n = 400;
  for (int i = 0; i <= n; ++i) {
    const double w = p.idle_speed_rad_s + (p.max_speed_rad_s - p.idle_speed_rad_s) * i / n;
    const double t_max = engine.max_torque_nm(w);
    for (int j = 1; j <= n; ++j) {
      const double t = t_max * j / n;
      const double fuel = engine.fuel_rate_hot_g_s(w, t);
      if (!(fuel > 0)) continue;
      const double eff = t * w / (fuel * p.fuel_lhv_j_per_g);
      if (eff > best.efficiency) best = {eff, w, t};
    }
  }
  return best;
}

double floor_fuel_g(const hybrid::HybridVehicle& vehicle, const cycle::DriveCycle& cycle) {
  const auto& body = vehicle.body();
  double energy_j = 0;
  for (const auto& s : stages_of(cycle)) {
    const double f = components::road_load_force_n(body, s.speed_m_s, s.grade, vehicle.mass_kg()) +
                     vehicle.mass_kg() * s.accel_m_s2;
    energy_j += (f * s.speed_m_s + body.auxiliary_load_w) * s.dt_s;
  }
  const auto best = engine_best_point(vehicle.engine);
  return std::max(0.0, energy_j) / (best.efficiency * vehicle.engine.params().fuel_lhv_j_per_g);
}

// ------------------------------------------------------------------------------- output

nlohmann::json Result::to_json() const {
  nlohmann::json j;
  j["vehicle"] = vehicle;
  j["cycle"] = cycle;
  j["method"] = "backward dynamic programming, SOC grid, boundary line; warm engine, quasi-static";
  j["fuel_g"] = fuel_g;
  j["fuel_l_per_100km"] = fuel_l_per_100km;
  j["co2_g_per_km"] = co2_g_per_km;
  j["cost_to_go_g"] = cost_to_go_g;
  j["distance_km"] = distance_m / 1000.0;
  j["soc_start"] = soc_start;
  j["soc_end"] = soc_end;
  j["delta_soc"] = soc_end - soc_start;
  j["battery_energy_change_kj"] = battery_energy_change_kj;
  j["floor_g"] = floor_g;
  j["engine_starts"] = engine_starts;
  j["start_cost_g"] = start_cost_g;
  j["inertia_cost_g"] = inertia_cost_g;
  j["grid"] = grid.to_json();
  j["grid"]["soc_nodes"] = soc_nodes;
  j["grid"]["soc_step_used"] = soc_step;
  j["stages"] = stages;
  j["controls_per_stage"] = mean_controls;
  j["controls_kept_per_stage"] = mean_kept;
  j["threads"] = threads;
  j["solve_s"] = solve_s;
  return j;
}

std::string Result::trajectory_csv() const {
  std::string out =
      "time_s,dt_s,speed_kmh,accel_m_s2,mode,mode_name,fuel_on,engine_speed_rpm,engine_torque_nm,generator_speed_rpm,"
      "generator_torque_nm,traction_motor_speed_rpm,traction_motor_torque_nm,brake_torque_nm,fuel_rate_g_s,"
      "generator_electric_kw,traction_motor_electric_kw,battery_power_kw,soc_start,soc_end\n";
  for (const auto& p : trajectory) {
    const auto& c = p.control;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.stage.time_s, p.stage.dt_s,
                       p.stage.speed_m_s * 3.6, p.stage.accel_m_s2, static_cast<int>(c.mode), control::name(c.mode),
                       c.fuel_on ? 1 : 0, c.engine_speed_rad_s * units::rad_s_to_rpm, c.engine_torque_nm,
                       c.generator_speed_rad_s * units::rad_s_to_rpm, c.generator_torque_nm,
                       c.traction_motor_speed_rad_s * units::rad_s_to_rpm, c.traction_motor_torque_nm, c.brake_nm,
                       c.fuel_g_s, c.generator_electric_w / 1000.0, c.traction_motor_electric_w / 1000.0,
                       c.battery_power_w / 1000.0, p.soc_start, p.soc_end);
  }
  return out;
}

}  // namespace hevsim::optimal
