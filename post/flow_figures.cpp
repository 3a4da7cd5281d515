// The flow figure sets (see flow_figures.hpp): the Sod profiles against post/riemann_exact.hpp, the acoustic wave and
// its decay (amplitudes fitted to line.csv snapshots), and the passage's relative-Mach contours (a span layer of the
// field dump unrolled to the axial/pitchwise plane), blade surface pressure and convergence histories.
#include "post/flow_figures.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "post/error.hpp"
#include "post/figure_writer.hpp"
#include "post/line_csv.hpp"
#include "post/riemann_exact.hpp"
#include "post/series.hpp"
#include "render/colormap.hpp"
#include "render/plot.hpp"

namespace tamale::post {
namespace fs = std::filesystem;
namespace r = tamale::render;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------- resolved parameters ----------

const json* at_path(const json& j, std::initializer_list<const char*> path) {
  const json* cur = &j;
  for (const char* key : path) {
    if (!cur->is_object()) return nullptr;
    const auto it = cur->find(key);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur;
}

const json& parameters_of(const FlowRun& run) {
  static const json empty = json::object();
  const json* p = at_path(run.run_json, {"parameters"});
  return p && p->is_object() ? *p : empty;
}

std::optional<double> number_at(const json& j, std::initializer_list<const char*> path) {
  const json* v = at_path(j, path);
  if (v && v->is_number()) return v->get<double>();
  return std::nullopt;
}

// A number the figure cannot do without: its absence is an input error naming run.json and the key.
double require_number(const FlowRun& run, std::initializer_list<const char*> path) {
  if (auto v = number_at(parameters_of(run), path)) return *v;
  std::string key;
  for (const char* k : path) {
    if (!key.empty()) key += '.';
    key += k;
  }
  throw InputError("figures: " + (run.dir / "run.json").string() + " has no number parameters." + key);
}

// Component k of a 3-vector parameter (0 when absent: the cases default to rest).
double vector_component(const json& j, std::initializer_list<const char*> path, std::size_t k) {
  const json* v = at_path(j, path);
  if (v && v->is_array() && v->size() > k && (*v)[k].is_number()) return (*v)[k].get<double>();
  return 0;
}

std::string string_at(const json& j, std::initializer_list<const char*> path) {
  const json* v = at_path(j, path);
  return v && v->is_string() ? v->get<std::string>() : "";
}

// Legend name of a run: its directory name, with the CFL number when the runs differ in it.
std::string run_label(const FlowRun& run, bool with_cfl) {
  std::string s = run.name;
  if (with_cfl)
    if (auto cfl = number_at(parameters_of(run), {"time", "cfl"})) s += " (CFL " + fmt("%.4g", *cfl) + ")";
  return s;
}

bool cfl_differs(const std::vector<const FlowRun*>& runs) {
  for (const FlowRun* a : runs)
    if (number_at(parameters_of(*a), {"time", "cfl"}) != number_at(parameters_of(*runs.front()), {"time", "cfl"}))
      return true;
  return false;
}

std::string list_join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

const LineSnapshot& latest_snapshot(const std::vector<LineSnapshot>& snaps, const fs::path& file) {
  const LineSnapshot* best = nullptr;
  for (const auto& s : snaps)
    if (s.probe == 0 && (!best || s.t > best->t)) best = &s;
  if (!best || best->size() < 2) throw InputError(file.string() + ": probe 0 has fewer than 2 samples");
  return *best;
}

// ---------- Sod ----------

struct SodProfile {
  const FlowRun* run = nullptr;
  double t = 0;
  std::size_t elements = 0;
  std::vector<double> x;               ///< element centres [m]
  std::vector<GasState> computed, exact;
  double l1_rho = 0, l1_u = 0, l1_p = 0;
};

// The computed profile at the probe time against the exact solution at the same points. On the box mesh along x
// each sample is the value of the element whose centre is nearest (line_probe.hpp), so the exact solution is taken at
// that centre and each element counted once with weight Δx: the L1 norm of tests/solver/fluid/sod_test.cpp.
// Elsewhere the samples' own positions with trapezoid weights.
SodProfile analyse_sod(const FlowRun& run) {
  const fs::path file = run.dir / "line.csv";
  const std::vector<LineSnapshot> snaps = read_line_csv(file);
  const LineSnapshot& snap = latest_snapshot(snaps, file);
  if (!(snap.t > 0)) throw AnalysisError(file.string() + ": the probe time must be positive for the exact solution");
  const json& p = parameters_of(run);
  const GasState left{require_number(run, {"initial", "density"}), vector_component(p, {"initial", "velocity"}, 0),
                      require_number(run, {"initial", "pressure"})};
  const GasState right{require_number(run, {"initial", "density_right"}), left.u,
                       require_number(run, {"initial", "pressure_right"})};
  const double gamma = require_number(run, {"fluid", "gamma"});
  const double x0 = require_number(run, {"initial", "split_x"});
  const ExactRiemannSolver exact(left, right, gamma);

  SodProfile out;
  out.run = &run;
  out.t = snap.t;
  std::vector<double> weight;
  const auto nx = number_at(p, {"fluid", "mesh", "nx"});
  const auto lx = number_at(p, {"fluid", "mesh", "lx"});
  const bool along_x = std::abs(snap.y.back() - snap.y.front()) < 1e-12 && std::abs(snap.z.back() - snap.z.front()) < 1e-12;
  if (string_at(p, {"fluid", "mesh", "kind"}) == "box" && nx && lx && *nx >= 1 && *lx > 0 && along_x) {
    const double dx = *lx / *nx;
    long last = -1;
    for (std::size_t i = 0; i < snap.size(); ++i) {
      const long k = std::clamp(static_cast<long>(std::floor(snap.x[i] / dx)), 0L, static_cast<long>(*nx) - 1);
      if (k == last) continue;
      last = k;
      out.x.push_back((static_cast<double>(k) + 0.5) * dx);
      out.computed.push_back({snap.rho[i], snap.ux[i], snap.p[i]});
      weight.push_back(dx);
    }
  } else {
    for (std::size_t i = 0; i < snap.size(); ++i) {
      out.x.push_back(snap.x[i]);
      out.computed.push_back({snap.rho[i], snap.ux[i], snap.p[i]});
      const double lo = i > 0 ? 0.5 * (snap.x[i] - snap.x[i - 1]) : 0.0;
      const double hi = i + 1 < snap.size() ? 0.5 * (snap.x[i + 1] - snap.x[i]) : 0.0;
      weight.push_back(std::abs(lo) + std::abs(hi));
    }
  }
  out.elements = out.x.size();
  out.exact = exact.profile(out.x, x0, out.t);
  for (std::size_t i = 0; i < out.x.size(); ++i) {
    out.l1_rho += std::abs(out.computed[i].rho - out.exact[i].rho) * weight[i];
    out.l1_u += std::abs(out.computed[i].u - out.exact[i].u) * weight[i];
    out.l1_p += std::abs(out.computed[i].p - out.exact[i].p) * weight[i];
  }
  return out;
}

void draw_sod_set(FigureWriter& w, const std::vector<const FlowRun*>& runs) {
  std::vector<SodProfile> profiles;
  for (const FlowRun* run : runs) {
    try {
      profiles.push_back(analyse_sod(*run));
    } catch (const AnalysisError& e) {
      w.skip("fig_sod_*.png (" + run->name + ")", e.what());
    }
  }
  if (profiles.empty()) return;
  struct Quantity {
    const char* file;
    const char* name;
    const char* axis;
    double GasState::*member;
    double SodProfile::*l1;
  };
  const Quantity quantities[] = {{"fig_sod_density.png", "density", "density ρ [kg/m³]", &GasState::rho, &SodProfile::l1_rho},
                                 {"fig_sod_velocity.png", "velocity", "velocity u [m/s]", &GasState::u, &SodProfile::l1_u},
                                 {"fig_sod_pressure.png", "pressure", "pressure p [Pa]", &GasState::p, &SodProfile::l1_p}};
  const SodProfile& first = profiles.front();
  // The exact solution finely sampled over the computed range, once (the runs share the case).
  std::vector<double> fine_x;
  // The plotted range is the line's element span: half an element beyond the first and last centres.
  const double half = first.x.size() > 1 ? 0.5 * (first.x[1] - first.x[0]) : 0.0;
  const double xa = first.x.front() - half, xb = first.x.back() + half;
  for (int i = 0; i <= 2000; ++i) fine_x.push_back(xa + (xb - xa) * i / 2000.0);
  const ExactRiemannSolver exact(
      {require_number(*first.run, {"initial", "density"}), vector_component(parameters_of(*first.run), {"initial", "velocity"}, 0),
       require_number(*first.run, {"initial", "pressure"})},
      {require_number(*first.run, {"initial", "density_right"}),
       vector_component(parameters_of(*first.run), {"initial", "velocity"}, 0),
       require_number(*first.run, {"initial", "pressure_right"})},
      require_number(*first.run, {"fluid", "gamma"}));
  const std::vector<GasState> fine = exact.profile(fine_x, require_number(*first.run, {"initial", "split_x"}), first.t);

  for (const Quantity& q : quantities) {
    std::vector<std::string> l1;
    for (const auto& s : profiles)
      l1.push_back(fmt("%.3g", s.*(q.l1)) + (profiles.size() > 1 ? " (" + s.run->name + ")" : ""));
    const std::string caption = std::string("Sod shock tube (Toro test 1), ") + q.name + " at t = " + fmt("%.4g", first.t) +
                                " s: computed (" + std::to_string(first.elements) +
                                " elements, markers) against the exact Riemann solution (line); L1 error " + list_join(l1);
    w.figure(q.file, caption, first.run->case_hash, [&] {
      r::PlotSpec p = w.plot();
      p.title = std::string("Sod shock tube: ") + q.name + " at t = " + fmt("%.4g", first.t) + " s";
      p.x.label = "x [m]";
      p.y.label = q.axis;
      p.x.min = xa;
      p.x.max = xb;
      for (std::size_t k = 0; k < profiles.size(); ++k) {
        const SodProfile& s = profiles[k];
        r::Series c;
        c.label = "computed, " + s.run->name + " (" + std::to_string(s.elements) + " elements), L1 = " +
                  fmt("%.3g", s.*(q.l1));
        c.style = r::LineStyle::none;
        c.marker = k % 2 == 0 ? r::Marker::circle : r::Marker::square;
        c.marker_size = std::clamp(1400.0 / static_cast<double>(s.elements), 5.0, 10.0);
        c.color = r::series_color(k + 1);
        c.x = s.x;
        for (const auto& g : s.computed) c.y.push_back(g.*(q.member));
        p.series.push_back(std::move(c));
      }
      r::Series e;
      e.label = "exact Riemann solution";
      e.color = {0, 0, 0, 255};
      e.line_width = 2.0;
      e.x = fine_x;
      for (const auto& g : fine) e.y.push_back(g.*(q.member));
      p.series.push_back(std::move(e));
      return r::render_plot(p).image;
    });
  }
}

// ---------- acoustic decay ----------

struct AcousticRun {
  const FlowRun* run = nullptr;
  double p0 = 0, c = 0, u = 0, f = 0, k = 0, lambda = 0;
  double x_start = 0, x_end = 0;                  ///< the duct along the line [m]
  double fit_lo = 0, fit_hi = 0;                  ///< the envelope fit's window [m]
  std::vector<LineSnapshot> snaps;                ///< probe 0 at every time
  std::vector<std::vector<double>> env_x, env_a;  ///< per snapshot: one-wavelength sliding amplitude along x [m], [Pa]
  std::vector<double> a1, a2, decay;              ///< per snapshot: envelope at the two stations [Pa], 1 − a2/a1
  double decay_mean = 0, decay_spread = 0;        ///< mean over the snapshots and half their range
};

// The reference stations of cases/verification/acoustic/README.md: 5 cm apart, the first 1.05 cm downstream of the inflow.
constexpr double kStation1 = 0.0105, kStation2 = 0.0605;

// Least squares of p − p0 on the given basis functions of ξ = x − x_ref over the samples with lo ≤ x ≤ hi.
template <int N, class Basis>
std::optional<Eigen::Matrix<double, N, 1>> fit_line(const LineSnapshot& s, double p0, double lo, double hi, double x_ref,
                                                    Basis basis) {
  std::vector<std::size_t> in;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.x[i] >= lo - 1e-12 && s.x[i] <= hi + 1e-12) in.push_back(i);
  if (in.size() < 2 * N) return std::nullopt;
  Eigen::Matrix<double, Eigen::Dynamic, N> a(static_cast<Eigen::Index>(in.size()), N);
  Eigen::VectorXd b(static_cast<Eigen::Index>(in.size()));
  for (std::size_t j = 0; j < in.size(); ++j) {
    a.row(static_cast<Eigen::Index>(j)) = basis(s.x[in[j]] - x_ref).transpose();
    b(static_cast<Eigen::Index>(j)) = s.p[in[j]] - p0;
  }
  return Eigen::Matrix<double, N, 1>(a.colPivHouseholderQr().solve(b));
}

// The amplitude of a plane wave p' = a + b sin kξ + c cos kξ fitted over one wavelength about xc (NaN: too few samples).
double sliding_amplitude(const LineSnapshot& s, double p0, double k, double lambda, double xc) {
  const auto c = fit_line<3>(s, p0, xc - lambda / 2, xc + lambda / 2, xc, [k](double xi) {
    return Eigen::Vector3d(1, std::sin(k * xi), std::cos(k * xi));
  });
  return c ? std::hypot((*c)(1), (*c)(2)) : kNaN;
}

// The decaying wave between the stations: a sinusoid of the acoustic wavelength whose in-phase and quadrature
// amplitudes vary along the duct, p' = a + e^{−αξ} [(b0 + b1 ξ) sin kξ + (c0 + c1 ξ) cos kξ], ξ = x − x₁, fitted by
// linear least squares over two wavelengths downstream of x₁ for a fixed α, which is then updated from the
// fitted envelope and the fit repeated (exact for an exponential envelope after a few passes; the first pass, α = 0,
// is a linear envelope). Short windows about each station alone are ill-conditioned: a fraction of a wavelength
// fits a line as well as a sinusoid. Envelope at the stations: |(b0, c0)| and e^{−αL} |(b0, c0) + L (b1, c1)|.
std::optional<std::array<double, 2>> station_amplitudes(const LineSnapshot& s, double p0, double k, double lo, double hi) {
  const double l = kStation2 - kStation1;
  double alpha = 0;
  std::array<double, 2> a{};
  for (int pass = 0; pass < 6; ++pass) {
    const auto c = fit_line<5>(s, p0, lo, hi, kStation1, [k, alpha](double xi) {
      const double d = std::exp(-alpha * xi);
      Eigen::Matrix<double, 5, 1> v;
      v << 1, d * std::sin(k * xi), d * std::cos(k * xi), d * xi * std::sin(k * xi), d * xi * std::cos(k * xi);
      return v;
    });
    if (!c) return std::nullopt;
    a = {std::hypot((*c)(1), (*c)(2)), std::exp(-alpha * l) * std::hypot((*c)(1) + l * (*c)(3), (*c)(2) + l * (*c)(4))};
    if (!(a[0] > 0) || !(a[1] > 0)) return std::nullopt;
    alpha = std::log(a[0] / a[1]) / l;
  }
  return a;
}

AcousticRun analyse_acoustic(const FlowRun& run) {
  const fs::path file = run.dir / "line.csv";
  AcousticRun out;
  out.run = &run;
  for (auto& s : read_line_csv(file))
    if (s.probe == 0 && s.size() >= 2) out.snaps.push_back(std::move(s));
  if (out.snaps.empty()) throw InputError(file.string() + ": probe 0 has fewer than 2 samples");
  const json& p = parameters_of(run);
  out.p0 = require_number(run, {"initial", "pressure"});
  const double rho0 = require_number(run, {"initial", "density"});
  const double gamma = require_number(run, {"fluid", "gamma"});
  out.c = std::sqrt(gamma * out.p0 / rho0);
  out.u = vector_component(p, {"boundary", "inflow", "velocity"}, 0);
  out.f = require_number(run, {"boundary", "inflow", "perturbation_hz"});
  if (!(out.f > 0)) throw AnalysisError(file.string() + ": boundary.inflow.perturbation_hz must be positive");
  out.lambda = (out.c + out.u) / out.f;
  out.k = 2 * std::numbers::pi / out.lambda;
  const LineSnapshot& s0 = out.snaps.front();
  // The duct begins half a sample spacing before the first sample (samples at element centres). The two elements
  // next to each end carry the boundary conditions' own start-up and are left out of every fit.
  const double dx = s0.x[1] - s0.x[0];
  out.x_start = s0.x.front() - 0.5 * dx;
  out.x_end = s0.x.back() + 0.5 * dx;
  out.fit_lo = out.x_start + 2 * dx;
  out.fit_hi = std::min(kStation1 + 2 * out.lambda, out.x_end - 2 * dx);
  if (out.fit_lo > kStation1 || out.fit_hi < kStation2 + out.lambda / 4)
    throw AnalysisError(file.string() + ": the line must cover " + fmt("%.2f", out.fit_lo * 100) + " to " +
                        fmt("%.2f", (kStation2 + out.lambda / 4) * 100) + " cm for the decay between 1.05 and 6.05 cm");
  double lo = 1, hi = -1, sum = 0;
  for (const auto& s : out.snaps) {
    const auto a = station_amplitudes(s, out.p0, out.k, out.fit_lo, out.fit_hi);
    if (!a || !((*a)[0] > 0))
      throw AnalysisError(file.string() + ": too few samples for the envelope fit at t = " + fmt("%.4g", s.t) + " s");
    out.a1.push_back((*a)[0]);
    out.a2.push_back((*a)[1]);
    out.decay.push_back(1 - (*a)[1] / (*a)[0]);
    sum += out.decay.back();
    lo = std::min(lo, out.decay.back());
    hi = std::max(hi, out.decay.back());
    std::vector<double> ex, ea;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.x[i] - out.lambda / 2 < out.fit_lo - 1e-12 || s.x[i] + out.lambda / 2 > out.x_end - 2 * dx + 1e-12) continue;
      const double amp = sliding_amplitude(s, out.p0, out.k, out.lambda, s.x[i]);
      if (!std::isfinite(amp)) continue;
      ex.push_back(s.x[i]);
      ea.push_back(amp);
    }
    out.env_x.push_back(std::move(ex));
    out.env_a.push_back(std::move(ea));
  }
  out.decay_mean = sum / static_cast<double>(out.snaps.size());
  out.decay_spread = 0.5 * (hi - lo);
  return out;
}

