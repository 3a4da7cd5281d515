// Modal analysis about the steady rotating state: tangent stiffness from the solid kernel, Spectra shift-invert.
#include "solver/modal/modal.hpp"

#include <Eigen/Sparse>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "solver/core/error.hpp"
#include "solver/lagrange/solid_kernel.hpp"

namespace tamale {
namespace {

/// One element's kernel on its own eight nodes (local connectivity 0..7), reading the solver's state of element e.
struct LocalElement {
  Index conn[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  double xo[8], yo[8], zo[8], x1[8], y1[8], z1[8], vx[8], vy[8], vz[8];
  double fx[8], fy[8], fz[8], hx[8], hy[8], hz[8];
  ElementState in, out;
  double mass = 0, dt_limit = 0;
  LocalElement() {
    in.resize(1);
    out.resize(1);
  }
  SolidKernelData data() {
    return {conn, xo, yo, zo, x1, y1, z1, vx, vy, vz, fx, fy, fz, hx, hy, hz, arrays_of(std::as_const(in)), arrays_of(out),
            &mass, &dt_limit};
  }
};

/// Total nodal force (stress + hourglass) of the element displaced by δ along local dof j (node j/3, component j%3)
/// from its state, as one explicit step of unit Δt with velocity δ: the incremental tangent of the kernel.
template <HourglassKind H, bool Orthogonal>
void element_forces(LocalElement& le, const SolidKernelParams& p, int j, double delta,
                    double (&f)[24]) {
  for (int i = 0; i < 8; ++i) {
    le.x1[i] = le.xo[i];
    le.y1[i] = le.yo[i];
    le.z1[i] = le.zo[i];
    le.vx[i] = le.vy[i] = le.vz[i] = 0.0;
    le.fx[i] = le.fy[i] = le.fz[i] = le.hx[i] = le.hy[i] = le.hz[i] = 0.0;
  }
  const int node = j / 3, comp = j % 3;
  (comp == 0 ? le.x1 : comp == 1 ? le.y1 : le.z1)[node] += delta;
  (comp == 0 ? le.vx : comp == 1 ? le.vy : le.vz)[node] = delta;
  solid_element<H, Orthogonal, true>(le.data(), p, 1.0, OneElement{0, le.conn});
  for (int i = 0; i < 8; ++i) {
    f[3 * i] = le.fx[i] + le.hx[i];
    f[3 * i + 1] = le.fy[i] + le.hy[i];
    f[3 * i + 2] = le.fz[i] + le.hz[i];
  }
}

template <HourglassKind H, bool Orthogonal>
void block_tangent(const LagrangeSolver& s, const SolidBlock& block, TangentStiffness& k) {
  SolidBlock b = block;
  b.q_linear = b.q_quadratic = 0.0;  // the shock viscosity of a perturbation is not a stiffness
  const SolidKernelParams p = SolidKernelParams::of(b);
  const NodeFields& n = s.nodes();
  const ElementState& st = s.elements().cur;
  LocalElement le;
  double fp[24], fm[24], ke[24][24];
  for (Index e : b.elements) {
    const Index* nd = s.mesh().connectivity.data() + 8 * static_cast<std::size_t>(e);
    for (int i = 0; i < 8; ++i) {
      le.xo[i] = n.cur.x[nd[i]];
      le.yo[i] = n.cur.y[nd[i]];
      le.zo[i] = n.cur.z[nd[i]];
    }
    le.in.sxx[0] = st.sxx[e];
    le.in.syy[0] = st.syy[e];
    le.in.szz[0] = st.szz[e];
    le.in.sxy[0] = st.sxy[e];
    le.in.syz[0] = st.syz[e];
    le.in.szx[0] = st.szx[e];
    le.in.q[0] = 0.0;
    le.in.volume[0] = st.volume[e];
    for (int i = 0; i < 12; ++i) le.in.hourglass[i] = st.hourglass[12 * static_cast<std::size_t>(e) + i];
    le.mass = s.elements().mass[e];
    const double delta = 1e-7 * std::cbrt(st.volume[e]);
    for (int j = 0; j < 24; ++j) {
      element_forces<H, Orthogonal>(le, p, j, delta, fp);
      element_forces<H, Orthogonal>(le, p, j, -delta, fm);
      for (int i = 0; i < 24; ++i) ke[i][j] = -(fp[i] - fm[i]) / (2.0 * delta);
    }
    double kmax = 0, amax = 0;
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 24; ++j) {
        kmax = std::max(kmax, std::fabs(ke[i][j]));
        amax = std::max(amax, std::fabs(ke[i][j] - ke[j][i]));
      }
    k.asymmetry = std::max(k.asymmetry, amax / kmax);
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 24; ++j) {
        k.row.push_back(static_cast<int>(3 * nd[i / 3] + i % 3));
        k.col.push_back(static_cast<int>(3 * nd[j / 3] + j % 3));
        k.value.push_back(0.5 * (ke[i][j] + ke[j][i]));
      }
  }
}

}  // namespace

