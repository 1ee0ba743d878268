// The data format: strict reading, refused descriptions, another layout (a manual
// gearbox), and the minimal read of a vehicle.toml.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "numerics/units.h"
#include "testing/test_files.h"
#include "transmission/figures.h"
#include "transmission/transmission.h"

using namespace hevsim::transmission;
using hevsim::testing::error_of;

namespace {

const std::string kPergear = std::string(HEVSIM_TEST_DATA_DIR) + "/vehicles/reference-hev/pergear.toml";

std::string pergear_text() {
  std::ifstream f(kPergear);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

std::string error_for(const std::string& text) {
  return error_of([&] { Transmission t(parse_description(text, "bad.toml")); });
}

void expect_has(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected to contain: " << part;
}

}  // namespace

TEST(TransmissionData, ShippedPergearLoads) {
  const auto t = Transmission::load(kPergear);
  EXPECT_EQ(t.member_count(), 9u);
  EXPECT_EQ(t.mode_count(), 4u);
  EXPECT_EQ(t.engine(), t.member_index("ice"));
  EXPECT_EQ(t.role_index(Role::wheels), t.member_index("wheels"));
}

// The 1-2 shift passes through C71 and C22 both closed (thesis 4.4.4: the clutches take a time
// to move): one degree of freedom, at the very ratio where C22 is synchronous in mode 1 and
// C71 in mode 2, so that engaging one and then opening the other moves no speed. Lock-up adds
// B71 to mode 2's C22: no third mode to pass through.
TEST(TransmissionData, TheOneTwoShiftsOverlapIsTheSynchronousFixedRatio) {
  const auto t = Transmission::load(kPergear);
  const auto m1 = t.mode_index("mode_1"), m2 = t.mode_index("mode_2"), m3 = t.mode_index("mode_3");
  const auto both = t.overlap_mode(m1, m2);
  ASSERT_EQ(both, t.mode_index("mode_1_2"));
  EXPECT_EQ(t.overlap_mode(m2, m1), both);
  EXPECT_EQ(t.overlap_mode(m2, m3), npos);
  EXPECT_EQ(t.degrees_of_freedom(both), 1u);
  const double sync = t.synchronous_itot(m1, m2);
  EXPECT_NEAR(t.member_ratio(both, t.wheels(), t.engine()), sync, 1e-12 * sync);
  // Its speeds satisfy both modes' constraints: leaving it for either is a release.
  const auto w = t.speeds_given(both, false, {{t.engine(), 200.0}});
  EXPECT_LT((t.constraint_matrix(m1) * w).cwiseAbs().maxCoeff(), 1e-10 * w.cwiseAbs().maxCoeff());
  EXPECT_LT((t.constraint_matrix(m2) * w).cwiseAbs().maxCoeff(), 1e-10 * w.cwiseAbs().maxCoeff());
  for (auto to : {m1, m2}) {
    auto s = t.make_state(both, false, w);
    const auto r = t.shift(s, to);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.count, 0u);
    EXPECT_LT(std::abs(r.kinetic_energy_loss_j), 1e-9);
    EXPECT_LT((s.speed_rad_s - w).cwiseAbs().maxCoeff(), 1e-10 * w.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(t.description().shift_time_s, 0.0);
}

TEST(TransmissionData, UnknownKeyIsAnError) {
  const auto msg = error_for(replaced(pergear_text(), "symbol = \"6\"", "symbol = \"6\"\ncolour = \"red\""));
  expect_has(msg, "bad.toml:");
  expect_has(msg, "member[1].colour: unknown key");
}

TEST(TransmissionData, ModeWithoutFreeCoordinateIsRefused) {
  const auto msg = error_for(replaced(pergear_text(), "free = [\"wheels\"]", "free = []"));
  expect_has(msg, "bad.toml:");
  expect_has(msg, "mode[2].free");
  expect_has(msg, "has no free coordinate");
}

TEST(TransmissionData, ModeLockingEverythingIsRefused) {
  auto text = replaced(pergear_text(), "engaged = [\"B71\", \"C22\"]", "engaged = [\"B71\", \"C22\", \"C71\"]");
  const auto msg = error_for(text);
  expect_has(msg, "mode[2]");
  expect_has(msg, "no free coordinate");
}

TEST(TransmissionData, FreeCoordinatesThatDoNotDetermineTheSpeedsAreRefused) {
  // wheels and lay shaft are tied by a fixed mesh: they cannot both be free.
  const auto msg = error_for(replaced(pergear_text(), "engaged = [\"C71\"]\nfree = [\"wheels\", \"ice\"]",
                                      "engaged = [\"C71\"]\nfree = [\"wheels\", \"lay\"]"));
  expect_has(msg, "mode[0].free");
  expect_has(msg, "do not determine all member speeds");
  const auto msg2 = error_for(replaced(pergear_text(), "engaged = [\"C71\"]\nfree = [\"wheels\", \"ice\"]",
                                       "engaged = [\"C71\"]\nfree = [\"wheels\"]"));
  expect_has(msg2, "has 2 degree(s) of freedom, but 1 free coordinate(s)");
}

TEST(TransmissionData, ClutchNamingAnUnknownMemberIsRefused) {
  const auto msg = error_for(replaced(pergear_text(), "a = \"z22\"\nb = \"m2\"", "a = \"z22\"\nb = \"member2\""));
  expect_has(msg, "bad.toml:");
  expect_has(msg, "clutch[1].name");
  expect_has(msg, "clutch names unknown member \"member2\"");
}

TEST(TransmissionData, RingTeethNotAboveSunTeethAreRefused) {
  const auto msg = error_for(replaced(pergear_text(), "z_sun = 32\nz_ring = 72", "z_sun = 72\nz_ring = 72"));
  expect_has(msg, "planetary[1].z_ring: expected more ring teeth than sun teeth (z_sun = 72), found 72");
}

TEST(TransmissionData, DuplicateMemberAndUnknownModeClutchAreRefused) {
  expect_has(error_for(replaced(pergear_text(), "name = \"z22\"", "name = \"z71\"")), "duplicate member name \"z71\"");
  const auto msg = error_for(replaced(pergear_text(), "engaged = [\"C71\"]", "engaged = [\"C7l\"]"));
  expect_has(msg, "mode[0].engaged");
  expect_has(msg, "unknown clutch or brake \"C7l\"");
}

TEST(TransmissionData, RedundantConstraintIsRefused) {
  // B2 grounds member 2, which mode 3 already holds (C22 with the TM at rest).
  const auto msg = error_for(replaced(pergear_text(), "engaged = [\"B71\", \"C22\"]\nfree = [\"wheels\"]",
                                      "engaged = [\"B71\", \"C22\", \"B2\"]\nfree = [\"wheels\"]"));
  expect_has(msg, "\"B2\" is redundant");
}

// A conventional car: clutch + 5-speed manual gearbox + final drive, same solver.
TEST(TransmissionData, ManualGearboxIsAnotherDescription) {
  std::string text = R"(name = "5-speed manual"
[[member]]
name = "engine"
inertia_kgm2 = 0.2
role = "engine"
[[member]]
name = "input"
inertia_kgm2 = 0.01
[[member]]
name = "output"
inertia_kgm2 = 0.01
[[member]]
name = "wheels"
inertia_kgm2 = 100.0
role = "wheels"
)";
  const double ratios[] = {3.07, 1.77, 1.19, 0.87, 0.67};
  for (int k = 1; k <= 5; ++k)
    text += "[[member]]\nname = \"g" + std::to_string(k) + "\"\ninertia_kgm2 = 0.002\n";
  for (int k = 1; k <= 5; ++k)
    text += "[[mesh]]\nname = \"pair" + std::to_string(k) + "\"\na = \"input\"\nb = \"g" + std::to_string(k) +
            "\"\nratio_a_over_b = " + std::to_string(ratios[k - 1]) + "\n";
  text += "[[mesh]]\nname = \"final_drive\"\na = \"output\"\nb = \"wheels\"\nratio_a_over_b = 3.77\n";
  text += "[[clutch]]\nname = \"clutch\"\na = \"engine\"\nb = \"input\"\n";
  for (int k = 1; k <= 5; ++k)
    text += "[[clutch]]\nname = \"s" + std::to_string(k) + "\"\na = \"g" + std::to_string(k) + "\"\nb = \"output\"\n";
  text += "[[mode]]\nname = \"neutral\"\nengaged = [\"clutch\"]\nfree = [\"engine\", \"wheels\"]\n";
  for (int k = 1; k <= 5; ++k)
    text += "[[mode]]\nname = \"gear_" + std::to_string(k) + "\"\nengaged = [\"clutch\", \"s" + std::to_string(k) +
            "\"]\nfree = [\"wheels\"]\n";
  const Transmission t(parse_description(text, "manual.toml"));
  EXPECT_FALSE(t.has_one_way_clutch());
  for (int k = 1; k <= 5; ++k) {
    const auto m = t.mode_index("gear_" + std::to_string(k));
    EXPECT_NEAR(t.member_ratio(m, t.wheels(), t.role_index(Role::engine)), 1.0 / (ratios[k - 1] * 3.77), 1e-12);
  }
  // Top gear about 47 km/h per 1000 rpm (reference-vehicle.md).
  const double kmh_per_1000 =
      hevsim::units::rpm(1000.0) * t.member_ratio(t.mode_index("gear_5"), t.wheels(), 0) * 0.316 * 3.6;
  EXPECT_NEAR(kmh_per_1000, 47.0, 0.5);
  // Shift 2 -> 3 needs the synchroniser s3 synchronous: refused at the gear-2 speeds.
  auto s = t.state_at(t.mode_index("gear_2"), 20.0, 20.0 * 1.77 * 3.77);
  EXPECT_FALSE(t.shift(s, t.mode_index("gear_3")).ok);
  // Power balance in gear 3.
  auto s3 = t.state_at(t.mode_index("gear_3"), 20.0, 20.0 * 1.19 * 3.77);
  MemberVector tau = MemberVector::Zero(static_cast<Eigen::Index>(t.member_count()));
  tau[0] = 150.0;
  tau[3] = -300.0;
  const double ke0 = t.kinetic_energy_j(s3);
  const auto r = t.advance(s3, tau, 1e-3);
  EXPECT_NEAR(t.kinetic_energy_j(s3) - ke0, r.power_in_w * 1e-3, 1e-9 * std::abs(r.power_in_w * 1e-3));
  EXPECT_NEAR(r.reaction_nm[static_cast<Eigen::Index>(t.element_index("clutch"))],
              150.0 - 0.2 * r.acceleration_rad_s2[0], 1e-9);  // clutch passes the engine torque less its inertia torque
}

TEST(TransmissionData, ReadsTheTransmissionKeyOfAVehicle) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("pergear.toml", pergear_text());
  const auto v = hevsim::testing::write("vehicle.toml",
                                        "name = \"x\"\ntransmission = \"pergear.toml\"\nengine = \"e.toml\"\n"
                                        "[body]\nwheel_radius_m = 0.3\ntest_mass_kg = 1500\n");
  const auto ref = read_vehicle_transmission(v);
  EXPECT_EQ(ref.transmission_file, dir / "pergear.toml");
  ASSERT_TRUE(ref.wheel_radius_m.has_value());
  EXPECT_DOUBLE_EQ(*ref.wheel_radius_m, 0.3);
  const auto v2 = hevsim::testing::write("v2.toml", "transmission = \"pergear.toml\"\n");
  EXPECT_FALSE(read_vehicle_transmission(v2).wheel_radius_m.has_value());
  const auto v3 = hevsim::testing::write("v3.toml", "transmission = \"absent.toml\"\n");
  expect_has(error_of([&] { read_vehicle_transmission(v3); }), "transmission: expected the name of an existing file");
}