void draw_acoustic_set(FigureWriter& w, const std::vector<const FlowRun*>& runs) {
  std::vector<AcousticRun> an;
  for (const FlowRun* run : runs) {
    try {
      an.push_back(analyse_acoustic(*run));
    } catch (const AnalysisError& e) {
      w.skip("fig_acoustic_*.png (" + run->name + ")", e.what());
    }
  }
  if (an.empty()) return;
  const bool with_cfl = cfl_differs(runs);
  const AcousticRun& a0 = an.front();
  const r::LineStyle styles[] = {r::LineStyle::solid, r::LineStyle::dashed, r::LineStyle::dotted};
  std::vector<std::string> times;
  for (const auto& s : a0.snaps) times.push_back(fmt("%.4g", s.t * 1e3));
  const std::string head = fmt("%.0f Hz", a0.f) + " wave at axial Mach " + fmt("%.2f", a0.u / a0.c);

  const std::string cap1 = "Acoustic check (paper p. 5): " + head + ", pressure perturbation p − p₀ (p₀ = " +
                           fmt("%.0f", a0.p0) + " Pa) along the duct at t = " + list_join(times) + " ms";
  w.figure("fig_acoustic_pressure.png", cap1, a0.run->case_hash, [&] {
    r::PlotSpec p = w.plot();
    p.title = head + ": pressure perturbation along the duct";
    p.x.label = "axial position x [cm]";
    p.y.label = "p − p₀ [Pa]";
    double top = 0;
    for (std::size_t i = 0; i < an.size(); ++i)
      for (std::size_t j = 0; j < an[i].snaps.size(); ++j) {
        const LineSnapshot& s = an[i].snaps[j];
        r::Series c;
        c.label = run_label(*an[i].run, with_cfl) + ", t = " + fmt("%.4g", s.t * 1e3) + " ms";
        c.color = r::series_color(i);
        c.style = styles[j % 3];
        c.line_width = 2.2;
        for (std::size_t k = 0; k < s.size(); ++k) {
          c.x.push_back(s.x[k] * 100);
          c.y.push_back(s.p[k] - an[i].p0);
          top = std::max(top, std::abs(c.y.back()));
        }
        p.series.push_back(std::move(c));
      }
    p.vlines.push_back({kStation1 * 100, "1.05 cm", {110, 110, 110, 255}, r::LineStyle::dotted, 1.5});
    p.vlines.push_back({kStation2 * 100, "6.05 cm", {110, 110, 110, 255}, r::LineStyle::dotted, 1.5});
    p.x.min = a0.x_start * 100;
    p.x.max = a0.x_end * 100;
    p.y.min = -top * 1.1;
    p.y.max = top * (1.1 + 0.45 * static_cast<double>(p.series.size()) / 3);  // room for the legend
    p.legend = r::LegendPlace::top_right;
    return r::render_plot(p).image;
  });

  std::vector<std::string> decays;
  for (const auto& a : an) {
    std::vector<std::string> each;
    for (double d : a.decay) each.push_back(fmt("%.2f", d * 100));
    decays.push_back(run_label(*a.run, true) + " " + fmt("%.2f", a.decay_mean * 100) + " ± " +
                     fmt("%.2f %%", a.decay_spread * 100) + " (snapshots " + list_join(each, " / ") + " %)");
  }
  const std::string cap2 =
      "Acoustic decay (paper p. 5): " + head + "; from the line.csv snapshots (the run writes no time history at "
      "the stations, so not the fit in time of cases/verification/acoustic/README.md): a sinusoid of wavelength "
      "(c + U)/f = " + fmt("%.2f", a0.lambda * 100) + " cm with an exponentially (and linearly) varying amplitude fitted by least squares over " +
      fmt("%.2f", a0.fit_lo * 100) + "-" + fmt("%.2f", a0.fit_hi * 100) +
      " cm, decay 1 − A(6.05 cm)/A(1.05 cm) over 5 cm, mean ± half range of the snapshots: " + list_join(decays, "; ") +
      " (paper: 1.7 % at the CFL step, 2.0 % at one 31 times smaller); lines: amplitude of a one-wavelength sliding fit";
  w.figure("fig_acoustic_decay.png", cap2, a0.run->case_hash, [&] {
    r::PlotSpec p = w.plot();
    p.title = head + ": amplitude along the duct";
    p.x.label = "axial position x [cm]";
    p.y.label = "amplitude of p' [Pa]";
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (std::size_t i = 0; i < an.size(); ++i) {
      const AcousticRun& a = an[i];
      for (std::size_t j = 0; j < a.snaps.size(); ++j) {
        r::Series c;
        c.label = run_label(*a.run, with_cfl) + ", t = " + fmt("%.4g", a.snaps[j].t * 1e3) + " ms, sliding fit";
        c.color = r::series_color(i);
        c.style = styles[j % 3];
        c.line_width = 1.8;
        c.x = a.env_x[j];
        for (double& x : c.x) x *= 100;
        c.y = a.env_a[j];
        p.series.push_back(std::move(c));
        // The envelope fit, drawn over its window, and its values at the stations.
        r::Series e;
        e.color = r::series_color(i);
        e.style = styles[j % 3];
        e.line_width = 3.4;
        for (int q = 0; q <= 20; ++q) {
          const double x = a.fit_lo + (a.fit_hi - a.fit_lo) * q / 20.0;
          e.x.push_back(x * 100);
          e.y.push_back(a.a1[j] * std::pow(a.a2[j] / a.a1[j], (x - kStation1) / (kStation2 - kStation1)));
        }
        p.series.push_back(std::move(e));
      }
      r::Series st;
      st.label = run_label(*a.run, with_cfl) + ": envelope fits, decay over 5 cm " + fmt("%.2f %%", a.decay_mean * 100);
      st.style = r::LineStyle::none;
      st.marker = i % 2 == 0 ? r::Marker::circle : r::Marker::square;
      st.marker_size = 14;
      st.color = r::series_color(i);
      for (std::size_t j = 0; j < a.snaps.size(); ++j) {
        st.x.insert(st.x.end(), {kStation1 * 100, kStation2 * 100});
        st.y.insert(st.y.end(), {a.a1[j], a.a2[j]});
      }
      p.series.push_back(std::move(st));
    }
    for (const auto& s : p.series)
      for (double v : s.y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    p.vlines.push_back({kStation1 * 100, "1.05 cm", {110, 110, 110, 255}, r::LineStyle::dotted, 1.5});
    p.vlines.push_back({kStation2 * 100, "6.05 cm", {110, 110, 110, 255}, r::LineStyle::dotted, 1.5});
    const double span = std::max(hi - lo, 1e-3 * hi);
    p.y.min = lo - 0.3 * span;
    p.y.max = hi + span * (0.3 + 0.12 * static_cast<double>(p.series.size()));
    p.x.min = a0.x_start * 100;
    p.x.max = a0.x_end * 100;
    return r::render_plot(p).image;
  });
}

// ---------- passage: field dump and span layers ----------

struct PassageField {
  fs::path file;
  double t = kNaN;                                  ///< time of the dump when known [s]
  std::vector<std::array<double, 3>> x;             ///< node positions [m]
  std::vector<std::array<double, 3>> velocity;      ///< nodal relative velocity [m/s]
  std::vector<double> span;                         ///< node span coordinate (0 hub … 1 tip)
  std::vector<std::array<int, 8>> hexes;
  std::vector<int> block;
  std::vector<double> density, pressure, mach;      ///< per cell; mach: relative Mach number
  bool mach_from_file = false;
};

vtkUnstructuredGrid* read_grid(vtkXMLUnstructuredGridReader* reader, const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError("figures: " + file.string() + " not found");
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  if (!g || g->GetNumberOfPoints() == 0 || g->GetNumberOfCells() == 0)
    throw InputError("figures: " + file.string() + " holds no mesh (not a VTK unstructured grid?)");
  return g;
}

std::vector<double> scalar_array(vtkDataArray* a, vtkIdType n) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = a->GetTuple1(i);
  return out;
}

