// Mesh pictures. The camera is fixed by the geometry (span up, chord across, thickness toward the viewer, then
// turned by azimuth/elevation) and the view is orthographic and fitted, so the same mesh always gives the same
// picture. Lighting is computed per face on the CPU (two-sided Lambert + ambient) so GL only rasterises.
#include "render/mesh_view.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "render/colormap.hpp"
#include "render/osmesa_context.hpp"

namespace tamale::render {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}

// VTK hexahedron faces, outward for a positively oriented element.
constexpr std::array<std::array<int, 4>, 6> kHexFaces{{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

void check(const HexMesh& mesh) {
  if (mesh.points.empty() || mesh.hexes.empty()) throw std::invalid_argument("mesh view: empty mesh");
  const int n = static_cast<int>(mesh.points.size());
  for (std::size_t e = 0; e < mesh.hexes.size(); ++e)
    for (int id : mesh.hexes[e])
      if (id < 0 || id >= n)
        throw std::invalid_argument("mesh view: hexahedron " + std::to_string(e) + " has node id " + std::to_string(id) +
                                    " outside 0.." + std::to_string(n - 1));
}

Rgba block_color(int block) {
  static constexpr std::array<Rgba, 4> colors{{{176, 184, 196, 255}, {150, 200, 235, 255}, {230, 190, 140, 255},
                                               {170, 215, 170, 255}}};
  return colors[static_cast<std::size_t>(std::abs(block)) % colors.size()];
}

}  // namespace

std::vector<std::array<int, 4>> boundary_faces(const HexMesh& mesh) {
  check(mesh);
  std::map<std::array<int, 4>, std::pair<int, std::array<int, 4>>> count;  // sorted ids -> (uses, oriented face)
  for (const auto& h : mesh.hexes)
    for (const auto& f : kHexFaces) {
      std::array<int, 4> face{h[static_cast<std::size_t>(f[0])], h[static_cast<std::size_t>(f[1])],
                              h[static_cast<std::size_t>(f[2])], h[static_cast<std::size_t>(f[3])]};
      std::array<int, 4> key = face;
      std::sort(key.begin(), key.end());
      auto& slot = count[key];
      if (slot.first++ == 0) slot.second = face;
    }
  std::vector<std::array<int, 4>> out;
  for (const auto& [key, v] : count)
    if (v.first == 1) out.push_back(v.second);
  return out;
}

MeshAxes mesh_axes(const HexMesh& mesh) {
  check(mesh);
  Vec3 mean{0, 0, 0};
  for (const auto& p : mesh.points)
    for (std::size_t k = 0; k < 3; ++k) mean[k] += p[k] / static_cast<double>(mesh.points.size());
  std::array<std::array<double, 3>, 3> a{};
  for (const auto& p : mesh.points)
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) a[i][j] += (p[i] - mean[i]) * (p[j] - mean[j]);
  // Cyclic Jacobi rotations: converges to machine precision for a 3x3 symmetric matrix in a few sweeps.
  std::array<std::array<double, 3>, 3> v{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 30; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off <= 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) + 1e-300) break;
    for (std::size_t p = 0; p < 2; ++p)
      for (std::size_t q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = 0.5 * std::atan2(2 * a[p][q], a[q][q] - a[p][p]);
        const double c = std::cos(theta), s = std::sin(theta);
        for (std::size_t k = 0; k < 3; ++k) {  // A <- A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < 3; ++k) {  // A <- J^T A
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  std::array<std::size_t, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return a[x][x] > a[y][y]; });
  const auto column = [&](std::size_t j) {
    Vec3 e{v[0][j], v[1][j], v[2][j]};
    std::size_t big = 0;
    for (std::size_t k = 1; k < 3; ++k)
      if (std::abs(e[k]) > std::abs(e[big]) + 1e-12) big = k;
    if (e[big] < 0)
      for (auto& x : e) x = -x;
    return e;
  };
  MeshAxes ax;
  ax.span = column(order[0]);
  ax.chord = column(order[1]);
  ax.thickness = cross(ax.span, ax.chord);  // right-handed, so the picture is never mirrored
  return ax;
}

