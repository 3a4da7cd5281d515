// Writes the synthetic flow run directories described in flow_runs.hpp.
#include "flow_runs.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "post/riemann_exact.hpp"

namespace tamale::test {
namespace fs = std::filesystem;
namespace {

void write_grid(vtkUnstructuredGrid* grid, const fs::path& file) {
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(grid);
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + file.string());
}

// A column of nx unit-section cubes along x, block 0 (air).
void write_box_mesh(const fs::path& file, int nx, double lx) {
  vtkNew<vtkPoints> points;
  const double h = lx / nx;
  for (int i = 0; i <= nx; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) points->InsertNextPoint(i * h, j * h, k * h);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  vtkNew<vtkIntArray> block;
  block->SetName("block");
  const auto id = [](int i, int j, int k) { return static_cast<vtkIdType>(4 * i + 2 * k + j); };
  for (int i = 0; i < nx; ++i) {
    const vtkIdType c[8] = {id(i, 0, 0), id(i + 1, 0, 0), id(i + 1, 1, 0), id(i, 1, 0),
                            id(i, 0, 1), id(i + 1, 0, 1), id(i + 1, 1, 1), id(i, 1, 1)};
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, c);
    block->InsertNextValue(0);
  }
  grid->GetCellData()->AddArray(block);
  write_grid(grid, file);
}

void write_history(const fs::path& dir, int rows, double dt) {
  std::ofstream f(dir / "history.csv");
  f << "# tamale history v1 (flow)\n# case: synthetic\n";
  f << "t,step,dt,mass,mdot_in,mdot_out,pt_in,pt_out,pt_ratio\n";
  for (int i = 0; i < rows; ++i) {
    const double t = i * dt, s = std::exp(-3.0 * i / rows);
    char line[256];
    std::snprintf(line, sizeof line, "%.9g,%d,%.6g,1e-3,%.9g,%.9g,101325,%.9g,%.9g\n", t, 10 * i, dt / 10,
                  5.216 + 0.3 * s * std::cos(0.4 * i), 5.216 - 0.5 * s * std::cos(0.3 * i), 101325 * (1.33 - 0.2 * s),
                  1.33 - 0.2 * s);
    f << line;
  }
}

}  // namespace

void write_sod_run(const fs::path& dir, int elements, double density_offset) {
  fs::create_directories(dir);
  std::ofstream(dir / "run.json")
      << R"({"kind": "flow", "case_sha256": "sod-synthetic", "mesh": {"blocks": ["air"], "elements": )" << elements
      << R"(}, "parameters": {"rotor": {"rpm": 0, "blades": 18}, "fluid": {"gamma": 1.4, "mesh": {"kind": "box", "nx": )"
      << elements << R"(, "lx": 1.0}}, "initial": {"kind": "riemann", "density": 1.0, "pressure": 1.0,
        "density_right": 0.125, "pressure_right": 0.1, "split_x": 0.5, "velocity": [0, 0, 0]},
        "boundary": {"inflow": {"perturbation": 0.0}}, "time": {"cfl": 0.5, "end_s": 0.2}}})"
      << "\n";
  const tamale::post::ExactRiemannSolver exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  std::ofstream f(dir / "line.csv");
  f << "probe,t,x,y,z,s,rho,p,e,ux,uy,uz\n";
  const double dx = 1.0 / elements;
  for (int i = 0; i < elements; ++i) {
    const double x = static_cast<double>(i) / (elements - 1);
    const int k = std::min(static_cast<int>(std::floor(x / dx)), elements - 1);
    const auto q = exact.sample(((k + 0.5) * dx - 0.5) / 0.2);
    char line[256];
    std::snprintf(line, sizeof line, "0,0.2,%.10g,0.001,0.001,%.10g,%.10g,%.10g,%.10g,%.10g,0,0\n", x, x,
                  q.rho + density_offset, q.p, q.p / (0.4 * q.rho), q.u);
    f << line;
  }
  write_history(dir, 21, 0.01);
  write_box_mesh(dir / "mesh.vtu", elements, 1.0);
}

void write_acoustic_run(const fs::path& dir, double decay_5cm, double cfl) {
  fs::create_directories(dir);
  std::ofstream(dir / "run.json")
      << R"({"kind": "flow", "case_sha256": "acoustic-synthetic", "mesh": {"blocks": ["air"]}, "parameters": {
        "rotor": {"rpm": 0}, "fluid": {"gamma": 1.4, "mesh": {"kind": "box", "nx": 80, "lx": 0.2}},
        "initial": {"kind": "uniform", "density": 1.2, "pressure": 101325, "velocity": [185.26, 0, 0]},
        "boundary": {"inflow": {"perturbation": 1.0, "perturbation_hz": 7200, "velocity": [185.26, 0, 0]}},
        "time": {"cfl": )"
      << cfl << "}}}\n";
  const double c = std::sqrt(1.4 * 101325 / 1.2), u = 185.26, w = 2 * std::numbers::pi * 7200;
  const double k = w / (c + u), alpha = -std::log(1 - decay_5cm) / 0.05;
  std::ofstream f(dir / "line.csv");
  f << "probe,t,x,y,z,s,rho,p,e,ux,uy,uz\n";
  for (double t : {0.8e-3, 1.0e-3, 1.222e-3})
    for (int i = 0; i < 80; ++i) {
      const double x = 0.00125 + 0.0025 * i;
      const double p = 101325 + 265 * std::exp(-alpha * (x - 0.0105)) * std::sin(w * t - k * x);
      char line[256];
      std::snprintf(line, sizeof line, "0,%.6g,%.10g,0.00125,0.00125,%.10g,1.2,%.10g,211000,185.26,0,0\n", t, x,
                    x - 0.00125, p);
      f << line;
    }
  write_history(dir, 123, 1e-5);
}

