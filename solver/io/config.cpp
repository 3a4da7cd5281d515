// Declarations of every case-file key: name, default, range, unit and meaning.
#include "solver/io/config.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace tamale {

double RotorConfig::omega() const { return rpm * 2.0 * std::numbers::pi / 60.0; }

const char* to_string(ImpulseMode m) {
  switch (m) {
    case ImpulseMode::None: return "none";
    case ImpulseMode::Bending: return "bending";
    case ImpulseMode::Torsion: return "torsion";
    case ImpulseMode::Both: return "both";
  }
  return "?";
}

StudyConfig read_config(CaseReader& r) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  StudyConfig c;
  c.title = r.string("title", std::string(), "a one-line description of the study");
  // One schema: case.kind picks the phases of a study. A blade study must say its speed and impulse; a flow case
  // (a Sod tube, a duct) need not declare a rotor or an impulse it does not have.
  c.flow_case = r.choice("case.kind", "blade", {"blade", "flow"},
                         "blade: the blade study (structure in vacuum); flow: a gas run on a box, annulus, passage "
                         "or column ([fluid] keys)") == "flow";

  c.rotor.blades = static_cast<int>(r.integer("rotor.blades", 18, 1, 1000, "blade count (pitch angle 2π/N)"));
  c.rotor.rpm = r.number("rotor.rpm", c.flow_case ? std::optional<double>(0.0) : std::nullopt, 0.0, 2e5, "rev/min",
                         "rotation speed about the +z (machine) axis (required of a blade study; flow cases: 0)");

  BladeConfig& b = c.blade;
  const BladeConfig ref;  // the reference blade's values are the defaults
  b.hub_radius = r.number("blade.hub_radius", ref.hub_radius, 1e-4, 100, "m", "hub radius (clamped blade root)");
  b.tip_radius = r.number("blade.tip_radius", ref.tip_radius, 1e-4, 100, "m", "tip radius");
  b.chord_hub = r.number("blade.chord_hub", ref.chord_hub, 1e-5, 100, "m", "true chord at the hub");
  b.chord_tip = r.number("blade.chord_tip", ref.chord_tip, 1e-5, 100, "m", "true chord at the tip");
  b.stagger_hub_deg = r.number("blade.stagger_hub_deg", ref.stagger_hub_deg, -89, 89, "deg", "chord angle from axial at the hub");
  b.stagger_tip_deg = r.number("blade.stagger_tip_deg", ref.stagger_tip_deg, -89, 89, "deg", "chord angle from axial at the tip");
  b.camber_hub_deg = r.number("blade.camber_hub_deg", ref.camber_hub_deg, -90, 90, "deg", "circular-arc camber angle at the hub");
  b.camber_tip_deg = r.number("blade.camber_tip_deg", ref.camber_tip_deg, -90, 90, "deg", "circular-arc camber angle at the tip");
  b.thickness_hub = r.number("blade.thickness_hub", ref.thickness_hub, 1e-6, 10, "m", "maximum thickness at the hub");
  b.thickness_tip = r.number("blade.thickness_tip", ref.thickness_tip, 1e-6, 10, "m", "maximum thickness at the tip");
  b.edge_thickness_ratio = r.number("blade.edge_thickness_ratio", ref.edge_thickness_ratio, 0.01, 1, "",
                                    "leading/trailing-edge thickness over the maximum thickness");
  b.axial_position = r.number("blade.axial_position", ref.axial_position, -100, 100, "m", "z of the mid-chord stacking line");
  if (b.tip_radius <= b.hub_radius) r.error("blade.tip_radius", "must exceed blade.hub_radius");

  MeshConfig& m = c.mesh;
  m.file = r.string("mesh.file", std::string(), "a .vtu hexahedral mesh to use instead of the generated blade");
  m.span_elements = static_cast<int>(r.integer("mesh.span_elements", 19, 1, 10000, "elements from hub to tip"));
  m.chord_elements = static_cast<int>(r.integer("mesh.chord_elements", 14, 2, 10000, "elements from leading to trailing edge (even)"));
  m.thickness_elements = static_cast<int>(r.integer("mesh.thickness_elements", 2, 2, 100, "elements through the thickness (even)"));
  m.refine_span = static_cast<int>(r.integer("mesh.refine_span", 1, 1, 64, "spanwise refinement factor"));
  m.refine_chord = static_cast<int>(r.integer("mesh.refine_chord", 1, 1, 64, "chordwise refinement factor"));
  if (m.chord_elements % 2) r.error("mesh.chord_elements", "must be even (a mid-chord node line is needed)");
  if (m.thickness_elements % 2) r.error("mesh.thickness_elements", "must be even (impulses act on mid-thickness nodes)");

  StructureConfig& s = c.structure;
  s.material.youngs_modulus = r.number("structure.youngs_modulus", 206e9, 1, 1e13, "Pa", "Young's modulus");
  s.material.poisson_ratio = r.number("structure.poisson_ratio", 0.28, -0.99, 0.499, "", "Poisson's ratio");
  s.material.density = r.number("structure.density", 7830, 1e-3, 1e5, "kg/m^3", "density");
  const std::string hg = r.choice("structure.hourglass", "viscous", {"viscous", "stiffness", "none", "assumed_strain"},
                                  "hourglass control: eq. (15) viscosity, Flanagan–Belytschko stiffness, none, or the "
                                  "assumed-strain stabilisation (Belytschko–Bindeman ASQBI: physical, no coefficient)");
  s.hourglass = hg == "stiffness"        ? HourglassKind::Stiffness
                : hg == "none"           ? HourglassKind::None
                : hg == "assumed_strain" ? HourglassKind::AssumedStrain
                                         : HourglassKind::Viscous;
  s.hourglass_q = r.number("structure.hourglass_q", 0.10, 0, 1, "", "hourglass coefficient Q_hg of eq. (15) (or of the stiffness form; assumed_strain has none)");
  s.hourglass_orthogonal = r.choice("structure.hourglass_basis", "table1", {"table1", "orthogonal"},
                                    "hourglass shape vectors: the paper's Table 1 Γ, or Γ made orthogonal to linear fields") == "orthogonal";
  s.shock_q_linear = r.number("structure.shock_q_linear", 0.0, 0, 10, "", "linear shock-viscosity coefficient");
  s.shock_q_quadratic = r.number("structure.shock_q_quadratic", 1.5, 0, 10, "", "quadratic shock-viscosity coefficient");

  ImpulseConfig& im = c.impulse;
  const std::string mode = r.choice("impulse.mode", c.flow_case ? "none" : "", {"bending", "torsion", "both", "none"},
                                    "impulse shape: eq. (20) bending, eq. (21) torsion, both at once, or none "
                                    "(required of a blade study; flow cases: none)");
  im.mode = mode == "torsion" ? ImpulseMode::Torsion : mode == "both" ? ImpulseMode::Both : mode == "none" ? ImpulseMode::None : ImpulseMode::Bending;
  im.force_n = r.number("impulse.force_n", 5.0, 0, 1e9, "N", "peak nodal force f of eqs. (20)-(21)");
  im.torsion_force_n = r.number("impulse.torsion_force_n", im.force_n, 0, 1e9, "N",
                                "peak nodal force of eq. (21)'s term (mode torsion, and the torsion part of both); "
                                "default impulse.force_n");
  im.duration_s = r.number("impulse.duration_s", 100e-6, 1e-12, 1e3, "s", "impulse duration");
  im.scale_with_mesh = r.boolean("impulse.scale_with_mesh", true,
                                 "scale the nodal force by (default mid-surface node count / actual) so refinement keeps the total load");

  RelaxConfig& rx = c.relax;
  rx.enabled = r.boolean("relax.enabled", true, "dynamic relaxation to the steady rotating state before the impulse (rpm > 0)");
  rx.tolerance = r.number("relax.tolerance", 1e-8, 1e-16, 1, "", "converged when a kinetic-energy peak is below this fraction of the largest");
  rx.residual_tolerance = r.number("relax.residual_tolerance", 1e-3, 1e-12, 1, "",
                                   "converged also needs |out-of-balance force| below this fraction of the centripetal load");
  rx.max_time_s = r.number("relax.max_time_s", 0.05, 0, 100, "s", "simulated-time budget of the relaxation (not converged by then: error)");
  rx.min_stops = static_cast<int>(r.integer("relax.min_stops", 3, 1, 10000, "least number of kinetic-energy stops"));
  rx.damped = r.choice("relax.method", "stops", {"stops", "damped"},
                       "stops: the paper's kinetic-energy stops; damped: mass-proportional damping critical at "
                       "relax.damping_frequency_hz (for an undamped blade in flow, where stops stall)") == "damped";
  rx.damping_frequency_hz = r.number("relax.damping_frequency_hz", 0.0, 0, 1e7, "Hz",
                                     "relax.method = damped: the blade's lowest natural frequency at the speed "
                                     "(tamale modal, or the vacuum run's bending peak); 0: from the modal analysis of "
                                     "the blade about its state at release (stiffness hourglass forms; run.json "
                                     "relax.damping_frequency_hz)");
  if (rx.damped && !(rx.damping_frequency_hz > 0) && c.structure.hourglass == HourglassKind::Viscous)
    r.error("relax.damping_frequency_hz", "relax.method = \"damped\" with structure.hourglass = \"viscous\" needs "
                                          "the blade's lowest natural frequency (the vacuum run's bending peak): eq. "
                                          "(15) has no stiffness, so no modal analysis gives it (tamale modal CASE "
                                          "--rpm RPM does for a stiffness form)");

  TimeConfig& t = c.time;
  t.end_s = r.number("time.end_s", std::nullopt, 0, 1e3, "s", "simulated time after the impulse starts");
  t.cfl = r.number("time.cfl", 0.9, 1e-3, 1.0, "", "safety factor on the Lagrangian time-step limit");
  t.dt_max_s = r.number("time.dt_max_s", 1e-5, 1e-15, 1, "s", "largest time step");
  t.growth = r.number("time.growth", 1.1, 1.0, 10.0, "", "largest ratio of consecutive time steps");

  OutputConfig& o = c.output;
  o.history_interval_s = r.number("output.history_interval_s", 2e-6, 1e-12, 1, "s", "sample interval of history.csv");
  o.fields_interval_s = r.number("output.fields_interval_s", 0.0, 0, inf, "s", "interval of VTK field dumps (0: first and last only)");
  o.progress_interval_s = r.number("output.progress_interval_s", 2.0, 0, inf, "s", "wall-clock interval of progress lines on stderr");
  // restart (issue 6: flow runs; issue 15: blade runs; docs/run-directory.md)
  c.restart_file = r.string("restart.file", std::string(),
                            "continue from this restart.bin (or relaxed.bin) of an earlier run of the same mesh "
                            "(relative: to the case file's folder; CLI: tamale run CASE --restart PATH); time runs on "
                            "from its time to time.end_s");
  o.restart_interval_s = r.number("output.restart_interval_s", 0.0, 0, inf, "s",
                                  "also write DIR/restart.bin every this long of simulated time, the time step "
                                  "landing on each (0: at the end only)");

  ModalConfig& md = c.modal;  // tamale modal (issue 13)
  md.count = static_cast<int>(r.integer("modal.count", md.count, 1, 200, "tamale modal: lowest natural frequencies and mode shapes per speed"));
  md.rpm = r.numbers("modal.rpm", std::vector<double>{}, 0, "rev/min",
                     "tamale modal: speeds of the analysis (empty: rotor.rpm; --rpm overrides)");
  for (double v : md.rpm)
    if (!(v >= 0 && v <= 2e5)) r.error("modal.rpm", "speeds must lie in [0, 200000] rev/min");
  md.engine_orders = static_cast<int>(r.integer("modal.engine_orders", md.engine_orders, 0, 100,
                                                "tamale modal: engine-order lines 1..N on the Campbell diagram"));
  return c;
}

}  // namespace tamale
