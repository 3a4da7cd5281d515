// Nearest-centre sampling of the gas elements along a line.
#include "solver/io/line_probe.hpp"

#include <cmath>
#include <limits>

namespace tamale {

std::vector<LineSample> sample_line(const LagrangeSolver& s, const LineProbeConfig& probe) {
  const HexMesh& m = s.mesh();
  const auto& c = s.nodes().cur;
  std::vector<Index> gas;
  std::vector<double> cx, cy, cz;
  for (const auto& b : s.gas_blocks())
    for (Index e : b.elements) {
      const Index* nd = m.element_nodes(e);
      double x = 0, y = 0, z = 0;
      for (int i = 0; i < 8; ++i) {
        x += 0.125 * c.x[nd[i]];
        y += 0.125 * c.y[nd[i]];
        z += 0.125 * c.z[nd[i]];
      }
      gas.push_back(e);
      cx.push_back(x);
      cy.push_back(y);
      cz.push_back(z);
    }
  std::vector<LineSample> out;
  const double len = std::sqrt((probe.end[0] - probe.start[0]) * (probe.end[0] - probe.start[0]) +
                               (probe.end[1] - probe.start[1]) * (probe.end[1] - probe.start[1]) +
                               (probe.end[2] - probe.start[2]) * (probe.end[2] - probe.start[2]));
  for (int k = 0; k < probe.count; ++k) {
    const double f = probe.count > 1 ? static_cast<double>(k) / (probe.count - 1) : 0.5;
    LineSample q{};
    q.x = probe.start[0] + f * (probe.end[0] - probe.start[0]);
    q.y = probe.start[1] + f * (probe.end[1] - probe.start[1]);
    q.z = probe.start[2] + f * (probe.end[2] - probe.start[2]);
    q.s = f * len;
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0;
    for (std::size_t i = 0; i < gas.size(); ++i) {
      const double d = (cx[i] - q.x) * (cx[i] - q.x) + (cy[i] - q.y) * (cy[i] - q.y) + (cz[i] - q.z) * (cz[i] - q.z);
      if (d < best) {
        best = d;
        bi = i;
      }
    }
    if (gas.empty()) break;
    const Index e = gas[bi];
    const int g = s.gas_block_of()[e];
    q.rho = s.elements().mass[e] / s.elements().cur.volume[e];
    q.p = s.pressure(e);
    q.e = s.gas_blocks()[g].material.energy(q.rho, q.p);
    const Index* nd = m.element_nodes(e);
    for (int i = 0; i < 8; ++i) {
      q.ux += 0.125 * c.vx[nd[i]];
      q.uy += 0.125 * c.vy[nd[i]];
      q.uz += 0.125 * c.vz[nd[i]];
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace tamale
