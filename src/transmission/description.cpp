#include "transmission/description.h"

#include "io/error.h"
#include "io/toml_reader.h"

namespace hevsim::transmission {

using io::TomlReader;

const char* role_name(Role r) {
  switch (r) {
    case Role::engine: return "engine";
    case Role::generator: return "generator";
    case Role::traction_motor: return "traction_motor";
    case Role::wheels: return "wheels";
    case Role::none: break;
  }
  return "none";
}

const char* mode_role_name(ModeRole r) {
  switch (r) {
    case ModeRole::input_split: return "input_split";
    case ModeRole::compound_split: return "compound_split";
    case ModeRole::lockup: return "lockup";
    case ModeRole::none: break;
  }
  return "none";
}

namespace {

std::string where_of(const TomlReader& t, std::string_view key) {
  return io::where(t.file(), t.line_of(key), t.key_path(key));
}

std::vector<TomlReader> optional_tables(TomlReader& r, std::string_view key) {
  if (!r.has(key)) return {};
  return r.tables(key);
}

Role read_role(TomlReader& t) {
  if (!t.has("role")) return Role::none;
  const auto s = t.choice("role", {"engine", "generator", "traction_motor", "wheels"});
  if (s == "engine") return Role::engine;
  if (s == "generator") return Role::generator;
  if (s == "traction_motor") return Role::traction_motor;
  return Role::wheels;
}

ModeRole read_mode_role(TomlReader& t) {
  if (!t.has("role")) return ModeRole::none;
  const auto s = t.choice("role", {"input_split", "compound_split", "lockup"});
  if (s == "input_split") return ModeRole::input_split;
  if (s == "compound_split") return ModeRole::compound_split;
  return ModeRole::lockup;
}

constexpr long long min_teeth = 5, max_teeth = 500;

TransmissionDescription read(TomlReader& r) {
  TransmissionDescription d;
  d.file = r.file();
  d.name = r.string("name");
  if (auto s = r.optional_table("shift")) {
    d.sync_tolerance_rad_s = s->number("sync_tolerance_rad_s", io::between(0, 100));
    d.sync_tolerance_relative = s->number("sync_tolerance_relative", io::fraction);
    d.shift_time_s = s->number_or("shift_time_s", 0.0, io::between(0, 2));
    s->finish();
  }
  for (auto& t : r.tables("member")) {
    MemberDesc m;
    m.where = where_of(t, "name");
    m.name = t.string("name");
    m.symbol = t.string_or("symbol", m.name);
    m.inertia_kgm2 = t.number("inertia_kgm2", io::between(0, 1000));  // up to a truck's wheels
    m.role = read_role(t);
    t.finish();
    d.members.push_back(std::move(m));
  }
  for (auto& t : optional_tables(r, "planetary")) {
    PlanetaryDesc p;
    p.where = where_of(t, "name");
    p.name = t.string("name");
    p.sun = t.string("sun");
    p.ring = t.string("ring");
    p.carrier = t.string("carrier");
    // Tooth counts of real gears: 5 (a pinion) to 500 (a large ring gear).
    p.z_sun = t.integer("z_sun", min_teeth, max_teeth);
    p.z_ring = t.integer("z_ring", min_teeth, max_teeth);
    if (p.z_ring <= p.z_sun)
      t.fail("z_ring", "expected more ring teeth than sun teeth (z_sun = " + std::to_string(p.z_sun) +
                           "), found " + std::to_string(p.z_ring));
    t.finish();
    d.planetaries.push_back(std::move(p));
  }
  for (auto& t : optional_tables(r, "mesh")) {
    MeshDesc m;
    m.where = where_of(t, "name");
    m.name = t.string("name");
    m.a = t.string("a");
    m.b = t.string("b");
    const bool teeth = t.has("z_a") || t.has("z_b");
    if (teeth == t.has("ratio_a_over_b"))
      t.fail(teeth ? "ratio_a_over_b" : "name",
             "expected either tooth counts z_a and z_b (an external mesh) or ratio_a_over_b, not both or neither");
    if (teeth) {
      m.z_a = t.integer("z_a", min_teeth, max_teeth);
      m.z_b = t.integer("z_b", min_teeth, max_teeth);
      m.ratio_a_over_b = static_cast<double>(m.z_b) / static_cast<double>(m.z_a);
      m.reverses = true;
    } else {
      m.ratio_a_over_b = t.number("ratio_a_over_b", io::between(0.01, 100));
      m.reverses = t.boolean_or("reverses", true);
    }
    t.finish();
    d.meshes.push_back(std::move(m));
  }
  for (auto& t : optional_tables(r, "clutch")) {
    ClutchDesc c;
    c.where = where_of(t, "name");
    c.name = t.string("name");
    c.symbol = t.string_or("symbol", c.name);
    c.a = t.string("a");
    c.b = t.string("b");
    t.finish();
    d.clutches.push_back(std::move(c));
  }
  for (auto& t : optional_tables(r, "brake")) {
    ClutchDesc c;
    c.where = where_of(t, "name");
    c.name = t.string("name");
    c.symbol = t.string_or("symbol", c.name);
    c.a = t.string("member");
    c.is_brake = true;
    t.finish();
    d.clutches.push_back(std::move(c));
  }
  if (auto t = r.optional_table("one_way_clutch")) {
    OneWayClutchDesc o;
    o.where = where_of(*t, "member");
    o.name = t->string_or("name", "one_way_clutch");
    o.member = t->string("member");
    t->finish();
    d.one_way_clutch = std::move(o);
  }
  for (auto& t : optional_tables(r, "drag")) {
    DragDesc g;
    g.where = where_of(t, "member");
    g.member = t.string("member");
    // Drag of a transmission member: at most 1 kN m (losses, not brakes), speeds up to 5000 rad/s.
    g.smoothing_rad_s = t.number("smoothing_rad_s", io::Range{0, 100, true, false});
    if (t.has("speed_rad_s") || t.has("torque_nm")) {
      g.speed_rad_s = t.numbers("speed_rad_s", io::between(0, 5000));
      g.torque_nm = t.numbers("torque_nm", io::between(0, 1000));
      if (g.speed_rad_s.size() != g.torque_nm.size() || g.speed_rad_s.size() < 2)
        t.fail("torque_nm", "expected as many values as speed_rad_s (at least 2)");
      for (std::size_t i = 1; i < g.speed_rad_s.size(); ++i)
        if (!(g.speed_rad_s[i] > g.speed_rad_s[i - 1])) t.fail("speed_rad_s", "expected strictly increasing speeds");
    } else {
      g.constant_nm = t.number_or("constant_nm", 0.0, io::between(0, 1000));
      g.linear_nm_per_rad_s = t.number_or("linear_nm_per_rad_s", 0.0, io::between(0, 10));
      g.quadratic_nm_per_rad_s2 = t.number_or("quadratic_nm_per_rad_s2", 0.0, io::between(0, 0.1));
    }
    t.finish();
    d.drags.push_back(std::move(g));
  }
  for (auto& t : r.tables("mode")) {
    ModeDesc m;
    m.where = where_of(t, "name");
    m.name = t.string("name");
    m.description = t.string_or("description", "");
    m.where_engaged = where_of(t, "engaged");
    m.engaged = t.strings("engaged");
    m.where_free = where_of(t, "free");
    m.free = t.strings("free");
    m.where_role = where_of(t, "role");
    m.role = read_mode_role(t);
    for (const auto& other : d.modes)
      if (m.role != ModeRole::none && other.role == m.role)
        throw io::DataError(m.where_role + ": role \"" + mode_role_name(m.role) + "\" already belongs to mode \"" +
                            other.name + "\" (" + other.where + "): each role names one mode");
    t.finish();
    d.modes.push_back(std::move(m));
  }
  r.finish();
  return d;
}

}  // namespace

TransmissionDescription load_description(const std::filesystem::path& file) {
  auto r = TomlReader::open(file);
  return read(r);
}

TransmissionDescription parse_description(const std::string& text, const std::filesystem::path& file) {
  auto r = TomlReader::parse(text, file);
  return read(r);
}

VehicleTransmissionRef read_vehicle_transmission(const std::filesystem::path& vehicle_toml) {
  // Deliberately no finish(): this reads two keys of a file whose format belongs to the
  // vehicle loader, which does the strict check.
  auto r = TomlReader::open(vehicle_toml);
  VehicleTransmissionRef v;
  v.vehicle_file = vehicle_toml;
  v.transmission_file = r.file_path("transmission");
  if (r.has("body")) {
    auto body = r.table("body");
    if (body.has("wheel_radius_m")) v.wheel_radius_m = body.number("wheel_radius_m", io::between(0.1, 2));
  }
  return v;
}

}  // namespace hevsim::transmission
