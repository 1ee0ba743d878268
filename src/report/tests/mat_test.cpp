// The exports read back: the .mat file through matio's read API and the CSV through the
// project's reader must hold the run's time series and summary.
#include <gtest/gtest.h>
#include <matio.h>

#include <filesystem>

#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "report/html.h"
#include "report/mat.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::report {
namespace {

namespace fs = std::filesystem;

struct MatReader {
  mat_t* mat;
  explicit MatReader(const fs::path& f) : mat(Mat_Open(f.c_str(), MAT_ACC_RDONLY)) {}
  ~MatReader() {
    if (mat) Mat_Close(mat);
  }
  MatReader(const MatReader&) = delete;
  MatReader& operator=(const MatReader&) = delete;
};

const sim::RunResult& run() {
  static const sim::RunResult r = [] {
    const auto spec = vehicle::load_vehicle(fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles/reference-hev/vehicle.toml");
    auto trace = cycle::load_cycle(fs::path(HEVSIM_TEST_DATA_DIR) / "cycles/eudc.csv");
    sim::RunOptions o;
    o.record_interval_s = 1.0;
    return run_cycle(*hybrid::HybridVehicle::build(spec), trace, o);
  }();
  return r;
}

fs::path temp_dir() {
  const auto d = fs::temp_directory_path() / ("hevsim_report_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(d);
  return d;
}

TEST(MatName, MakesMatlabIdentifiers) {
  EXPECT_EQ(mat_name("speed_kmh"), "speed_kmh");
  EXPECT_EQ(mat_name("1st gear/ratio"), "x1st_gear_ratio");
  EXPECT_EQ(mat_name(std::string(80, 'a')).size(), 63u);
}

TEST(MatExport, TimeSeriesAndSummaryReadBack) {
  const auto& r = run();
  ASSERT_GT(r.series.rows<hybrid::Sample>().size(), 100u);
  MatFile m;
  m.add_series(r.series);
  m.add_struct("summary", r.summary.to_json());
  const auto file = temp_dir() / "run.mat";
  m.write(file);
  ASSERT_TRUE(fs::exists(file));
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary file left: " << e.path();

  MatReader in(file);
  ASSERT_NE(in.mat, nullptr);
  const auto samples = r.series.rows<hybrid::Sample>();
  for (const auto& c : hybrid::Sample::fields()) {
    matvar_t* v = Mat_VarRead(in.mat, c.name);
    ASSERT_NE(v, nullptr) << c.name;
    EXPECT_EQ(v->class_type, MAT_C_DOUBLE);
    ASSERT_EQ(v->dims[0], samples.size()) << c.name;
    EXPECT_EQ(v->dims[1], 1u);
    const auto* d = static_cast<const double*>(v->data);
    for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(d[i], c.value(samples[i])) << c.name << " row " << i;
    Mat_VarFree(v);
  }
  matvar_t* s = Mat_VarRead(in.mat, "summary");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->class_type, MAT_C_STRUCT);
  auto scalar = [&](matvar_t* st, const char* field) {
    matvar_t* f = Mat_VarGetStructFieldByName(st, field, 0);
    EXPECT_NE(f, nullptr) << field;
    return f ? *static_cast<const double*>(f->data) : -1.0;
  };
  EXPECT_DOUBLE_EQ(scalar(s, "fuel_g"), r.summary.to_json()["fuel_g"].get<double>());
  EXPECT_DOUBLE_EQ(scalar(s, "soc_end"), r.summary.soc_end);
  matvar_t* audit = Mat_VarGetStructFieldByName(s, "energy_audit", 0);
  ASSERT_NE(audit, nullptr);
  EXPECT_EQ(audit->class_type, MAT_C_STRUCT);
  EXPECT_DOUBLE_EQ(scalar(audit, "fuel_kj"), r.summary.audit.fuel_j / 1000.0);
  matvar_t* name = Mat_VarGetStructFieldByName(s, "vehicle", 0);
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->class_type, MAT_C_CHAR);
  EXPECT_EQ(std::string(static_cast<const char*>(name->data), name->dims[1]), r.summary.vehicle);
  Mat_VarFree(s);
}

TEST(MatExport, UnwritableFolderIsAClearError) {
  MatFile m;
  m.add_vector("x", {1, 2, 3});
  EXPECT_THROW(m.write("/proc/hevsim/no/such/run.mat"), std::exception);
}

TEST(CsvExport, TimeSeriesReadsBack) {
  const auto& r = run();
  const auto file = temp_dir() / "timeseries.csv";
  r.series.write_csv(file);
  const auto csv = io::read_csv(file);
  const auto samples = r.series.rows<hybrid::Sample>();
  ASSERT_EQ(csv.rows.size(), samples.size());
  for (const auto& c : hybrid::Sample::fields()) {
    const auto v = csv.column(c.name);
    for (std::size_t i = 0; i < v.size(); ++i)
      ASSERT_NEAR(v[i], c.value(samples[i]), 1e-8 * (1.0 + std::abs(v[i]))) << c.name << " row " << i;
  }
}

TEST(Html, MissingPlotlyIsAClearError) {
  ::setenv("HEVSIM_PLOTLY_JS", "/no/such/plotly.min.js", 1);
  try {
    load_plotly_js();
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("scripts/setup.sh"), std::string::npos) << e.what();
  }
  ::unsetenv("HEVSIM_PLOTLY_JS");
}

TEST(Html, DataCannotEndTheScriptEarly) {
  Report r{"t", "s", {}, {}};
  Section s{"sec", "", {}, {}};
  s.figures.push_back(Figure{"f1", "</script><b>", nlohmann::json::array({{{"name", "</script>"}}}), nlohmann::json::object()});
  r.sections.push_back(s);
  const auto h = render_html(r, "var Plotly={};");
  EXPECT_EQ(h.find("</script><b>"), std::string::npos);
  EXPECT_THROW(([&] {
                 auto r2 = r;
                 r2.sections.push_back(s);
                 render_html(r2, "");
               }()),
               std::logic_error);
}

}  // namespace
}  // namespace hevsim::report
