#pragma once
// The operating modes and engine states the control unit reports (and the time series records).
namespace hevsim::control {

enum class OperatingMode : int { electric_1 = 0, electric_2 = 1, hybrid_1 = 2, hybrid_2 = 3, lockup = 4 };
inline constexpr int operating_mode_count = 5;
const char* name(OperatingMode m);

enum class EngineState : int { off = 0, cranking = 1, running = 2, stopping = 3 };
const char* name(EngineState s);

}  // namespace hevsim::control