// The field dump of a passage run: fields/final.vtu, else the last fields/*.vtu; span_coordinate from it or mesh.vtu.
PassageField read_passage_field(const FlowRun& run) {
  PassageField f;
  const fs::path fields = run.dir / "fields";
  f.file = fields / "final.vtu";
  if (!fs::is_regular_file(f.file)) {
    std::vector<fs::path> dumps;
    if (fs::is_directory(fields))
      for (const auto& e : fs::directory_iterator(fields))
        if (e.path().extension() == ".vtu" && e.path().stem() != "last_good") dumps.push_back(e.path());
    std::sort(dumps.begin(), dumps.end());
    if (dumps.empty()) throw AnalysisError("no field dump in " + fields.string() + " (expected final.vtu)");
    f.file = dumps.back();
  }
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkUnstructuredGrid* g = read_grid(reader, f.file);
  const vtkIdType np = g->GetNumberOfPoints(), nc = g->GetNumberOfCells();
  f.x.resize(static_cast<std::size_t>(np));
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    g->GetPoint(i, p);
    f.x[static_cast<std::size_t>(i)] = {p[0], p[1], p[2]};
  }
  vtkDataArray* vel = g->GetPointData()->GetArray("velocity");
  vtkDataArray* rho = g->GetCellData()->GetArray("density");
  vtkDataArray* pre = g->GetCellData()->GetArray("pressure");
  if (!vel || vel->GetNumberOfComponents() != 3 || !rho || !pre)
    throw InputError("figures: " + f.file.string() + " lacks point velocity or cell density/pressure");
  f.velocity.resize(f.x.size());
  for (vtkIdType i = 0; i < np; ++i) {
    const double* v = vel->GetTuple3(i);
    f.velocity[static_cast<std::size_t>(i)] = {v[0], v[1], v[2]};
  }
  vtkDataArray* block = g->GetCellData()->GetArray("block");
  vtkNew<vtkIdList> ids;
  std::vector<vtkIdType> kept;
  for (vtkIdType c = 0; c < nc; ++c) {
    if (g->GetCellType(c) != VTK_HEXAHEDRON) continue;
    g->GetCellPoints(c, ids);
    std::array<int, 8> h{};
    for (vtkIdType k = 0; k < 8; ++k) h[static_cast<std::size_t>(k)] = static_cast<int>(ids->GetId(k));
    f.hexes.push_back(h);
    f.block.push_back(block ? static_cast<int>(block->GetTuple1(c)) : 1);
    kept.push_back(c);
  }
  if (f.hexes.empty()) throw InputError("figures: " + f.file.string() + " has no hexahedra");
  if (f.file.filename() == "final.vtu") f.t = number_at(parameters_of(run), {"time", "end_s"}).value_or(kNaN);
  for (vtkIdType c : kept) {
    f.density.push_back(rho->GetTuple1(c));
    f.pressure.push_back(pre->GetTuple1(c));
  }
  if (vtkDataArray* m = g->GetCellData()->GetArray("mach_relative")) {
    for (vtkIdType c : kept) f.mach.push_back(m->GetTuple1(c));
    f.mach_from_file = true;
  }
  vtkDataArray* span = g->GetPointData()->GetArray("span_coordinate");
  if (span) {
    f.span = scalar_array(span, np);
  } else {
    vtkNew<vtkXMLUnstructuredGridReader> mesh_reader;
    const fs::path mesh = run.dir / "mesh.vtu";
    vtkUnstructuredGrid* m = read_grid(mesh_reader, mesh);
    vtkDataArray* s = m->GetPointData()->GetArray("span_coordinate");
    if (!s || m->GetNumberOfPoints() != np)
      throw InputError("figures: neither " + f.file.string() + " nor " + mesh.string() +
                       " has a point field span_coordinate for the field's nodes");
    f.span = scalar_array(s, np);
  }
  return f;
}

