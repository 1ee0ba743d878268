// `hevsim transmission` run as a program against small vehicle files in a temp folder.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "testing/test_files.h"

namespace {

const std::string kPergear = std::string(HEVSIM_TEST_DATA_DIR) + "/vehicles/reference-hev/pergear.toml";

struct Run {
  int status;
  std::string out;
};
Run run(const std::string& args) {
  const std::string cmd = std::string(HEVSIM_EXE) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), static_cast<int>(buf.size()), p.get())) out += buf.data();
  const int status = pclose(p.release());
  return {WEXITSTATUS(status), out};
}

}  // namespace

TEST(TransmissionCommand, JsonFromATempVehicle) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("vehicle.toml", "name = \"t\"\ntransmission = \"" + kPergear +
                                             "\"\n[body]\nwheel_radius_m = 0.316\nother_key = 1\n");
  const auto r = run("transmission " + dir.string() + " --json --diagram");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("itot_shift_1_2").get<double>(), 0.21776, 5e-6);
  EXPECT_NEAR(j.at("itot_lockup").get<double>(), 0.43250, 5e-6);
  EXPECT_NEAR(j.at("tm_to_wheel_ratio_mode_1").get<double>(), 11.32, 5e-3);
  EXPECT_NEAR(100.0 * j.at("c22_slip_at_pg_standstill").get<double>(), -0.09, 5e-3);
  EXPECT_NEAR(j.at("vehicle_speed_at_shift_1_2_kmh").get<double>(), 104.0, 0.5);
  ASSERT_EQ(j.at("modes").size(), 4u);  // and mode_1_2, the 1-2 shift's overlap
  EXPECT_EQ(j["modes"][2]["name"], "mode_3");
  EXPECT_EQ(j["modes"][2]["engaged"], nlohmann::json({"B71", "C22"}));
  EXPECT_EQ(j["modes"][0]["free"], nlohmann::json({"wheels", "ice"}));
  ASSERT_EQ(j.at("diagram").at("series").size(), 4u);
  EXPECT_GT(j["diagram"]["series"][0]["points"].size(), 100u);
}

TEST(TransmissionCommand, WheelRadiusOptionAndReadableTable) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("vehicle.toml", "transmission = \"" + kPergear + "\"\n");
  const auto j = nlohmann::json::parse(run("transmission " + dir.string() + " --json --wheel-radius-m 0.3").out);
  EXPECT_NEAR(j.at("vehicle_speed_at_shift_1_2_kmh").get<double>(), 103.7662 * 0.3 / 0.316, 1e-3);
  const auto no_radius = nlohmann::json::parse(run("transmission " + dir.string() + " --json").out);
  EXPECT_FALSE(no_radius.contains("vehicle_speed_at_shift_1_2_kmh"));
  const auto table = run("transmission " + dir.string());
  EXPECT_EQ(table.status, 0);
  EXPECT_NE(table.out.find("itot_lockup"), std::string::npos);
  EXPECT_NE(table.out.find("mode_2"), std::string::npos);
}

TEST(TransmissionCommand, MissingTransmissionFileIsADataError) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("vehicle.toml", "transmission = \"nope.toml\"\n");
  const auto r = run("transmission " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("vehicle.toml:1: transmission: expected the name of an existing file"), std::string::npos) << r.out;
}
