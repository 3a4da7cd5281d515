// Mesh I/O through VTK and mesh validation: what we write reads back whole; bad meshes give clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "solver/core/error.hpp"
#include "solver/io/config.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/generators.hpp"

using namespace tamale;

namespace {
BladeConfig test_blade() { return BladeConfig{}; }  // the reference blade
}  // namespace

TEST(MeshIO, BladeRoundTripsThroughVtu) {
  const HexMesh m = generate_blade(test_blade(), MeshConfig{});
  EXPECT_EQ(m.num_elements(), 532);  // 19 × 14 × 2, the paper's blade
  const auto path = std::filesystem::temp_directory_path() / "tamale_blade_roundtrip.vtu";
  write_vtu(path, m, m.x, m.y, m.z, {});
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const HexMesh r = read_vtu(path);
  EXPECT_EQ(r.num_nodes(), m.num_nodes());
  EXPECT_EQ(r.connectivity, m.connectivity);
  EXPECT_EQ(r.node_sets, m.node_sets);
  ASSERT_EQ(r.face_sets.size(), m.face_sets.size());
  for (const auto& [name, faces] : m.face_sets) EXPECT_EQ(r.face_sets.at(name).size(), faces.size()) << name;
  EXPECT_EQ(r.point_fields.at("chord_coordinate"), m.point_fields.at("chord_coordinate"));
  for (Index i = 0; i < m.num_nodes(); ++i) EXPECT_DOUBLE_EQ(r.x[i], m.x[i]);
}

TEST(MeshIO, RefinementMultipliesTheElementCount) {
  MeshConfig mc;
  mc.refine_span = 2;
  mc.refine_chord = 2;
  EXPECT_EQ(generate_blade(test_blade(), mc).num_elements(), 38 * 28 * 2);
}

TEST(MeshValidation, InvertedElementIsNamed) {
  HexMesh m = generate_box(3, 1, 1, 3, 1, 1);
  // Swap the top and bottom faces of element 1: negative volume.
  Index* n = m.connectivity.data() + 8;
  for (int i = 0; i < 4; ++i) std::swap(n[i], n[i + 4]);
  try {
    m.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("element 1 is inverted"), std::string::npos) << e.what();
  }
}

TEST(MeshValidation, MissingFileAndGarbageFileAreInputErrors) {
  EXPECT_THROW(read_vtu("/nonexistent/mesh.vtu"), InputError);
  const auto p = std::filesystem::temp_directory_path() / "tamale_garbage.vtu";
  std::ofstream(p) << "not a vtk file";
  EXPECT_THROW(read_vtu(p), InputError);
}