// The block id of the air: run.json mesh.blocks lists the block names in id order.
int air_block(const FlowRun& run) {
  const json* blocks = at_path(run.run_json, {"mesh", "blocks"});
  if (blocks && blocks->is_array())
    for (std::size_t i = 0; i < blocks->size(); ++i)
      if ((*blocks)[i].is_string() && (*blocks)[i].get<std::string>() == "air") return static_cast<int>(i);
  return 1;
}

// One span layer's mid-surface in the unrolled (axial z, r·θ) plane [mm]: the air as a scalar field on triangles
// (cell values averaged to the layer's vertices) and the blade as polygons.
struct SpanLayer {
  r::FieldMesh air;
  std::vector<std::vector<std::array<double, 2>>> blade;
  double span_lo = 0, span_hi = 0, radius = 0;  ///< span interval and mean radius [m] of the layer
  double value_min = 0, value_max = 0;          ///< of the cell values in the layer
  std::size_t cells = 0;
};

// Triangles covering a simple polygon (ear clipping; the polygon in either orientation). A blade section is not
// convex, and render/ fills convex polygons only.
std::vector<std::vector<std::array<double, 2>>> triangulate(std::vector<std::array<double, 2>> poly) {
  std::vector<std::vector<std::array<double, 2>>> out;
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area += a[0] * b[1] - b[0] * a[1];
  }
  if (area < 0) std::reverse(poly.begin(), poly.end());
  const auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  while (poly.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < poly.size() && !clipped; ++i) {
      const std::size_t ip = (i + poly.size() - 1) % poly.size(), in = (i + 1) % poly.size();
      const auto &a = poly[ip], &b = poly[i], &c = poly[in];
      if (cross(a, b, c) <= 0) continue;  // reflex (or degenerate) corner
      bool empty = true;
      for (std::size_t j = 0; j < poly.size() && empty; ++j) {
        if (j == ip || j == i || j == in) continue;
        const auto& q = poly[j];
        empty = !(cross(a, b, q) >= 0 && cross(b, c, q) >= 0 && cross(c, a, q) >= 0);
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return out;  // not simple: leave the rest unfilled rather than fill wrongly
  }
  if (poly.size() == 3) out.push_back(poly);
  return out;
}

