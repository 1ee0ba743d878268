#pragma once
// The optimal fuel bound of a drive cycle: backward dynamic programming over the cycle for the
// least fuel that ends with the battery where it started (issue 19, first part).
//
// Problem. Stages are the cycle's own sample intervals [t_k, t_k+1] (1 s for the shipped
// cycles). The state is the battery's SOC on a uniform grid, the mode clutch engaged (mode 1's
// or mode 2's: two layers of the grid) and, with a fuel cost per engine start,
// GridSettings::engine_start_g > 0, whether the engine was fuelled in the stage before (two
// layers more; the car starts with the engine off, in mode 1), or with engine_speed_bins > 0 the
// engine's speed bin of the stage before (at rest or one of the bins: 2 x (bins + 1) layers; a
// change of layer costs Solver's trans: the start cost and the driveline's kinetic energy change,
// a stop giving nothing back); the controls are the operating
// mode (electric 1 and 2: modes 1 and 2 with the one-way clutch holding the engine; hybrid 1
// and 2: the power-split modes, engine speed free; lock-up), the engine's speed and torque
// (fuelled, or dragged without fuel in lock-up) and, while the car decelerates, the share of
// the braking left to the friction brake. Per stage the car's speed is the mean of the
// interval's end speeds, its acceleration their difference over the step (so that the
// kinetic energy the stages ask for sums exactly to the cycle's), the grade the ends' mean.
//
// Quasi-static model (the forward model's components, not a copy of them):
//   * the transmission: the vehicle's own transmission::Transmission, its kinematic map T and
//     reflected inertia M = T' J T per mode (J with the engine, rotors, wheels and the vehicle
//     m r^2, as HybridVehicle adds them), and its drag torques at the member speeds; the
//     generalised torques balance T' (tau + drag) = M qdot with qdot = (a / r, 0): the wheels'
//     coordinate accelerates with the car, the engine's does not within a stage; between
//     stages, with GridSettings::engine_speed_bins > 0, the engine's speed bin of the stage
//     before is in the state and a change of it costs the driveline's kinetic energy change
//     through the machines (a start or a stop too); otherwise the changes are free;
//   * the machines' torques follow from that balance (two power-split modes: two equations,
//     two machine torques; one equation and two machines, as in the electric modes, at rest or
//     in lock-up: the generator's torque on a grid of `split_points`, the pair drawing the
//     least electric power kept); both within their peak torque limits and maximum speeds;
//   * electric modes need the one-way clutch's reaction >= 0 (the free variant's engine
//     equation must not turn the engine forward);
//   * engine: warm (the hot fuel map; no cold start), fuel rate at (speed, torque) between
//     0 and full load, idle to maximum speed; engine off is the electric modes (engine held)
//     or lock-up without fuel (dragged at its closed-throttle torque);
//   * battery: the terminal power is the machines' DC power plus the auxiliaries; the pack's
//     limits at the SOC (Battery's discharge and charge bounds: power, current, voltage,
//     matched load, SOC window) make a control infeasible, they do not clip it; the SOC moves
//     by the pack's current over the stage (Battery::solve, the coulombic efficiency on
//     charge), an explicit Euler step of Battery::advance.
//   * at rest (both ends of the stage at 0) the brake holds the wheels: only the engine's
//     equation remains (the engine may charge the battery through the generator in mode 1).
//   * the 1-2 shift needs its synchronous point (the engine at the wheels' speed over the
//     transmission's synchronous ratio, w6 = 0): a moving car in an electric mode (engine at
//     rest) keeps the mode clutch the stage before left engaged, as the forward model's electric
//     modes change only at rest; a power-split stage changes it only with the engine within a
//     step of the engine-speed grid of that point; lock-up only from mode 2's clutch; at rest
//     the clutches are free. The way to the synchronous speed is free (as any engine-speed
//     change), and there are no shift losses.
// Cost: fuel (g) over the cycle; terminal set SOC_N >= SOC_0 (the optimum ends at SOC_0: any
// surplus could have replaced fuel); SOC at least the grid's soc_min at every stage, and within
// the battery's window (its charge and discharge bounds).
//
// Cost-to-go interpolation (README "The optimal fuel bound"): linear between grid nodes;
// above the top node the top node's value (more charge is never worth less: the grid's top is
// a computational edge, and a hard one there would make the cost-to-go rise with SOC and forbid
// every control that charges from the top node), +inf below the bottom node (the SOC floor);
// the lower edge of the feasible region (the lowest SOC from which
// SOC_0 can still be reached at the end) is tracked exactly as a boundary line (Sundstrom and
// Guzzella's dpm): per stage the lowest SOC whose most-charging control still reaches the next
// stage's boundary (bisection), with its cost; between the boundary and the first node above
// it the cost-to-go is interpolated between the boundary's cost and that node's, so the grid
// does not round the feasible region up by a node per stage.
// Forward pass: from SOC_0, each stage's control is chosen again at the actual SOC against
// the interpolated cost-to-go (not read from the nodes' decisions), and the SOC is advanced
// exactly; the trajectory's fuel is the result.
//
// Pruning (exact under a monotone cost-to-go): per stage a control that burns no less fuel
// and draws no less battery power than another is dropped, when the other is feasible
// wherever it is (its power within the charge bound at every node). Nodes where the charge
// bound is below that threshold (at the top of the SOC window) use the full control set.
//
// Parallel over the SOC nodes (std::thread, contiguous blocks); each node's value depends only
// on the previous stage's, so the result is the same bit for bit for any thread count.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybrid/control/modes.h"
#include "cycle/drive_cycle.h"
#include "hybrid/vehicle.h"

