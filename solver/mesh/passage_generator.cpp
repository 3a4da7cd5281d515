// The passage mesh of issue 6. The blade is generate_blade's, bit for bit; the fluid is built from the blade's own nodes
// (no second copy of the section formulas): in every span section an H-type grid of (axial J, pitchwise K) lines,
//   J: inflow … leading edge (upstream), the blade's chord stations, trailing edge … outflow (downstream),
//   K: periodic_low … suction side, the blade's thickness stations (only on the leading- and trailing-edge lines,
//      where the fluid meets the blunt edges), pressure side … periodic_high,
// with the blade's cells left out. Over the blade the pitchwise lines run at constant z from each suction- and
// pressure-side node to the periodic sides half a pitch either side of the mid-thickness line; upstream and downstream
// the lines are cubic curves from the edge lines, leaving them along the mid-thickness line and meeting the
// inflow/outflow planes axially, where they are spread evenly over the pitch. The chordwise spacing is the blade's, uniform, so the edges are as coarse as the rest: the paper's Fig. 3
// ("coarse around the leading and trailing edges so that the solution can be run in reasonable time", p. 6).
#include "solver/mesh/passage_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <tuple>

#include "solver/core/error.hpp"
#include "solver/element/hex8.hpp"
#include "solver/mesh/generators.hpp"

