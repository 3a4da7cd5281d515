// line.csv of a flow run (solver/io/line_probe.hpp, docs/run-directory.md): element-centred gas fields sampled along
// straight lines at chosen times, one row per sample, columns probe,t,x,y,z,s,rho,p,e,ux,uy,uz. Read into one
// snapshot per (probe, time).
#pragma once

#include <filesystem>
#include <vector>

namespace tamale::post {

/// The samples of one probe at one time, in file order (increasing s).
struct LineSnapshot {
  int probe = 0;                             ///< probe index ([[output.line]] order)
  double t = 0;                              ///< sample time [s]
  std::vector<double> x, y, z, s;            ///< position and distance from the probe's start [m]
  std::vector<double> rho, p, e;             ///< [kg/m³], [Pa], [J/kg]
  std::vector<double> ux, uy, uz;            ///< element-mean velocity (relative frame) [m/s]
  std::size_t size() const { return x.size(); }
};

/// Reads a line.csv file. Columns are found by name (probe and t optional, default 0); `#` lines are skipped.
/// Throws InputError naming the file (and line) when it is missing, lacks a column, or holds a non-number.
std::vector<LineSnapshot> read_line_csv(const std::filesystem::path& file);

}  // namespace tamale::post
