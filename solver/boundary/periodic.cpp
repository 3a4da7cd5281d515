// Periodic node pairing by coordinates (sorted sweep, no quadratic search) and resolution of chains.
#include "solver/boundary/periodic.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "solver/core/error.hpp"

namespace tamale {

PeriodicLinks pair_periodic_nodes(const HexMesh& mesh, const std::vector<PeriodicSpec>& specs) {
  const Index nn = mesh.num_nodes();
  PeriodicLinks pl;
  pl.master_of.resize(nn);
  std::iota(pl.master_of.begin(), pl.master_of.end(), 0);
  pl.to_node.assign(nn, PeriodicMap{});
  std::vector<std::vector<Index>> members(nn);  // nodes whose master is n (besides n)
  double size = 0;
  {
    double lo_b[3] = {INFINITY, INFINITY, INFINITY}, hi_b[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (Index n = 0; n < nn; ++n) {
      const double p[3] = {mesh.x[n], mesh.y[n], mesh.z[n]};
      for (int k = 0; k < 3; ++k) {
        lo_b[k] = std::min(lo_b[k], p[k]);
        hi_b[k] = std::max(hi_b[k], p[k]);
      }
    }
    size = std::max({hi_b[0] - lo_b[0], hi_b[1] - lo_b[1], hi_b[2] - lo_b[2]});
  }
  const double tol = 1e-6 * size;
  for (const PeriodicSpec& sp : specs) {
    const auto& lo = mesh.node_set(sp.lo);
    const auto& hi = mesh.node_set(sp.hi);
    if (lo.size() != hi.size())
      throw InputError("periodic pairing: node sets '" + sp.lo + "' (" + std::to_string(lo.size()) + " nodes) and '" +
                       sp.hi + "' (" + std::to_string(hi.size()) + " nodes) differ in size");
    struct Img {
      double x, y, z;
      Index node;
    };
    std::vector<Img> img;
    for (Index n : lo) {
      double x = mesh.x[n], y = mesh.y[n], z = mesh.z[n];
      sp.map.apply(x, y, z);
      img.push_back({x, y, z, n});
    }
    std::sort(img.begin(), img.end(), [](const Img& a, const Img& b) { return a.x < b.x; });
    std::vector<char> used(img.size(), 0);
    for (Index h : hi) {
      const double x = mesh.x[h], y = mesh.y[h], z = mesh.z[h];
      auto it = std::lower_bound(img.begin(), img.end(), x - tol, [](const Img& a, double v) { return a.x < v; });
      Index l = -1;
      for (; it != img.end() && it->x <= x + tol; ++it)
        if (!used[it - img.begin()] && std::fabs(it->y - y) <= tol && std::fabs(it->z - z) <= tol) {
          l = it->node;
          used[it - img.begin()] = 1;
          break;
        }
      if (l < 0) {
        std::ostringstream m;
        m << "periodic pairing failed: node " << h << " of node set '" << sp.hi << "' at (" << x << ", " << y << ", "
          << z << ") m has no partner in '" << sp.lo << "' under the periodic map (rotation " << sp.map.angle
          << " rad, shift " << sp.map.shift[0] << ", " << sp.map.shift[1] << ", " << sp.map.shift[2] << " m)";
        throw InputError(m.str());
      }
      // x_h = P(x_l), x_l = A_l(x_Ml), x_h = A_h(x_Mh): attach M(h) to M(l) with x_Mh = A_h⁻¹ P A_l (x_Ml).
      const Index ml = pl.master_of[l], mh = pl.master_of[h];
      if (ml == mh) continue;
      const PeriodicMap link = pl.to_node[h].inverse().compose(sp.map.compose(pl.to_node[l]));
      std::vector<Index> moved = std::move(members[mh]);
      moved.push_back(mh);
      for (Index n : moved) {
        pl.to_node[n] = pl.to_node[n].compose(link);
        pl.master_of[n] = ml;
        members[ml].push_back(n);
      }
      members[mh].clear();
    }
  }
  for (Index n = 0; n < nn; ++n) {
    if (pl.master_of[n] == n) continue;
    pl.master.push_back(pl.master_of[n]);
    pl.slave.push_back(n);
    pl.cos_a.push_back(std::cos(pl.to_node[n].angle));
    pl.sin_a.push_back(std::sin(pl.to_node[n].angle));
    pl.shift.push_back(pl.to_node[n].shift);
  }
  return pl;
}

}  // namespace tamale
