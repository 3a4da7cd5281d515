// The derived fields of a flow dump (issue 6) on a uniform flow in a rotating frame, against a hand calculation:
// u = (100, 20, 5) m/s (relative), ρ = 1.2 kg/m³, p = 1e5 Pa, R = 287 J/(kg K), 600 rpm about +z:
// c = sqrt(1.4 p/ρ), mach_relative = |u|/c, temperature = p/(ρR), velocity_absolute = u + Ω ẑ × x,
// mach_absolute = |u + Ω ẑ × x_centre|/c. And `tamale run` writes them into fields/*.vtu beside the older names.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "passage_cli_support.hpp"
#include "solver/flow_driver.hpp"
#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/io/flow_config.hpp"
#include "solver/io/flow_outputs.hpp"

namespace {

using namespace tamale;
namespace fs = std::filesystem;

const char* kUniformCase = R"(title = "uniform flow in a rotating frame"
[case]
kind = "flow"
[rotor]
rpm = 600
[impulse]
mode = "none"
[fluid.mesh]
kind = "box"
nx = 4
ny = 2
nz = 2
lx = 0.4
ly = 0.2
lz = 0.2
[initial]
density = 1.2
pressure = 100000
velocity = [100.0, 20.0, 5.0]
[boundary]
periodic = "xyz"
[time]
end_s = 2e-6
)";

TEST(FlowFields, DerivedFieldsMatchAHandCalculationOnAUniformFlow) {
  const fs::path dir = test::scratch_dir("fields");
  const fs::path file = dir / "uniform.toml";
  std::ofstream(file) << kUniformCase;
  CaseReader reader(file.string(), {});
  StudyConfig study = read_config(reader);
  FlowConfig flow = read_flow_config(reader, study);
  reader.finish();
  FlowStudy s(study, flow, {file.string(), reader.sha256(), {}, reader.resolved()}, true);
  const double omega = 600 * 2 * std::numbers::pi / 60;
  FlowFields f;
  compute_flow_fields(s.solver(), omega, f);
  const double c = std::sqrt(1.4 * 1e5 / 1.2), speed = std::sqrt(100.0 * 100 + 20 * 20 + 5 * 5);
  const HexMesh& m = s.solver().mesh();
  ASSERT_EQ(f.mach_relative.size(), static_cast<std::size_t>(m.num_elements()));
  for (Index e = 0; e < m.num_elements(); ++e) {
    EXPECT_NEAR(f.mach_relative[e], speed / c, 1e-12);
    EXPECT_NEAR(f.temperature[e], 1e5 / (1.2 * 287.0), 1e-9);
    double xc = 0, yc = 0;
    for (int k = 0; k < 8; ++k) {
      xc += 0.125 * m.x[m.element_nodes(e)[k]];
      yc += 0.125 * m.y[m.element_nodes(e)[k]];
    }
    EXPECT_NEAR(f.mach_absolute[e], std::hypot(100 - omega * yc, 20 + omega * xc, 5.0) / c, 1e-12);
  }
  // The node at (0.4, 0.2, z): u_abs = (100 − Ω 0.2, 20 + Ω 0.4, 5).
  for (Index i = 0; i < m.num_nodes(); ++i)
    if (std::fabs(m.x[i] - 0.4) < 1e-12 && std::fabs(m.y[i] - 0.2) < 1e-12) {
      EXPECT_NEAR(f.velocity_absolute[3 * i], 100 - omega * 0.2, 1e-10);
      EXPECT_NEAR(f.velocity_absolute[3 * i + 1], 20 + omega * 0.4, 1e-10);
      EXPECT_NEAR(f.velocity_absolute[3 * i + 2], 5.0, 1e-12);
    }

  // Through the CLI: the dumps carry the new fields beside the old names; a box run writes no surface_pressure.csv.
  ASSERT_EQ(test::run_tamale("run " + file.string() + " -o " + (dir / "r").string(), dir / "r.log"), 0)
      << test::read_text(dir / "r.log");
  const std::string vtu = test::read_text(dir / "r" / "fields" / "final.vtu");
  for (const char* name : {"velocity", "density", "pressure", "velocity_absolute", "mach_relative", "mach_absolute",
                           "temperature"})
    EXPECT_NE(vtu.find("Name=\"" + std::string(name) + "\""), std::string::npos) << name;
  EXPECT_FALSE(fs::exists(dir / "r" / "surface_pressure.csv"));
  EXPECT_TRUE(fs::exists(dir / "r" / "restart.bin"));
  fs::remove_all(dir);
}

}  // namespace
