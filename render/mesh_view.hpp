// Pictures of hexahedral meshes like the paper's Figs. 2-3: the 3-D blade with shaded faces and element edges seen
// from a fixed camera derived from the mesh's own extents, optionally coloured by a nodal field with a colour bar,
// and the faces of the tip section as 2-D polygons for a plot.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "render/font.hpp"
#include "render/image.hpp"
#include "render/plot.hpp"

namespace tamale::render {

/// The mesh as render/ needs it; node order of each hexahedron is VTK's (bottom face 0-3, top face 4-7).
struct HexMesh {
  std::vector<std::array<double, 3>> points;  ///< [m]
  std::vector<std::array<int, 8>> hexes;
  std::vector<int> block;                     ///< per hex (optional; empty = all block 0)
};

struct MeshViewSpec {
  int width = 1600, height = 1000;
  std::string title;
  std::string caption;                        ///< small text at the bottom left (e.g. element count)
  std::vector<double> point_field;            ///< per point; empty = plain shaded faces coloured by block
  std::string field_label;                    ///< colour-bar label, with units
  double azimuth_deg = 40;                    ///< camera turn about the span axis from the thickness normal
  double elevation_deg = 25;                  ///< camera tilt toward the tip
  bool edges = true;                          ///< element edges on the boundary faces
  std::filesystem::path font = default_font_path();
  int supersample = 3;
};

/// The faces that belong to exactly one hexahedron (the outer surface), as 4 node ids each, ordered so
/// that the right-hand normal points out of the element.
std::vector<std::array<int, 4>> boundary_faces(const HexMesh& mesh);

/// The principal axes of the node cloud (unit vectors): span = largest spread, thickness = smallest, chord = the
/// other; a twisted, staggered blade is seen along its mean thickness normal whatever its orientation in space.
/// Signs are fixed (largest component positive) so the camera does not flip between runs.
struct MeshAxes {
  std::array<double, 3> span{0, 0, 1}, chord{1, 0, 0}, thickness{0, 1, 0};
};
MeshAxes mesh_axes(const HexMesh& mesh);

/// Shaded 3-D view. Throws RenderError (font/GL) or std::invalid_argument (empty mesh, bad node id, field size).
Image render_mesh(const HexMesh& mesh, const MeshViewSpec& spec);

/// Coordinates of a tip section picture.
struct SectionView {
  std::vector<Polygon> polygons;  ///< in the section's 2-D coordinates times `scale`
  std::string x_name, y_name;     ///< what the two coordinates are ("axial z", "circumferential r·θ", ...)
};

/// The element faces lying on the blade tip, filled by block colour. With a rotation axis (0, 1, 2 = x, y, z) the
/// tip is the outermost cylinder r = r_max about it and the section is unrolled to (axial, r_max·θ), the
/// blade-to-blade view of the paper's Fig. 3; without one it is the outermost plane along the span axis.
SectionView tip_section(const HexMesh& mesh, double scale, const std::vector<Rgba>& block_colors, int rotation_axis = -1);

}  // namespace tamale::render
