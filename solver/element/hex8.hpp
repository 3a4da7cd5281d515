// One-element math of the 8-node hexahedron with single-point integration: the mean-gradient (B) vectors from the
// element's bounding surface (the dual-mesh surface integral of eq. 11), the exact trilinear volume, the
// characteristic length of the time-step limit, and the deformation modes of Table 1.
// Node order is VTK's (= the paper's Fig. 1): 0..3 the bottom face counter-clockwise, 4..7 the top face.
#pragma once
#include <array>
#include <cmath>

#include "solver/core/lane_math.hpp"

namespace tamale::hex8 {

/// Eight nodal values of one element (T = double), or of one vector of elements (lagrange/simd_pack.hpp).
template <class T>
using NodalT = std::array<T, 8>;
using Nodal = NodalT<double>;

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
template <class T>
struct GeometryT {
  NodalT<T> bx, by, bz;  ///< B_I = ∫_V ∇N_I dV  [m²]; ∇N_I (mean) = B_I / V
  T volume = 0.0;        ///< exact trilinear volume [m³]
  T max_face_area = 0.0; ///< largest |∫ n dS| over the six faces [m²]
};
using Geometry = GeometryT<double>;

/// B_I = ∫_V ∇N_I dV = ∮_S N_I n dS, integrated exactly over the six bilinear faces. A face x(s,t) = x0 + a s + c t + b s t
/// has n dS = [a×c + s (a×b) + t (b×c)] ds dt, so node k (at s_k, t_k) receives a×c + (s_k a×b + t_k b×c)/3. On a planar
/// parallelogram face this is a quarter of the face's area vector: the dual-mesh area ΔS' n' of eq. (11). Because the
/// isoparametric map reproduces x, Σ_I x_I ⊗ B_I = V·I exactly: linear fields give exact gradients (patch test) and V follows.
/// `WithFaceArea` false skips the largest-face area (only the time-step limit needs it).
template <bool WithFaceArea = true, class T>
[[gnu::always_inline]] inline void compute_geometry(const NodalT<T>& x, const NodalT<T>& y, const NodalT<T>& z,
                                                    GeometryT<T>& g) noexcept {
  T bx[8] = {}, by[8] = {}, bz[8] = {};  // locals: the compiler need not assume they alias the inputs
  T max_area2 = 0.0;
  for (const auto& f : kFaces) {
    const int p0 = f[0], p1 = f[1], p2 = f[2], p3 = f[3];
    const T dx02 = x[p2] - x[p0], dx13 = x[p3] - x[p1];  // diagonals
    const T dy02 = y[p2] - y[p0], dy13 = y[p3] - y[p1];
    const T dz02 = z[p2] - z[p0], dz13 = z[p3] - z[p1];
    // a = ¼(d02 − d13), c = ¼(d02 + d13), b = ¼(x0 − x1 + x2 − x3)
    const T ax = 0.25 * (dx02 - dx13), ay = 0.25 * (dy02 - dy13), az = 0.25 * (dz02 - dz13);
    const T cx = 0.25 * (dx02 + dx13), cy = 0.25 * (dy02 + dy13), cz = 0.25 * (dz02 + dz13);
    const T qx = 0.25 * (x[p0] - x[p1] + x[p2] - x[p3]);
    const T qy = 0.25 * (y[p0] - y[p1] + y[p2] - y[p3]);
    const T qz = 0.25 * (z[p0] - z[p1] + z[p2] - z[p3]);
    const T Ax = ay * cz - az * cy, Ay = az * cx - ax * cz, Az = ax * cy - ay * cx;  // a×c
    const T abx = ay * qz - az * qy, aby = az * qx - ax * qz, abz = ax * qy - ay * qx;  // a×b
    const T bcx = qy * cz - qz * cy, bcy = qz * cx - qx * cz, bcz = qx * cy - qy * cx;  // b×c
    constexpr double third = 1.0 / 3.0;
    const T Px = third * (abx + bcx), Py = third * (aby + bcy), Pz = third * (abz + bcz);
    const T Mx = third * (abx - bcx), My = third * (aby - bcy), Mz = third * (abz - bcz);
    // (s, t) = (−,−), (+,−), (+,+), (−,+) for p0..p3.
    bx[p0] += Ax - Px; by[p0] += Ay - Py; bz[p0] += Az - Pz;
    bx[p1] += Ax + Mx; by[p1] += Ay + My; bz[p1] += Az + Mz;
    bx[p2] += Ax + Px; by[p2] += Ay + Py; bz[p2] += Az + Pz;
    bx[p3] += Ax - Mx; by[p3] += Ay - My; bz[p3] += Az - Mz;
    if constexpr (WithFaceArea) {
      const T area2 = 16.0 * (Ax * Ax + Ay * Ay + Az * Az);
      max_area2 = vselect(area2 > max_area2, area2, max_area2);
    }
  }
  // V = (1/3) Σ_I (x_I − x̄)·B_I; taking the centroid out (Σ_I B_I = 0) keeps round-off small.
  T xm = 0.0, ym = 0.0, zm = 0.0;
  for (int i = 0; i < 8; ++i) {
    xm += x[i];
    ym += y[i];
    zm += z[i];
  }
  xm *= 0.125;
  ym *= 0.125;
  zm *= 0.125;
  T v = 0.0;
  for (int i = 0; i < 8; ++i) {
    v += (x[i] - xm) * bx[i] + (y[i] - ym) * by[i] + (z[i] - zm) * bz[i];
    g.bx[i] = bx[i];
    g.by[i] = by[i];
    g.bz[i] = bz[i];
  }
  g.volume = v / 3.0;
  if constexpr (WithFaceArea)
    g.max_face_area = vsqrt(max_area2);
  else
    g.max_face_area = 0.0;
}

/// The exact trilinear volume alone, for where only the volume is wanted (the remap's swept-face and relaxed volumes,
/// ale/advect.cpp): V = ∮_S (x − x̄) n_x dS (the divergence theorem with the field x − x̄), i.e. Σ_I (x_I − x̄) B_xI with
/// the x components of compute_geometry's face integrals, a third of its cross products. Equal to compute_geometry's
/// volume (the mean of the x, y and z forms) to round-off.
template <class T>
[[gnu::always_inline]] inline T volume(const NodalT<T>& x, const NodalT<T>& y, const NodalT<T>& z) noexcept {
  T xm = 0.0;
  for (int i = 0; i < 8; ++i) xm += x[i];
  xm *= 0.125;
  constexpr double third = 1.0 / 3.0;
  T v = 0.0;
  for (const auto& f : kFaces) {
    const int p0 = f[0], p1 = f[1], p2 = f[2], p3 = f[3];
    const T dy02 = y[p2] - y[p0], dy13 = y[p3] - y[p1];
    const T dz02 = z[p2] - z[p0], dz13 = z[p3] - z[p1];
    const T ay = 0.25 * (dy02 - dy13), az = 0.25 * (dz02 - dz13);
    const T cy = 0.25 * (dy02 + dy13), cz = 0.25 * (dz02 + dz13);
    const T qy = 0.25 * (y[p0] - y[p1] + y[p2] - y[p3]);
    const T qz = 0.25 * (z[p0] - z[p1] + z[p2] - z[p3]);
    const T Ax = ay * cz - az * cy, abx = ay * qz - az * qy, bcx = qy * cz - qz * cy;  // x of a×c, a×b, b×c
    const T Px = third * (abx + bcx), Mx = third * (abx - bcx);
    v += (x[p0] - xm) * (Ax - Px) + (x[p1] - xm) * (Ax + Mx) + (x[p2] - xm) * (Ax + Px) + (x[p3] - xm) * (Ax - Mx);
  }
  return v;
}

/// Characteristic length of the Lagrangian time-step limit (paper p. 5): volume over the largest face area.
template <class T>
inline T characteristic_length(const GeometryT<T>& g) noexcept {
  return g.volume / g.max_face_area;
}

/// Hourglass shape vectors at the current configuration. Basis "table1" uses the paper's Γ_Ik as they stand (eq. 14);
/// "orthogonal" uses the Flanagan–Belytschko projection γ_Ik = Γ_Ik − (Σ_J Γ_Jk x_J)·B_I / V, which equals Γ_Ik on a
/// parallelepiped but is orthogonal to every linear velocity field on a distorted element too.
template <bool Orthogonal, class T>
inline void compute_hourglass_shapes(const NodalT<T>& x, const NodalT<T>& y, const NodalT<T>& z,
                                     const GeometryT<T>& g, T (&gamma)[4][8]) noexcept {
  for (int k = 0; k < 4; ++k) {
    if constexpr (Orthogonal) {
      T gx = 0.0, gy = 0.0, gz = 0.0;
      for (int j = 0; j < 8; ++j) {
        gx += kGamma[k][j] * x[j];
        gy += kGamma[k][j] * y[j];
        gz += kGamma[k][j] * z[j];
      }
      const T inv_v = 1.0 / g.volume;
      for (int i = 0; i < 8; ++i)
        gamma[k][i] = kGamma[k][i] - inv_v * (gx * g.bx[i] + gy * g.by[i] + gz * g.bz[i]);
    } else {
      for (int i = 0; i < 8; ++i) gamma[k][i] = kGamma[k][i];
    }
  }
}

}  // namespace tamale::hex8
