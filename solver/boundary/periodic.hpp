// Periodic boundaries of a blade passage: the two blade-to-blade sides are the same surface seen a pitch apart
// (rotation about +z by 2π/N: the paper's "flow variables transferred directly between the blade-to-blade
// boundaries", p. 5), or, for verification boxes, translations. Each slave node is the image of one master node; the
// pair moves as one node: forces and masses add on the master, the slave copies the master's state mapped.
// 0° interblade phase angle: the slave's state is the master's, rotated. A non-zero interblade phase angle (complex
// periodicity with a phase lag) would change only how the slave value is formed from the master's history.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// Affine map x ↦ R(angle) x + shift, R a rotation about +z.
struct PeriodicMap {
  double angle = 0;  ///< [rad]
  Vec3 shift{};      ///< [m]
  void apply(double& x, double& y, double& z) const {
    const double c = std::cos(angle), s = std::sin(angle);
    const double xr = c * x - s * y, yr = s * x + c * y;
    x = xr + shift[0];
    y = yr + shift[1];
    z += shift[2];
  }
  void apply_inverse(double& x, double& y, double& z) const {
    x -= shift[0];
    y -= shift[1];
    z -= shift[2];
    const double c = std::cos(angle), s = std::sin(angle);
    const double xr = c * x + s * y, yr = -s * x + c * y;
    x = xr;
    y = yr;
  }
  /// (this ∘ b)(x) = this(b(x)).
  PeriodicMap compose(const PeriodicMap& b) const {
    PeriodicMap r;
    r.angle = angle + b.angle;
    double x = b.shift[0], y = b.shift[1], z = b.shift[2];
    apply(x, y, z);
    r.shift = {x, y, z};
    return r;
  }
  PeriodicMap inverse() const {
    PeriodicMap r;
    r.angle = -angle;
    double x = 0, y = 0, z = 0;
    apply_inverse(x, y, z);
    r.shift = {x, y, z};
    return r;
  }
};

/// One periodic pairing of the case: node set `hi` is node set `lo` mapped by `map`.
struct PeriodicSpec {
  std::string lo, hi;
  PeriodicMap map;
};

/// Slave k is master[k] mapped by (cos_a[k], sin_a[k]) rotation and shift: x_s = R x_m + t, u_s = R u_m.
struct PeriodicLinks {
  std::vector<Index> master, slave;
  std::vector<double> cos_a, sin_a;
  std::vector<Vec3> shift;
  std::vector<Index> master_of;       ///< per node: its master, or itself
  std::vector<PeriodicMap> to_node;   ///< per node: the map master → node (identity for masters)
  bool empty() const { return master.empty(); }
  /// Puts every slave at its master's image, x_s = R x_m + t (positions; velocities take R alone).
  void place_slaves(double* x, double* y, double* z) const noexcept {
    for (std::size_t k = 0; k < slave.size(); ++k) {
      const Index m = master[k], s = slave[k];
      x[s] = cos_a[k] * x[m] - sin_a[k] * y[m] + shift[k][0];
      y[s] = sin_a[k] * x[m] + cos_a[k] * y[m] + shift[k][1];
      z[s] = z[m] + shift[k][2];
    }
  }
};

/// Pairs every node of each spec's `hi` set with the `lo` node its map takes onto it (tolerance 1e-6 of the mesh
/// size) and resolves chains (a corner periodic in two directions has one master). Throws InputError naming the
/// first node without a partner, or sets that differ in size.
PeriodicLinks pair_periodic_nodes(const HexMesh& mesh, const std::vector<PeriodicSpec>& specs);

}  // namespace tamale
