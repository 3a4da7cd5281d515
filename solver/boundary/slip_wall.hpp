// Slip walls (paper p. 5: "zero velocity and displacement normal to the hub/tip surface"): planes from any face
// set (normal from the face areas, fixed) and cylinders about the machine axis (hub and tip; normal radial at the
// node's current position, the node projected back onto the radius after the position update). A node on several
// walls (an edge) loses the velocity along every wall normal.
#pragma once
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "solver/core/types.hpp"

namespace tamale {

class SlipWalls {
 public:
  void add_plane(Index node, double nx, double ny, double nz) {
    const std::size_t k = entry(node);
    if (planes_[k] < 3) {
      normals_[9 * k + 3 * planes_[k]] = nx;
      normals_[9 * k + 3 * planes_[k] + 1] = ny;
      normals_[9 * k + 3 * planes_[k] + 2] = nz;
      ++planes_[k];
    }
  }
  void add_cylinder(Index node, double radius) { radius_[entry(node)] = radius; }
  bool empty() const { return nodes_.empty(); }
  const std::vector<Index>& nodes() const { return nodes_; }

  /// Removes the velocity components along the wall normals (orthonormalised per node).
  void apply_velocity(const double* x, const double* y, double* vx, double* vy, double* vz) const noexcept {
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const Index n = nodes_[k];
      double basis[4][3];
      int nb = 0;
      auto add = [&](double a, double b, double c) {
        for (int j = 0; j < nb; ++j) {
          const double d = a * basis[j][0] + b * basis[j][1] + c * basis[j][2];
          a -= d * basis[j][0];
          b -= d * basis[j][1];
          c -= d * basis[j][2];
        }
        const double len = std::sqrt(a * a + b * b + c * c);
        if (len > 1e-8) {
          basis[nb][0] = a / len;
          basis[nb][1] = b / len;
          basis[nb][2] = c / len;
          ++nb;
        }
      };
      for (int p = 0; p < planes_[k]; ++p) add(normals_[9 * k + 3 * p], normals_[9 * k + 3 * p + 1], normals_[9 * k + 3 * p + 2]);
      if (radius_[k] > 0.0) {
        const double r = std::hypot(x[n], y[n]);
        add(x[n] / r, y[n] / r, 0.0);
      }
      for (int j = 0; j < nb; ++j) {
        const double d = vx[n] * basis[j][0] + vy[n] * basis[j][1] + vz[n] * basis[j][2];
        vx[n] -= d * basis[j][0];
        vy[n] -= d * basis[j][1];
        vz[n] -= d * basis[j][2];
      }
    }
  }
  /// Puts nodes of cylindrical walls back onto their radius (the tangential step of eq. 18 leaves the circle).
  void apply_position(double* x, double* y) const noexcept {
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      if (!(radius_[k] > 0.0)) continue;
      const Index n = nodes_[k];
      const double r = std::hypot(x[n], y[n]);
      x[n] *= radius_[k] / r;
      y[n] *= radius_[k] / r;
    }
  }

 private:
  std::size_t entry(Index node) {
    auto [it, fresh] = index_.try_emplace(node, nodes_.size());
    if (fresh) {
      nodes_.push_back(node);
      planes_.push_back(0);
      normals_.resize(normals_.size() + 9, 0.0);
      radius_.push_back(0.0);
    }
    return it->second;
  }
  std::map<Index, std::size_t> index_;
  std::vector<Index> nodes_;
  std::vector<std::uint8_t> planes_;
  std::vector<double> normals_, radius_;
};

}  // namespace tamale
