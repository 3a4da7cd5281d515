// The slide surface (paper p. 5, eq. 19): attachment of slave nodes to master bilinear faces, the exact normal
// constraint impulses, and the projection back onto the moved surface (slide_surface.hpp).
#include "solver/fsi/slide_surface.hpp"

#include <Eigen/LU>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"

namespace tamale {

namespace {

// Weights exactly 0 or 1 at a corner, so that a slave on a master node couples to that node alone.
constexpr double kSnapWidth = 1e-10;
inline double snap(double s) noexcept {
  if (std::fabs(s - 1.0) < kSnapWidth) return 1.0;
  if (std::fabs(s + 1.0) < kSnapWidth) return -1.0;
  return s;
}

struct Corners {
  double p[4][3];
};

// Closest point of the bilinear patch to q, (ξ, η) clamped to the face; Gauss–Newton from (ξ, η). Returns the distance.
// It stops when a step moves (ξ, η) by less than kParametricTolerance in sum. Round-off bounds what is reachable: q − x(ξ)
// is a difference of coordinates of ~0.1 m (a ulp 1.4e-17 m) over a face of ~1 mm, so ξ jitters by ~1e-14 from one
// iteration to the next; a tolerance below that (it was 1e-15) never met, and 41 % of the calls of an in-flow run ran
// all 30 iterations (2.9 per call on average now, against 15.6; positions the same to 1e-10 of the tip motion).
constexpr double kParametricTolerance = 1e-12;
// The iterative solve of K λ = −g (correct_velocity): relative residual 1e-14 (λ to round-off of its largest row), at
// most 50 iterations before the sparse LU takes over.
constexpr double kIterativeTolerance = 1e-14;
constexpr int kIterativeMaxIterations = 50;
// A face's parametric extent: [−1, 1]² but past an open edge (one a trailing face lies beyond), where a row that
// leaves the surface there may follow the face's bilinear extension up to kOpenExtent (1.5 face lengths past it).
constexpr double kOpenExtent = 4.0;
struct Extent {
  double lo_xi = -1, hi_xi = 1, lo_eta = -1, hi_eta = 1;
};
// Which edges of [−1, 1]² the nearest point on the face's bilinear extension lies beyond (by more than snap()'s
// width): 0 (η = −1), 1 (ξ = 1), 2 (η = 1), 3 (ξ = −1). A point left on an edge that its face's minimiser does not lie
// beyond is nearest on this face: a neighbour across that edge is not tried (a slave at a master node, as every slave
// of a conforming interface, sits on two edges each step; trying both neighbours tripled the projection's cost).
struct Beyond {
  bool edge[4] = {true, true, true, true};
};
double closest_point(const Corners& c, const double (&q)[3], double& xi, double& eta, const Extent& ext = {},
                     Beyond* beyond = nullptr) noexcept {
  for (int it = 0; it < 30; ++it) {
    double phi[4];
    face_weights(xi, eta, phi);
    double r[3], dxi[3], deta[3];
    for (int d = 0; d < 3; ++d) {
      r[d] = q[d] - (phi[0] * c.p[0][d] + phi[1] * c.p[1][d] + phi[2] * c.p[2][d] + phi[3] * c.p[3][d]);
      dxi[d] = 0.25 * (-(1 - eta) * c.p[0][d] + (1 - eta) * c.p[1][d] + (1 + eta) * c.p[2][d] - (1 + eta) * c.p[3][d]);
      deta[d] = 0.25 * (-(1 - xi) * c.p[0][d] - (1 + xi) * c.p[1][d] + (1 + xi) * c.p[2][d] + (1 - xi) * c.p[3][d]);
    }
    const double a11 = dxi[0] * dxi[0] + dxi[1] * dxi[1] + dxi[2] * dxi[2];
    const double a12 = dxi[0] * deta[0] + dxi[1] * deta[1] + dxi[2] * deta[2];
    const double a22 = deta[0] * deta[0] + deta[1] * deta[1] + deta[2] * deta[2];
    const double b1 = dxi[0] * r[0] + dxi[1] * r[1] + dxi[2] * r[2];
    const double b2 = deta[0] * r[0] + deta[1] * r[1] + deta[2] * r[2];
    const double det = a11 * a22 - a12 * a12;
    if (!(det > 0)) break;
    const double d1 = (a22 * b1 - a12 * b2) / det, d2 = (a11 * b2 - a12 * b1) / det;
    if (beyond) {
      const double txi = xi + d1, teta = eta + d2, w = kSnapWidth;
      beyond->edge[0] = teta < -1.0 - w;
      beyond->edge[1] = txi > 1.0 + w;
      beyond->edge[2] = teta > 1.0 + w;
      beyond->edge[3] = txi < -1.0 - w;
    }
    const double nxi = std::clamp(xi + d1, ext.lo_xi, ext.hi_xi), neta = std::clamp(eta + d2, ext.lo_eta, ext.hi_eta);
    const double moved = std::fabs(nxi - xi) + std::fabs(neta - eta);
    xi = nxi;
    eta = neta;
    if (moved < kParametricTolerance) break;
  }
  xi = snap(xi);
  eta = snap(eta);
  double phi[4];
  face_weights(xi, eta, phi);
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double r = q[d] - (phi[0] * c.p[0][d] + phi[1] * c.p[1][d] + phi[2] * c.p[2][d] + phi[3] * c.p[3][d]);
    d2 += r * r;
  }
  return std::sqrt(d2);
}

}  // namespace