// The holes of a quadrilateral mesh (boundary loops other than the outermost, the largest by area), as triangles:
// in a passage run's air the blade section is such a hole.
std::vector<std::vector<std::array<double, 2>>> hole_triangles(const std::vector<std::array<double, 2>>& pts,
                                                               const std::vector<std::array<int, 4>>& quads) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& q : quads)
    for (int k = 0; k < 4; ++k) ++uses[std::minmax(q[static_cast<std::size_t>(k)], q[static_cast<std::size_t>((k + 1) % 4)])];
  std::map<int, std::vector<int>> next;
  for (const auto& [e, n] : uses)
    if (n == 1) {
      next[e.first].push_back(e.second);
      next[e.second].push_back(e.first);
    }
  for (const auto& [v, nb] : next)
    if (nb.size() != 2) return {};  // boundary not a set of simple loops: no fill
  std::vector<std::vector<int>> loops;
  std::map<int, bool> seen;
  for (const auto& [start, nb] : next) {
    if (seen[start]) continue;
    std::vector<int> loop{start};
    seen[start] = true;
    int prev = start, cur = nb[0];
    while (cur != start && !seen[cur]) {
      loop.push_back(cur);
      seen[cur] = true;
      const auto& n = next[cur];
      const int nxt = n[0] == prev ? n[1] : n[0];
      prev = cur;
      cur = nxt;
    }
    loops.push_back(std::move(loop));
  }
  std::vector<double> area(loops.size(), 0);
  std::size_t outer = 0;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    for (std::size_t i = 0; i < loops[l].size(); ++i) {
      const auto& a = pts[static_cast<std::size_t>(loops[l][i])];
      const auto& b = pts[static_cast<std::size_t>(loops[l][(i + 1) % loops[l].size()])];
      area[l] += 0.5 * (a[0] * b[1] - b[0] * a[1]);
    }
    if (std::abs(area[l]) > std::abs(area[outer])) outer = l;
  }
  std::vector<std::vector<std::array<double, 2>>> out;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (l == outer || loops[l].size() < 3) continue;
    std::vector<std::array<double, 2>> poly;
    for (int v : loops[l]) poly.push_back(pts[static_cast<std::size_t>(v)]);
    for (auto& t : triangulate(std::move(poly))) out.push_back(std::move(t));
  }
  return out;
}

// The hexahedron's four edges across the span direction (the family with the largest span difference), in cyclic
// order so their midpoints form the mid-surface quadrilateral.
std::array<std::array<int, 2>, 4> span_edges(const PassageField& f, const std::array<int, 8>& h) {
  static constexpr int families[3][4][2] = {{{0, 1}, {3, 2}, {7, 6}, {4, 5}},   // ξ
                                            {{0, 3}, {1, 2}, {5, 6}, {4, 7}},   // η
                                            {{0, 4}, {1, 5}, {2, 6}, {3, 7}}};  // ζ
  int best = 2;
  double best_d = -1;
  for (int fam = 0; fam < 3; ++fam) {
    double d = 0;
    for (const auto& e : families[fam])
      d += std::abs(f.span[static_cast<std::size_t>(h[e[1]])] - f.span[static_cast<std::size_t>(h[e[0]])]);
    if (d > best_d) {
      best_d = d;
      best = fam;
    }
  }
  std::array<std::array<int, 2>, 4> out{};
  for (int k = 0; k < 4; ++k) out[k] = {h[families[best][k][0]], h[families[best][k][1]]};
  return out;
}

