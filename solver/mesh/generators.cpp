// Structured hexahedral generators.
#include "solver/mesh/generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/core/error.hpp"

namespace tamale {

namespace {

// Hex node order for structured index (a, b, c) with a, b, c the local ξ, η, ζ directions.
template <class Id>
void push_hex(std::vector<Index>& conn, Id id, int a, int b, int c) {
  const Index n[8] = {id(a, b, c),         id(a + 1, b, c),         id(a + 1, b + 1, c),     id(a, b + 1, c),
                      id(a, b, c + 1),     id(a + 1, b, c + 1),     id(a + 1, b + 1, c + 1), id(a, b + 1, c + 1)};
  conn.insert(conn.end(), n, n + 8);
}

}  // namespace

HexMesh generate_box(int nx, int ny, int nz, double lx, double ly, double lz,
                     const std::function<void(double&, double&, double&)>& map) {
  if (nx < 1 || ny < 1 || nz < 1) throw InputError("box mesh needs at least one element per direction");
  HexMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<Index>((k * (ny + 1) + j) * (nx + 1) + i); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        double x = lx * i / nx, y = ly * j / ny, z = lz * k / nz;
        if (map) map(x, y, z);
        m.x.push_back(x);
        m.y.push_back(y);
        m.z.push_back(z);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) push_hex(m.connectivity, id, i, j, k);
  m.block.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  m.block_names = {"box"};
  auto& xmin = m.node_sets["xmin"];
  auto& xmax = m.node_sets["xmax"];
  auto& ymin = m.node_sets["ymin"];
  auto& ymax = m.node_sets["ymax"];
  auto& zmin = m.node_sets["zmin"];
  auto& zmax = m.node_sets["zmax"];
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const Index n = id(i, j, k);
        if (i == 0) xmin.push_back(n);
        if (i == nx) xmax.push_back(n);
        if (j == 0) ymin.push_back(n);
        if (j == ny) ymax.push_back(n);
        if (k == 0) zmin.push_back(n);
        if (k == nz) zmax.push_back(n);
      }
  for (auto* s : {&xmin, &xmax, &ymin, &ymax, &zmin, &zmax}) std::sort(s->begin(), s->end());
  auto eid = [&](int i, int j, int k) { return static_cast<Index>((k * ny + j) * nx + i); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i == 0) m.face_sets["xmin"].push_back({eid(i, j, k), 4});
        if (i == nx - 1) m.face_sets["xmax"].push_back({eid(i, j, k), 5});
        if (j == 0) m.face_sets["ymin"].push_back({eid(i, j, k), 2});
        if (j == ny - 1) m.face_sets["ymax"].push_back({eid(i, j, k), 3});
        if (k == 0) m.face_sets["zmin"].push_back({eid(i, j, k), 0});
        if (k == nz - 1) m.face_sets["zmax"].push_back({eid(i, j, k), 1});
      }
  return m;
}