struct SlideSurface::Impl {
  struct Side {
    std::string name;
    std::vector<std::array<Index, 4>> faces;
    std::vector<std::array<Index, 4>> face_local;        ///< corners as indices into `nodes` (local)
    std::vector<std::array<Index, 4>> neighbour;         ///< face across edge (0-1, 1-2, 2-3, 3-0), −1 none
    std::vector<Index> master_local;                     ///< local ids of this side's master nodes
    std::vector<double> nx, ny, nz;                      ///< nodal normals, indexed by local id (this side's nodes)
    std::vector<char> trailing;                          ///< per face: the flow leaves the surface over it (or empty)
    std::vector<Extent> open;                            ///< per face: its extent for a leaving row (empty: none)
    std::vector<char> on_wetted;                         ///< per local id: the node touches a face not trailing
    std::vector<double> tnx, tny, tnz;                   ///< nodal normals of the trailing faces alone (rows on them)
    bool is_trailing(Index f) const noexcept { return !trailing.empty() && trailing[f] != 0; }
  };
  std::vector<Side> sides;
  double tolerance = 1e-6;
  std::vector<Index> nodes;                              ///< every node involved (slaves and masters), sorted
  std::vector<Index> masters, slaves;                    ///< sorted, unique (global ids)
  std::vector<char> is_master;                           ///< per local id
  // rows
  std::vector<SlidePoint> point, point0;
  std::vector<Index> row_slave_local;
  std::vector<char> primary;
  std::vector<char> leaving;  ///< per row: started on a wetted face of a side with trailing faces; never tracked onto one
  bool retrack = false;       ///< a restart state put leaving rows on trailing faces (a "wrap" run's): re-placed
  std::vector<Index> primary_rows, secondary_rows;  ///< rows whose slave is first met here / already placed
  // per-step scratch (allocated once)
  std::vector<double> rn;            ///< 3 per row: normal
  std::vector<double> rphi;          ///< 4 per row
  std::vector<double> b;             ///< 9 per local node
  std::vector<double> px, py, pz;    ///< impulse per local node
  std::vector<double> g, lambda;
  std::vector<std::vector<std::pair<std::size_t, double>>> node_rows;  ///< per local node: (row, coefficient)
  std::vector<Eigen::Triplet<double>> triplets;
  // K and its factorisation kept across steps: the ordering (COLAMD) and the symbolic analysis are redone only when the
  // pattern changes (a slave tracked onto another face), so a step costs one numeric factorisation, no set-up.
  Eigen::SparseMatrix<double> kmat;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  std::vector<int> pattern_outer, pattern_inner;
  bool analysed = false;
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::DiagonalPreconditioner<double>> iterative;
  long direct_solves = 0;  ///< steps the iterative solve left to the LU
  bool iterative_solve = true;
  Eigen::VectorXd rhs, sol;
  double work_master = 0, work_slave = 0, impulse_norm = 0;
  std::array<double, 3> impulse_sum{0, 0, 0};
  std::vector<double> packed;

  Corners corners(const Side& s, Index f, const double* x, const double* y, const double* z) const {
    Corners c;
    for (int j = 0; j < 4; ++j) {
      const Index n = s.faces[f][j];
      c.p[j][0] = x[n];
      c.p[j][1] = y[n];
      c.p[j][2] = z[n];
    }
    return c;
  }