TangentStiffness assemble_tangent_stiffness(const LagrangeSolver& s) {
  TangentStiffness k;
  for (const SolidBlock& b : s.blocks()) {
    switch (b.hourglass) {
      case HourglassKind::Viscous:  // a damper: no stiffness (see modal.hpp)
      case HourglassKind::None: block_tangent<HourglassKind::None, false>(s, b, k); break;
      case HourglassKind::Stiffness: block_tangent<HourglassKind::Stiffness, true>(s, b, k); break;
      case HourglassKind::AssumedStrain: block_tangent<HourglassKind::AssumedStrain, true>(s, b, k); break;
    }
  }
  const double w2 = s.omega() * s.omega();
  const NodeFields& n = s.nodes();
  if (w2 > 0)
    for (Index i = 0; i < n.size(); ++i)
      for (int c = 0; c < 2; ++c) {  // ∂(m Ω² (x, y, 0))/∂x = m Ω² P_xy: K gets −m Ω² P_xy
        k.row.push_back(static_cast<int>(3 * i + c));
        k.col.push_back(static_cast<int>(3 * i + c));
        k.value.push_back(-n.mass[i] * w2);
      }
  return k;
}

std::vector<ModeShape> compute_modes(const LagrangeSolver& s, int count, const TipFrame& tip) {
  const NodeFields& n = s.nodes();
  const Index nn = n.size();
  std::vector<int> free_of(3 * static_cast<std::size_t>(nn), -1), dof;
  // The solid's free components: in a coupled model the air's nodes have no stiffness here (K_T is the solid
  // kernel's), so they are left out, and the modes are the blade's in vacuum about its current state.
  const auto& medium = s.node_medium();
  for (Index i = 0; i < nn; ++i)
    for (int c = 0; c < 3; ++c)
      if (!((n.fixed[i] >> c) & 1) && n.mass[i] > 0 && medium[i] == static_cast<std::uint8_t>(Medium::Solid)) {
        free_of[3 * i + c] = static_cast<int>(dof.size());
        dof.push_back(static_cast<int>(3 * i + c));
      }
  const int nf = static_cast<int>(dof.size());
  if (count < 1 || count >= nf / 2) throw InputError("modal.count must be at least 1 and below half the free degrees of freedom");
  std::vector<double> inv_sqrt_m(static_cast<std::size_t>(nf));
  for (int a = 0; a < nf; ++a) inv_sqrt_m[a] = 1.0 / std::sqrt(n.mass[dof[a] / 3]);
  const TangentStiffness k = assemble_tangent_stiffness(s);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(k.value.size());
  for (std::size_t q = 0; q < k.value.size(); ++q) {
    const int a = free_of[k.row[q]], b = free_of[k.col[q]];
    if (a >= 0 && b >= 0) t.emplace_back(a, b, k.value[q] * inv_sqrt_m[a] * inv_sqrt_m[b]);
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(t.begin(), t.end());  // duplicates (shared nodes) are summed
  A.makeCompressed();
  // Shift just below zero: the lowest modes are the wanted ones, and a viscous block's zero-energy hourglass patterns
  // keep K_T singular (a shift of −(2π·1 Hz)² keeps the factorisation regular).
  const double sigma = -std::pow(2.0 * std::numbers::pi, 2);
  Spectra::SparseSymShiftSolve<double> op(A);
  const int ncv = std::min(nf, std::max(2 * count + 1, count + 20));
  Spectra::SymEigsShiftSolver<Spectra::SparseSymShiftSolve<double>> eigs(op, count, ncv, sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw SimulationError("modal analysis: the shift-invert Lanczos iteration (Spectra) did not converge");
  const Eigen::VectorXd lam = eigs.eigenvalues();
  const Eigen::MatrixXd vec = eigs.eigenvectors();
  std::vector<int> order(static_cast<std::size_t>(lam.size()));
  for (int i = 0; i < lam.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lam[a] < lam[b]; });
  std::vector<ModeShape> modes;
  for (int i : order) {
    ModeShape m;
    m.eigenvalue = lam[i];
    const double w = std::sqrt(std::fabs(lam[i]));
    m.frequency_hz = (lam[i] >= 0 ? w : -w) / (2.0 * std::numbers::pi);
    m.ux.assign(nn, 0.0);
    m.uy.assign(nn, 0.0);
    m.uz.assign(nn, 0.0);
    for (int a = 0; a < nf; ++a) {
      const double v = vec(a, i) * inv_sqrt_m[a];
      const int node = dof[a] / 3, c = dof[a] % 3;
      (c == 0 ? m.ux : c == 1 ? m.uy : m.uz)[node] = v;
    }
    modes.push_back(std::move(m));
  }
  label_modes(modes, s, tip);
  return modes;
}

double lowest_frequency_hz(const LagrangeSolver& s) {
  for (const auto& b : s.blocks())
    if (b.hourglass == HourglassKind::Viscous)
      throw InputError("relax.damping_frequency_hz: the blade's frequency cannot come from a modal analysis with "
                       "structure.hourglass = \"viscous\" (eq. 15 is a damper, no stiffness); give it (the vacuum "
                       "run's bending peak) or use a stiffness form");
  const std::vector<ModeShape> modes = compute_modes(s, 1, {});
  if (modes.empty() || !(modes.front().frequency_hz > 0))
    throw SimulationError("relax.damping_frequency_hz: the lowest mode of the blade about its state at release is not "
                          "a vibration (eigenvalue " + std::to_string(modes.empty() ? 0.0 : modes.front().eigenvalue) +
                          "); give the frequency");
  return modes.front().frequency_hz;
}

void label_modes(std::vector<ModeShape>& modes, const LagrangeSolver& s, const TipFrame& tip) {
  if (tip.le < 0 || tip.mid < 0 || tip.te < 0) {
    for (std::size_t i = 0; i < modes.size(); ++i) modes[i].label = "mode " + std::to_string(i + 1);
    return;
  }
  const NodeFields& n = s.nodes();
  const double* nv = tip.normal;
  double ch[3] = {n.cur.x[tip.te] - n.cur.x[tip.le], n.cur.y[tip.te] - n.cur.y[tip.le], n.cur.z[tip.te] - n.cur.z[tip.le]};
  const double cl = std::sqrt(ch[0] * ch[0] + ch[1] * ch[1] + ch[2] * ch[2]);
  for (double& v : ch) v /= cl;
  const double r = std::hypot(n.cur.x[tip.mid], n.cur.y[tip.mid]);
  const double er[3] = {n.cur.x[tip.mid] / r, n.cur.y[tip.mid] / r, 0.0};
  int bending = 0, torsion = 0, edgewise = 0, extension = 0;
  for (ModeShape& m : modes) {
    auto along = [&](Index i, const double* d) { return m.ux[i] * d[0] + m.uy[i] * d[1] + m.uz[i] * d[2]; };
    const double w_le = along(tip.le, nv), w_mid = along(tip.mid, nv), w_te = along(tip.te, nv);
    const double scale = std::max({std::fabs(w_le), std::fabs(w_mid), std::fabs(w_te), 1e-300});
    m.tip_normal[0] = w_le / scale;
    m.tip_normal[1] = w_mid / scale;
    m.tip_normal[2] = w_te / scale;
    const double flap = 0.5 * (w_le + w_te), twist = 0.5 * (w_te - w_le);
    const double chord = std::fabs(along(tip.mid, ch)), radial = std::fabs(along(tip.mid, er));
    const double normal = std::max(std::fabs(flap), std::fabs(twist));
    if (std::max(chord, radial) > normal)
      m.label = chord >= radial ? "edgewise " + std::to_string(++edgewise) : "extension " + std::to_string(++extension);
    else if (std::fabs(twist) > std::fabs(flap))
      m.label = "torsion " + std::to_string(++torsion);
    else
      m.label = "bending " + std::to_string(++bending);
  }
}

}  // namespace tamale
