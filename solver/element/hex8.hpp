// One-element math of the 8-node hexahedron with single-point integration: the mean-gradient (B) vectors from the
// element's bounding surface (the dual-mesh surface integral of eq. 11), the exact trilinear volume, the
// characteristic length of the time-step limit, and the deformation modes of Table 1.
// Node order is VTK's (= the paper's Fig. 1): 0..3 the bottom face counter-clockwise, 4..7 the top face.
#pragma once
#include <array>
#include <cmath>

namespace tamale::hex8 {

using Nodal = std::array<double, 8>;

/// Table 1: hourglass basis vectors Γ_Ik (k = 0..3 are the paper's Hourglass 1..4).
inline constexpr double kGamma[4][8] = {
    {-1, -1, 1, 1, 1, 1, -1, -1},
    {-1, 1, 1, -1, 1, -1, -1, 1},
    {1, -1, 1, -1, 1, -1, 1, -1},
    {1, -1, 1, -1, -1, 1, -1, 1},
};

/// The six faces, nodes ordered counter-clockwise seen from outside (so x_s × x_t points outward).
inline constexpr int kFaces[6][4] = {
    {0, 3, 2, 1},  // ζ = -1
    {4, 5, 6, 7},  // ζ = +1
    {0, 1, 5, 4},  // η = -1
    {2, 3, 7, 6},  // η = +1
    {0, 4, 7, 3},  // ξ = -1
    {1, 2, 6, 5},  // ξ = +1
};

/// Geometry of one element at one configuration.
struct Geometry {
  Nodal bx, by, bz;      ///< B_I = ∫_V ∇N_I dV  [m²]; ∇N_I (mean) = B_I / V
  double volume = 0;     ///< exact trilinear volume [m³]
  double max_face_area = 0;  ///< largest |∫ n dS| over the six faces [m²]
};

/// B_I = ∫_V ∇N_I dV = ∮_S N_I n dS, integrated exactly over the six bilinear faces. A face x(s,t) = x0 + a s + c t + b s t
/// has n dS = [a×c + s (a×b) + t (b×c)] ds dt, so node k (at s_k, t_k) receives a×c + (s_k a×b + t_k b×c)/3. On a planar
/// parallelogram face this is a quarter of the face's area vector: the dual-mesh area ΔS' n' of eq. (11). Because the
/// isoparametric map reproduces x, Σ_I x_I ⊗ B_I = V·I exactly: linear fields give exact gradients (patch test) and V follows.
inline void compute_geometry(const Nodal& x, const Nodal& y, const Nodal& z, Geometry& g) noexcept {
  g.bx.fill(0.0);
  g.by.fill(0.0);
  g.bz.fill(0.0);
  double max_area2 = 0.0;
  constexpr double s_k[4] = {-1, 1, 1, -1};
  constexpr double t_k[4] = {-1, -1, 1, 1};
  for (const auto& f : kFaces) {
    const int p0 = f[0], p1 = f[1], p2 = f[2], p3 = f[3];
    const double ax = 0.25 * (-x[p0] + x[p1] + x[p2] - x[p3]);
    const double ay = 0.25 * (-y[p0] + y[p1] + y[p2] - y[p3]);
    const double az = 0.25 * (-z[p0] + z[p1] + z[p2] - z[p3]);
    const double cx = 0.25 * (-x[p0] - x[p1] + x[p2] + x[p3]);
    const double cy = 0.25 * (-y[p0] - y[p1] + y[p2] + y[p3]);
    const double cz = 0.25 * (-z[p0] - z[p1] + z[p2] + z[p3]);
    const double bx = 0.25 * (x[p0] - x[p1] + x[p2] - x[p3]);
    const double by = 0.25 * (y[p0] - y[p1] + y[p2] - y[p3]);
    const double bz = 0.25 * (z[p0] - z[p1] + z[p2] - z[p3]);
    const double acx = ay * cz - az * cy, acy = az * cx - ax * cz, acz = ax * cy - ay * cx;
    const double abx = ay * bz - az * by, aby = az * bx - ax * bz, abz = ax * by - ay * bx;
    const double bcx = by * cz - bz * cy, bcy = bz * cx - bx * cz, bcz = bx * cy - by * cx;
    const double area2 = 16.0 * (acx * acx + acy * acy + acz * acz);
    max_area2 = area2 > max_area2 ? area2 : max_area2;
    for (int k = 0; k < 4; ++k) {
      const int node = f[k];
      const double s3 = s_k[k] / 3.0, t3 = t_k[k] / 3.0;
      g.bx[node] += acx + s3 * abx + t3 * bcx;
      g.by[node] += acy + s3 * aby + t3 * bcy;
      g.bz[node] += acz + s3 * abz + t3 * bcz;
    }
  }
  // V = (1/3) Σ_I (x_I − x̄)·B_I; taking the centroid out (Σ_I B_I = 0) keeps round-off small.
  double xm = 0, ym = 0, zm = 0;
  for (int i = 0; i < 8; ++i) {
    xm += x[i];
    ym += y[i];
    zm += z[i];
  }
  xm *= 0.125;
  ym *= 0.125;
  zm *= 0.125;
  double v = 0.0;
  for (int i = 0; i < 8; ++i) v += (x[i] - xm) * g.bx[i] + (y[i] - ym) * g.by[i] + (z[i] - zm) * g.bz[i];
  g.volume = v / 3.0;
  g.max_face_area = std::sqrt(max_area2);
}

/// Characteristic length of the Lagrangian time-step limit (paper p. 5): volume over the largest face area.
inline double characteristic_length(const Geometry& g) noexcept { return g.volume / g.max_face_area; }

/// Hourglass shape vectors at the current configuration. Basis "table1" uses the paper's Γ_Ik as they stand (eq. 14);
/// "orthogonal" uses the Flanagan–Belytschko projection γ_Ik = Γ_Ik − (Σ_J Γ_Jk x_J)·B_I / V, which equals Γ_Ik on a
/// parallelepiped but is orthogonal to every linear velocity field on a distorted element too.
template <bool Orthogonal>
inline void compute_hourglass_shapes(const Nodal& x, const Nodal& y, const Nodal& z, const Geometry& g,
                                     double (&gamma)[4][8]) noexcept {
  for (int k = 0; k < 4; ++k) {
    if constexpr (Orthogonal) {
      double gx = 0, gy = 0, gz = 0;
      for (int j = 0; j < 8; ++j) {
        gx += kGamma[k][j] * x[j];
        gy += kGamma[k][j] * y[j];
        gz += kGamma[k][j] * z[j];
      }
      const double inv_v = 1.0 / g.volume;
      for (int i = 0; i < 8; ++i)
        gamma[k][i] = kGamma[k][i] - inv_v * (gx * g.bx[i] + gy * g.by[i] + gz * g.bz[i]);
    } else {
      for (int i = 0; i < 8; ++i) gamma[k][i] = kGamma[k][i];
    }
  }
}

}  // namespace tamale::hex8