void write_passage_run(const fs::path& dir, bool with_surface_pressure) {
  fs::create_directories(dir / "fields");
  const int ns = 4, nj = 12, nk = 8, hole_j0 = 4, hole_j1 = 8, hole_k0 = 3, hole_k1 = 5;
  const double r_hub = 0.112, r_tip = 0.150, pitch = 2 * std::numbers::pi / 18, omega = 20000 * 2 * std::numbers::pi / 60;
  std::ofstream(dir / "run.json")
      << R"({"kind": "flow", "case_sha256": "passage-synthetic", "mesh": {"blocks": ["air"]}, "parameters": {
        "rotor": {"rpm": 20000, "blades": 18}, "fluid": {"gamma": 1.4, "mesh": {"kind": "passage"}},
        "initial": {"density": 1.1, "pressure": 90000}, "time": {"cfl": 0.9, "end_s": 0.001}}})"
      << "\n";
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> velocity, span;
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  span->SetName("span_coordinate");
  const auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>((i * (nj + 1) + j) * (nk + 1) + k); };
  for (int i = 0; i <= ns; ++i)
    for (int j = 0; j <= nj; ++j)
      for (int k = 0; k <= nk; ++k) {
        const double r = r_hub + (r_tip - r_hub) * i / ns, z = -0.025 + 0.05 * j / nj;
        const double theta = pitch * (static_cast<double>(k) / nk - 0.5) - 0.6 * z / r;  // staggered passage
        points->InsertNextPoint(r * std::cos(theta), r * std::sin(theta), z);
        const double axial = 200 + 50 * z / 0.025, swirl = -omega * r;  // relative frame
        velocity->InsertNextTuple3(-swirl * std::sin(theta), swirl * std::cos(theta), axial);
        span->InsertNextValue(static_cast<double>(i) / ns);
      }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  vtkNew<vtkIntArray> block;
  vtkNew<vtkDoubleArray> density, pressure;
  block->SetName("block");
  density->SetName("density");
  pressure->SetName("pressure");
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nj; ++j)
      for (int k = 0; k < nk; ++k) {
        if (j >= hole_j0 && j < hole_j1 && k >= hole_k0 && k < hole_k1) continue;  // the blade
        const vtkIdType c[8] = {id(i, j, k),     id(i, j + 1, k),     id(i, j + 1, k + 1),     id(i, j, k + 1),
                                id(i + 1, j, k), id(i + 1, j + 1, k), id(i + 1, j + 1, k + 1), id(i + 1, j, k + 1)};
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, c);
        block->InsertNextValue(0);
        density->InsertNextValue(1.1);
        pressure->InsertNextValue(90000);
      }
  grid->GetCellData()->AddArray(block);
  write_grid(grid, dir / "mesh.vtu");
  grid->GetPointData()->AddArray(velocity);
  grid->GetPointData()->AddArray(span);
  grid->GetCellData()->AddArray(density);
  grid->GetCellData()->AddArray(pressure);
  write_grid(grid, dir / "fields" / "final.vtu");
  write_history(dir, 100, 1e-5);
  if (with_surface_pressure) {
    std::ofstream f(dir / "surface_pressure.csv");
    f << "# tamale blade surface pressure v1\n# t: 0.001\nsection,span,r,side,chord,x,y,z,p\n";
    const char* names[] = {"hub", "mid", "tip"};
    for (int s = 0; s < 3; ++s) {
      const double r = r_hub + (r_tip - r_hub) * (0.026 + 0.474 * s);
      for (const char* side : {"pressure", "suction"})
        for (int i = 0; i < 14; ++i) {
          const double chord = (i + 0.5) / 14, sign = std::string(side) == "pressure" ? 1 : -1;
          f << names[s] << "," << 0.026 + 0.474 * s << "," << r << "," << side << "," << chord << ",0,0,0,"
            << 95000 - 4000 * s + sign * 8000 * std::sin(std::numbers::pi * chord) + 20000 * chord << "\n";
        }
      f << names[s] << "," << 0.026 + 0.474 * s << "," << r << ",edge,0,0,0,0," << 105000 - 4000 * s << "\n";
    }
  }
}

}  // namespace tamale::test
