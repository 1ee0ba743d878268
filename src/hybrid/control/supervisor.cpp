#include "hybrid/control/supervisor.h"

#include <algorithm>

#include "hybrid/control/torque_split.h"

namespace hevsim::control {

Supervisor::Supervisor(const PlantFigures& plant, const ControlCalibration& cal)
    : plant_(plant), cal_(cal), hybrid_bound_nm_(control::hybrid_wheel_bound_nm(plant)) {}

SupervisorDecision Supervisor::step(SupervisorState& s, const SupervisorInputs& in) const {
  SupervisorDecision d;
  const double v = in.speed_m_s;
  const bool standstill = in.standstill;
  const int tmode = in.transmission_mode;

  // Pedal interpretation.
  if (in.pedal >= 0.999 && v < cal_.variogram.max_performance_below_m_s) s.max_performance = true;
  if (in.pedal < 0.999) s.max_performance = false;
  d.effective_pedal = s.max_performance ? 1.1 : std::clamp(in.pedal, 0.0, 1.0);
  d.max_performance = s.max_performance;

  // Electric propulsion and engine start/stop.
  if (standstill || (in.pedal <= 0.0 && v < cal_.electric.reentry_speed_m_s)) s.electric_allowed = true;
  const bool soc_ok = in.soc > cal_.electric.soc_min;
  // Full pedal with the engine off: where the electric drive (both machines) asks more at the
  // wheels than hybrid mode 1 can give at all (the generator, holding the engine speed, adds only
  // its reaction of the engine's torque), the engine waits until the electric drive falls short of
  // its demand and below that bound (the battery's discharge bound or the machines' limits cut it
  // as the speed rises), or the pedal's electric speed is passed, as at any pedal.
  const bool full_pedal = in.pedal >= 0.999;
  const bool urgent =
      !soc_ok || (full_pedal && !(s.engine_state == EngineState::off && s.electric_allowed &&
                                  in.electric_demand_nm > hybrid_bound_nm_ &&
                                  !(in.electric_short && in.electric_wheel_nm <= hybrid_bound_nm_)));
  const double electric_max_m_s = cal_.electric.max_speed_m_s(in.pedal, s.electric_max_speed_hint);
  const bool wants_engine = urgent || v > electric_max_m_s;
  // A running engine stops only a margin below the line (no stop and restart about it).
  const bool may_go_electric = !urgent && v < electric_max_m_s - cal_.electric.stop_speed_margin_m_s;
  if (s.engine_state == EngineState::running) s.run_s += in.dt_s;
  if (s.engine_state == EngineState::off) s.off_s += in.dt_s;
  const bool may_stop = s.run_s >= cal_.start.min_run_s;
  const bool may_start = urgent || s.off_s >= cal_.start.min_off_s;
  switch (s.engine_state) {
    case EngineState::off:
      // The take-off's electric mode (thesis 4.4.2), kept until hybrid propulsion: read at rest
      // on the pedal the driver has put down (rising slower than the choice's rate) and held
      // from then; until then, on the pedal of the moment.
      if (!standstill || in.pedal <= 0.0) s.takeoff_chosen = false;
      if (standstill && (in.pedal > 0.0 || !soc_ok) && !s.takeoff_chosen) {
        s.electric_mode = (in.pedal > cal_.electric.mode_1_pedal_min || !soc_ok) ? 0 : 1;
        s.takeoff_chosen = in.pedal > 0.0 && in.pedal - s.last_pedal <= cal_.electric.choice_pedal_rate_per_s * in.dt_s;
      }
      if ((wants_engine || !s.electric_allowed) && may_start) s.engine_state = EngineState::cranking;
      break;
    case EngineState::cranking:
      if (in.engine_rad_s >= plant_.engine_firing_rad_s) {
        s.engine_state = EngineState::running;
        s.electric_allowed = false;
        s.run_s = 0.0;
        s.running_up = true;
        d.engine_fired = true;
      }
      break;
    case EngineState::running:
      if (in.engine_rad_s < 0.5 * plant_.engine_firing_rad_s) {
        // Dragged down to (nearly) rest: it stalled; crank it again.
        s.engine_state = EngineState::cranking;
      } else if (standstill && tmode == 1) {
        // Stopped in mode 2 with the engine running: no synchronous way back to mode 1.
        // Stop the engine, shift at rest, start again in mode 1.
        s.engine_state = EngineState::stopping;
        s.electric_mode = 0;
      } else if (may_stop && s.electric_allowed && may_go_electric &&
                 in.soc > cal_.electric.soc_min + cal_.electric.soc_stop_margin && tmode != 2) {
        s.engine_state = EngineState::stopping;
        s.electric_mode = std::min(tmode, 1);
      }
      break;
    case EngineState::stopping:
      if (wants_engine) {
        // Fuelled again while let down: a start, with its minimum run time.
        s.engine_state = in.engine_rad_s >= plant_.engine_firing_rad_s ? EngineState::running : EngineState::cranking;
        s.run_s = 0.0;
      } else if (in.engine_held) {
        s.engine_state = EngineState::off;
        s.off_s = 0.0;
      }
      break;
  }
  // Latched until the engine first reaches idle: at low speed its set point is idle, and a
  // condition on the speed alone would switch the charging on and off about it.
  if (s.engine_state != EngineState::running || in.engine_rad_s >= plant_.engine_idle_rad_s) s.running_up = false;
  d.running_up = s.running_up;
  d.engine_state = s.engine_state;
  s.last_pedal = in.pedal;
  return d;
}

}  // namespace hevsim::control
