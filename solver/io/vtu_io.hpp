// .vtu (VTK XML unstructured grid) reading and writing of hexahedral meshes and field dumps, and the .pvd index.
// Node sets travel as point data "nodeset_<name>" (0/1), face sets as cell data "faceset_<name>" (bit k = local
// face k), blocks as cell data "block" with the names in field data "block_names".
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// Reads a hexahedral mesh. Throws InputError naming the file if it cannot be read or holds non-hexahedra.
HexMesh read_vtu(const std::filesystem::path& path);

/// A named field for a dump: `components` values per node or per element.
struct VtuField {
  std::string name;
  int components = 1;
  const std::vector<double>* values = nullptr;  ///< size = components × count
  bool point_data = true;
};

/// Writes the mesh (with node/face sets and blocks) at the given node positions, plus fields; atomic.
void write_vtu(const std::filesystem::path& path, const HexMesh& mesh, const std::vector<double>& x,
               const std::vector<double>& y, const std::vector<double>& z, const std::vector<VtuField>& fields,
               const std::vector<int>& element_color = {});

/// Writes a ParaView collection listing (time, relative file) pairs; atomic.
void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& entries);

}  // namespace tamale