SpanLayer span_layer(const PassageField& f, const std::vector<double>& cell_value, int air, double target, double theta_ref) {
  SpanLayer L;
  const double s = std::clamp(target, 1e-9, 1 - 1e-9);
  std::map<std::pair<int, int>, int> vertex;  // span edge (sorted node pair) -> vertex of the mid-surface
  std::vector<double> sum, count;
  std::vector<std::array<int, 4>> quads;
  double r_sum = 0;
  L.span_lo = 1;
  L.span_hi = 0;
  L.value_min = std::numeric_limits<double>::infinity();
  L.value_max = -L.value_min;
  const auto plane = [&](int a, int b) -> std::array<double, 2> {
    const auto& pa = f.x[static_cast<std::size_t>(a)];
    const auto& pb = f.x[static_cast<std::size_t>(b)];
    const double x = 0.5 * (pa[0] + pb[0]), y = 0.5 * (pa[1] + pb[1]), z = 0.5 * (pa[2] + pb[2]);
    const double rr = std::hypot(x, y);
    const double th = std::remainder(std::atan2(y, x) - theta_ref, 2 * std::numbers::pi);
    return {z * 1e3, rr * th * 1e3};
  };
  for (std::size_t e = 0; e < f.hexes.size(); ++e) {
    const auto& h = f.hexes[e];
    double lo = 1e300, hi = -1e300;
    for (int n : h) {
      lo = std::min(lo, f.span[static_cast<std::size_t>(n)]);
      hi = std::max(hi, f.span[static_cast<std::size_t>(n)]);
    }
    if (!(s >= lo && s < hi)) continue;
    const auto edges = span_edges(f, h);
    if (f.block[e] != air) {
      std::vector<std::array<double, 2>> quad;
      for (const auto& ed : edges) quad.push_back(plane(ed[0], ed[1]));
      L.blade.push_back(std::move(quad));
      continue;
    }
    L.span_lo = std::min(L.span_lo, lo);
    L.span_hi = std::max(L.span_hi, hi);
    const double v = cell_value[e];
    L.value_min = std::min(L.value_min, v);
    L.value_max = std::max(L.value_max, v);
    std::array<int, 4> q{};
    for (int k = 0; k < 4; ++k) {
      const auto key = std::minmax(edges[k][0], edges[k][1]);
      auto [it, fresh] = vertex.try_emplace({key.first, key.second}, static_cast<int>(L.air.points.size()));
      if (fresh) {
        L.air.points.push_back(plane(edges[k][0], edges[k][1]));
        sum.push_back(0);
        count.push_back(0);
        const auto& pa = f.x[static_cast<std::size_t>(key.first)];
        const auto& pb = f.x[static_cast<std::size_t>(key.second)];
        r_sum += 0.5 * (std::hypot(pa[0], pa[1]) + std::hypot(pb[0], pb[1]));
      }
      q[static_cast<std::size_t>(k)] = it->second;
      sum[static_cast<std::size_t>(it->second)] += v;
      count[static_cast<std::size_t>(it->second)] += 1;
    }
    quads.push_back(q);
    L.air.triangles.push_back({q[0], q[1], q[2]});
    L.air.triangles.push_back({q[0], q[2], q[3]});
    ++L.cells;
  }
  if (L.cells == 0) throw AnalysisError("no air element of " + f.file.string() + " spans the span fraction " + fmt("%.3g", target));
  for (std::size_t i = 0; i < sum.size(); ++i) L.air.values.push_back(sum[i] / count[i]);
  L.radius = r_sum / static_cast<double>(L.air.points.size());
  // A blade that is not meshed (the rigid blade of the steady run is a slip wall) is the hole in the air.
  for (auto& t : hole_triangles(L.air.points, quads)) L.blade.push_back(std::move(t));
  return L;
}

// A copy of the layer turned by one pitch: r·θ shifted by r·2π/N (each point at its own radius).
void append_next_passage(const SpanLayer& one, double pitch, SpanLayer& two) {
  const auto base = static_cast<int>(two.air.points.size());
  for (std::size_t i = 0; i < one.air.points.size(); ++i) {
    const auto& p = one.air.points[i];
    two.air.points.push_back({p[0], p[1] + one.radius * 1e3 * pitch});
    two.air.values.push_back(one.air.values[i]);
  }
  for (const auto& t : one.air.triangles) two.air.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  for (const auto& b : one.blade) {
    auto q = b;
    for (auto& p : q) p[1] += one.radius * 1e3 * pitch;
    two.blade.push_back(std::move(q));
  }
}

// Cell relative Mach number |ū|/c: ū the mean of the cell's eight nodal relative velocities, c = sqrt(γ p/ρ).
std::vector<double> relative_mach(const PassageField& f, double gamma, int air) {
  if (f.mach_from_file) return f.mach;
  std::vector<double> m(f.hexes.size(), kNaN);
  for (std::size_t e = 0; e < f.hexes.size(); ++e) {
    if (f.block[e] != air) continue;
    std::array<double, 3> u{0, 0, 0};
    for (int n : f.hexes[e])
      for (int d = 0; d < 3; ++d) u[static_cast<std::size_t>(d)] += 0.125 * f.velocity[static_cast<std::size_t>(n)][static_cast<std::size_t>(d)];
    const double c2 = gamma * f.pressure[e] / f.density[e];
    m[e] = c2 > 0 && f.density[e] > 0 ? std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / c2) : kNaN;
  }
  return m;
}

// ---------- passage: blade surface pressure ----------

struct SurfacePoint {
  double chord = 0, p = 0, r = kNaN, span = kNaN;
};

struct SurfacePressure {
  double t = kNaN;
  std::map<std::pair<std::string, std::string>, std::vector<SurfacePoint>> groups;  ///< (section, side) -> points
};

SurfacePressure read_surface_pressure(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  SurfacePressure out;
  std::map<std::string, std::size_t> col;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
    if (line.front() == '#') {
      const auto colon = line.find(':');
      std::string key = colon == std::string::npos ? "" : line.substr(1, colon - 1);
      key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
      if (key == "t") {
        try {
          out.t = std::stod(line.substr(colon + 1));
        } catch (const std::exception&) {
          throw InputError(where + "the time line '# t:' holds no number");
        }
      }
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) fields.push_back(item);
    if (col.empty()) {
      for (std::size_t k = 0; k < fields.size(); ++k) col[fields[k]] = k;
      for (const char* need : {"section", "side", "chord", "p"})
        if (!col.count(need)) throw InputError(where + "no column '" + need + "' (expected section,span,r,side,chord,x,y,z,p)");
      continue;
    }
    if (fields.size() != col.size())
      throw InputError(where + "expected " + std::to_string(col.size()) + " fields, found " + std::to_string(fields.size()));
    const auto num = [&](const char* name) {
      const auto it = col.find(name);
      if (it == col.end()) return kNaN;
      try {
        std::size_t used = 0;
        const double v = std::stod(fields[it->second], &used);
        if (used != fields[it->second].size() || !std::isfinite(v)) throw std::invalid_argument("x");
        return v;
      } catch (const std::exception&) {
        throw InputError(where + "column '" + name + "' is not a finite number ('" + fields[it->second] + "')");
      }
    };
    const std::string section = fields[col["section"]], side = fields[col["side"]];
    if (side != "pressure" && side != "suction" && side != "edge")
      throw InputError(where + "side must be pressure, suction or edge, found '" + side + "'");
    out.groups[{section, side}].push_back({num("chord"), num("p"), num("r"), num("span")});
  }
  if (col.empty() || out.groups.empty()) throw InputError(file.string() + ": no header or no data rows");
  for (auto& [key, pts] : out.groups)
    std::stable_sort(pts.begin(), pts.end(), [](const SurfacePoint& a, const SurfacePoint& b) { return a.chord < b.chord; });
  return out;
}