  // Nodal normals of every side: the normalised sum of the area vectors of its faces around each node.
  void compute_normals(const double* x, const double* y, const double* z) {
    for (Side& s : sides) {
      std::fill(s.nx.begin(), s.nx.end(), 0.0);
      std::fill(s.ny.begin(), s.ny.end(), 0.0);
      std::fill(s.nz.begin(), s.nz.end(), 0.0);
      std::fill(s.tnx.begin(), s.tnx.end(), 0.0);
      std::fill(s.tny.begin(), s.tny.end(), 0.0);
      std::fill(s.tnz.begin(), s.tnz.end(), 0.0);
      for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const bool trailing_face = s.is_trailing(static_cast<Index>(f));
        const auto& q = s.faces[f];
        const double d1[3] = {x[q[2]] - x[q[0]], y[q[2]] - y[q[0]], z[q[2]] - z[q[0]]};
        const double d2[3] = {x[q[3]] - x[q[1]], y[q[3]] - y[q[1]], z[q[3]] - z[q[1]]};
        const double a[3] = {0.5 * (d1[1] * d2[2] - d1[2] * d2[1]), 0.5 * (d1[2] * d2[0] - d1[0] * d2[2]),
                             0.5 * (d1[0] * d2[1] - d1[1] * d2[0])};
        for (int j = 0; j < 4; ++j) {
          const Index l = s.face_local[f][j];
          if (trailing_face) {
            s.tnx[l] += a[0];
            s.tny[l] += a[1];
            s.tnz[l] += a[2];
            if (s.on_wetted[l]) continue;  // a corner of the base: the wetted faces' normal
          }
          s.nx[l] += a[0];
          s.ny[l] += a[1];
          s.nz[l] += a[2];
        }
      }
      for (Index l : s.master_local) {
        const double len = std::sqrt(s.nx[l] * s.nx[l] + s.ny[l] * s.ny[l] + s.nz[l] * s.nz[l]);
        if (len > 0) {
          s.nx[l] /= len;
          s.ny[l] /= len;
          s.nz[l] /= len;
        }
        if (s.trailing.empty()) continue;
        const double tl = std::sqrt(s.tnx[l] * s.tnx[l] + s.tny[l] * s.tny[l] + s.tnz[l] * s.tnz[l]);
        if (tl > 0) {
          s.tnx[l] /= tl;
          s.tny[l] /= tl;
          s.tnz[l] /= tl;
        }
      }
    }
  }

  // A restart state written with the trailing faces wrapped round may hold a leaving row's point on a trailing
  // face: it is re-found on the wetted faces from its starting point, at the slave's position.
  void replace_leaving_rows(const double* x, const double* y, const double* z) {
    for (std::size_t r = 0; r < point.size(); ++r) {
      const Side& s = sides[point[r].side];
      if (!leaving[r] || !s.is_trailing(point[r].face)) continue;
      const Index n = nodes[row_slave_local[r]];
      const double q[3] = {x[n], y[n], z[n]};
      point[r] = point0[r];
      track(s, point[r], q, x, y, z, true);
    }
    retrack = false;
  }

  // Rows at positions (x, y, z): normal n_r (the master surface's nodal normals interpolated at the point), and in
  // node_rows the coefficients +1 on the slave and −φ_j on the face's corners.
  void build_rows(const double* x, const double* y, const double* z) {
    if (retrack) replace_leaving_rows(x, y, z);
    compute_normals(x, y, z);
    for (auto& list : node_rows) list.clear();
    for (std::size_t r = 0; r < point.size(); ++r) {
      const SlidePoint& p = point[r];
      const Side& s = sides[p.side];
      double phi[4];
      face_weights(p.xi, p.eta, phi);
      double n[3] = {0, 0, 0};
      // A row on a trailing face: the trailing faces' normals (the base's own), else the wetted faces'.
      const bool on_trailing = s.is_trailing(p.face);
      const std::vector<double>& nx = on_trailing ? s.tnx : s.nx;
      const std::vector<double>& ny = on_trailing ? s.tny : s.ny;
      const std::vector<double>& nz = on_trailing ? s.tnz : s.nz;
      for (int j = 0; j < 4; ++j) {
        const Index l = s.face_local[p.face][j];
        n[0] += phi[j] * nx[l];
        n[1] += phi[j] * ny[l];
        n[2] += phi[j] * nz[l];
      }
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int d = 0; d < 3; ++d) rn[3 * r + d] = n[d] / len;
      node_rows[row_slave_local[r]].emplace_back(r, 1.0);
      for (int j = 0; j < 4; ++j) {
        rphi[4 * r + j] = phi[j];
        if (phi[j] != 0.0) node_rows[s.face_local[p.face][j]].emplace_back(r, -phi[j]);
      }
    }
  }

  // The gap velocity of every row, g_r = Σ_nodes c_r n_r · u (slave less the master point, normal to the surface).
  void gap_velocities(const double* vx, const double* vy, const double* vz) {
    std::fill(g.begin(), g.end(), 0.0);
    for (std::size_t l = 0; l < nodes.size(); ++l) {
      const Index n = nodes[l];
      for (const auto& [r, c] : node_rows[l])
        g[r] += c * (rn[3 * r] * vx[n] + rn[3 * r + 1] * vy[n] + rn[3 * r + 2] * vz[n]);
    }
  }

  // The impulse on local node l from the rows' λ: p = Σ_r c_rl λ_r n_r.
  void impulse(std::size_t l, double (&p)[3]) const {
    p[0] = p[1] = p[2] = 0.0;
    for (const auto& [r, c] : node_rows[l])
      for (int d = 0; d < 3; ++d) p[d] += c * lambda[r] * rn[3 * r + d];
  }

  // The point of side s nearest to q, starting on face f and stepping across edges while that gets closer.
  // A leaving row (see `leaving`) follows the faces beside trailing faces past their open edges and is never moved
  // onto a trailing face.
  void track(const Side& s, SlidePoint& p, const double (&q)[3], const double* x, const double* y, const double* z,
             bool leaves = false) const {
    const auto extent = [&](Index f) { return leaves && !s.open.empty() ? s.open[f] : Extent{}; };
    double xi = p.xi, eta = p.eta;
    Beyond beyond;
    double dist = closest_point(corners(s, p.face, x, y, z), q, xi, eta, extent(p.face), &beyond);
    for (int hop = 0; hop < 8; ++hop) {
      int edge = -1;  // the edge the point sits on: 0 (η = −1), 1 (ξ = 1), 2 (η = 1), 3 (ξ = −1)
      if (eta == -1.0) edge = 0;
      else if (xi == 1.0) edge = 1;
      else if (eta == 1.0) edge = 2;
      else if (xi == -1.0) edge = 3;
      if (edge < 0) break;
      bool moved = false;
      // Try every edge the point touches (a corner touches two).
      for (int e = 0; e < 4 && !moved; ++e) {
        const bool on = (e == 0 && eta == -1.0) || (e == 1 && xi == 1.0) || (e == 2 && eta == 1.0) || (e == 3 && xi == -1.0);
        if (!on || !beyond.edge[e]) continue;
        const Index nb = s.neighbour[p.face][e];
        if (nb < 0 || (leaves && s.is_trailing(nb))) continue;
        double nxi = 0, neta = 0;
        Beyond nb_beyond;
        const double nd = closest_point(corners(s, nb, x, y, z), q, nxi, neta, extent(nb), &nb_beyond);
        if (nd < dist * (1 - 1e-12) - 1e-300) {
          p.face = nb;
          xi = nxi;
          eta = neta;
          dist = nd;
          beyond = nb_beyond;
          moved = true;
        }
      }
      if (!moved) break;
    }
    p.xi = xi;
    p.eta = eta;
  }
};

