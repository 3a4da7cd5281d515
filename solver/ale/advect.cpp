// Remap of mass, internal energy and momentum between the Lagrangian and relaxed meshes (see advect.hpp).
#include "solver/ale/advect.hpp"

#include <algorithm>
#include <cmath>

#include "solver/boundary/inflow_outflow.hpp"
#include "solver/core/parallel.hpp"
#include "solver/element/hex8.hpp"
#include "solver/mesh/face_geometry.hpp"

namespace tamale {

namespace {

// Edges of the hexahedron along ξ, η, ζ, each from its minus end to its plus end; local faces of those directions
// (hex8::kFaces: 0 ζ−, 1 ζ+, 2 η−, 3 η+, 4 ξ−, 5 ξ+).
constexpr int kEdges[3][4][2] = {{{0, 1}, {3, 2}, {4, 5}, {7, 6}},
                                 {{0, 3}, {1, 2}, {4, 7}, {5, 6}},
                                 {{0, 4}, {1, 5}, {2, 6}, {3, 7}}};
constexpr int kDirFaces[3][2] = {{4, 5}, {2, 3}, {0, 1}};

inline double van_leer(double a, double b) noexcept { return a * b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

// Solves the symmetric 3×3 system A g = b by the adjugate; a singular A (too few neighbours) gives g = 0.
inline void solve3(const double (&a)[6], const double (&b)[3], double (&g)[3]) noexcept {
  const double a00 = a[0], a11 = a[1], a22 = a[2], a01 = a[3], a12 = a[4], a02 = a[5];
  const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
  const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  const double scale = a00 * a11 * a22;
  if (!(std::fabs(det) > 1e-12 * std::fabs(scale))) {
    g[0] = g[1] = g[2] = 0.0;
    return;
  }
  const double inv = 1.0 / det;
  g[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) * inv;
  g[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) * inv;
  g[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv;
}

inline void map_point(const FaceTopology::Map& m, double& x, double& y, double& z) noexcept {  // right → left
  const double xr = m.c * x - m.s * y + m.t[0], yr = m.s * x + m.c * y + m.t[1];
  x = xr;
  y = yr;
  z += m.t[2];
}
inline void unmap_point(const FaceTopology::Map& m, double& x, double& y, double& z) noexcept {  // left → right
  x -= m.t[0];
  y -= m.t[1];
  z -= m.t[2];
  const double xr = m.c * x + m.s * y, yr = -m.s * x + m.c * y;
  x = xr;
  y = yr;
}

}  // namespace

Remapper::Remapper(const HexMesh& mesh, const std::vector<GasBlock>& blocks, FaceTopology topology,
                   const PeriodicLinks& periodic, AleOptions options)
    : mesh_(mesh), blocks_(blocks), topo_(std::move(topology)), periodic_(periodic), opt_(options) {
  const Index ne = mesh.num_elements(), nn = mesh.num_nodes();
  for (const auto& b : blocks_) elements_.insert(elements_.end(), b.elements.begin(), b.elements.end());
  std::sort(elements_.begin(), elements_.end());
  is_fluid_node_.assign(nn, 0);
  for (Index e : elements_)
    for (int k = 0; k < 8; ++k) is_fluid_node_[mesh.element_nodes(e)[k]] = 1;
  for (Index n = 0; n < nn; ++n)
    if (is_fluid_node_[n]) fluid_nodes_.push_back(n);
  for (auto* v : {&cx_, &cy_, &cz_, &rho_, &en_, &new_mass_, &new_energy_, &new_volume_}) v->assign(ne, 0.0);
  grad_rho_.assign(3 * static_cast<std::size_t>(ne), 0.0);
  grad_en_.assign(3 * static_cast<std::size_t>(ne), 0.0);
  vgrad_e_.assign(9 * static_cast<std::size_t>(ne), 0.0);
  vgrad_n_.assign(9 * static_cast<std::size_t>(nn), 0.0);
  for (auto* v : {&mold_, &mnew_, &dpx_, &dpy_, &dpz_, &dk_, &kin_, &loss_, &uox_, &uoy_, &uoz_}) v->assign(nn, 0.0);
  face_dm_.assign(topo_.faces.size(), 0.0);
  face_de_.assign(topo_.faces.size(), 0.0);
  face_dk_.assign(topo_.faces.size(), 0.0);
}

void Remapper::compute_dual_mass(const std::vector<double>& element_mass, std::vector<double>& out) const {
  const FaceTopology& t = topo_;
  parallel_for(static_cast<Index>(fluid_nodes_.size()), [&](Index k) noexcept {
    const Index n = fluid_nodes_[k];
    double m = 0.0;
    for (Index j = t.node_offsets[n]; j < t.node_offsets[n + 1]; ++j) m += 0.125 * element_mass[t.node_elements[j]];
    out[n] = m;
  });
  const PeriodicLinks& p = periodic_;
  for (std::size_t k = 0; k < p.slave.size(); ++k) out[p.master[k]] += out[p.slave[k]];
  for (std::size_t k = 0; k < p.slave.size(); ++k) out[p.slave[k]] = out[p.master[k]];
}

bool Remapper::remap(const double* xl, const double* yl, const double* zl, const double* xr, const double* yr,
                     const double* zr, const ElementState& s, const std::vector<double>& emass, const GhostState& ghost,
                     double* vx, double* vy, double* vz) {
  const Index* conn = mesh_.connectivity.data();
  const FaceTopology& t = topo_;
  const Index nel = static_cast<Index>(elements_.size());
  const bool second = opt_.second_order;
  // A. Element centroids, density, specific energy and velocity gradient on the Lagrangian mesh.
  parallel_for(nel, [&](Index k) noexcept {
    const Index e = elements_[k];
    const Index* nd = conn + 8 * static_cast<std::size_t>(e);
    hex8::Nodal x, y, z;
    double sx = 0, sy = 0, sz = 0;
    for (int i = 0; i < 8; ++i) {
      x[i] = xl[nd[i]];
      y[i] = yl[nd[i]];
      z[i] = zl[nd[i]];
      sx += x[i];
      sy += y[i];
      sz += z[i];
    }
    cx_[e] = 0.125 * sx;
    cy_[e] = 0.125 * sy;
    cz_[e] = 0.125 * sz;
    rho_[e] = emass[e] / s.volume[e];
    en_[e] = s.energy[e];
    if (second) {
      hex8::Geometry g;
      hex8::compute_geometry<false>(x, y, z, g);
      double* l = vgrad_e_.data() + 9 * static_cast<std::size_t>(e);
      for (int j = 0; j < 9; ++j) l[j] = 0.0;
      for (int i = 0; i < 8; ++i) {
        const double u[3] = {vx[nd[i]], vy[nd[i]], vz[nd[i]]};
        const double b[3] = {g.bx[i], g.by[i], g.bz[i]};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) l[3 * r + c] += u[r] * b[c];  // ∫∇u dV = Σ u_I ⊗ B_I
      }
    }
  });
  // B. Limited least-squares gradients of ρ and e (mirror ghosts on walls and outflow, the inflow state on inflow).
  if (second) {
    parallel_for(nel, [&](Index k) noexcept {
      const Index e = elements_[k];
      const Index* nd = conn + 8 * static_cast<std::size_t>(e);
      double a[6] = {0, 0, 0, 0, 0, 0}, br[3] = {0, 0, 0}, be[3] = {0, 0, 0};
      double fx[6][3];
      double rmin = rho_[e], rmax = rho_[e], emin = en_[e], emax = en_[e];
      for (int f = 0; f < 6; ++f) {
        double px = 0, py = 0, pz = 0;
        for (int j = 0; j < 4; ++j) {
          const Index n = nd[hex8::kFaces[f][j]];
          px += 0.25 * xl[n];
          py += 0.25 * yl[n];
          pz += 0.25 * zl[n];
        }
        fx[f][0] = px - cx_[e];
        fx[f][1] = py - cy_[e];
        fx[f][2] = pz - cz_[e];
        const FaceTopology::Face& fc = t.faces[t.elem_face[6 * static_cast<std::size_t>(e) + f]];
        double drho = 0, den = 0, d[3];
        if (fc.right >= 0) {
          const bool left = fc.left == e && fc.left_face == f;
          const Index o = left ? fc.right : fc.left;
          double ox = cx_[o], oy = cy_[o], oz = cz_[o];
          if (fc.map >= 0) {
            if (left)
              map_point(t.maps[fc.map], ox, oy, oz);
            else
              unmap_point(t.maps[fc.map], ox, oy, oz);
          }
          d[0] = ox - cx_[e];
          d[1] = oy - cy_[e];
          d[2] = oz - cz_[e];
          drho = rho_[o] - rho_[e];
          den = en_[o] - en_[e];
        } else {
          d[0] = 2 * fx[f][0];
          d[1] = 2 * fx[f][1];
          d[2] = 2 * fx[f][2];
          if (fc.ghost == FaceGhost::Inflow) {
            drho = (ghost.density_of ? ghost.density_of[e] : ghost.density) - rho_[e];
            den = (ghost.energy_of ? ghost.energy_of[e] : ghost.energy) - en_[e];
          }
        }
        rmin = std::min(rmin, rho_[e] + drho);
        rmax = std::max(rmax, rho_[e] + drho);
        emin = std::min(emin, en_[e] + den);
        emax = std::max(emax, en_[e] + den);
        a[0] += d[0] * d[0];
        a[1] += d[1] * d[1];
        a[2] += d[2] * d[2];
        a[3] += d[0] * d[1];
        a[4] += d[1] * d[2];
        a[5] += d[0] * d[2];
        for (int c = 0; c < 3; ++c) {
          br[c] += d[c] * drho;
          be[c] += d[c] * den;
        }
      }
      double gr[3], ge[3];
      solve3(a, br, gr);
      solve3(a, be, ge);
      // Barth–Jespersen: the reconstruction at each face centre stays within the neighbours' range.
      double phr = 1.0, phe = 1.0;
      for (int f = 0; f < 6; ++f) {
        const double dr = gr[0] * fx[f][0] + gr[1] * fx[f][1] + gr[2] * fx[f][2];
        const double de = ge[0] * fx[f][0] + ge[1] * fx[f][1] + ge[2] * fx[f][2];
        if (dr > 0) phr = std::min(phr, (rmax - rho_[e]) / dr);
        if (dr < 0) phr = std::min(phr, (rmin - rho_[e]) / dr);
        if (de > 0) phe = std::min(phe, (emax - en_[e]) / de);
        if (de < 0) phe = std::min(phe, (emin - en_[e]) / de);
      }
      for (int c = 0; c < 3; ++c) {
        grad_rho_[3 * static_cast<std::size_t>(e) + c] = phr * gr[c];
        grad_en_[3 * static_cast<std::size_t>(e) + c] = phe * ge[c];
      }
    });
    // Nodal velocity gradient: volume average of the elements around the node, ∇u_I = Σ_e ∫∇u dV / Σ_e V.
    parallel_for(static_cast<Index>(fluid_nodes_.size()), [&](Index k) noexcept {
      const Index n = fluid_nodes_[k];
      double l[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, v = 0;
      for (Index j = t.node_offsets[n]; j < t.node_offsets[n + 1]; ++j) {
        const Index e = t.node_elements[j];
        const double* le = vgrad_e_.data() + 9 * static_cast<std::size_t>(e);
        for (int c = 0; c < 9; ++c) l[c] += le[c];
        v += s.volume[e];
      }
      for (int c = 0; c < 9; ++c) vgrad_n_[9 * static_cast<std::size_t>(n) + c] = l[c] / v;
    });
  }
  // C. Face fluxes: swept volume between the Lagrangian and relaxed face, donor reconstruction at its centroid.
  const Index nf = static_cast<Index>(t.faces.size());
  parallel_for(nf, [&](Index id) noexcept {
    const FaceTopology::Face& fc = t.faces[id];
    const Index* nd = conn + 8 * static_cast<std::size_t>(fc.left);
    hex8::Nodal x, y, z;
    double sx = 0, sy = 0, sz = 0;
    for (int j = 0; j < 4; ++j) {
      const Index n = nd[hex8::kFaces[fc.left_face][j]];
      x[j] = xl[n];
      y[j] = yl[n];
      z[j] = zl[n];
      x[4 + j] = xr[n];
      y[4 + j] = yr[n];
      z[4 + j] = zr[n];
      sx += xl[n] + xr[n];
      sy += yl[n] + yr[n];
      sz += zl[n] + zr[n];
    }
    const double dv = hex8::volume(x, y, z);  // > 0: the face moved out of the left element, which gains this volume
    double px = 0.125 * sx, py = 0.125 * sy, pz = 0.125 * sz;
    double rho_f, e_f;
    auto reconstruct = [&](Index o, double qx, double qy, double qz) {
      rho_f = rho_[o];
      e_f = en_[o];
      if (second) {
        const double d[3] = {qx - cx_[o], qy - cy_[o], qz - cz_[o]};
        const double* gr = grad_rho_.data() + 3 * static_cast<std::size_t>(o);
        const double* ge = grad_en_.data() + 3 * static_cast<std::size_t>(o);
        rho_f += gr[0] * d[0] + gr[1] * d[1] + gr[2] * d[2];
        e_f += ge[0] * d[0] + ge[1] * d[1] + ge[2] * d[2];
      }
    };
    if (dv <= 0.0) {
      reconstruct(fc.left, px, py, pz);
    } else if (fc.right >= 0) {
      if (fc.map >= 0) unmap_point(t.maps[fc.map], px, py, pz);
      reconstruct(fc.right, px, py, pz);
    } else if (fc.ghost == FaceGhost::Inflow) {
      rho_f = ghost.density_of ? ghost.density_of[fc.left] : ghost.density;
      e_f = ghost.energy_of ? ghost.energy_of[fc.left] : ghost.energy;
    } else if (fc.ghost == FaceGhost::Outflow && ghost.backflow_total_pressure > 0.0 && ghost.backflow_energy > 0.0) {
      // outflow backflow at the exit total state (advect.hpp): outward area vector of the Lagrangian face (its sign
      // from the element's centroid) and the face's mean normal velocity
      Index q[4];
      for (int j = 0; j < 4; ++j) q[j] = nd[hex8::kFaces[fc.left_face][j]];
      double a[3];
      face_area_vector(xl, yl, zl, q, a);
      const double ax = a[0], ay = a[1], az = a[2];
      const double ox = 0.25 * (x[0] + x[1] + x[2] + x[3]) - cx_[fc.left];
      const double oy = 0.25 * (y[0] + y[1] + y[2] + y[3]) - cy_[fc.left];
      const double oz = 0.25 * (z[0] + z[1] + z[2] + z[3]) - cz_[fc.left];
      const double len = std::sqrt(ax * ax + ay * ay + az * az);
      const double sgn = ax * ox + ay * oy + az * oz < 0.0 ? -1.0 : 1.0;
      double un = 0.0;
      for (int j = 0; j < 4; ++j) un += 0.25 * (vx[q[j]] * ax + vy[q[j]] * ay + vz[q[j]] * az);
      un = len > 0.0 ? sgn * un / len : 0.0;
      const double tr = backflow_temperature_ratio(ghost.gamma, ghost.backflow_energy, un);
      e_f = ghost.backflow_energy * tr;
      rho_f = ghost.backflow_total_pressure * std::pow(tr, ghost.gamma / (ghost.gamma - 1.0)) / ((ghost.gamma - 1.0) * e_f);
    } else {  // outflow backflow: the element's own state
      reconstruct(fc.left, px, py, pz);
    }
    const bool flux = fc.right >= 0 || fc.ghost != FaceGhost::Wall;
    const double dm = flux ? dv * rho_f : 0.0;
    face_dm_[id] = dm;
    face_de_[id] = dm * e_f;
  });
  // D. New element mass, energy and volume.
  failed_ = -1;
  parallel_for(nel, [&](Index k) noexcept {
    const Index e = elements_[k];
    double m = emass[e], me = emass[e] * s.energy[e];
    for (int f = 0; f < 6; ++f) {
      const Index id = t.elem_face[6 * static_cast<std::size_t>(e) + f];
      const FaceTopology::Face& fc = t.faces[id];
      const double sign = (fc.left == e && fc.left_face == f) ? 1.0 : -1.0;
      m += sign * face_dm_[id];
      me += sign * face_de_[id];
    }
    const Index* nd = conn + 8 * static_cast<std::size_t>(e);
    hex8::Nodal x, y, z;
    for (int i = 0; i < 8; ++i) {
      x[i] = xr[nd[i]];
      y[i] = yr[nd[i]];
      z[i] = zr[nd[i]];
    }
    new_mass_[e] = m;
    new_energy_[e] = me / m;
    new_volume_[e] = hex8::volume(x, y, z);
  });
  for (Index e : elements_)
    if (!(new_mass_[e] > 0.0) || !(new_volume_[e] > 0.0) || !(new_energy_[e] > 0.0) || !std::isfinite(new_energy_[e])) {
      failed_ = e;
      return false;
    }
  // E. Dual-mesh momentum: transfers along the element's edges and through its open boundary faces.
  compute_dual_mass(emass, mold_);
  for (Index n : fluid_nodes_) {
    dpx_[n] = dpy_[n] = dpz_[n] = dk_[n] = 0.0;
    uox_[n] = vx[n];
    uoy_[n] = vy[n];
    uoz_[n] = vz[n];
  }
  for (const auto& b : blocks_) {
    for_each_colored_element(b.coloring, [&](Index e) noexcept {
      const Index* nd = conn + 8 * static_cast<std::size_t>(e);
      double fin[6];
      for (int f = 0; f < 6; ++f) {
        const Index id = t.elem_face[6 * static_cast<std::size_t>(e) + f];
        const FaceTopology::Face& fc = t.faces[id];
        fin[f] = (fc.left == e && fc.left_face == f) ? face_dm_[id] : -face_dm_[id];
      }
      auto transfer = [&](Index a, Index c, double g) {  // mass g from node a to node c
        const Index donor = g > 0.0 ? a : c, other = g > 0.0 ? c : a;
        double u[3] = {uox_[donor], uoy_[donor], uoz_[donor]};
        if (second) {
          const double d[3] = {xl[other] - xl[donor], yl[other] - yl[donor], zl[other] - zl[donor]};
          const double uo[3] = {uox_[other], uoy_[other], uoz_[other]};
          const double* l = vgrad_n_.data() + 9 * static_cast<std::size_t>(donor);
          // Time-centred like the element fluxes: evaluated at the centroid of the volume the dual face sweeps, i.e.
          // the face midpoint moved back by half the mesh displacement there (toward the donor): the fraction of d is
          // ½(1 − ν), ν = −δ̄·d/|d|² the dual-face Courant number. The midpoint value (½ always, forward-Euler MUSCL)
          // is stable only for ν ≤ ½: a Mach 2.5 column at CFL 0.9 blew up after 320 steps.
          const double da[3] = {xr[a] - xl[a] + xr[c] - xl[c], yr[a] - yl[a] + yr[c] - yl[c], zr[a] - zl[a] + zr[c] - zl[c]};
          const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          const double nu = dd > 0.0 ? -0.5 * (da[0] * d[0] + da[1] * d[1] + da[2] * d[2]) / dd : 0.0;
          const double frac = 0.5 * (1.0 - std::clamp(nu, 0.0, 1.0));
          for (int r = 0; r < 3; ++r) {
            const double delta = uo[r] - u[r];
            const double up = 2.0 * (l[3 * r] * d[0] + l[3 * r + 1] * d[1] + l[3 * r + 2] * d[2]) - delta;
            u[r] += frac * van_leer(up, delta);
          }
        }
        const double k2 = 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        dpx_[a] -= g * u[0];
        dpy_[a] -= g * u[1];
        dpz_[a] -= g * u[2];
        dk_[a] -= g * k2;
        dpx_[c] += g * u[0];
        dpy_[c] += g * u[1];
        dpz_[c] += g * u[2];
        dk_[c] += g * k2;
      };
      for (int dir = 0; dir < 3; ++dir) {
        const double gdir = 0.125 * (fin[kDirFaces[dir][0]] - fin[kDirFaces[dir][1]]);
        if (gdir == 0.0) continue;
        for (const auto& ed : kEdges[dir]) transfer(nd[ed[0]], nd[ed[1]], gdir);
      }
      for (int f = 0; f < 6; ++f) {
        const Index id = t.elem_face[6 * static_cast<std::size_t>(e) + f];
        const FaceTopology::Face& fc = t.faces[id];
        if (fc.right >= 0 || fc.ghost == FaceGhost::Wall) continue;
        face_dk_[id] = 0.0;  // an open face belongs to this element alone: no other colour writes it
        if (fin[f] == 0.0) continue;
        const double g = 0.25 * fin[f];
        double dk_face = 0.0;
        for (int j = 0; j < 4; ++j) {
          const Index n = nd[hex8::kFaces[f][j]];
          double u[3] = {uox_[n], uoy_[n], uoz_[n]};
          if (g > 0.0 && fc.ghost == FaceGhost::Inflow && ghost.ux) u[0] = ghost.ux[n], u[1] = ghost.uy[n], u[2] = ghost.uz[n];
          dpx_[n] += g * u[0];
          dpy_[n] += g * u[1];
          dpz_[n] += g * u[2];
          const double dk = g * 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
          dk_[n] += dk;
          dk_face += dk;
        }
        face_dk_[id] = dk_face;
      }
    });
  }
  // F. Periodic slaves hand their transfers to the master (vectors rotated back); new nodal velocities.
  const PeriodicLinks& p = periodic_;
  for (std::size_t k = 0; k < p.slave.size(); ++k) {
    const Index m = p.master[k], sl = p.slave[k];
    const double c = p.cos_a[k], sn = p.sin_a[k];
    dpx_[m] += c * dpx_[sl] + sn * dpy_[sl];
    dpy_[m] += -sn * dpx_[sl] + c * dpy_[sl];
    dpz_[m] += dpz_[sl];
    dk_[m] += dk_[sl];
  }
  compute_dual_mass(new_mass_, mnew_);
  parallel_for(static_cast<Index>(fluid_nodes_.size()), [&](Index k) noexcept {
    const Index n = fluid_nodes_[k];
    if (periodic_.master_of.size() && periodic_.master_of[n] != n) return;
    const double inv = 1.0 / mnew_[n];
    vx[n] = (mold_[n] * uox_[n] + dpx_[n]) * inv;
    vy[n] = (mold_[n] * uoy_[n] + dpy_[n]) * inv;
    vz[n] = (mold_[n] * uoz_[n] + dpz_[n]) * inv;
    kin_[n] = 0.5 * mold_[n] * (uox_[n] * uox_[n] + uoy_[n] * uoy_[n] + uoz_[n] * uoz_[n]) + dk_[n];
  });
  for (std::size_t k = 0; k < p.slave.size(); ++k) {
    const Index m = p.master[k], sl = p.slave[k];
    vx[sl] = p.cos_a[k] * vx[m] - p.sin_a[k] * vy[m];
    vy[sl] = p.sin_a[k] * vx[m] + p.cos_a[k] * vy[m];
    vz[sl] = vz[m];
  }
  return true;
}

RemapReport Remapper::finish(const double* vx, const double* vy, const double* vz, ElementState& s,
                             std::vector<double>& emass, std::vector<double>& node_mass, std::vector<double>& inv_mass) {
  RemapReport r;
  const FaceTopology& t = topo_;
  const bool has_periodic = !periodic_.master_of.empty();
  parallel_for(static_cast<Index>(fluid_nodes_.size()), [&](Index k) noexcept {
    const Index n = fluid_nodes_[k];
    if (has_periodic && periodic_.master_of[n] != n) return;
    loss_[n] = kin_[n] - 0.5 * mnew_[n] * (vx[n] * vx[n] + vy[n] * vy[n] + vz[n] * vz[n]);
  });
  for (std::size_t k = 0; k < periodic_.slave.size(); ++k) loss_[periodic_.slave[k]] = loss_[periodic_.master[k]];
  const auto total = deterministic_sum<1>(static_cast<Index>(fluid_nodes_.size()), node_sums_,
                                          [&](Index k, std::array<double, 1>& acc) noexcept {
                                            const Index n = fluid_nodes_[k];
                                            if (!has_periodic || periodic_.master_of[n] == n) acc[0] += loss_[n];
                                          });
  r.kinetic_loss = total[0];
  const bool give_back = opt_.ke_to_internal;
  const Index* conn = mesh_.connectivity.data();
  parallel_for(static_cast<Index>(elements_.size()), [&](Index k) noexcept {
    const Index e = elements_[k];
    double e_new = new_energy_[e];
    if (give_back) {
      const Index* nd = conn + 8 * static_cast<std::size_t>(e);
      double share = 0.0;
      for (int i = 0; i < 8; ++i) share += loss_[nd[i]] * (0.125 * new_mass_[e]) / mnew_[nd[i]];
      e_new += share / new_mass_[e];
    }
    s.energy[e] = e_new;
    s.volume[e] = new_volume_[e];
    emass[e] = new_mass_[e];
  });
  for (Index n : fluid_nodes_) {
    const bool slave = has_periodic && periodic_.master_of[n] != n;
    node_mass[n] = slave ? 0.0 : mnew_[n];
    inv_mass[n] = slave ? 0.0 : 1.0 / mnew_[n];
  }
  // Boundary transfers (inflow and outflow faces), for mdot and energy diagnostics.
  const auto sums = deterministic_sum<4>(static_cast<Index>(t.faces.size()), face_sums_,
                                         [&](Index id, std::array<double, 4>& acc) noexcept {
                                           const FaceTopology::Face& fc = t.faces[id];
                                           if (fc.right >= 0) return;
                                           // energy: the internal energy of the face's mass (element) and the
                                           // kinetic energy it carries to the face's nodes (dual mesh, E above)
                                           if (fc.ghost == FaceGhost::Inflow) {
                                             acc[0] += face_dm_[id];
                                             acc[2] += face_de_[id] + face_dk_[id];
                                           } else if (fc.ghost == FaceGhost::Outflow) {
                                             acc[1] -= face_dm_[id];
                                             acc[3] -= face_de_[id] + face_dk_[id];
                                           }
                                         });
  r.mass_in = sums[0];
  r.mass_out = sums[1];
  r.energy_in = sums[2];
  r.energy_out = sums[3];
  return r;
}

}  // namespace tamale