void draw_surface_pressure(FigureWriter& w, const FlowRun& run) {
  const fs::path file = run.dir / "surface_pressure.csv";
  if (!fs::is_regular_file(file)) {
    w.skip("fig_passage_surface_pressure.png", file.string() + " not written by this run");
    return;
  }
  const SurfacePressure sp = read_surface_pressure(file);
  std::vector<std::string> sections;
  for (const char* s : {"hub", "mid", "tip"}) sections.push_back(s);
  for (const auto& [key, pts] : sp.groups)
    if (std::find(sections.begin(), sections.end(), key.first) == sections.end()) sections.push_back(key.first);
  const std::string when = std::isfinite(sp.t) ? ", t = " + fmt("%.4g", sp.t * 1e3) + " ms" : "";
  const std::string caption = "Blade surface static pressure against chord fraction (0 leading edge, 1 trailing edge) at hub, "
                              "mid and tip span sections" + when +
                              ": pressure side solid, suction side dashed, edge points as markers (" + run.name + ")";
  w.figure("fig_passage_surface_pressure.png", caption, run.case_hash, [&] {
    r::PlotSpec p = w.plot();
    p.title = "Blade surface pressure" + when;
    p.x.label = "chord fraction (0 leading edge, 1 trailing edge)";
    p.y.label = "static pressure [kPa]";
    p.x.min = -0.02;  // the edge markers at 0 and 1 whole
    p.x.max = 1.02;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < sections.size(); ++k)
      for (const char* side : {"pressure", "suction", "edge"}) {
        const auto it = sp.groups.find({sections[k], side});
        if (it == sp.groups.end()) continue;
        r::Series s;
        const SurfacePoint& p0 = it->second.front();
        const std::string where = std::isfinite(p0.r) ? " (r = " + fmt("%.1f", p0.r * 1e3) + " mm)" : "";
        s.label = sections[k] + where + ", " + side + (std::string(side) == "edge" ? " points" : " side");
        s.color = r::series_color(k);
        s.line_width = 2.4;
        if (std::string(side) == "suction") s.style = r::LineStyle::dashed;
        if (std::string(side) == "edge") {
          s.style = r::LineStyle::none;
          s.marker = r::Marker::circle;
          s.marker_size = 9;
        }
        for (const auto& q : it->second) {
          s.x.push_back(q.chord);
          s.y.push_back(q.p * 1e-3);
          lo = std::min(lo, s.y.back());
          hi = std::max(hi, s.y.back());
        }
        p.series.push_back(std::move(s));
      }
    const double span = std::max(hi - lo, 1e-6 * std::abs(hi) + 1e-9);
    p.y.min = lo - 0.05 * span;
    p.y.max = hi + span * (0.1 + 0.07 * static_cast<double>(p.series.size()));
    return r::render_plot(p).image;
  });
}

// ---------- passage: convergence ----------

