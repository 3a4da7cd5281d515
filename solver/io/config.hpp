// The resolved study configuration: one struct per case-file table, filled and validated by read_config().
#pragma once
#include <string>
#include <vector>

#include "solver/io/case_file.hpp"
#include "solver/lagrange/hourglass_kind.hpp"

namespace tamale {

struct RotorConfig {
  int blades = 18;       ///< blade count N (pitch angle 2π/N)
  double rpm = 0;        ///< rotation about +z [rev/min]
  double omega() const;  ///< [rad/s]
};

/// Parametric blade of the reference rotor (solver/mesh/blade_generator.hpp): radially stacked circular-arc
/// sections with linear chord, stagger, camber and thickness variation from hub to tip.
struct BladeConfig {
  // Defaults: the reference blade (cases/transonic-rotor/README.md); read_config takes its defaults from here.
  double hub_radius = 0.112, tip_radius = 0.150;          ///< [m]
  double chord_hub = 0.034, chord_tip = 0.044;            ///< true chord [m]
  double stagger_hub_deg = 39, stagger_tip_deg = 55;      ///< chord angle from the axial direction [deg]
  double camber_hub_deg = 40, camber_tip_deg = 20;        ///< circular-arc camber (turning) angle [deg]
  double thickness_hub = 0.00162, thickness_tip = 0.00067; ///< maximum thickness [m]
  double edge_thickness_ratio = 0.35;                     ///< leading/trailing-edge thickness over maximum thickness
  double axial_position = 0;                              ///< z of the mid-chord stacking line [m]
};

struct MeshConfig {
  std::string file;       ///< a .vtu mesh to read instead of generating one (empty: generate)
  int span_elements = 19, chord_elements = 14, thickness_elements = 2;
  int refine_span = 1, refine_chord = 1;
};

struct ElasticMaterial {
  double youngs_modulus = 0, poisson_ratio = 0, density = 0;  ///< [Pa], [-], [kg/m³]
};

struct StructureConfig {
  ElasticMaterial material;
  HourglassKind hourglass = HourglassKind::Viscous;
  double hourglass_q = 0.10;     ///< Q_hg of eq. (15), or the stiffness coefficient
  bool hourglass_orthogonal = false;  ///< false: Table 1 Γ as in the paper; true: Flanagan–Belytschko γ
  double shock_q_linear = 0, shock_q_quadratic = 1.5;
};

enum class ImpulseMode { None, Bending, Torsion, Both };

struct ImpulseConfig {
  ImpulseMode mode = ImpulseMode::Bending;
  double force_n = 5;          ///< peak nodal force f of eqs. (20)-(21) [N]
  double torsion_force_n = 5;  ///< f of eq. (21)'s term (torsion, and the torsion part of both) [N]; default force_n
  double duration_s = 100e-6;  ///< [s]
  bool scale_with_mesh = true; ///< keep the total load of the default mesh when the mesh is refined
};

struct RelaxConfig {
  bool enabled = true;      ///< dynamic relaxation to the steady rotating state before the impulse (rpm > 0 only)
  double tolerance = 1e-8;  ///< stop when a kinetic-energy peak falls below this fraction of the largest one
  double residual_tolerance = 1e-3;  ///< ... and the out-of-balance force below this fraction of the load
  double max_time_s = 0.05;
  int min_stops = 3;
  /// relax.method = "damped": no stops, mass-proportional damping critical at damping_frequency_hz instead
  /// (time/dynamic_relaxation.hpp); "stops" (false): the paper's kinetic-energy stops.
  bool damped = false;
  double damping_frequency_hz = 0;  ///< the blade's lowest natural frequency (relax.method = "damped") [Hz]
};

struct TimeConfig {
  double end_s = 0.01;
  double cfl = 0.9;        ///< safety factor on the Lagrangian limit
  double dt_max_s = 1e-5;
  double growth = 1.1;     ///< largest allowed ratio of consecutive time steps
};

struct OutputConfig {
  double history_interval_s = 2e-6;
  double fields_interval_s = 0;  ///< 0: fields at the start and end only
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress lines
  /// output.restart_interval_s: also write DIR/restart.bin every this long of simulated time, the time step landing
  /// on each (0: at the end only); blade and flow studies alike (issue 15)
  double restart_interval_s = 0;
};

/// tamale modal (issue 13): the modal analysis about the steady rotating state.
struct ModalConfig {
  int count = 6;              ///< lowest natural frequencies and shapes per speed
  std::vector<double> rpm;    ///< speeds [rev/min] (empty: rotor.rpm; tamale modal --rpm overrides)
  int engine_orders = 8;      ///< engine-order lines 1..N on the Campbell diagram
};

struct StudyConfig {
  std::string title;
  bool flow_case = false;  ///< case.kind == "flow" (the flow keys of flow_config.hpp apply; rotor.rpm defaults to 0)
  RotorConfig rotor;
  BladeConfig blade;
  MeshConfig mesh;
  StructureConfig structure;
  ImpulseConfig impulse;
  RelaxConfig relax;
  TimeConfig time;
  OutputConfig output;
  ModalConfig modal;
  /// restart.file: continue from this restart.bin (or relaxed.bin) of an earlier run of the same mesh (relative: to
  /// the case file's folder; empty: from the initial state)
  std::string restart_file;
};

/// Reads and validates the study keys. The caller reads any further sections, then calls reader.finish(), which
/// throws InputError listing every problem (unknown keys included).
StudyConfig read_config(CaseReader& reader);

const char* to_string(ImpulseMode m);

}  // namespace tamale