HexMesh generate_blade(const BladeConfig& bc, const MeshConfig& mc) {
  const int ns = mc.span_elements * mc.refine_span;
  const int nc = mc.chord_elements * mc.refine_chord;
  const int nt = mc.thickness_elements;
  const double deg = std::numbers::pi / 180.0;
  HexMesh m;
  auto id = [&](int j, int k, int i) { return static_cast<Index>((i * (nc + 1) + j) * (nt + 1) + k); };
  auto& span_coord = m.point_fields["span_coordinate"];
  auto& chord_coord = m.point_fields["chord_coordinate"];
  for (int i = 0; i <= ns; ++i) {
    const double y = static_cast<double>(i) / ns;  // spanwise coordinate of eq. (20): 0 at the hub, 1 at the tip
    const double r = bc.hub_radius + y * (bc.tip_radius - bc.hub_radius);
    const double chord = bc.chord_hub + y * (bc.chord_tip - bc.chord_hub);
    const double stagger = (bc.stagger_hub_deg + y * (bc.stagger_tip_deg - bc.stagger_hub_deg)) * deg;
    const double camber = (bc.camber_hub_deg + y * (bc.camber_tip_deg - bc.camber_hub_deg)) * deg;
    const double tmax = bc.thickness_hub + y * (bc.thickness_tip - bc.thickness_hub);
    // Section plane: m = axial (z), s = circumferential arc length r·θ. The chord runs from the leading edge
    // (upstream) toward +z and −θ: the relative flow of a rotor turning toward +θ. e_n points to the pressure side (+θ).
    const double ecz = std::cos(stagger), ecs = -std::sin(stagger);
    const double enz = std::sin(stagger), ens = std::cos(stagger);
    const double hmax = 0.5 * chord * std::tan(0.25 * camber);  // circular-arc height, as a parabola
    for (int j = 0; j <= nc; ++j) {
      const double u = static_cast<double>(j) / nc;  // chord fraction
      const double thick = tmax * (bc.edge_thickness_ratio + (1.0 - bc.edge_thickness_ratio) * 4.0 * u * (1.0 - u));
      // Camber line bulges toward the suction side (−e_n), so the flow turns toward axial.
      const double h = 4.0 * hmax * u * (1.0 - u);
      const double dh = 4.0 * hmax * (1.0 - 2.0 * u) / chord;  // dh/d(chordwise distance)
      const double cz = bc.axial_position + (u - 0.5) * chord * ecz - h * enz;
      const double cs = (u - 0.5) * chord * ecs - h * ens;
      // Unit normal of the camber line toward the pressure side.
      double nz = enz + dh * ecz, nsv = ens + dh * ecs;
      const double nn = std::hypot(nz, nsv);
      nz /= nn;
      nsv /= nn;
      for (int k = 0; k <= nt; ++k) {
        const double w = 0.5 - static_cast<double>(k) / nt;  // +1/2 pressure side (k = 0) … −1/2 suction side
        const double pz = cz + w * thick * nz;
        const double ps = cs + w * thick * nsv;
        const double theta = ps / r;
        m.x.push_back(r * std::cos(theta));
        m.y.push_back(r * std::sin(theta));
        m.z.push_back(pz);
        span_coord.push_back(y);
        chord_coord.push_back(2.0 * u - 1.0);
      }
    }
  }
  // Local ξ = chord, η = thickness (pressure → suction), ζ = span: chord × (−e_n) points outward along the span.
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nt; ++k) push_hex(m.connectivity, id, j, k, i);
  m.block.assign(static_cast<std::size_t>(ns) * nc * nt, 0);
  m.block_names = {"blade"};
  for (int i = 0; i <= ns; ++i)
    for (int j = 0; j <= nc; ++j)
      for (int k = 0; k <= nt; ++k) {
        const Index n = id(j, k, i);
        if (i == 0) m.node_sets["hub"].push_back(n);
        if (i == ns) m.node_sets["tip"].push_back(n);
        if (k == nt / 2) m.node_sets["mid_thickness"].push_back(n);
      }
  m.node_sets["tip_le"] = {id(0, nt / 2, ns)};
  m.node_sets["tip_mid"] = {id(nc / 2, nt / 2, ns)};
  m.node_sets["tip_te"] = {id(nc, nt / 2, ns)};
  for (auto& [name, ids] : m.node_sets) std::sort(ids.begin(), ids.end());
  auto eid = [&](int i, int j, int k) { return static_cast<Index>((i * nc + j) * nt + k); };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nc; ++j)
      for (int k = 0; k < nt; ++k) {
        const Index e = eid(i, j, k);
        if (k == 0) m.face_sets["pressure_side"].push_back({e, 2});
        if (k == nt - 1) m.face_sets["suction_side"].push_back({e, 3});
        if (i == 0) m.face_sets["blade_hub"].push_back({e, 0});
        if (i == ns - 1) m.face_sets["blade_tip"].push_back({e, 1});
        if (j == 0) m.face_sets["leading_edge"].push_back({e, 4});
        if (j == nc - 1) m.face_sets["trailing_edge"].push_back({e, 5});
      }
  m.validate();
  return m;
}

}  // namespace tamale
