// Line probes ([[output.line]]): element-centred gas fields sampled at `count` points evenly spaced between two end
// points, each from the element whose centre is nearest the point (the element-constant value of eqs. 5-7).
#pragma once
#include <string>
#include <vector>

#include "solver/io/flow_config.hpp"
#include "solver/lagrange/lagrange_step.hpp"

namespace tamale {

struct LineSample {
  double x, y, z, s;    ///< position [m] and distance from the start point [m]
  double rho, p, e;     ///< [kg/m³], [Pa], [J/kg]
  double ux, uy, uz;    ///< element-mean velocity (relative frame) [m/s]
};

std::vector<LineSample> sample_line(const LagrangeSolver& solver, const LineProbeConfig& probe);

/// CSV header of line.csv: probe index, sample time, then the columns of issue 5.
inline const char* line_csv_header() { return "probe,t,x,y,z,s,rho,p,e,ux,uy,uz"; }

}  // namespace tamale