SlideSurface::SlideSurface(SlideSurfaceSpec spec, const double* x, const double* y, const double* z)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.tolerance = spec.tolerance;
  m.iterative_solve = spec.iterative_solve;
  m.iterative.setTolerance(kIterativeTolerance);  // once: they hold across compute() calls
  m.iterative.setMaxIterations(kIterativeMaxIterations);
  // Every involved node, local numbering.
  std::vector<Index> all;
  for (const auto& side : spec.sides) {
    for (const auto& f : side.faces) all.insert(all.end(), f.begin(), f.end());
    for (const auto& f : side.faces) m.masters.insert(m.masters.end(), f.begin(), f.end());
    all.insert(all.end(), side.slaves.begin(), side.slaves.end());
    m.slaves.insert(m.slaves.end(), side.slaves.begin(), side.slaves.end());
  }
  for (auto* v : {&all, &m.masters, &m.slaves}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  {
    std::vector<Index> both;
    std::set_intersection(m.masters.begin(), m.masters.end(), m.slaves.begin(), m.slaves.end(), std::back_inserter(both));
    if (!both.empty())
      throw InputError("slide surface: node " + std::to_string(both.front()) + " is both a master and a slave node");
  }
  m.nodes = all;
  std::unordered_map<Index, Index> local;
  for (std::size_t i = 0; i < all.size(); ++i) local[all[i]] = static_cast<Index>(i);
  m.is_master.assign(all.size(), 0);
  for (Index n : m.masters) m.is_master[local[n]] = 1;
  std::vector<char> placed(all.size(), 0);
  for (std::size_t si = 0; si < spec.sides.size(); ++si) {
    const SlideSurfaceSide& in = spec.sides[si];
    Impl::Side s;
    s.name = in.name;
    s.faces = in.faces;
    if (s.faces.empty() && !in.slaves.empty())
      throw InputError("slide surface '" + in.name + "': slave nodes but no master faces");
    s.face_local.resize(s.faces.size());
    std::map<std::pair<Index, Index>, std::vector<std::pair<Index, int>>> edges;
    for (std::size_t f = 0; f < s.faces.size(); ++f)
      for (int j = 0; j < 4; ++j) {
        s.face_local[f][j] = local[s.faces[f][j]];
        const Index a = s.faces[f][j], b = s.faces[f][(j + 1) % 4];
        edges[{std::min(a, b), std::max(a, b)}].emplace_back(static_cast<Index>(f), j);
      }
    s.neighbour.assign(s.faces.size(), {-1, -1, -1, -1});
    for (const auto& [key, list] : edges)
      if (list.size() == 2) {
        s.neighbour[list[0].first][list[0].second] = list[1].first;
        s.neighbour[list[1].first][list[1].second] = list[0].first;
      }
    std::vector<Index> ml;
    for (const auto& f : s.face_local) ml.insert(ml.end(), f.begin(), f.end());
    std::sort(ml.begin(), ml.end());
    ml.erase(std::unique(ml.begin(), ml.end()), ml.end());
    s.master_local = ml;
    s.nx.assign(all.size(), 0.0);
    s.ny.assign(all.size(), 0.0);
    s.nz.assign(all.size(), 0.0);
    // Trailing faces: the wetted faces' corners on them take the wetted faces' normal; an edge of a wetted face with
    // a trailing face beyond it is open for the rows that leave there.
    s.on_wetted.assign(all.size(), 1);
    if (!in.trailing.empty()) {
      if (in.trailing.size() != s.faces.size())
        throw InputError("slide surface '" + in.name + "': " + std::to_string(in.trailing.size()) +
                         " trailing-face flags for " + std::to_string(s.faces.size()) + " faces");
      s.trailing = in.trailing;
      s.tnx.assign(all.size(), 0.0);
      s.tny.assign(all.size(), 0.0);
      s.tnz.assign(all.size(), 0.0);
      std::fill(s.on_wetted.begin(), s.on_wetted.end(), 0);
      for (std::size_t f = 0; f < s.faces.size(); ++f)
        if (!s.trailing[f])
          for (Index l : s.face_local[f]) s.on_wetted[l] = 1;
      s.open.assign(s.faces.size(), Extent{});
      for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (s.trailing[f]) continue;
        Extent& e = s.open[f];
        const auto beyond = [&](int edge) { const Index nb = s.neighbour[f][edge]; return nb >= 0 && s.trailing[nb]; };
        if (beyond(0)) e.lo_eta = -kOpenExtent;
        if (beyond(1)) e.hi_xi = kOpenExtent;
        if (beyond(2)) e.hi_eta = kOpenExtent;
        if (beyond(3)) e.lo_xi = -kOpenExtent;
      }
    }
    m.sides.push_back(std::move(s));
    const Impl::Side& side = m.sides.back();
    for (Index sl : in.slaves) {
      const double q[3] = {x[sl], y[sl], z[sl]};
      // The nearest point; a slave as near a wetted face as a trailing one (a corner of the base, within a
      // thousandth of the tolerance) is placed on the wetted face and leaves the surface there.
      SlidePoint best{static_cast<int>(si), 0, 0, 0}, best_wetted = best;
      double best_d = std::numeric_limits<double>::infinity(), best_wetted_d = best_d;
      for (std::size_t f = 0; f < side.faces.size(); ++f) {
        double xi = 0, eta = 0;
        const double d = closest_point(m.corners(side, static_cast<Index>(f), x, y, z), q, xi, eta);
        if (d < best_d) {
          best_d = d;
          best = {static_cast<int>(si), static_cast<Index>(f), xi, eta};
        }
        if (!side.is_trailing(static_cast<Index>(f)) && d < best_wetted_d) {
          best_wetted_d = d;
          best_wetted = {static_cast<int>(si), static_cast<Index>(f), xi, eta};
        }
      }
      const bool leaves = !side.trailing.empty() && best_wetted_d <= best_d + 1e-3 * m.tolerance;
      if (leaves) {
        best = best_wetted;
        best_d = best_wetted_d;
      }
      if (!(best_d <= m.tolerance)) {
        std::ostringstream msg;
        msg << "slide surface '" << in.name << "': slave node " << sl << " at (" << x[sl] << ", " << y[sl] << ", "
            << z[sl] << ") m is " << best_d << " m from the nearest master face (tolerance " << m.tolerance << " m)";
        throw InputError(msg.str());
      }
      m.point.push_back(best);
      m.leaving.push_back(leaves ? 1 : 0);
      const Index l = local[sl];
      m.row_slave_local.push_back(l);
      m.primary.push_back(placed[l] ? 0 : 1);
      placed[l] = 1;
    }
  }
  m.point0 = m.point;
  for (std::size_t r = 0; r < m.primary.size(); ++r)
    (m.primary[r] ? m.primary_rows : m.secondary_rows).push_back(static_cast<Index>(r));
  const std::size_t nr = m.point.size(), nl = all.size();
  m.rn.assign(3 * nr, 0.0);
  m.rphi.assign(4 * nr, 0.0);
  m.g.assign(nr, 0.0);
  m.lambda.assign(nr, 0.0);
  m.b.assign(9 * nl, 0.0);
  m.px.assign(nl, 0.0);
  m.py.assign(nl, 0.0);
  m.pz.assign(nl, 0.0);
  m.node_rows.resize(nl);
  m.compute_normals(x, y, z);
}

