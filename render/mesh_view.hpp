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
  double azimuth_deg = 30;                    ///< camera turn about the span axis from the thickness normal
  double elevation_deg = 20;                  ///< camera tilt toward the tip
  bool edges = true;                          ///< element edges on the boundary faces
  std::filesystem::path font = default_font_path();
  int supersample = 3;
};

/// The faces that belong to exactly one hexahedron (the outer surface), as 4 node ids each, ordered so
/// that the right-hand normal points out of the element.
std::vector<std::array<int, 4>> boundary_faces(const HexMesh& mesh);

/// The principal axes of the picture: span = longest bounding-box extent, thickness = shortest, chord = the other.
struct MeshAxes {
  int span = 2, chord = 0, thickness = 1;
};
MeshAxes mesh_axes(const HexMesh& mesh);

/// Shaded 3-D view. Throws RenderError (font/GL) or std::invalid_argument (empty mesh, bad node id, field size).
Image render_mesh(const HexMesh& mesh, const MeshViewSpec& spec);

/// The boundary faces lying in the outermost span plane (the blade tip), as polygons in (chord, thickness)
/// coordinates scaled by `scale` (e.g. 100 for cm), filled by block colour.
std::vector<Polygon> tip_section(const HexMesh& mesh, double scale, const std::vector<Rgba>& block_colors);

}  // namespace tamale::render
