#pragma once
// The forward-facing step loop: driver -> control unit -> components -> transmission
// dynamics -> integration -> record, at a fixed step.
//
// Simulation::step() is the one place where the parts are wired together, in this order:
//   1. sensors: speeds from the transmission state, SOC, battery limits;
//   2. (the caller's driver has given pedal and brake);
//   3. control unit: torque requests, fuel, brake torque, wanted mode;
//   4. mode shift, if the wanted mode's clutches are synchronous (slip recorded);
//   5. limits: engine, machines, then the battery; a request the battery cannot meet
//      is cut back at the traction motor (then the generator), so that the electric bus
//      balances exactly;
//   6. transmission dynamics with engine, machine, road-load and brake torques; a step whose
//      machines draw more than the battery's bound at the speeds the step used is cut back
//      the same way and taken again;
//   7. integrate the engine's thermal state and the battery's SOC; energy audit.
// Scenarios drive it through one loop (sim/run_loop.h): run_cycle() with the driver model on
// a speed trace, the performance manoeuvres with their own pedal programmes, each with an
// observer for what it records. The step allocates nothing.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "hybrid/control/control_unit.h"
#include "hybrid/sample.h"
#include "hybrid/vehicle.h"
#include "sim/energy_audit.h"
#include "sim/run.h"

namespace hevsim::hybrid {

// Everything that changes during a hybrid run, apart from the vehicle: the transmission's
// state, the components' states, the control unit's state, the last step's readings and the
// running totals. Copying it takes a snapshot; assigning it back resumes the run bit for bit.
struct HybridRunState {
  transmission::TransmissionState transmission;
  components::EngineState engine;
  components::BatteryState battery;
  components::Machine::Lookup generator, traction_motor;
  control::ControlState control;
  // The last step: what the recorded sample shows, and what the next step measures.
  transmission::MemberVector applied_nm;
  transmission::StepResult step;
  control::ControlOutputs control_out;
  components::EngineOutput engine_out;
  double engine_out_rad_s = 0;  // the engine speed engine_out was evaluated at (the step's start)
  components::MachineOutput generator_out, traction_motor_out;
  components::BatteryOutput battery_out;
  driver::DriverCommand command;
  double acceleration_m_s2 = 0, grade = 0;
  control::EngineState last_engine_state = control::EngineState::off;
  // The last transmission step stood still (speeds zero before and after, the same mode and
  // holds): its inputs, to repeat it without solving.
  struct Rest {
    bool at_rest = false, engine_held = false;
    std::size_t mode = 0;
    double step_s = 0, brake_nm = 0;
  } rest;
  // A 1-2 shift in progress (HybridVehicle::shift_overlap): the transmission in the mode with both
  // modes' clutches closed, since elapsed_s; `from` the mode it left (what the control unit sees
  // until the offgoing clutch opens), `to` the mode it goes to.
  struct Shift {
    bool active = false;
    std::size_t from = 0, to = 0;
    double elapsed_s = 0;
  } shift;
  bool overlap_step = false;  // the last step ran in a shift's overlap (the sample's shift_overlap)
  double takeoff_stall_s = 0;  // the hill hold's present time against full pedal
  sim::RunTotals totals;
  std::array<double, control::operating_mode_count> mode_time_s{};
  double kinetic_energy_start_j = 0;
};

// One run of a hybrid vehicle. The vehicle is read only (many simulations may share it, in any
// threads); the run's state is this object's.
class Simulation {
 public:
  using Sample = hybrid::Sample;

  Simulation(const HybridVehicle& vehicle, const sim::InitialState& initial);
  Simulation(const Simulation&) = delete;  // the machine maps refer to this run's state
  Simulation& operator=(const Simulation&) = delete;

  // One step of length dt_s with the driver's pedals, on a road of the given grade.
  void step(const driver::DriverCommand& command, double grade, double dt_s);

  double time_s() const { return run_.totals.time_s; }
  double speed_m_s() const { return run_.transmission.speed_rad_s(iw_) * v_.body().wheel_radius_m; }
  double acceleration_m_s2() const { return run_.acceleration_m_s2; }
  double soc() const { return run_.battery.soc; }
  double engine_temp_c() const { return run_.engine.coolant_temp_c; }
  const sim::RunTotals& totals() const { return run_.totals; }
  // Time in each operating mode of the control unit, named as in the summary.
  std::vector<std::pair<std::string, double>> mode_time_s() const;
  const control::ControlOutputs& control_outputs() const { return run_.control_out; }
  int transmission_mode() const;  // 1, 2, 3 (during a shift's overlap, the mode it left)
  // Closes the audit (kinetic energy change) up to now.
  sim::EnergyAudit audit() const;
  // The last step as a time-series sample (target speed is the caller's).
  Sample sample(double target_speed_m_s) const;
  const HybridVehicle& vehicle() const { return v_; }
  // The drivability meter's view (sim/drivability.h).
  sim::DrivabilityScope drivability_scope() const;
  sim::DrivabilityReading drivability_reading() const;

  // The run's state, to copy (a snapshot) and to restore (resume from the snapshot).
  const HybridRunState& state() const { return run_; }
  void restore(const HybridRunState& snapshot) { run_ = snapshot; }

 private:
  // A shift's overlap that has lasted `elapsed_s` at the end of a step of `h` is over (the shift
  // time resolved to the nearest step): the clutch not wanted opens at that step's end.
  bool overlap_time_up(double elapsed_s, double h) const { return elapsed_s + 0.5 * h >= v_.shift_time_s(); }
  // What the time series and the drivability meter read alike of the driveline.
  sim::DrivelineReading driveline(double target_speed_m_s) const;
  const HybridVehicle& v_;
  HybridRunState run_;
  ComponentMaps maps_;  // the machines with this run's lookup memory
  Eigen::Index ie_, ig_, it_, iw_;
};


sim::RunResult run_cycle(const HybridVehicle& vehicle, const cycle::DriveCycle& cycle, const sim::RunOptions& options);

}  // namespace hevsim::hybrid