SlideSurface::~SlideSurface() = default;
SlideSurface::SlideSurface(SlideSurface&&) noexcept = default;
SlideSurface& SlideSurface::operator=(SlideSurface&&) noexcept = default;

// GCC 12 sees a null outer-index pointer on a path Eigen's BiCGSTAB::compute cannot take (K is compressed and sized
// above): a false -Wnull-dereference from the inlined Eigen headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
bool SlideSurface::correct_velocity(const double* x, const double* y, const double* z, const double* v0x, const double* v0y,
                                  const double* v0z, double* vx, double* vy, double* vz, const MobilityFn& mobility) {
  Impl& m = *impl_;
  const std::size_t nr = m.point.size(), nl = m.nodes.size();
  m.build_rows(x, y, z);
  // Mobility of every node, the gap velocity of every row.
  for (std::size_t l = 0; l < nl; ++l) {
    double bl[9];
    mobility(m.nodes[l], bl);
    std::copy(bl, bl + 9, m.b.begin() + 9 * l);
  }
  m.gap_velocities(vx, vy, vz);
  // K = C B Cᵀ, K_rt = Σ_nodes c_r c_t n_rᵀ B n_t.
  m.triplets.clear();
  bool diagonal = true;
  for (std::size_t l = 0; l < nl; ++l) {
    const double* bl = &m.b[9 * l];
    for (const auto& [t, ct] : m.node_rows[l]) {
      const double* nt = &m.rn[3 * t];
      const double bn[3] = {bl[0] * nt[0] + bl[1] * nt[1] + bl[2] * nt[2], bl[3] * nt[0] + bl[4] * nt[1] + bl[5] * nt[2],
                            bl[6] * nt[0] + bl[7] * nt[1] + bl[8] * nt[2]};
      for (const auto& [r, cr] : m.node_rows[l]) {
        const double* nrr = &m.rn[3 * r];
        const double k = cr * ct * (nrr[0] * bn[0] + nrr[1] * bn[1] + nrr[2] * bn[2]);
        if (k == 0.0) continue;
        if (r != t) diagonal = false;
        m.triplets.emplace_back(static_cast<int>(r), static_cast<int>(t), k);
      }
    }
  }
  if (diagonal) {
    std::vector<double>& kd = m.lambda;  // diagonal first, then λ in place
    std::fill(kd.begin(), kd.end(), 0.0);
    for (const auto& tr : m.triplets) kd[tr.row()] += tr.value();
    for (std::size_t r = 0; r < nr; ++r) {
      if (!(kd[r] > 0.0)) {
        if (m.g[r] == 0.0) { kd[r] = 0.0; continue; }
        return false;
      }
      kd[r] = -m.g[r] / kd[r];
    }
  } else {
    Eigen::SparseMatrix<double>& k = m.kmat;
    k.resize(static_cast<int>(nr), static_cast<int>(nr));
    k.setFromTriplets(m.triplets.begin(), m.triplets.end());
    k.makeCompressed();
    m.rhs.resize(static_cast<Eigen::Index>(nr));
    for (std::size_t r = 0; r < nr; ++r) m.rhs[static_cast<Eigen::Index>(r)] = -m.g[r];
    // K is nearly diagonal where light slaves (the air's nodes) lie on heavy masters (the blade's): a row's diagonal
    // holds its slave's mobility, 1/m_air, its off-diagonals only the shared masters', 1/m_steel. A Jacobi-
    // preconditioned BiCGSTAB (K is not symmetric: the Coriolis coupling of the mobility) then reaches round-off in a
    // few iterations, where the sparse LU cost a quarter of a subcycled in-flow step. If it does not converge (heavy
    // slaves, a stiff coupling), the sparse LU solves it; the LU's ordering and symbolic analysis are redone only when
    // K's pattern changes.
    bool solved = false;
    if (m.iterative_solve) {
      m.iterative.compute(k);
      if (m.iterative.info() == Eigen::Success) m.sol = m.iterative.solve(m.rhs);
      solved = m.iterative.info() == Eigen::Success && m.sol.allFinite();
    }
    if (!solved) {
      const int cols = static_cast<int>(k.cols()), nnz = static_cast<int>(k.nonZeros());
      const bool same = m.analysed && m.pattern_outer.size() == static_cast<std::size_t>(cols) + 1 &&
                        m.pattern_inner.size() == static_cast<std::size_t>(nnz) &&
                        std::equal(m.pattern_outer.begin(), m.pattern_outer.end(), k.outerIndexPtr()) &&
                        std::equal(m.pattern_inner.begin(), m.pattern_inner.end(), k.innerIndexPtr());
      if (!same) {
        m.lu.analyzePattern(k);
        m.pattern_outer.assign(k.outerIndexPtr(), k.outerIndexPtr() + cols + 1);
        m.pattern_inner.assign(k.innerIndexPtr(), k.innerIndexPtr() + nnz);
        m.analysed = true;
      }
      m.lu.factorize(k);
      if (m.lu.info() != Eigen::Success) return false;
      m.sol = m.lu.solve(m.rhs);
      if (m.lu.info() != Eigen::Success) return false;
      ++m.direct_solves;
    }
    for (std::size_t r = 0; r < nr; ++r) m.lambda[r] = m.sol[static_cast<Eigen::Index>(r)];
  }
  // Impulses p_k = Σ_r c_rk λ_r n_r, velocities u += B p, and their work.
  m.work_master = m.work_slave = m.impulse_norm = 0.0;
  m.impulse_sum = {0, 0, 0};
  for (std::size_t l = 0; l < nl; ++l) {
    double p[3];
    m.impulse(l, p);
    const Index n = m.nodes[l];
    const double* bl = &m.b[9 * l];
    vx[n] += bl[0] * p[0] + bl[1] * p[1] + bl[2] * p[2];
    vy[n] += bl[3] * p[0] + bl[4] * p[1] + bl[5] * p[2];
    vz[n] += bl[6] * p[0] + bl[7] * p[1] + bl[8] * p[2];
    m.px[l] = p[0];
    m.py[l] = p[1];
    m.pz[l] = p[2];
    const double w = 0.5 * (p[0] * (v0x[n] + vx[n]) + p[1] * (v0y[n] + vy[n]) + p[2] * (v0z[n] + vz[n]));
    if (m.is_master[l]) {
      m.work_master += w;
      m.impulse_norm += std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    } else {
      m.work_slave += w;
    }
    for (int d = 0; d < 3; ++d) m.impulse_sum[d] += p[d];
  }
  return true;
}