void draw_passage_history(FigureWriter& w, const std::vector<const FlowRun*>& runs) {
  struct Hist {
    const FlowRun* run;
    Series s;
  };
  std::vector<Hist> hs;
  for (const FlowRun* run : runs) {
    Series s = read_series(run->dir, 2);
    for (const char* c : {"mdot_in", "mdot_out", "pt_ratio"}) (void)s.column(c);  // a missing column is named now
    hs.push_back({run, std::move(s)});
  }
  if (hs.empty()) return;
  const auto last = [](const std::vector<double>& v) { return v.back(); };
  std::vector<std::string> summary, ratio;
  for (const auto& h : hs) {
    const double in = last(h.s.column("mdot_in")), out = last(h.s.column("mdot_out"));
    summary.push_back(h.run->name + ": mdot_in " + fmt("%.4g", in) + ", mdot_out " + fmt("%.4g", out) + " kg/s (" +
                      fmt("%+.2f %%", (out - in) / in * 100) + ") at t = " + fmt("%.4g", h.s.t.back() * 1e3) + " ms");
    ratio.push_back(h.run->name + ": " + fmt("%.4g", last(h.s.column("pt_ratio"))) + " at t = " +
                    fmt("%.4g", h.s.t.back() * 1e3) + " ms");
  }
  const auto time_ms = [](const Series& s) {
    std::vector<double> t = s.t;
    for (double& v : t) v *= 1e3;
    return t;
  };
  // A dotted grey line at the design or paper value across the first run's time span, and the y range fitted
  // around every series and that value (room above for the legend).
  const auto finish_convergence_plot = [&](r::PlotSpec& p, const std::string& label, double value, double top) {
    double lo = value, hi = value;
    for (const r::Series& s : p.series)
      for (double v : s.y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    r::Series d;
    d.label = label;
    d.x = {time_ms(hs.front().s).front(), time_ms(hs.front().s).back()};
    d.y = {value, value};
    d.color = {90, 90, 90, 255};
    d.style = r::LineStyle::dotted;
    d.line_width = 2;
    p.series.push_back(std::move(d));
    const double span = std::max(hi - lo, 1e-3);
    p.y.min = lo - 0.05 * span;
    p.y.max = hi + top * span;
  };
  w.figure("fig_passage_mass_flow.png",
           "Convergence to the steady design point: mass flow through the inflow and outflow planes (whole annulus) "
           "against time; " + list_join(summary, "; ") + "; paper 5.234 / 5.225 kg/s, design 5.216 kg/s",
           hs.front().run->case_hash, [&] {
             r::PlotSpec p = w.plot();
             p.title = "Passage flow: mass flow, inflow and outflow";
             p.x.label = "time [ms]";
             p.y.label = "mass flow [kg/s]";
             for (std::size_t i = 0; i < hs.size(); ++i)
               for (const char* c : {"mdot_in", "mdot_out"}) {
                 r::Series s;
                 s.label = hs[i].run->name + ", " + (std::string(c) == "mdot_in" ? "inflow" : "outflow");
                 s.x = time_ms(hs[i].s);
                 s.y = hs[i].s.column(c);
                 s.color = r::series_color(2 * i + (std::string(c) == "mdot_in" ? 0 : 1));
                 s.style = std::string(c) == "mdot_in" ? r::LineStyle::solid : r::LineStyle::dashed;
                 s.line_width = 2.4;
                 p.series.push_back(std::move(s));
               }
             finish_convergence_plot(p, "design 5.216 kg/s", 5.216, 0.35);
             return r::render_plot(p).image;
           });
  w.figure("fig_passage_pt_ratio.png",
           "Convergence to the steady design point: total-pressure ratio pt_out/pt_in (mass-averaged, absolute frame) "
           "against time; " + list_join(ratio, "; ") + "; paper 1.33",
           hs.front().run->case_hash, [&] {
             r::PlotSpec p = w.plot();
             p.title = "Passage flow: total-pressure ratio";
             p.x.label = "time [ms]";
             p.y.label = "total-pressure ratio pt_out / pt_in";
             for (std::size_t i = 0; i < hs.size(); ++i) {
               r::Series s;
               s.label = hs[i].run->name;
               s.x = time_ms(hs[i].s);
               s.y = hs[i].s.column("pt_ratio");
               s.color = r::series_color(i);
               s.line_width = 2.4;
               p.series.push_back(std::move(s));
             }
             finish_convergence_plot(p, "paper 1.33", 1.33, 0.3);
             return r::render_plot(p).image;
           });
}

// ---------- passage: the set ----------

void draw_passage_set(FigureWriter& w, const std::vector<const FlowRun*>& runs) {
  const FlowRun& run = *runs.front();
  std::optional<PassageField> field;
  try {
    field = read_passage_field(run);
  } catch (const AnalysisError& e) {
    w.skip("fig_passage_mach_*.png", e.what());
  }
  if (field) {
    const double gamma = require_number(run, {"fluid", "gamma"});
    const double blades = require_number(run, {"rotor", "blades"});
    if (!(blades >= 1)) throw InputError("figures: " + (run.dir / "run.json").string() + ": rotor.blades must be >= 1");
    const int air = air_block(run);
    const std::vector<double> mach = relative_mach(*field, gamma, air);
    // The reference angle: the air's mean direction, so the passage sits about r·θ = 0 whatever its position.
    double sx = 0, sy = 0;
    for (std::size_t e = 0; e < field->hexes.size(); ++e)
      if (field->block[e] == air)
        for (int n : field->hexes[e]) {
          sx += field->x[static_cast<std::size_t>(n)][0];
          sy += field->x[static_cast<std::size_t>(n)][1];
        }
    const double theta_ref = std::atan2(sy, sx);
    const double pitch = 2 * std::numbers::pi / blades;
    struct Want {
      const char* file;
      const char* name;
      double span;
    };
    const Want wants[] = {{"fig_passage_mach_mid.png", "mid span", 0.5}, {"fig_passage_mach_tip.png", "tip span", 1.0}};
    std::vector<SpanLayer> layers;
    for (const Want& want : wants) {
      try {
        SpanLayer one = span_layer(*field, mach, air, want.span, theta_ref);
        SpanLayer two = one;
        append_next_passage(one, pitch, two);
        layers.push_back(std::move(two));
      } catch (const AnalysisError& e) {
        w.skip(want.file, e.what());
        layers.emplace_back();
      }
    }
    // One colour scale for both pictures, in bands of 0.05 (0.02 for a narrow range) between rounded limits.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& L : layers)
      if (L.cells > 0) {
        lo = std::min(lo, L.value_min);
        hi = std::max(hi, L.value_max);
      }
    if (std::isfinite(lo) && std::isfinite(hi)) {
      double step = hi - lo > 0.6 ? 0.05 : 0.02;
      lo = std::floor(lo / step) * step;
      hi = std::max(std::ceil(hi / step) * step, lo + step);
      const int bands = static_cast<int>(std::lround((hi - lo) / step));
      const std::string when = std::isfinite(field->t) ? ", t = " + fmt("%.4g", field->t * 1e3) + " ms" : "";
      const std::string source = field->mach_from_file ? "cell mach_relative of "
                                                       : "from the cell-mean nodal velocity, p and ρ (γ = " +
                                                             fmt("%.3g", gamma) + ") of ";
      for (std::size_t k = 0; k < 2; ++k) {
        const SpanLayer& L = layers[k];
        if (L.cells == 0) continue;
        const std::string caption =
            std::string("Relative Mach number at ") + wants[k].name + " (the fluid element layer at span " +
            fmt("%.3f", L.span_lo) + "-" + fmt("%.3f", L.span_hi) + ", r = " + fmt("%.1f", L.radius * 1e3) +
            " mm, its mid-surface unrolled to axial z and pitchwise r·θ), two passages (the periodic copy turned by 2π/" +
            fmt("%.0f", blades) + "), blade black; " + source + field->file.filename().string() + "; range " +
            fmt("%.3f", L.value_min) + "-" + fmt("%.3f", L.value_max) + " (" + run.name + ")";
        w.figure(wants[k].file, caption, run.case_hash, [&] {
          r::PlotSpec p = w.plot();
          // Equal scales make the two passages tall and narrow: the image is as wide as they need (plus margins
          // and colour bar, estimated at the plot's text scale), its text as large as at the requested size.
          double zmin = 1e300, zmax = -1e300, ymin = 1e300, ymax = -1e300;
          for (const auto& q : L.air.points) {
            zmin = std::min(zmin, q[0]);
            zmax = std::max(zmax, q[0]);
            ymin = std::min(ymin, q[1]);
            ymax = std::max(ymax, q[1]);
          }
          p.text_scale = std::min(p.width / 1600.0, p.height / 1000.0);
          const double box_h = p.height - 190 * p.text_scale;
          const double want_w = box_h * (zmax - zmin) / std::max(ymax - ymin, 1e-9) * 1.08 + 400 * p.text_scale;
          p.width = static_cast<int>(std::clamp(want_w, 0.6 * p.height, static_cast<double>(p.width)));
          p.title = std::string("Relative Mach number, ") + wants[k].name + " (r = " + fmt("%.0f", L.radius * 1e3) + " mm)";
          p.x.label = "axial z [mm]";
          p.y.label = "pitchwise r·θ [mm]";
          p.equal_aspect = true;
          p.grid = false;
          p.fields.push_back(L.air);
          p.color_bar = r::ColorBar{"relative Mach number", lo, hi, bands};
          for (const auto& b : L.blade) p.polygons.push_back({b, {0, 0, 0, 255}, {0, 0, 0, 255}, 1.0});
          return r::render_plot(p).image;
        });
      }
    }
  }
  draw_surface_pressure(w, run);
  draw_passage_history(w, runs);
}

}  // namespace

FlowSet flow_set_of(const json& run_json, const fs::path& dir) {
  const json* pp = at_path(run_json, {"parameters"});
  const json& p = pp && pp->is_object() ? *pp : run_json;
  if (string_at(p, {"fluid", "mesh", "kind"}) == "passage") return FlowSet::passage;
  const bool line = fs::is_regular_file(dir / "line.csv");
  if (line && number_at(p, {"boundary", "inflow", "perturbation"}).value_or(0) > 0) return FlowSet::acoustic;
  if (line && string_at(p, {"initial", "kind"}) == "riemann") return FlowSet::sod;
  return FlowSet::other;
}

std::string flow_set_name(FlowSet set) {
  switch (set) {
    case FlowSet::sod: return "Sod shock tube";
    case FlowSet::acoustic: return "acoustic decay";
    case FlowSet::passage: return "passage flow";
    case FlowSet::other: break;
  }
  return "flow";
}

void draw_flow_figures(FigureWriter& w, const std::vector<FlowRun>& runs) {
  std::map<FlowSet, std::vector<const FlowRun*>> by_set;
  for (const FlowRun& run : runs) by_set[run.set].push_back(&run);
  if (auto it = by_set.find(FlowSet::sod); it != by_set.end()) draw_sod_set(w, it->second);
  if (auto it = by_set.find(FlowSet::acoustic); it != by_set.end()) draw_acoustic_set(w, it->second);
  if (auto it = by_set.find(FlowSet::passage); it != by_set.end()) draw_passage_set(w, it->second);
  if (auto it = by_set.find(FlowSet::other); it != by_set.end())
    for (const FlowRun* run : it->second)
      w.skip(run->dir.string(), "a flow run that is neither a Sod tube (initial.kind riemann + line.csv), an acoustic "
                                "duct (inflow perturbation + line.csv) nor a passage: no flow figure set for it");
}

}  // namespace tamale::post