namespace tamale {

void PassageSpec::validate() const {
  std::ostringstream err;
  if (blades < 1) err << "passage.blades must be at least 1; ";
  if (!(upstream > 0.0)) err << "passage.upstream must be positive; ";
  if (!(downstream > 0.0)) err << "passage.downstream must be positive; ";
  if (upstream_elements < 1 || downstream_elements < 1) err << "at least one element upstream and downstream; ";
  if (suction_elements < 1 || pressure_elements < 1) err << "at least one element pitchwise on each side of the blade; ";
  if (refine < 1 || refine > 64) err << "passage.refine must be 1 … 64; ";
  if (edge_cells < 0 || edge_cells > 1024) err << "passage.edge_cells must be 0 … 1024; ";
  if (!err.str().empty()) throw InputError("passage mesh: " + err.str());
}

namespace {

// Position of one fluid node in its span section: axial z [m] and angle θ [rad] (the radius is the section's), or,
// for a node on the blade, the exact point of the blade face.
struct SectionPoint {
  double z = 0, theta = 0;
  bool on_blade = false;
  std::array<double, 3> xyz{};
};

SectionPoint blend(const SectionPoint& a, const SectionPoint& b, double s) {
  // (1 − s) a + s b: exact at s = 0 and s = 1, so the periodic sides' z and θ come out identical on both.
  SectionPoint p;
  p.z = (1.0 - s) * a.z + s * b.z;
  p.theta = (1.0 - s) * a.theta + s * b.theta;
  return p;
}

}  // namespace

HexMesh generate_passage(const BladeConfig& bc, const MeshConfig& mc, const PassageSpec& ps) {
  ps.validate();
  HexMesh m = generate_blade(bc, mc);
  const int ns = mc.span_elements * mc.refine_span, nc = mc.chord_elements * mc.refine_chord, nt = mc.thickness_elements;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"hub", "blade_hub"}, {"tip", "blade_tip"}}) {
    m.node_sets[to] = std::move(m.node_sets.at(from));
    m.node_sets.erase(from);
  }

  // Blade node (span i, chord j, thickness k) as generate_blade numbers it; a point of the blade at fractional
  // indices is the trilinear interpolation of its element, i.e. on a face the face's bilinear surface, and a node's
  // own coordinates exactly at integer indices (weights 1 and 0).
  auto bid = [&](int i, int j, int k) { return static_cast<Index>((i * (nc + 1) + j) * (nt + 1) + k); };
  auto blade_point = [&](double ai, double aj, double ak) {
    const int i0 = std::min(static_cast<int>(std::floor(ai)), ns - 1), j0 = std::min(static_cast<int>(std::floor(aj)), nc - 1),
              k0 = std::min(static_cast<int>(std::floor(ak)), nt - 1);
    const double fi = ai - i0, fj = aj - j0, fk = ak - k0;
    std::array<double, 3> p{0.0, 0.0, 0.0};
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double w = (di ? fi : 1.0 - fi) * (dj ? fj : 1.0 - fj) * (dk ? fk : 1.0 - fk);
      if (w == 0.0) continue;
      const Index n = bid(i0 + di, j0 + dj, k0 + dk);
      p[0] += w * m.x[n];
      p[1] += w * m.y[n];
      p[2] += w * m.z[n];
    }
    return p;
  };
  auto on_blade = [](const std::array<double, 3>& p) {
    SectionPoint s;
    s.z = p[2];
    s.theta = std::atan2(p[1], p[0]);
    s.on_blade = true;
    s.xyz = p;
    return s;
  };

  const int f = ps.refine;
  const int NT = ps.edge_cells > 0 ? ps.edge_cells : f == 1 ? nt : 1;  // cells across the blunt edges
  const int NS = ns * f, NC = nc * f, NU = ps.upstream_elements * f, ND = ps.downstream_elements * f;
  const int NL = ps.suction_elements * f, NH = ps.pressure_elements * f;
  const int NJ = NU + NC + ND, NK = NL + NT + NH;
  const int JL = NU, JT = NU + NC, KS = NL, KP = NL + NT;  // leading/trailing-edge lines, suction/pressure rows
  const double pitch = 2.0 * std::numbers::pi / ps.blades;
  const auto [zmin_it, zmax_it] = std::minmax_element(m.z.begin(), m.z.end());
  const double z_in = *zmin_it - ps.upstream, z_out = *zmax_it + ps.downstream;

  auto present = [&](int J, int K) { return !(J > JL && J < JT && K > KS && K < KP); };
  auto fluid_cell = [&](int J, int K) { return !(J >= JL && J < JT && K >= KS && K < KP); };
  std::vector<Index> ids(static_cast<std::size_t>(NS + 1) * (NJ + 1) * (NK + 1), -1);
  auto slot = [&](int I, int J, int K) { return (static_cast<std::size_t>(I) * (NJ + 1) + J) * (NK + 1) + K; };
  auto& span_coord = m.point_fields.at("span_coordinate");
  auto& chord_coord = m.point_fields.at("chord_coordinate");
  std::vector<SectionPoint> sec(static_cast<std::size_t>(NJ + 1) * (NK + 1));
  auto at = [&](int J, int K) -> SectionPoint& { return sec[static_cast<std::size_t>(J) * (NK + 1) + K]; };

  for (int I = 0; I <= NS; ++I) {
    const double ai = static_cast<double>(I) / f;
    const double y = static_cast<double>(I) / NS;
    const double r = bc.hub_radius + y * (bc.tip_radius - bc.hub_radius);  // generate_blade's section radius
    // Over the blade: constant-z pitchwise lines from each side's node to the periodic sides.
    std::vector<double> theta_low(NJ + 1), z_line(NJ + 1);
    for (int J = JL; J <= JT; ++J) {
      const double aj = static_cast<double>(J - JL) / f;
      const SectionPoint s = on_blade(blade_point(ai, aj, nt)), p = on_blade(blade_point(ai, aj, 0));
      SectionPoint lo, hi;
      lo.z = hi.z = 0.5 * (s.z + p.z);
      lo.theta = 0.5 * (s.theta + p.theta) - 0.5 * pitch;
      hi.theta = lo.theta + pitch;
      theta_low[J] = lo.theta;
      z_line[J] = lo.z;
      for (int K = 0; K < KS; ++K) at(J, K) = blend(lo, s, static_cast<double>(K) / NL);
      at(J, KS) = s;
      at(J, KP) = p;
      for (int K = KP + 1; K <= NK; ++K) at(J, K) = blend(p, hi, static_cast<double>(K - KP) / NH);
      if (J == JL || J == JT)  // the blunt edge's face, suction → pressure side
        for (int K = KS + 1; K < KP; ++K) at(J, K) = on_blade(blade_point(ai, aj, nt - static_cast<double>(nt * (K - KS)) / NT));
    }
    // Upstream and downstream: cubic Hermite curves from each edge-line node to the inflow/outflow plane, where the
    // nodes are spread evenly over the pitch. They leave the edge along the mid-thickness line's first (last) chord
    // segment and meet the plane axially: a straight blend would meet the blunt edge face, which at 60° stagger runs
    // only 30° off axial, at a 30° angle (scaled Jacobian 0.23 in the cells just ahead of the leading edge). The same
    // tangent in (z, θ) for every node of a line keeps the two periodic sides a rotation apart.
    for (const auto& [edge, inner, z_end, n, dir] :
         {std::tuple{JL, JL + 1, z_in, NU, -1}, std::tuple{JT, JT - 1, z_out, ND, 1}}) {
      const double slope = (theta_low[edge] - theta_low[inner]) / (z_line[edge] - z_line[inner]);  // dθ/dz
      for (int K = 0; K <= NK; ++K) {
        const SectionPoint& a = at(edge, K);
        // The plane's nodes are shifted by half the edge tangent's swing, so θ runs monotonically (T0 = 2 Δθ < 3 Δθ).
        const double th_end = theta_low[edge] + 0.5 * (z_end - z_line[edge]) * slope + pitch * (static_cast<double>(K) / NK);
        const double len = z_end - a.z;  // tangents per unit parameter: along the edge direction, then axial
        for (int step = 1; step <= n; ++step) {
          const double t = static_cast<double>(step) / n;
          const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t);
          const double h10 = t * (1 - t) * (1 - t), h11 = t * t * (t - 1);
          SectionPoint q;
          q.z = h00 * a.z + h01 * z_end + (h10 + h11) * len;
          q.theta = h00 * a.theta + h01 * th_end + h10 * len * slope;
          if (ps.fan_edges) {
            // The same curve for the line's first node (K = 0), the offsets of the others from it blended with
            // w = (1 − t)⁴: K = NK stays a pitch away, so the periodic sides stay paired.
            const SectionPoint& a0 = at(edge, 0);
            const double th0_end = theta_low[edge] + 0.5 * (z_end - z_line[edge]) * slope;
            const double th0 = h00 * a0.theta + h01 * th0_end + h10 * len * slope;
            const double w = std::pow(1 - t, 4);
            q.theta = th0 + w * (a.theta - a0.theta) + (1 - w) * (th_end - th0_end);
          }
          at(edge + dir * step, K) = q;
        }
      }
    }
    for (int J = 0; J <= NJ; ++J)
      for (int K = 0; K <= NK; ++K) {
        if (!present(J, K)) continue;
        const SectionPoint& q = at(J, K);
        ids[slot(I, J, K)] = m.num_nodes();
        if (q.on_blade) {
          m.x.push_back(q.xyz[0]);
          m.y.push_back(q.xyz[1]);
          m.z.push_back(q.xyz[2]);
        } else {
          m.x.push_back(r * std::cos(q.theta));
          m.y.push_back(r * std::sin(q.theta));
          m.z.push_back(q.z);
        }
        span_coord.push_back(y);
        chord_coord.push_back(-2.0);
      }
  }

  // Elements: local ξ = K (+θ), η = J (+z), ζ = I (+r); (e_θ, e_z, e_r) is right-handed, so volumes are positive.
  const Index first_air = m.num_elements();
  auto id = [&](int K, int J, int I) { return ids[slot(I, J, K)]; };
  std::vector<std::array<int, 3>> cells;  // (I, J, K) of each air element
  for (int I = 0; I < NS; ++I)
    for (int J = 0; J < NJ; ++J)
      for (int K = 0; K < NK; ++K) {
        if (!fluid_cell(J, K)) continue;
        const Index n[8] = {id(K, J, I),         id(K + 1, J, I),         id(K + 1, J + 1, I),     id(K, J + 1, I),
                            id(K, J, I + 1),     id(K + 1, J, I + 1),     id(K + 1, J + 1, I + 1), id(K, J + 1, I + 1)};
        m.connectivity.insert(m.connectivity.end(), n, n + 8);
        cells.push_back({I, J, K});
      }
  m.block.resize(static_cast<std::size_t>(m.num_elements()), 1);
  m.block_names = {"blade", "air"};

  // Face sets, hex8::kFaces order: 4/5 ξ∓ (K), 2/3 η∓ (J), 0/1 ζ∓ (I).
  auto& fs = m.face_sets;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const Index e = first_air + static_cast<Index>(c);
    const auto [I, J, K] = cells[c];
    const bool over_blade = J >= JL && J < JT, beside_edges = K >= KS && K < KP;
    if (K == 0) fs["periodic_low"].push_back({e, 4});
    if (K == NK - 1) fs["periodic_high"].push_back({e, 5});
    if (J == 0) fs["inflow"].push_back({e, 2});
    if (J == NJ - 1) fs["outflow"].push_back({e, 3});
    if (I == 0) fs["hub"].push_back({e, 0});
    if (I == NS - 1) fs["tip"].push_back({e, 1});
    if (over_blade && K == KS - 1) fs["air_suction_side"].push_back({e, 5});
    if (over_blade && K == KP) fs["air_pressure_side"].push_back({e, 4});
    if (beside_edges && J == JL - 1) fs["air_leading_edge"].push_back({e, 3});
    if (beside_edges && J == JT) fs["air_trailing_edge"].push_back({e, 2});
  }
  for (const char* s : {"air_suction_side", "air_pressure_side", "air_leading_edge", "air_trailing_edge"})
    fs["air_blade"].insert(fs["air_blade"].end(), fs[s].begin(), fs[s].end());

  // Node sets: the nodes of each face set, plus the blade-tip ring.
  for (const char* s : {"inflow", "outflow", "hub", "tip", "periodic_low", "periodic_high", "air_suction_side",
                        "air_pressure_side", "air_leading_edge", "air_trailing_edge", "air_blade"}) {
    auto& ids_of = m.node_sets[s];
    for (const FaceRef& fr : fs[s])
      for (int q = 0; q < 4; ++q) ids_of.push_back(m.element_nodes(fr.element)[hex8::kFaces[fr.face][q]]);
    std::sort(ids_of.begin(), ids_of.end());
    ids_of.erase(std::unique(ids_of.begin(), ids_of.end()), ids_of.end());
  }
  auto& tip_ring = m.node_sets["air_blade_tip"];
  for (int J = JL; J <= JT; ++J)
    for (int K = KS; K <= KP; ++K)
      if (present(J, K) && (J == JL || J == JT || K == KS || K == KP)) tip_ring.push_back(ids[slot(NS, J, K)]);
  std::sort(tip_ring.begin(), tip_ring.end());
  m.validate();
  return m;
}

