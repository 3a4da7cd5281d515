// Slip walls (paper p. 5: "zero velocity and displacement normal to the hub/tip surface"): planes from any face
// set (normal from the face areas, fixed) and cylinders about the machine axis (hub and tip; normal radial at the
// node's current position, the node projected back onto the radius after the position update). A node on several
// walls (an edge) loses the velocity along every wall normal.
#pragma once
#include <algorithm>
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
      const int nb = normal_basis(k, x, y, basis);
      for (int j = 0; j < nb; ++j) {
        const double d = vx[n] * basis[j][0] + vy[n] * basis[j][1] + vz[n] * basis[j][2];
        vx[n] -= d * basis[j][0];
        vy[n] -= d * basis[j][1];
        vz[n] -= d * basis[j][2];
      }
    }
  }
  /// Eq. (17) with the time-centred Coriolis force of rotating_frame.hpp solved *with* the wall reaction: for a wall
  /// node, v⁺ ∈ T (the tangent space, projector P) and v⁺ = P(v⁻ + Δt a) − ωΔt P J (v⁻ + v⁺), J v = ẑ × v, i.e.
  /// (I + ωΔt P J) v⁺ = P(v⁻ + Δt a) − ωΔt P J v⁻, solved exactly (3×3). Projecting after an unconstrained Coriolis
  /// solve instead would let the implicit solve turn the (wall-supported) normal acceleration, e.g. the centrifugal
  /// Ω²r at a tip wall, into tangential velocity by ωΔt per step, and shrink the tangential velocity by 1/(1 + (ωΔt)²):
  /// at 20,000 rpm both wreck a steady swirl within a few hundred steps. On a cylinder about z the result is
  /// v⁺ = P(v⁻ + Δt a): Coriolis of the tangential motion is normal to the wall, carried by the wall.
  /// `accel(n, a)` gives node n's acceleration of eq. (16) including the centripetal term; v⁻ from `v0*`, v⁺ into `v*`.
  template <class Accel>
  void advance_velocity_in_rotating_frame(double omega, double dt, const double* x, const double* y, Accel&& accel,
                                          const double* v0x, const double* v0y, const double* v0z, double* vx,
                                          double* vy, double* vz) const noexcept {
    const double c = omega * dt;
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const Index n = nodes_[k];
      double basis[4][3];
      const int nb = normal_basis(k, x, y, basis);
      double pm[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // P = I − Σ n nᵀ
      for (int j = 0; j < nb; ++j)
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) pm[r][q] -= basis[j][r] * basis[j][q];
      // PJ: J = [[0,−1,0],[1,0,0],[0,0,0]]
      double pj[3][3];
      for (int r = 0; r < 3; ++r) {
        pj[r][0] = pm[r][1];
        pj[r][1] = -pm[r][0];
        pj[r][2] = 0.0;
      }
      double acc[3];
      accel(n, acc);
      const double w[3] = {v0x[n] + dt * acc[0], v0y[n] + dt * acc[1], v0z[n] + dt * acc[2]};
      const double v0[3] = {v0x[n], v0y[n], v0z[n]};
      double rhs[3], a[3][3];
      for (int r = 0; r < 3; ++r) {
        rhs[r] = 0.0;
        for (int q = 0; q < 3; ++q) {
          rhs[r] += pm[r][q] * w[q] - c * pj[r][q] * v0[q];
          a[r][q] = (r == q ? 1.0 : 0.0) + c * pj[r][q];
        }
      }
      // Cramer's rule: det(a) = det(I + cPJP) on T times 1 on N, > 0 (PJP is skew-symmetric).
      const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
      double sol[3];
      for (int col = 0; col < 3; ++col) {
        double m[3][3];
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) m[r][q] = q == col ? rhs[r] : a[r][q];
        sol[col] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                    m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
      }
      vx[n] = sol[0];
      vy[n] = sol[1];
      vz[n] = sol[2];
    }
  }
  /// Turns the velocity of every node on a cylindrical wall by the azimuth it moved from (x0, y0) to (x1, y1): the
  /// wall's normal reaction supplies the centripetal acceleration u_θ²/r of sliding along it and does no work.
  void apply_velocity_turn(const double* x0, const double* y0, const double* x1, const double* y1, double* vx,
                           double* vy) const noexcept {
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      if (!(radius_[k] > 0.0)) continue;
      const Index n = nodes_[k];
      const double rr = std::sqrt((x0[n] * x0[n] + y0[n] * y0[n]) * (x1[n] * x1[n] + y1[n] * y1[n]));
      const double c = (x0[n] * x1[n] + y0[n] * y1[n]) / rr, s = (x0[n] * y1[n] - y0[n] * x1[n]) / rr;
      const double ux = vx[n], uy = vy[n];
      vx[n] = c * ux - s * uy;
      vy[n] = s * ux + c * uy;
    }
  }
  /// The response of a wall node's rotating-frame solve to an impulse p: Δv = R p with R = (I + cPJ)⁻¹ P (row-major),
  /// c = ωΔt, P the projector on the wall's tangent space at (x, y) (the slide surface's mobility, slide_surface.hpp).
  /// Returns false (R untouched) for a node on no wall.
  bool impulse_response(Index node, double c, const double* x, const double* y, double (&r)[9]) const noexcept {
    const auto it = index_.find(node);
    if (it == index_.end()) return false;
    double basis[4][3];
    const int nb = normal_basis(it->second, x, y, basis);
    double pm[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int j = 0; j < nb; ++j)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) pm[a][b] -= basis[j][a] * basis[j][b];
    // A = I + c P J, J = [[0,−1,0],[1,0,0],[0,0,0]]: (PJ)_{a0} = P_{a1}, (PJ)_{a1} = −P_{a0}.
    double a[3][3];
    for (int i = 0; i < 3; ++i) {
      a[i][0] = (i == 0) + c * pm[i][1];
      a[i][1] = (i == 1) - c * pm[i][0];
      a[i][2] = (i == 2);
    }
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    double inv[3][3];
    inv[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
    inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
    inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
    inv[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
    inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
    inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
    inv[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
    inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
    inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += inv[i][k] * pm[k][j];
        r[3 * i + j] = s;
      }
    return true;
  }
  /// The walls of the listed nodes only, in the listed order (nodes not in this set left out): structural subcycling moves
  /// the blade's slave nodes on the solid's substeps (lagrange/subcycle.cpp).
  SlipWalls restricted_to(const std::vector<Index>& nodes) const {
    SlipWalls w;
    for (Index n : nodes) {
      const auto it = index_.find(n);
      if (it == index_.end()) continue;  // a node removed from its walls stays listed, as in this set
      const std::size_t k = it->second, j = w.entry(n);
      w.planes_[j] = planes_[k];
      std::copy(normals_.begin() + 9 * k, normals_.begin() + 9 * k + 9, w.normals_.begin() + 9 * j);
      w.radius_[j] = radius_[k];
    }
    return w;
  }
  /// Removes a node from every wall (the air nodes on the blade tip, which follow the blade instead, p. 6).
  void remove(Index node) {
    const auto it = index_.find(node);
    if (it == index_.end()) return;
    const std::size_t k = it->second;
    planes_[k] = 0;
    radius_[k] = 0.0;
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
  // Orthonormalised wall normals of entry k at the node's current position (cylinders: radial); returns how many.
  int normal_basis(std::size_t k, const double* x, const double* y, double (&basis)[4][3]) const noexcept {
    const Index n = nodes_[k];
    int nb = 0;
    auto add = [&](double a, double b, double c) {
      for (int j = 0; j < nb; ++j) {
        const double d = a * basis[j][0] + b * basis[j][1] + c * basis[j][2];
        a -= d * basis[j][0];
        b -= d * basis[j][1];
        c -= d * basis[j][2];
      }
      const double len = std::sqrt(a * a + b * b + c * c);
      if (len > 1e-8 && nb < 3) {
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
    return nb;
  }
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
