#pragma once
// The forward-facing step loop of a conventional car, in the hybrid's order (simulation.h):
//   1. sensors: engine, clutch-input and wheel speeds from the transmission state;
//   2. (the caller's driver has given pedal and brake);
//   3. control (conventional/control.h): gear lever, clutch phase, clutch torque, throttle
//      and idle governor; friction brake = brake pedal x the body's maximum brake torque;
//   4. the lever and the clutch on the transmission: releasing the clutch, or moving the
//      lever (the synchroniser brings the input shaft to the new gear's speed), projects the
//      speeds onto the new mode with the inertia metric (the impulse's loss is recorded);
//   5. limits: the engine's full-load and motoring torque (fuel cut-off on overrun);
//   6. transmission dynamics with the engine, alternator, clutch friction (while slipping:
//      -T_c on "engine", +T_c on "input", T_c = c sign(w_engine - w_input)), road-load and
//      brake torques; the clutch locks (projection) when its slip crosses zero or is within
//      the gearbox's synchronous tolerance;
//   7. integrate the engine's thermal state; energy audit.
// No traction battery: soc() stays at the initial value (delta SOC = 0), and there is no
// regenerative braking. The 300 W electrical load is driven by the alternator from the
// crankshaft: its loss is booked as generator_loss_j, the electrical load as auxiliary_j.
// The clutch's slip loss and the synchroniser and lock-up impulses are engagement_loss_j.
// The step allocates nothing.
#include <array>

#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "conventional/control.h"
#include "conventional/vehicle.h"
#include "conventional/sample.h"
#include "sim/run.h"

namespace hevsim::conventional {

// Everything that changes during a conventional car's run, apart from the vehicle: the
// transmission's and the engine's states, the control's state, the last step's readings and the
// running totals. Copying it takes a snapshot; assigning it back resumes the run bit for bit.
struct ConventionalRunState {
  const RegulatedGears* regulated = nullptr;  // the cycle's regulated gear table, if any
  transmission::TransmissionState transmission;
  components::EngineState engine;
  ConventionalControlState control;
  // The last step: what the recorded sample shows, and what the next step measures.
  transmission::MemberVector applied_nm;
  transmission::StepResult step;
  ConventionalOutputs control_out;
  components::EngineOutput engine_out;
  driver::DriverCommand command;
  double soc = 0, acceleration_m_s2 = 0, grade = 0, brake_nm = 0, alternator_nm = 0, clutch_nm = 0;
  // Totals beyond sim::RunTotals.
  double kinetic_energy_start_j = 0, max_engine_rad_s = 0, clutch_slip_j = 0, impulse_j = 0;
  int clutch_locks = 0;
  std::array<double, kMaxGears + 1> gear_time_s{};  // clutch locked in gear k (1 .. n), open or slipping (0)
  sim::RunTotals totals;
};

class ConventionalSimulation {
 public:
  using Sample = conventional::Sample;

  ConventionalSimulation(const ConventionalVehicle& vehicle, const sim::InitialState& initial);

  // The regulated gear table of a cycle of this name applies, if the calibration has one.
  void set_cycle(const cycle::DriveCycle& cycle);
  void step(const driver::DriverCommand& command, double grade, double dt_s);

  double time_s() const { return run_.totals.time_s; }
  double speed_m_s() const;
  double acceleration_m_s2() const { return run_.acceleration_m_s2; }
  double soc() const { return run_.soc; }
  double engine_temp_c() const { return run_.engine.coolant_temp_c; }
  const sim::RunTotals& totals() const { return run_.totals; }
  // Time in each gear with the clutch locked, then with it open or slipping, named as in the
  // summary.
  std::vector<std::pair<std::string, double>> mode_time_s() const;
  sim::EnergyAudit audit() const;
  Sample sample(double target_speed_m_s) const;
  const ConventionalVehicle& vehicle() const { return v_; }
  // The run's state, to copy (a snapshot) and to restore (resume from the snapshot).
  const ConventionalRunState& state() const { return run_; }
  void restore(const ConventionalRunState& snapshot) { run_ = snapshot; }

  int gear() const { return v_.gear_of(run_.transmission.mode); }
  bool clutch_engaged() const { return v_.clutch_engaged_in(run_.transmission.mode); }
  const ConventionalOutputs& control_outputs() const { return run_.control_out; }
  double engine_speed_rad_s() const { return run_.transmission.speed_rad_s(ie_); }
  double max_engine_speed_rad_s() const { return run_.max_engine_rad_s; }
  double clutch_slip_loss_j() const { return run_.clutch_slip_j; }
  bool regulated() const { return run_.regulated != nullptr; }
  nlohmann::json details_json() const;
  // The drivability meter's view (sim/drivability.h): the engine runs the whole run (no start
  // nor stop; a fuel cut-off on overrun is not a stop), no lock-up nor controlled loops.
  sim::DrivabilityScope drivability_scope() const { return {}; }
  sim::DrivabilityReading drivability_reading() const;

 private:
  // What the time series and the drivability meter read alike of the driveline.
  sim::DrivelineReading driveline(double target_speed_m_s) const;
  double project(std::size_t mode);  // returns the kinetic-energy loss

  const ConventionalVehicle& v_;
  ConventionalControl control_;  // parameters only: its state is the run's
  Eigen::Index ie_, iin_, iw_;
  ConventionalRunState run_;
};

// A drive cycle on a conventional car: the same driver, trace following, summary and time
// series as the hybrid's run_cycle (one shared template, sim/run.h).
sim::RunResult run_cycle(const ConventionalVehicle& vehicle, const cycle::DriveCycle& cycle, const sim::RunOptions& options);

}  // namespace hevsim::conventional
