#include "hybrid/control/strategy_parts.h"

#include <algorithm>

namespace hevsim::control {

StrategyParts::StrategyParts(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                             const MachineMaps* maps)
    : plant_(plant), cal_(cal), supervisor_(plant, cal), energy_(plant, cal), split_(plant, cal, variogram, maps) {}

void StrategyParts::initial_state(StrategyState& s, bool engine_running, int transmission_mode) const {
  s.supervisor.engine_state = engine_running ? EngineState::running : EngineState::off;
  s.supervisor.electric_mode = std::min(transmission_mode, 1);
  s.supervisor.electric_allowed = !engine_running;
}

}  // namespace hevsim::control