namespace hevsim::optimal {

// The grid (data/optimal/default.toml, or a file of the same keys).
struct GridSettings {
  double soc_min = 0.3, soc_max = 0.85, soc_step = 0.001;
  int engine_speed_points = 60;   // idle ... maximum speed
  int engine_torque_points = 25;  // 0 ... full load at that speed
  int split_points = 21;          // generator torque where one equation leaves two machine torques
  int brake_fraction_points = 5;  // friction-brake share of a deceleration 0 ... 1 (engine off)
  // Fuel charged per engine start (g; 0: starts are free). Above 0 the engine's state (fuelled in
  // the stage before or not) joins the SOC in the DP's state; the car starts with it off.
  double engine_start_g = 0.0;
  // The engine's speed in the stage before, in engine_speed_bins bins of equal width from idle
  // to maximum speed (and at rest), joins the DP's state when above 0; a change of the engine's
  // speed between stages, or a start or a stop, then costs the change of the driveline's
  // kinetic energy at the wheels' speed there (the engine coordinate's reflected inertia and its
  // coupling with the wheels', at the bins' centres), through the machines at
  // inertia_efficiency each way (drawn / efficiency, returned x efficiency), in fuel at the
  // engine's best efficiency; a stop's energy is lost (let down on the engine's friction).
  // 0: speed changes, starts and stops are free.
  int engine_speed_bins = 0;
  double inertia_efficiency = 1.0;
  std::filesystem::path file;     // where they came from (empty: built in code, tests)
  nlohmann::json to_json() const;
};

GridSettings load_grid(const std::filesystem::path& file);
GridSettings parse_grid(const std::string& text, const std::filesystem::path& file);
std::filesystem::path default_grid_file();  // data/optimal/default.toml

struct SolveOptions {
  unsigned threads = 1;  // 0: all cores
  bool prune = true;     // exact pruning of dominated controls (off: every control, for tests)
};

// One control of one stage.
struct Control {
  double fuel_g_s = 0, battery_power_w = 0;  // battery: terminal power, > 0 discharging
  double engine_speed_rad_s = 0, engine_torque_nm = 0;
  double generator_speed_rad_s = 0, generator_torque_nm = 0;
  double traction_motor_speed_rad_s = 0, traction_motor_torque_nm = 0;
  double generator_electric_w = 0, traction_motor_electric_w = 0;
  double brake_nm = 0;  // friction brake at the wheels (>= 0)
  control::OperatingMode mode = control::OperatingMode::electric_1;
  bool fuel_on = false;
};

// A stage of the cycle, as the DP sees it.
struct Stage {
  double time_s = 0, dt_s = 0, speed_m_s = 0, accel_m_s2 = 0, grade = 0;
  bool at_rest = false;  // both ends at 0: the brake holds the wheels
};
std::vector<Stage> stages_of(const cycle::DriveCycle& c);

// The controls of a stage (the full set, before pruning). Thread-safe (read-only vehicle).
class ControlSet {
 public:
  ControlSet(const hybrid::HybridVehicle& vehicle, const GridSettings& grid);
  ~ControlSet();
  ControlSet(const ControlSet&) = delete;
  ControlSet& operator=(const ControlSet&) = delete;
  void controls(const Stage& s, std::vector<Control>& out) const;  // out is cleared first
  const hybrid::HybridVehicle& vehicle() const { return v_; }

