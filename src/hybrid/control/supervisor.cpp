#include "hybrid/control/supervisor.h"

#include <algorithm>

namespace hevsim::control {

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
  const bool wants_engine =
      in.pedal >= 0.999 || !soc_ok || v > cal_.electric.max_speed_m_s(in.pedal, s.electric_max_speed_hint);
  switch (s.engine_state) {
    case EngineState::off:
      if (standstill && (in.pedal > 0.0 || !soc_ok))
        s.electric_mode = (in.pedal > cal_.electric.mode_1_pedal_min || !soc_ok) ? 0 : 1;
      if (wants_engine || !s.electric_allowed) s.engine_state = EngineState::cranking;
      break;
    case EngineState::cranking:
      if (in.engine_rad_s >= plant_.engine_firing_rad_s) {
        s.engine_state = EngineState::running;
        s.electric_allowed = false;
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
      } else if (s.electric_allowed && !wants_engine && in.soc > cal_.electric.soc_min + cal_.electric.soc_stop_margin &&
                 tmode != 2) {
        s.engine_state = EngineState::stopping;
        s.electric_mode = std::min(tmode, 1);
      }
      break;
    case EngineState::stopping:
      if (wants_engine)
        s.engine_state = in.engine_rad_s >= plant_.engine_firing_rad_s ? EngineState::running : EngineState::cranking;
      else if (in.engine_held) s.engine_state = EngineState::off;
      break;
  }
  d.engine_state = s.engine_state;
  return d;
}

}  // namespace hevsim::control
