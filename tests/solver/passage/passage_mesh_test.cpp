// The passage mesh (issue 6): valid and positive, blade unchanged, periodic sides matched node to node under the
// rotation by 2π/18, fluid nodes on the blade's faces, the paper's size (7986 fluid hexahedra) and refinement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "solver/boundary/periodic.hpp"
#include "solver/core/error.hpp"
#include "solver/element/hex8.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/passage_generator.hpp"

namespace tamale::test {
namespace {

// The reference blade: the defaults of read_config, which are cases/transonic-rotor/vacuum.toml's values.
BladeConfig reference_blade() { return BladeConfig{}; }  // the struct defaults are the reference blade

Index count_block(const HexMesh& m, int b) { return static_cast<Index>(std::count(m.block.begin(), m.block.end(), b)); }

TEST(PassageMesh, DefaultSizeNearThePapers) {
  const HexMesh m = generate_passage(reference_blade(), MeshConfig{}, PassageSpec{});
  EXPECT_EQ(m.block_names, (std::vector<std::string>{"blade", "air"}));
  EXPECT_EQ(count_block(m, 0), 532);  // Fig. 2: 19 × 14 × 2
  const Index air = count_block(m, 1);
  EXPECT_NEAR(air, 7986, 0.02 * 7986) << "paper: 7986 fluid hexahedra";
  const auto q = block_quality(m);
  ASSERT_EQ(q.size(), 2u);
  for (const auto& b : q) {
    EXPECT_GT(b.quality.min_scaled_jacobian, 0.2) << b.name;
    EXPECT_LT(b.quality.max_aspect_ratio, 40.0) << b.name;
  }
}

TEST(PassageMesh, BladeIsGenerateBladeBitForBit) {
  const BladeConfig bc = reference_blade();
  const HexMesh blade = generate_blade(bc, MeshConfig{});
  const HexMesh m = generate_passage(bc, MeshConfig{}, PassageSpec{});
  for (Index n = 0; n < blade.num_nodes(); ++n) {
    ASSERT_EQ(m.x[n], blade.x[n]);
    ASSERT_EQ(m.y[n], blade.y[n]);
    ASSERT_EQ(m.z[n], blade.z[n]);
  }
  ASSERT_TRUE(std::equal(blade.connectivity.begin(), blade.connectivity.end(), m.connectivity.begin()));
  EXPECT_EQ(m.node_sets.at("blade_hub"), blade.node_sets.at("hub"));
  EXPECT_EQ(m.node_sets.at("blade_tip"), blade.node_sets.at("tip"));
  for (const char* s : {"mid_thickness", "tip_le", "tip_mid", "tip_te"}) EXPECT_EQ(m.node_sets.at(s), blade.node_sets.at(s)) << s;
  for (const char* s : {"pressure_side", "suction_side", "blade_tip", "blade_hub", "leading_edge", "trailing_edge"})
    EXPECT_EQ(m.face_sets.at(s).size(), blade.face_sets.at(s).size()) << s;
}

TEST(PassageMesh, PeriodicSidesMatchUnderTheRotation) {
  for (const auto& [refine, fan] : {std::pair{1, false}, {2, false}, {1, true}, {2, true}}) {
    PassageSpec ps;
    ps.refine = refine;
    ps.fan_edges = fan;
    const HexMesh m = generate_passage(reference_blade(), MeshConfig{}, ps);
    const auto& lo = m.node_set("periodic_low");
    const auto& hi = m.node_set("periodic_high");
    ASSERT_EQ(lo.size(), hi.size());
    const PeriodicMap rot{2.0 * std::numbers::pi / 18.0, {0, 0, 0}};
    // Structured: the k-th low and high nodes are partners in generation order; check every pair by the map.
    double worst = 0;
    std::vector<std::array<double, 4>> img;
    for (Index n : lo) {
      double x = m.x[n], y = m.y[n], z = m.z[n];
      rot.apply(x, y, z);
      img.push_back({x, y, z, static_cast<double>(n)});
    }
    for (Index h : hi) {
      double best = INFINITY;
      for (const auto& p : img)
        best = std::min(best, std::hypot(p[0] - m.x[h], p[1] - m.y[h], p[2] - m.z[h]));
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 1e-12) << "refine " << refine << ", fan_edges " << fan;
    // The solver's pairing (tolerance 1e-6 of the mesh size) finds a partner for every node.
    const PeriodicLinks links = pair_periodic_nodes(m, {{"periodic_low", "periodic_high", rot}});
    EXPECT_EQ(links.slave.size(), hi.size());
  }
}

// Distance from p to the bilinear face (q0 … q3, kFaces order) by Newton on the face parameters.
double distance_to_face(const std::array<double, 3>& p, const std::array<std::array<double, 3>, 4>& q) {
  double u = 0.5, v = 0.5;
  auto point = [&](double a, double b, int c) {
    return (1 - a) * (1 - b) * q[0][c] + a * (1 - b) * q[1][c] + a * b * q[2][c] + (1 - a) * b * q[3][c];
  };
  for (int it = 0; it < 30; ++it) {
    double r[3], du[3], dv[3];
    for (int c = 0; c < 3; ++c) {
      r[c] = point(u, v, c) - p[c];
      du[c] = (1 - v) * (q[1][c] - q[0][c]) + v * (q[2][c] - q[3][c]);
      dv[c] = (1 - u) * (q[3][c] - q[0][c]) + u * (q[2][c] - q[1][c]);
    }
    const double a11 = du[0] * du[0] + du[1] * du[1] + du[2] * du[2], a12 = du[0] * dv[0] + du[1] * dv[1] + du[2] * dv[2];
    const double a22 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    const double b1 = -(r[0] * du[0] + r[1] * du[1] + r[2] * du[2]), b2 = -(r[0] * dv[0] + r[1] * dv[1] + r[2] * dv[2]);
    const double det = a11 * a22 - a12 * a12;
    u += (b1 * a22 - b2 * a12) / det;
    v += (a11 * b2 - a12 * b1) / det;
  }
  if (u < -1e-9 || u > 1 + 1e-9 || v < -1e-9 || v > 1 + 1e-9) return INFINITY;
  double d2 = 0;
  for (int c = 0; c < 3; ++c) d2 += (point(u, v, c) - p[c]) * (point(u, v, c) - p[c]);
  return std::sqrt(d2);
}

// fluid.mesh.fan_edges: the cells that carry the thin edges up- and downstream widen, so their characteristic length
// V/A_max (which sets the time step, paper p. 5) grows, and the mesh stays valid (generate_passage validates it).
TEST(PassageMesh, FannedEdgesWidenTheCellsBehindTheEdges) {
  auto shortest_at_edges = [](bool fan) {
    PassageSpec ps;
    ps.fan_edges = fan;
    const HexMesh m = generate_passage(reference_blade(), MeshConfig{}, ps);
    double shortest = INFINITY;
    for (const char* set : {"air_leading_edge", "air_trailing_edge"})
      for (const FaceRef& f : m.face_sets.at(set)) {
        hex8::Nodal x, y, z;
        for (int k = 0; k < 8; ++k) {
          const Index n = m.connectivity[8 * static_cast<std::size_t>(f.element) + k];
          x[k] = m.x[n];
          y[k] = m.y[n];
          z[k] = m.z[n];
        }
        hex8::Geometry g;
        hex8::compute_geometry(x, y, z, g);
        shortest = std::min(shortest, hex8::characteristic_length(g));
      }
    return shortest;
  };
  const double smooth = shortest_at_edges(false), fanned = shortest_at_edges(true);
  std::printf("shortest characteristic length at the edges: %.3e m smooth, %.3e m fanned\n", smooth, fanned);
  EXPECT_GT(fanned, 2.0 * smooth);
}

TEST(PassageMesh, FluidNodesOnTheBladeLieOnItsFaces) {
  for (int refine : {1, 2}) {
    PassageSpec ps;
    ps.refine = refine;
    const HexMesh m = generate_passage(reference_blade(), MeshConfig{}, ps);
    std::vector<std::array<std::array<double, 3>, 4>> faces;
    for (const char* s : {"pressure_side", "suction_side", "leading_edge", "trailing_edge"})
      for (const FaceRef& f : m.face_sets.at(s)) {
        std::array<std::array<double, 3>, 4> q;
        for (int j = 0; j < 4; ++j) {
          const Index n = m.element_nodes(f.element)[hex8::kFaces[f.face][j]];
          q[j] = {m.x[n], m.y[n], m.z[n]};
        }
        faces.push_back(q);
      }
    const auto& air = m.node_set("air_blade");
    ASSERT_FALSE(air.empty());
    double worst = 0;
    for (Index n : air) {
      ASSERT_EQ(m.block[0], 0);
      double best = INFINITY;
      for (const auto& q : faces) {
        // Faces whose first corner is farther than 1 cm cannot hold the node (blade faces are a few mm across).
        if (std::hypot(q[0][0] - m.x[n], q[0][1] - m.y[n], q[0][2] - m.z[n]) > 0.01) continue;
        best = std::min(best, distance_to_face({m.x[n], m.y[n], m.z[n]}, q));
      }
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 1e-12) << "refine " << refine;
    // Blade and air do not share nodes (the paper's master and slave slide-surface nodes).
    std::vector<char> blade_node(m.num_nodes(), 0);
    for (Index e = 0; e < m.num_elements(); ++e)
      if (m.block[e] == 0)
        for (int i = 0; i < 8; ++i) blade_node[m.element_nodes(e)[i]] = 1;
    for (Index e = 0; e < m.num_elements(); ++e) {
      if (m.block[e] != 1) continue;
      for (int i = 0; i < 8; ++i) ASSERT_FALSE(blade_node[m.element_nodes(e)[i]]) << "air element " << e;
    }
    // Unrefined, every fluid node on the blade sits exactly on a blade node; each air face set has the blade's count.
    if (refine == 1) {
      EXPECT_EQ(m.face_sets.at("air_pressure_side").size(), m.face_sets.at("pressure_side").size());
      EXPECT_EQ(m.face_sets.at("air_suction_side").size(), m.face_sets.at("suction_side").size());
      EXPECT_EQ(m.face_sets.at("air_leading_edge").size(), m.face_sets.at("leading_edge").size());
      EXPECT_EQ(m.face_sets.at("air_trailing_edge").size(), m.face_sets.at("trailing_edge").size());
    }
  }
}

TEST(PassageMesh, BoundariesLieOnTheirSurfaces) {
  const BladeConfig bc = reference_blade();
  const HexMesh m = generate_passage(bc, MeshConfig{}, PassageSpec{});
  for (Index n : m.node_set("hub")) EXPECT_NEAR(std::hypot(m.x[n], m.y[n]), bc.hub_radius, 1e-14);
  for (Index n : m.node_set("tip")) EXPECT_NEAR(std::hypot(m.x[n], m.y[n]), bc.tip_radius, 1e-14);
  const double z_in = m.z[m.node_set("inflow").front()], z_out = m.z[m.node_set("outflow").front()];
  for (Index n : m.node_set("inflow")) EXPECT_EQ(m.z[n], z_in);
  for (Index n : m.node_set("outflow")) EXPECT_EQ(m.z[n], z_out);
  EXPECT_NEAR(z_out - z_in, 0.05, 0.004) << "paper: about 5 cm axially";
  const Index blade_nodes = generate_blade(bc, MeshConfig{}).num_nodes();
  const auto [lo, hi] = std::minmax_element(m.z.begin(), m.z.begin() + blade_nodes);
  EXPECT_NEAR(*lo - z_in, 0.012, 1e-15);
  EXPECT_NEAR(z_out - *hi, 0.012, 1e-15);
  // The blade-tip ring: fluid nodes on the blade at the tip radius, 2 (nc + nt) of them.
  EXPECT_EQ(m.node_set("air_blade_tip").size(), 2u * (14 + 2));
  // Every boundary face of the air is in exactly one of the boundary face sets.
  std::size_t boundary = 0;
  for (const char* s : {"inflow", "outflow", "hub", "tip", "periodic_low", "periodic_high", "air_blade"})
    boundary += m.face_sets.at(s).size();
  const HexMesh air = extract_block(m, "air");
  std::map<std::array<Index, 4>, int> count;
  for (Index e = 0; e < air.num_elements(); ++e)
    for (const auto& f : hex8::kFaces) {
      std::array<Index, 4> k;
      for (int j = 0; j < 4; ++j) k[j] = air.element_nodes(e)[f[j]];
      std::sort(k.begin(), k.end());
      ++count[k];
    }
  const auto open = static_cast<std::size_t>(std::count_if(count.begin(), count.end(), [](const auto& c) { return c.second == 1; }));
  EXPECT_EQ(open, boundary);
}

TEST(PassageMesh, RefinementScalesTheCount) {
  const HexMesh m1 = generate_passage(reference_blade(), MeshConfig{}, PassageSpec{});
  PassageSpec ps;
  ps.refine = 2;
  ps.edge_cells = 4;  // every count refined, the blunt edges' thickness division too (nt x refine)
  EXPECT_EQ(count_block(generate_passage(reference_blade(), MeshConfig{}, ps), 1), 8 * count_block(m1, 1));
  ps.edge_cells = 0;  // the default: one cell across each blunt edge when refining (refined_passage_mesh_test.cpp)
  const HexMesh m2 = generate_passage(reference_blade(), MeshConfig{}, ps);
  EXPECT_EQ(count_block(m2, 1), 38 * (56 * 29 - 28));
  EXPECT_EQ(count_block(m2, 0), count_block(m1, 0));  // the blade is refined by mesh.refine_*, not passage.refine
  const auto q1 = block_quality(m1), q2 = block_quality(m2);
  EXPECT_GT(q2[1].quality.min_scaled_jacobian, 0.8 * q1[1].quality.min_scaled_jacobian);
}

TEST(PassageMesh, BadSpecIsAnInputError) {
  PassageSpec ps;
  ps.upstream = -1;
  ps.refine = 0;
  try {
    generate_passage(reference_blade(), MeshConfig{}, ps);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("upstream"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("refine"), std::string::npos);
  }
}

TEST(PassageMesh, ExtractBlockKeepsSets) {
  const HexMesh m = generate_passage(reference_blade(), MeshConfig{}, PassageSpec{});
  const HexMesh air = extract_block(m, "air");
  EXPECT_EQ(air.num_elements(), count_block(m, 1));
  EXPECT_NO_THROW(air.validate());
  EXPECT_EQ(air.node_set("periodic_low").size(), m.node_set("periodic_low").size());
  EXPECT_EQ(air.face_sets.count("pressure_side"), 0u);  // a blade face set
  EXPECT_EQ(air.face_sets.at("air_blade").size(), m.face_sets.at("air_blade").size());
  EXPECT_THROW(extract_block(m, "water"), InputError);
}

}  // namespace
}  // namespace tamale::test
