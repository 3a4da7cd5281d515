// Writes the synthetic run directories described in synthetic_runs.hpp.
#include "synthetic_runs.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace tamale::test {
namespace {

double damped(const ModeSignal& m, double t) {
  if (m.amplitude_m == 0) return 0;
  const double w = 2 * std::numbers::pi * m.frequency_hz;
  return m.amplitude_m * std::exp(-m.zeta * w * t) * std::sin(w * std::sqrt(1 - m.zeta * m.zeta) * t);
}

// The blade mesh; with_displacement adds point data "displacement" shaped like eq. (20), 1 - cos(y pi / 2), y the span.
void write_blade_mesh(const std::filesystem::path& file, bool with_displacement) {
  const int nc = 14, nt = 2, ns = 19;  // chord, thickness, span elements: 532 like the paper's blade
  const double r_hub = 0.10, r_tip = 0.20;
  vtkNew<vtkPoints> points;
  const auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>((k * (nt + 1) + j) * (nc + 1) + i); };
  for (int k = 0; k <= ns; ++k) {
    const double s = static_cast<double>(k) / ns, r = r_hub + (r_tip - r_hub) * s;
    const double stagger = (30 + 25 * s) * std::numbers::pi / 180, chord = 0.05 + 0.01 * s;
    const double thick = 0.006 - 0.003 * s;
    for (int j = 0; j <= nt; ++j)
      for (int i = 0; i <= nc; ++i) {
        const double xi = -1 + 2.0 * i / nc, eta = -1 + 2.0 * j / nt;
        const double a = 0.5 * chord * xi;
        const double b = 0.5 * thick * eta * (0.2 + 0.8 * std::sqrt(1 - xi * xi)) + 0.06 * chord * (1 - xi * xi);
        const double z = a * std::cos(stagger) - b * std::sin(stagger);
        const double arc = a * std::sin(stagger) + b * std::cos(stagger);
        points->InsertNextPoint(r * std::cos(arc / r), r * std::sin(arc / r), z);
      }
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  vtkNew<vtkIntArray> block;
  block->SetName("block");
  for (int k = 0; k < ns; ++k)
    for (int j = 0; j < nt; ++j)
      for (int i = 0; i < nc; ++i) {
        const vtkIdType h[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                                id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, h);
        block->InsertNextValue(0);
      }
  grid->GetCellData()->AddArray(block);
  if (with_displacement) {
    vtkNew<vtkDoubleArray> u;
    u->SetName("displacement");
    u->SetNumberOfComponents(3);
    for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
      double p[3];
      points->GetPoint(i, p);
      const double y = (std::hypot(p[0], p[1]) - r_hub) / (r_tip - r_hub);
      const double w = 3.5e-4 * (1 - std::cos(y * std::numbers::pi / 2));
      u->InsertNextTuple3(0, w * 0.8, w * 0.6);
    }
    grid->GetPointData()->AddArray(u);
  }
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(grid);
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void write_synthetic_run(const std::filesystem::path& dir, const SyntheticRun& run) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "history.csv");
    f << "# tamale history v1\n# case: synthetic\n# rpm: " << run.rpm << "\n# impulse_mode: " << run.impulse
      << "\n# medium: " << run.medium << "\n# sample_interval_s: " << run.dt_s << "\n";
    f << "t,step,dt,tip_le_normal,tip_mid_normal,tip_te_normal\n";
    const auto n = static_cast<long>(std::llround(run.duration_s / run.dt_s));
    char line[256];
    for (long i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * run.dt_s;
      const double b = damped(run.bending, t), tor = damped(run.torsion, t);
      // Torsion moves the leading and trailing edges in opposite directions; bending moves all three alike.
      std::snprintf(line, sizeof line, "%.9g,%ld,%.6g,%.9g,%.9g,%.9g\n", t, i * 10, run.dt_s / 10, run.mean_m + b + tor,
                    0.6 * run.mean_m + b, 0.15 * run.mean_m + b - tor);
      f << line;
    }
  }
  std::ofstream(dir / "run.json") << "{\"version\": \"synthetic\", \"case_sha256\": \"0123456789abcdef\", \"rotor\": {\"rpm\": "
                                  << run.rpm << "}}\n";
  if (run.mesh) write_blade_mesh(dir / "mesh.vtu", false);
  if (run.fields) {
    std::filesystem::create_directories(dir / "fields");
    write_blade_mesh(dir / "fields" / "step_000100.vtu", true);
  }
}

}  // namespace tamale::test