HexMesh extract_block(const HexMesh& mesh, const std::string& block) {
  const auto it = std::find(mesh.block_names.begin(), mesh.block_names.end(), block);
  if (it == mesh.block_names.end()) throw InputError("mesh has no block '" + block + "'");
  const int b = static_cast<int>(it - mesh.block_names.begin());
  HexMesh out;
  std::vector<Index> node_map(mesh.num_nodes(), -1), elem_map(mesh.num_elements(), -1);
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    if (mesh.block[e] != b) continue;
    elem_map[e] = out.num_elements();
    for (int i = 0; i < 8; ++i) {
      const Index n = mesh.element_nodes(e)[i];
      if (node_map[n] < 0) {
        node_map[n] = out.num_nodes();
        out.x.push_back(mesh.x[n]);
        out.y.push_back(mesh.y[n]);
        out.z.push_back(mesh.z[n]);
      }
      out.connectivity.push_back(node_map[n]);
    }
  }
  out.block.assign(static_cast<std::size_t>(out.num_elements()), 0);
  out.block_names = {block};
  for (const auto& [name, ids] : mesh.node_sets) {
    std::vector<Index> kept;
    for (Index n : ids)
      if (node_map[n] >= 0) kept.push_back(node_map[n]);
    std::sort(kept.begin(), kept.end());
    if (!kept.empty()) out.node_sets[name] = std::move(kept);
  }
  for (const auto& [name, faces] : mesh.face_sets) {
    std::vector<FaceRef> kept;
    for (const FaceRef& f : faces)
      if (elem_map[f.element] >= 0) kept.push_back({elem_map[f.element], f.face});
    if (!kept.empty()) out.face_sets[name] = std::move(kept);
  }
  for (const auto& [name, values] : mesh.point_fields) {
    auto& v = out.point_fields[name];
    v.resize(static_cast<std::size_t>(out.num_nodes()));
    for (Index n = 0; n < mesh.num_nodes(); ++n)
      if (node_map[n] >= 0) v[node_map[n]] = values[n];
  }
  return out;
}