#pragma GCC diagnostic pop

bool SlideSurface::close_slave_gaps(const double* x, const double* y, const double* z, double* vx, double* vy,
                                    double* vz, const MobilityFn& mobility, double* rx, double* ry, double* rz,
                                    double& slave_work) {
  Impl& m = *impl_;
  m.build_rows(x, y, z);
  m.gap_velocities(vx, vy, vz);
  // With the masters held, K is block-diagonal: each slave's own rows (at most three) solved with its mobility alone.
  std::fill(m.lambda.begin(), m.lambda.end(), 0.0);
  for (std::size_t l = 0; l < m.nodes.size(); ++l) {
    if (m.is_master[l]) continue;
    double bl[9];
    mobility(m.nodes[l], bl);
    std::copy(bl, bl + 9, m.b.begin() + 9 * l);
    const double* b = bl;
    const auto& rows = m.node_rows[l];  // the slave's own rows (coefficient +1)
    const int k = static_cast<int>(rows.size());
    if (k == 0) continue;
    if (k > 3) return false;
    Eigen::Matrix3d kk = Eigen::Matrix3d::Identity();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int a = 0; a < k; ++a) {
      const double* na = &m.rn[3 * rows[a].first];
      g[a] = m.g[rows[a].first];
      for (int c = 0; c < k; ++c) {
        const double* nc = &m.rn[3 * rows[c].first];
        double bn[3];
        for (int d = 0; d < 3; ++d) bn[d] = b[3 * d] * nc[0] + b[3 * d + 1] * nc[1] + b[3 * d + 2] * nc[2];
        kk(a, c) = na[0] * bn[0] + na[1] * bn[1] + na[2] * bn[2];
      }
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(kk);
    if (!lu.isInvertible()) {
      if (g.head(k).cwiseAbs().maxCoeff() == 0.0) continue;
      return false;
    }
    const Eigen::Vector3d lam = lu.solve(-g);
    for (int a = 0; a < k; ++a) m.lambda[rows[a].first] = lam[a];
  }
  // The impulses: the slaves' velocities change, the masters' reactions are handed back.
  slave_work = 0.0;
  for (std::size_t l = 0; l < m.nodes.size(); ++l) {
    double p[3];
    m.impulse(l, p);
    const Index n = m.nodes[l];
    if (m.is_master[l]) {
      rx[n] += p[0];
      ry[n] += p[1];
      rz[n] += p[2];
      continue;
    }
    const double* b = &m.b[9 * l];
    const double u0[3] = {vx[n], vy[n], vz[n]};
    vx[n] += b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
    vy[n] += b[3] * p[0] + b[4] * p[1] + b[5] * p[2];
    vz[n] += b[6] * p[0] + b[7] * p[1] + b[8] * p[2];
    slave_work += 0.5 * (p[0] * (u0[0] + vx[n]) + p[1] * (u0[1] + vy[n]) + p[2] * (u0[2] + vz[n]));
  }
  return true;
}

