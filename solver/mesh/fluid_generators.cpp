// Annular-sector generator of a blade passage's fluid mesh.
#include "solver/mesh/fluid_generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "solver/core/error.hpp"

namespace tamale {

double sector_pitch(const AnnularSectorSpec& s) { return 2.0 * std::numbers::pi / s.blades; }

HexMesh generate_annular_sector(const AnnularSectorSpec& s) {
  if (!(s.hub_radius > 0.0) || !(s.tip_radius > s.hub_radius))
    throw InputError("annular sector: need 0 < hub radius < tip radius (got " + std::to_string(s.hub_radius) + ", " +
                     std::to_string(s.tip_radius) + " m)");
  if (s.blades < 1) throw InputError("annular sector: the blade count must be at least 1");
  if (!(s.length > 0.0)) throw InputError("annular sector: the axial length must be positive");
  if (s.radial < 1 || s.pitchwise < 1 || s.axial < 1)
    throw InputError("annular sector: at least one element in every direction");
  const int nr = s.radial, nt = s.pitchwise, nz = s.axial;
  const double pitch = sector_pitch(s);
  HexMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<Index>((k * (nt + 1) + j) * (nr + 1) + i); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= nt; ++j)
      for (int i = 0; i <= nr; ++i) {
        const double r = i == nr ? s.tip_radius : s.hub_radius + (s.tip_radius - s.hub_radius) * i / nr;
        const double th = s.theta0 + pitch * j / nt;
        m.x.push_back(r * std::cos(th));
        m.y.push_back(r * std::sin(th));
        m.z.push_back(k == nz ? s.z0 + s.length : s.z0 + s.length * k / nz);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nt; ++j)
      for (int i = 0; i < nr; ++i) {
        const Index n[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        m.connectivity.insert(m.connectivity.end(), n, n + 8);
      }
  m.block.assign(static_cast<std::size_t>(nr) * nt * nz, 0);
  m.block_names = {"air"};
  auto& hub = m.node_sets["hub"];
  auto& tip = m.node_sets["tip"];
  auto& lo = m.node_sets["periodic_low"];
  auto& hi = m.node_sets["periodic_high"];
  auto& in = m.node_sets["inflow"];
  auto& out = m.node_sets["outflow"];
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= nt; ++j)
      for (int i = 0; i <= nr; ++i) {
        const Index n = id(i, j, k);
        if (i == 0) hub.push_back(n);
        if (i == nr) tip.push_back(n);
        if (j == 0) lo.push_back(n);
        if (j == nt) hi.push_back(n);
        if (k == 0) in.push_back(n);
        if (k == nz) out.push_back(n);
      }
  for (auto* v : {&hub, &tip, &lo, &hi, &in, &out}) std::sort(v->begin(), v->end());
  // Local faces in hex8::kFaces order (as generate_box): 4/5 ξ∓ (radial), 2/3 η∓ (pitchwise), 0/1 ζ∓ (axial).
  auto eid = [&](int i, int j, int k) { return static_cast<Index>((k * nt + j) * nr + i); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nt; ++j)
      for (int i = 0; i < nr; ++i) {
        if (i == 0) m.face_sets["hub"].push_back({eid(i, j, k), 4});
        if (i == nr - 1) m.face_sets["tip"].push_back({eid(i, j, k), 5});
        if (j == 0) m.face_sets["periodic_low"].push_back({eid(i, j, k), 2});
        if (j == nt - 1) m.face_sets["periodic_high"].push_back({eid(i, j, k), 3});
        if (k == 0) m.face_sets["inflow"].push_back({eid(i, j, k), 0});
        if (k == nz - 1) m.face_sets["outflow"].push_back({eid(i, j, k), 1});
      }
  m.validate();
  return m;
}

}  // namespace tamale