std::vector<BlockQuality> block_quality(const HexMesh& mesh) {
  std::vector<BlockQuality> out;
  for (const std::string& name : mesh.block_names) {
    const HexMesh part = extract_block(mesh, name);
    if (part.num_elements() == 0) continue;
    BlockQuality q;
    q.name = name;
    q.elements = part.num_elements();
    q.quality = compute_quality(part);
    for (Index e = 0; e < part.num_elements(); ++e) {
      const Index* n = part.element_nodes(e);
      auto d = [&](int a, int b, int c) { return (a == 0 ? part.x : a == 1 ? part.y : part.z)[n[b]] -
                                                 (a == 0 ? part.x : a == 1 ? part.y : part.z)[n[c]]; };
      // Verdict's principal axes: sums of the four edges along ξ, η, ζ.
      double ax[3][3];
      for (int c = 0; c < 3; ++c) {
        ax[0][c] = d(c, 1, 0) + d(c, 2, 3) + d(c, 5, 4) + d(c, 6, 7);
        ax[1][c] = d(c, 3, 0) + d(c, 2, 1) + d(c, 7, 4) + d(c, 6, 5);
        ax[2][c] = d(c, 4, 0) + d(c, 5, 1) + d(c, 6, 2) + d(c, 7, 3);
      }
      for (auto& a : ax) {
        const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        for (double& v : a) v /= len;
      }
      for (const auto& [p, s] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}})
        q.max_skew = std::max(q.max_skew, std::fabs(ax[p][0] * ax[s][0] + ax[p][1] * ax[s][1] + ax[p][2] * ax[s][2]));
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace tamale