// Each row tracks its own point and a primary row moves its own slave (a slave is no master), so the rows of each
// loop are independent: threaded, with the same result for any thread count. A row costs a few Gauss-Newton
// projections (about a microsecond), so a few hundred rows are worth a second thread.
constexpr Index kMinProjectionRows = 256;
void SlideSurface::project_positions(double* x, double* y, double* z) {
  Impl& m = *impl_;
  if (m.retrack) m.replace_leaving_rows(x, y, z);
  parallel_for(static_cast<Index>(m.primary_rows.size()), [&](Index k) noexcept {
    const std::size_t r = static_cast<std::size_t>(m.primary_rows[k]);
    const Index n = m.nodes[m.row_slave_local[r]];
    const double q[3] = {x[n], y[n], z[n]};
    SlidePoint& p = m.point[r];
    const Impl::Side& s = m.sides[p.side];
    m.track(s, p, q, x, y, z, m.leaving[r] != 0);
    double out[3];
    point_position(p, x, y, z, out);
    x[n] = out[0];
    y[n] = out[1];
    z[n] = out[2];
  }, kMinProjectionRows);
  parallel_for(static_cast<Index>(m.secondary_rows.size()), [&](Index k) noexcept {
    const std::size_t r = static_cast<std::size_t>(m.secondary_rows[k]);
    const Index n = m.nodes[m.row_slave_local[r]];
    const double q[3] = {x[n], y[n], z[n]};
    m.track(m.sides[m.point[r].side], m.point[r], q, x, y, z, m.leaving[r] != 0);
  }, kMinProjectionRows);
}