 private:
  struct Variant;
  const hybrid::HybridVehicle& v_;
  GridSettings grid_;
  std::vector<Variant> variants_;
  void add_variant(control::OperatingMode op, std::size_t mode, bool held);
  void controls_of(const Variant& var, const Stage& s, std::vector<Control>& out) const;
};

struct TrajectoryPoint {
  Stage stage;
  Control control;
  double soc_start = 0, soc_end = 0;
};

struct Result {
  std::string vehicle, cycle;
  GridSettings grid;
  std::size_t soc_nodes = 0, stages = 0;
  double soc_step = 0;                 // the grid's actual step (the range divided evenly)
  double soc_start = 0, soc_end = 0;
  double fuel_g = 0;                   // the forward pass's trajectory (with its start costs)
  double cost_to_go_g = 0;             // the cost-to-go interpolated at SOC_0 (the backward pass's figure)
  double distance_m = 0, fuel_l_per_100km = 0, co2_g_per_km = 0;
  double battery_energy_change_kj = 0; // stored energy, end less start (>= 0: SOC_N >= SOC_0)
  double floor_g = 0;                  // physical floor (floor_fuel_g)
  int engine_starts = 0;               // off -> fuelled transitions of the trajectory (from off)
  double start_cost_g = 0;             // engine_start_g x starts (part of fuel_g)
  // With engine speed bins: the engine's speed changes, starts and stops, their driveline
  // kinetic energy through the machines as fuel at the engine's best efficiency (part of fuel_g).
  double inertia_cost_g = 0;
  double mean_controls = 0, mean_kept = 0;  // per stage: generated, kept after pruning
  unsigned threads = 1;
  double solve_s = 0;                  // wall time of the solve
  std::vector<double> cost_to_go_start;  // J_0 at the nodes (tests: thread-count identity)
  std::vector<TrajectoryPoint> trajectory;
  nlohmann::json to_json() const;
  std::string trajectory_csv() const;
};

// The DP. Throws io::DataError when SOC_0 or the grid is outside the battery's SOC window,
// or when no control sequence ends at SOC_0 from within the grid.
Result solve(const hybrid::HybridVehicle& vehicle, const cycle::DriveCycle& cycle, double soc_start,
             const GridSettings& grid, const SolveOptions& options = {});

// A floor no powertrain of this car can beat on the cycle: the road-load energy at the stages'
// mid speeds (aerodynamic, rolling, grade) plus the kinetic energy change of the car's mass and
// the auxiliaries' energy, all at the engine's best efficiency (the best of its hot fuel map
// between idle and maximum speed, 0 and full load), with lossless regeneration and storage.
double floor_fuel_g(const hybrid::HybridVehicle& vehicle, const cycle::DriveCycle& cycle);
// The engine's best efficiency (brake power over fuel power) and where.
struct BestPoint {
  double efficiency = 0, speed_rad_s = 0, torque_nm = 0;
};
BestPoint engine_best_point(const components::Engine& engine);

}  // namespace hevsim::optimal