Image render_mesh(const HexMesh& mesh, const MeshViewSpec& spec) {
  check(mesh);
  if (!spec.point_field.empty() && spec.point_field.size() != mesh.points.size())
    throw std::invalid_argument("mesh view: field has " + std::to_string(spec.point_field.size()) + " values for " +
                                std::to_string(mesh.points.size()) + " points");
  if (spec.width < 64 || spec.height < 64) throw std::invalid_argument("mesh view size must be at least 64x64 px");
  const Font font(spec.font);
  const int ss = std::clamp(spec.supersample, 1, 4);
  const auto faces = boundary_faces(mesh);
  const MeshAxes ax = mesh_axes(mesh);

  // Camera basis: right = chord, up = span, toward = thickness, turned by azimuth about up, then elevation.
  const double az = spec.azimuth_deg * std::numbers::pi / 180, el = spec.elevation_deg * std::numbers::pi / 180;
  const Vec3 c = ax.chord, s = ax.span, t = ax.thickness;
  Vec3 right{}, toward{};
  for (std::size_t k = 0; k < 3; ++k) {
    right[k] = std::cos(az) * c[k] - std::sin(az) * t[k];
    toward[k] = std::sin(az) * c[k] + std::cos(az) * t[k];
  }
  Vec3 up{}, view{};
  for (std::size_t k = 0; k < 3; ++k) {
    up[k] = std::cos(el) * s[k] - std::sin(el) * toward[k];
    view[k] = std::sin(el) * s[k] + std::cos(el) * toward[k];  // from the object toward the camera
  }

  // Fit the projected points into the picture area (left of the colour bar when there is one).
  const double scale_px = std::min(spec.width / 1600.0, spec.height / 1000.0);
  const int text_px = std::max(10, static_cast<int>(std::lround(24 * scale_px)));
  const int title_px = std::max(12, static_cast<int>(std::lround(32 * scale_px)));
  const bool has_field = !spec.point_field.empty();
  const double margin = 30 * scale_px + 10;
  const double area_left = margin, area_right = spec.width - margin - (has_field ? 260 * scale_px : 0);
  const double area_top = margin + (spec.title.empty() ? 0 : title_px + margin), area_bottom = spec.height - margin - text_px;
  double u0 = std::numeric_limits<double>::max(), u1 = -u0, v0 = u0, v1 = -u0, d0 = u0, d1 = -u0;
  std::vector<Vec3> proj(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const Vec3& p = mesh.points[i];
    proj[i] = {dot(p, right), dot(p, up), dot(p, view)};
    u0 = std::min(u0, proj[i][0]); u1 = std::max(u1, proj[i][0]);
    v0 = std::min(v0, proj[i][1]); v1 = std::max(v1, proj[i][1]);
    d0 = std::min(d0, proj[i][2]); d1 = std::max(d1, proj[i][2]);
  }
  const double k = std::min((area_right - area_left) / std::max(u1 - u0, 1e-30),
                            (area_bottom - area_top) / std::max(v1 - v0, 1e-30));
  const double cx = 0.5 * (area_left + area_right), cy = 0.5 * (area_top + area_bottom);
  const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1), dc = 0.5 * (d0 + d1), dh = std::max(0.5 * (d1 - d0), 1e-30);
  const auto screen = [&](std::size_t i) {
    return Vec3{cx + (proj[i][0] - uc) * k, cy - (proj[i][1] - vc) * k, 0.9 * (proj[i][2] - dc) / dh};
  };

  double f0 = 0, f1 = 1;
  if (has_field) {
    f0 = *std::min_element(spec.point_field.begin(), spec.point_field.end());
    f1 = *std::max_element(spec.point_field.begin(), spec.point_field.end());
    if (!(f1 > f0)) f1 = f0 + 1;
  }

  OsmesaContext gl(spec.width * ss, spec.height * ss);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0.0, spec.width, spec.height, 0.0, -1.0, 1.0);  // z toward the viewer is closer (smaller depth)
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);

  // Light from above-left of the camera; two-sided so inverted or inner-facing faces still read.
  const Vec3 light = normalized({view[0] + 0.4 * up[0] - 0.3 * right[0], view[1] + 0.4 * up[1] - 0.3 * right[1],
                                 view[2] + 0.4 * up[2] - 0.3 * right[2]});
  std::vector<int> face_block;
  if (!mesh.block.empty()) {
    // Boundary face -> its block: recompute via the owning hex (faces keep the hex's orientation).
    std::map<std::array<int, 4>, int> owner;
    for (std::size_t e = 0; e < mesh.hexes.size(); ++e)
      for (const auto& f : kHexFaces) {
        std::array<int, 4> key{mesh.hexes[e][static_cast<std::size_t>(f[0])], mesh.hexes[e][static_cast<std::size_t>(f[1])],
                               mesh.hexes[e][static_cast<std::size_t>(f[2])], mesh.hexes[e][static_cast<std::size_t>(f[3])]};
        std::sort(key.begin(), key.end());
        owner.emplace(key, e < mesh.block.size() ? mesh.block[e] : 0);
      }
    for (const auto& f : faces) {
      std::array<int, 4> key = f;
      std::sort(key.begin(), key.end());
      face_block.push_back(owner[key]);
    }
  }

  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  glBegin(GL_QUADS);
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const auto& f = faces[fi];
    const auto p = [&](int j) { return mesh.points[static_cast<std::size_t>(f[static_cast<std::size_t>(j)])]; };
    const Vec3 n = normalized(cross(sub(p(2), p(0)), sub(p(3), p(1))));
    const double shade = 0.32 + 0.68 * std::abs(dot(n, light));
    const Rgba base = block_color(face_block.empty() ? 0 : face_block[fi]);
    for (int j = 0; j < 4; ++j) {
      const auto id = static_cast<std::size_t>(f[static_cast<std::size_t>(j)]);
      const Rgba col = has_field ? viridis((spec.point_field[id] - f0) / (f1 - f0)) : base;
      glColor3d(col.r / 255.0 * shade, col.g / 255.0 * shade, col.b / 255.0 * shade);
      const Vec3 q = screen(id);
      glVertex3d(q[0], q[1], q[2]);
    }
  }
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);

  if (spec.edges) {
    glColor3ub(25, 25, 30);
    glLineWidth(static_cast<float>(1.1 * ss));
    for (const auto& f : faces) {
      glBegin(GL_LINE_LOOP);
      for (int id : f) {
        const Vec3 q = screen(static_cast<std::size_t>(id));
        glVertex3d(q[0], q[1], q[2]);
      }
      glEnd();
    }
  }

  // Colour bar geometry (drawn in GL; labels after the resolve).
  const double bar_w = 40 * scale_px, bar_left = spec.width - margin - 200 * scale_px;
  const double bar_top = area_top + 40 * scale_px, bar_bottom = area_bottom - 40 * scale_px;
  std::vector<double> bar_ticks;
  if (has_field) {
    glDisable(GL_DEPTH_TEST);
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= 64; ++i) {
      const Rgba col = viridis(i / 64.0);
      glColor3ub(col.r, col.g, col.b);
      const double y = bar_bottom - (bar_bottom - bar_top) * i / 64.0;
      glVertex2d(bar_left, y);
      glVertex2d(bar_left + bar_w, y);
    }
    glEnd();
    glColor3ub(0, 0, 0);
    glLineWidth(static_cast<float>(1.4 * ss));
    glBegin(GL_LINE_LOOP);
    glVertex2d(bar_left, bar_top); glVertex2d(bar_left + bar_w, bar_top);
    glVertex2d(bar_left + bar_w, bar_bottom); glVertex2d(bar_left, bar_bottom);
    glEnd();
    bar_ticks = nice_ticks(f0, f1, 5);
    glBegin(GL_LINES);
    for (double v : bar_ticks) {
      const double y = bar_bottom - (v - f0) / (f1 - f0) * (bar_bottom - bar_top);
      glVertex2d(bar_left + bar_w, y);
      glVertex2d(bar_left + bar_w + 8 * scale_px + 2, y);
    }
    glEnd();
  }

  Image img = gl.finish().downsampled(ss);
  const Rgba ink{0, 0, 0, 255};
  if (!spec.title.empty()) font.draw(img, spec.title, title_px, spec.width / 2.0, margin, ink, Anchor::top_center);
  if (!spec.caption.empty()) font.draw(img, spec.caption, text_px, margin, spec.height - margin / 2, ink, Anchor::bottom_left);
  if (has_field) {
    const double step = bar_ticks.size() > 1 ? bar_ticks[1] - bar_ticks[0] : (f1 - f0);
    for (double v : bar_ticks) {
      const double y = bar_bottom - (v - f0) / (f1 - f0) * (bar_bottom - bar_top);
      font.draw(img, format_tick(v, step), text_px, bar_left + bar_w + 14 * scale_px + 2, y, ink, Anchor::middle_left);
    }
    font.draw(img, spec.field_label, text_px, bar_left + bar_w / 2, bar_top - 14 * scale_px, ink, Anchor::bottom_center);
  }
  return img;
}