void SlideSurface::point_position(const SlidePoint& p, const double* x, const double* y, const double* z,
                                  double (&out)[3]) const {
  const Impl::Side& s = impl_->sides[p.side];
  double phi[4];
  face_weights(p.xi, p.eta, phi);
  out[0] = out[1] = out[2] = 0.0;
  for (int j = 0; j < 4; ++j) {
    const Index n = s.faces[p.face][j];
    out[0] += phi[j] * x[n];
    out[1] += phi[j] * y[n];
    out[2] += phi[j] * z[n];
  }
}

void SlideSurface::reference_position(std::size_t row, const double* x, const double* y, const double* z,
                                      double (&out)[3]) const {
  point_position(impl_->point0[row], x, y, z, out);
}

SlidePoint SlideSurface::nearest_point(int side, Index start, const double (&q)[3], const double* x, const double* y,
                                       const double* z) const {
  SlidePoint p{side, start, 0.0, 0.0};
  impl_->track(impl_->sides[side], p, q, x, y, z);
  return p;
}

const std::vector<SlidePoint>& SlideSurface::initial_points() const { return impl_->point0; }
const std::vector<SlidePoint>& SlideSurface::points() const { return impl_->point; }
Index SlideSurface::row_slave(std::size_t r) const { return impl_->nodes[impl_->row_slave_local[r]]; }
bool SlideSurface::row_primary(std::size_t r) const { return impl_->primary[r] != 0; }
std::size_t SlideSurface::rows() const { return impl_->point.size(); }
std::array<double, 3> SlideSurface::last_normal(std::size_t r) const {
  return {impl_->rn[3 * r], impl_->rn[3 * r + 1], impl_->rn[3 * r + 2]};
}
const std::vector<Index>& SlideSurface::master_nodes() const { return impl_->masters; }
const std::vector<Index>& SlideSurface::slave_nodes() const { return impl_->slaves; }
double SlideSurface::last_master_work() const { return impl_->work_master; }
double SlideSurface::last_slave_work() const { return impl_->work_slave; }
std::array<double, 3> SlideSurface::last_impulse_sum() const { return impl_->impulse_sum; }
double SlideSurface::last_master_impulse_norm() const { return impl_->impulse_norm; }
long SlideSurface::direct_solves() const { return impl_->direct_solves; }

std::vector<double>* SlideSurface::restart_state() {
  Impl& m = *impl_;
  m.packed.resize(3 * m.point.size());
  for (std::size_t r = 0; r < m.point.size(); ++r) {
    m.packed[3 * r] = static_cast<double>(m.point[r].face);
    m.packed[3 * r + 1] = m.point[r].xi;
    m.packed[3 * r + 2] = m.point[r].eta;
  }
  return &m.packed;
}

void SlideSurface::restart_loaded() {
  Impl& m = *impl_;
  if (m.packed.size() != 3 * m.point.size()) throw InputError("restart state: the slide surface has another row count");
  for (std::size_t r = 0; r < m.point.size(); ++r) {
    const double f = m.packed[3 * r];
    if (!(f >= 0 && f < static_cast<double>(m.sides[m.point[r].side].faces.size())))
      throw InputError("restart state: a slide-surface point names a face that does not exist");
    m.point[r].face = static_cast<Index>(f);
    m.point[r].xi = m.packed[3 * r + 1];
    m.point[r].eta = m.packed[3 * r + 2];
    if (m.leaving[r] && m.sides[m.point[r].side].is_trailing(m.point[r].face)) m.retrack = true;
  }
}

}  // namespace tamale
