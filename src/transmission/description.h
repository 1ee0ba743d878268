#pragma once
// The data source of a transmission: a plain description of its members, gear sets,
// meshes, clutches, brakes, one-way clutch, drag curves and modes, read from TOML.
//
// Input : a TOML file (format documented in data/vehicles/reference-hev/pergear.toml).
// Output: TransmissionDescription, a passive value. Reading is strict (io::TomlReader:
//         every table finish()ed, so unknown keys are errors naming file:line:key).
//         Structural checks that need the whole description (unknown member names,
//         duplicate names, ring teeth not above sun teeth, rank of each mode) are done
//         by the model, Transmission, which reports them with the `where` recorded here.
// No physics here: the model class never parses a file (Chrono's layering).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hevsim::transmission {

// What a member is to the rest of the vehicle; the simulation finds its inputs by role.
enum class Role { none, engine, generator, traction_motor, wheels };
const char* role_name(Role r);

struct MemberDesc {
  std::string name;        // unique, used by every other element
  std::string symbol;      // the thesis' symbol ("1", "6", "out", ...), for reports
  double inertia_kgm2 = 0; // the member's own inertia; components add theirs at run time
  Role role = Role::none;
  std::string where;       // "file:line: key" for error messages
};

// drag_nm(w) = -s(w) * (constant_nm + linear_nm_per_rad_s*|w| + quadratic_nm_per_rad_s2*w^2)
// or, when a table is given, -s(w) * table(|w|) (linear extrapolation), where
// s(w) = tanh(w / smoothing_rad_s) replaces sign(w) so the drag is smooth through zero
// speed and a member at rest feels no drag (no chatter, no creep).
struct DragDesc {
  std::string member;
  double constant_nm = 0;
  double linear_nm_per_rad_s = 0;
  double quadratic_nm_per_rad_s2 = 0;
  double smoothing_rad_s = 1.0;
  std::vector<double> speed_rad_s, torque_nm;  // optional table instead of the polynomial
  std::string where;
};

// Willis relation: z_sun*w_sun + z_ring*w_ring = (z_sun + z_ring)*w_carrier.
struct PlanetaryDesc {
  std::string name, sun, ring, carrier;
  long long z_sun = 0, z_ring = 0;
  std::string where;
};

// A fixed speed ratio between two members: w_a / w_b = -ratio_a_over_b when `reverses`
// (an external mesh by tooth counts: ratio = z_b / z_a), +ratio_a_over_b otherwise
// (a chain, or a gear pair with an idler given by its ratio).
struct MeshDesc {
  std::string name, a, b;
  long long z_a = 0, z_b = 0;      // 0 when given by a ratio
  double ratio_a_over_b = 0;       // |w_a / w_b|
  bool reverses = true;
  std::string where;
};

// A clutch locks a to b (w_a = w_b); a brake grounds a member (w = 0, b empty).
struct ClutchDesc {
  std::string name, symbol, a, b;
  bool is_brake = false;
  std::string where;
};

struct OneWayClutchDesc {
  std::string name, member;  // w_member >= 0
  std::string where;
};

// What a mode is for, read by the control strategies (none: a mode no strategy asks for by
// role, e.g. a conventional gearbox's gears, named by the gearbox's own convention).
enum class ModeRole { none, input_split, compound_split, lockup };
const char* mode_role_name(ModeRole r);

struct ModeDesc {
  std::string name, description;
  ModeRole role = ModeRole::none;
  std::vector<std::string> engaged;  // clutch and brake names
  std::vector<std::string> free;     // member names chosen as free coordinates
  std::string where, where_engaged, where_free, where_role;
};

struct TransmissionDescription {
  std::string name;
  std::filesystem::path file;
  std::vector<MemberDesc> members;
  std::vector<PlanetaryDesc> planetaries;
  std::vector<MeshDesc> meshes;
  std::vector<ClutchDesc> clutches;  // clutches and brakes, file order
  std::optional<OneWayClutchDesc> one_way_clutch;
  std::vector<DragDesc> drags;
  std::vector<ModeDesc> modes;
  // A shift may engage a clutch when |w_a - w_b| <= max(abs, relative * max(|w_a|, |w_b|)).
  double sync_tolerance_rad_s = 1.0;
  double sync_tolerance_relative = 0.002;
  // How long a shift between two modes keeps both modes' clutches closed (the mode engaging
  // both, see Transmission::overlap_mode) before the offgoing one opens; 0: shifts are instant.
  double shift_time_s = 0.0;
};

// Reads a transmission file strictly. Throws io::DataError naming file:line:key.
TransmissionDescription load_description(const std::filesystem::path& file);
TransmissionDescription parse_description(const std::string& text, const std::filesystem::path& file);

// The two things the transmission needs from a vehicle.toml (read with a minimal parse:
// the full vehicle loader belongs to the vehicle library): the `transmission` file named
// relative to the vehicle file, and [body] wheel_radius_m when present.
struct VehicleTransmissionRef {
  std::filesystem::path vehicle_file;
  std::filesystem::path transmission_file;
  std::optional<double> wheel_radius_m;
};
VehicleTransmissionRef read_vehicle_transmission(const std::filesystem::path& vehicle_toml);

}  // namespace hevsim::transmission
