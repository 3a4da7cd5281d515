// Boundary flow averages, derived dump fields, the density residual and the blade surface pressure sections.
#include "solver/io/flow_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"
#include "solver/mesh/face_geometry.hpp"

namespace tamale {

namespace {

const IdealGas& gas_of(const LagrangeSolver& s, Index e) {
  const int b = s.gas_block_of()[e];
  return s.gas_blocks()[b >= 0 ? b : 0].material;
}

}  // namespace

FaceFlow face_flow(const LagrangeSolver& s, const std::vector<FaceRef>& faces, double omega) {
  const HexMesh& m = s.mesh();
  const auto& c = s.nodes().cur;
  double w = 0, wpt = 0, wtt = 0;
  FaceFlow out;
  for (const FaceRef& f : faces) {
    Index q[4];
    face_nodes(m, f, q);
    double a[3];
    face_area_vector(c.x.data(), c.y.data(), c.z.data(), q, a);
    double u[3] = {0, 0, 0}, x = 0, y = 0;
    for (int j = 0; j < 4; ++j) {
      u[0] += 0.25 * c.vx[q[j]];
      u[1] += 0.25 * c.vy[q[j]];
      u[2] += 0.25 * c.vz[q[j]];
      x += 0.25 * c.x[q[j]];
      y += 0.25 * c.y[q[j]];
    }
    const Index e = f.element;
    const double rho = s.elements().mass[e] / s.elements().cur.volume[e], p = s.pressure(e);
    const double flux = rho * (u[0] * a[0] + u[1] * a[1] + u[2] * a[2]);
    out.mdot += flux;
    const double ua[3] = {u[0] - omega * y, u[1] + omega * x, u[2]};
    const IdealGas& g = gas_of(s, e);
    const double ua2 = ua[0] * ua[0] + ua[1] * ua[1] + ua[2] * ua[2];
    const double mach2 = ua2 / (g.gamma * p / rho);
    const double ptot = p * std::pow(1.0 + 0.5 * (g.gamma - 1.0) * mach2, g.gamma / (g.gamma - 1.0));
    const double cp = g.gamma * g.gas_constant / (g.gamma - 1.0);
    const double ttot = p / (rho * g.gas_constant) + 0.5 * ua2 / cp;
    w += std::fabs(flux);
    wpt += std::fabs(flux) * ptot;
    wtt += std::fabs(flux) * ttot;
  }
  out.pt = w > 0 ? wpt / w : 0.0;
  out.tt = w > 0 ? wtt / w : 0.0;
  return out;
}

void compute_flow_fields(const LagrangeSolver& s, double omega, FlowFields& out) {
  const HexMesh& m = s.mesh();
  const auto& c = s.nodes().cur;
  const Index nn = m.num_nodes(), ne = m.num_elements();
  out.velocity_absolute.assign(3 * static_cast<std::size_t>(nn), 0.0);
  out.mach_relative.assign(ne, 0.0);
  out.mach_absolute.assign(ne, 0.0);
  out.temperature.assign(ne, 0.0);
  parallel_for(nn, [&](Index i) noexcept {  // u_abs = u + Ω ẑ × x
    out.velocity_absolute[3 * i] = c.vx[i] - omega * c.y[i];
    out.velocity_absolute[3 * i + 1] = c.vy[i] + omega * c.x[i];
    out.velocity_absolute[3 * i + 2] = c.vz[i];
  });
  parallel_for(ne, [&](Index e) noexcept {
    if (s.gas_block_of()[e] < 0) return;
    const Index* nd = m.element_nodes(e);
    double u[3] = {0, 0, 0}, x = 0, y = 0;
    for (int k = 0; k < 8; ++k) {
      u[0] += 0.125 * c.vx[nd[k]];
      u[1] += 0.125 * c.vy[nd[k]];
      u[2] += 0.125 * c.vz[nd[k]];
      x += 0.125 * c.x[nd[k]];
      y += 0.125 * c.y[nd[k]];
    }
    const IdealGas& g = gas_of(s, e);
    const double rho = s.elements().mass[e] / s.elements().cur.volume[e], p = s.pressure(e);
    const double cs = g.sound_speed(rho, p);
    const double ua[3] = {u[0] - omega * y, u[1] + omega * x, u[2]};
    out.mach_relative[e] = cs > 0 ? std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / cs : 0.0;
    out.mach_absolute[e] = cs > 0 ? std::sqrt(ua[0] * ua[0] + ua[1] * ua[1] + ua[2] * ua[2]) / cs : 0.0;
    out.temperature[e] = p / (rho * g.gas_constant);
  });
}

void element_densities(const LagrangeSolver& s, std::vector<double>& rho) {
  const auto& el = s.elements();
  parallel_for(static_cast<Index>(rho.size()), [&](Index e) noexcept {
    rho[e] = el.cur.volume[e] > 0 ? el.mass[e] / el.cur.volume[e] : 0.0;
  });
}

double density_residual(const LagrangeSolver& s, const std::vector<double>& rho_before, double dt) {
  const auto& el = s.elements();
  double sum = 0;
  long count = 0;
  for (const auto& b : s.gas_blocks())
    for (Index e : b.elements) {
      const double rho = el.mass[e] / el.cur.volume[e];
      const double r = (rho - rho_before[e]) / (rho * dt);
      sum += r * r;
      ++count;
    }
  return count > 0 && dt > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

std::vector<SurfacePressureRow> blade_surface_pressure(const LagrangeSolver& s) {
  const HexMesh& m = s.mesh();
  const auto& c = s.nodes().cur;
  const auto span_it = m.point_fields.find("span_coordinate");
  if (span_it == m.point_fields.end() || span_it->second.size() != static_cast<std::size_t>(m.num_nodes()))
    throw InputError("blade surface pressure: the mesh has no point field span_coordinate (fluid.mesh.kind = \"passage\" only)");
  const std::vector<double>& span = span_it->second;
  enum Side { Pressure, Suction, Edge };
  struct Face {
    Index element;
    Side side;
    double span, x, y, z, zmin, zmax;
  };
  std::vector<Face> faces;
  for (const auto& [name, side] : {std::pair{"air_pressure_side", Pressure}, std::pair{"air_suction_side", Suction},
                                   std::pair{"air_leading_edge", Edge}, std::pair{"air_trailing_edge", Edge}}) {
    const auto it = m.face_sets.find(name);
    if (it == m.face_sets.end())
      throw InputError(std::string("blade surface pressure: the mesh has no face set ") + name);
    for (const FaceRef& f : it->second) {
      Index q[4];
      face_nodes(m, f, q);
      Face a{f.element, side, 0, 0, 0, 0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
      for (int j = 0; j < 4; ++j) {
        a.span += 0.25 * span[q[j]];
        a.x += 0.25 * c.x[q[j]];
        a.y += 0.25 * c.y[q[j]];
        a.z += 0.25 * c.z[q[j]];
        a.zmin = std::min(a.zmin, c.z[q[j]]);
        a.zmax = std::max(a.zmax, c.z[q[j]]);
      }
      faces.push_back(a);
    }
  }
  if (faces.empty()) return {};
  // Span layers: the faces of one layer of elements share their mean span coordinate (structured in span).
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.span != b.span ? a.span < b.span : a.element < b.element;
  });
  std::vector<std::size_t> layer_start{0};
  for (std::size_t i = 1; i < faces.size(); ++i)
    if (faces[i].span - faces[i - 1].span > 1e-6) layer_start.push_back(i);
  layer_start.push_back(faces.size());
  std::vector<double> layer_span(layer_start.size() - 1, 0.0);
  for (std::size_t l = 0; l + 1 < layer_start.size(); ++l) {
    for (std::size_t i = layer_start[l]; i < layer_start[l + 1]; ++i) layer_span[l] += faces[i].span;
    layer_span[l] /= static_cast<double>(layer_start[l + 1] - layer_start[l]);
  }
  std::vector<SurfacePressureRow> rows;
  for (const auto& [section, target] : {std::pair{"hub", 0.05}, std::pair{"mid", 0.5}, std::pair{"tip", 0.95}}) {
    std::size_t best = 0;
    for (std::size_t l = 1; l < layer_span.size(); ++l)
      if (std::fabs(layer_span[l] - target) < std::fabs(layer_span[best] - target)) best = l;
    const std::size_t lo = layer_start[best], hi = layer_start[best + 1];
    double r = 0, z_le = std::numeric_limits<double>::infinity(), z_te = -z_le;
    for (std::size_t i = lo; i < hi; ++i) {
      r += std::hypot(faces[i].x, faces[i].y);
      z_le = std::min(z_le, faces[i].zmin);
      z_te = std::max(z_te, faces[i].zmax);
    }
    r /= static_cast<double>(hi - lo);
    const std::size_t first_row = rows.size();
    for (std::size_t i = lo; i < hi; ++i) {
      const Face& f = faces[i];
      Side side = f.side;
      if (side == Edge) {  // the side of the nearest pressure- or suction-side face centre (a tie: pressure)
        double d[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        for (std::size_t j = lo; j < hi; ++j)
          if (faces[j].side != Edge) {
            const double dd = (faces[j].x - f.x) * (faces[j].x - f.x) + (faces[j].y - f.y) * (faces[j].y - f.y) +
                              (faces[j].z - f.z) * (faces[j].z - f.z);
            d[faces[j].side] = std::min(d[faces[j].side], dd);
          }
        side = d[Suction] < d[Pressure] ? Suction : Pressure;
      }
      rows.push_back({section, layer_span[best], r, side == Pressure ? "pressure" : "suction",
                      z_te > z_le ? (f.z - z_le) / (z_te - z_le) : 0.0, f.x, f.y, f.z, s.pressure(f.element)});
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first_row), rows.end(),
              [](const SurfacePressureRow& a, const SurfacePressureRow& b) {
                return a.side != b.side ? a.side < b.side : a.chord < b.chord;
              });
  }
  return rows;
}

std::string surface_pressure_csv(const std::vector<SurfacePressureRow>& rows, double t) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "# tamale blade surface pressure v1\n# t: " << t << "\nsection,span,r,side,chord,x,y,z,p\n";
  for (const auto& r : rows)
    s << r.section << ',' << r.span << ',' << r.r << ',' << r.side << ',' << r.chord << ',' << r.x << ',' << r.y << ','
      << r.z << ',' << r.p << '\n';
  return s.str();
}

}  // namespace tamale