SectionView tip_section(const HexMesh& mesh, double scale, const std::vector<Rgba>& block_colors, int rotation_axis) {
  const MeshAxes ax = mesh_axes(mesh);
  const bool cylinder = rotation_axis >= 0 && rotation_axis < 3;
  const auto ra = static_cast<std::size_t>(cylinder ? rotation_axis : 0);
  const std::size_t u = (ra + 1) % 3, w = (ra + 2) % 3;  // the plane normal to the rotation axis
  const auto span_of = [&](const Vec3& p) { return cylinder ? std::hypot(p[u], p[w]) : dot(p, ax.span); };
  double top = -std::numeric_limits<double>::max(), bottom = std::numeric_limits<double>::max();
  for (const auto& p : mesh.points) {
    top = std::max(top, span_of(p));
    bottom = std::min(bottom, span_of(p));
  }
  const double tol = 1e-6 * std::max(top - bottom, 1e-30);
  const auto coords = [&](const Vec3& p) -> std::array<double, 2> {
    if (cylinder) return {p[ra] * scale, top * std::atan2(p[w], p[u]) * scale};
    return {dot(p, ax.chord) * scale, dot(p, ax.thickness) * scale};
  };
  SectionView out;
  static constexpr const char* names[3] = {"x", "y", "z"};
  out.x_name = cylinder ? std::string("axial ") + names[ra] : "chordwise";
  out.y_name = cylinder ? "circumferential r·θ" : "thickness";
  for (std::size_t e = 0; e < mesh.hexes.size(); ++e) {
    const int block = e < mesh.block.size() ? mesh.block[e] : 0;
    for (const auto& f : kHexFaces) {
      bool on_tip = true;
      for (int j : f)
        on_tip = on_tip && std::abs(span_of(mesh.points[static_cast<std::size_t>(mesh.hexes[e][static_cast<std::size_t>(j)])]) - top) <= tol;
      if (!on_tip) continue;
      Polygon poly;
      const auto b = static_cast<std::size_t>(std::abs(block));
      poly.fill = b < block_colors.size() ? block_colors[b] : block_color(block);
      for (int j : f) poly.points.push_back(coords(mesh.points[static_cast<std::size_t>(mesh.hexes[e][static_cast<std::size_t>(j)])]));
      out.polygons.push_back(std::move(poly));
    }
  }
  return out;
}

}  // namespace tamale::render
