// The third, independent aerodynamic damping estimate: zeta_a per mode from the energy the air takes from the blade
// (the interface work of a coupled run), beside the paper's two-pass envelope fit (eq. 22, pp. 7-8) and the matrix
// pencil. The derivation is in interface_work.cpp; post/README.md has the short version.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "post/series.hpp"

namespace tamale::post {

struct ModesReport;

/// The two history columns whose sum is the blade's mechanical energy (kinetic + strain). A flow history's
/// energy_kinetic / energy_internal are the AIR's; the blade's are energy_solid_*. A vacuum history's energy_kinetic is
/// the blade's.
struct BladeEnergyColumns {
  std::string kinetic, strain;
};

/// Whether a history is a flow run's: `# medium: flow` metadata, or flow/interface columns (mdot_in, interface_work,
/// energy_solid_kinetic) when the metadata is absent.
bool is_flow_history(const Series& series);

/// energy_solid_kinetic + energy_solid_strain in a flow history; energy_kinetic + energy_strain in a vacuum history;
/// nullopt when the history has neither pair (never the air's energy_kinetic for the blade's).
std::optional<BladeEnergyColumns> blade_energy_columns(const Series& series);

/// What the mode energies are fitted to. twice_kinetic: 2 <kinetic> (a linear mode's energy is twice its
/// cycle-averaged kinetic energy whatever stores the potential part: strain, prestress, centrifugal field; and the
/// kinetic energy has no static level, so an unrelaxed start or a static load still settling does not enter).
/// kinetic_plus_strain: <kinetic + strain> less the first sample (the static level before the impulse).
enum class VibrationEnergy { twice_kinetic, kinetic_plus_strain };

struct InterfaceWorkOptions {
  VibrationEnergy energy = VibrationEnergy::twice_kinetic;
  std::size_t sub_windows = 6;             ///< sub-windows for the spread part of the uncertainty
  double sub_window_fraction = 2.0 / 3.0;  ///< their length relative to the fit window
};

/// One mode's input: its filtered response (the band filter's, on the series' grid) and natural frequency.
struct InterfaceWorkModeInput {
  std::string name;
  double omega = 0;               ///< [rad/s]
  std::vector<double> response;   ///< filtered tip response [m], one value per sample
};

struct InterfaceWorkMode {
  std::string name;
  double omega = 0;           ///< [rad/s]
  double beta = 0;            ///< E_k = beta env_k^2 [J/m^2]
  double zeta = 0;            ///< zeta_a from the interface work
  double zeta_std = 0;        ///< hypot(zeta_lsq_std, zeta_spread)
  double zeta_lsq_std = 0;    ///< least-squares standard error, residuals counted once per smoothing length
  double zeta_spread = 0;     ///< standard deviation over the sub-windows
  double energy_start = 0;    ///< E_k at the window start [J]
  double energy_integral = 0; ///< X_k(end) = int 2 omega_k E_k dt over the window [J]
  double energy_lost = 0;     ///< zeta X_k(end): the energy the air took from this mode in the window [J]
};

struct InterfaceWorkEstimate {
  bool available = false;      ///< false: no interface_work column or no blade energy (a vacuum run); see note
  std::string note;            ///< why not available, or which columns were used
  double window_begin = 0, window_end = 0;  ///< [s]
  std::string energy_columns;  ///< e.g. "energy_solid_kinetic + energy_solid_strain"
  double static_energy = 0;    ///< kinetic_plus_strain: the first sample, subtracted [J]; twice_kinetic: 0
  double work_change = 0;      ///< smoothed interface work, end minus start of the window [J] (< 0: lost to the air)
  double energy_fit_rms = 0;   ///< rms residual of sum beta_k env_k^2 against the vibration energy / its rms
  double work_fit_rms = 0;     ///< rms residual of the work fit / |work_change|
  std::vector<InterfaceWorkMode> modes;
  std::vector<std::string> warnings;
  /// The fit's curves on the window's samples (for figures and tests): t, smoothed vibration energy, its modal model,
  /// smoothed interface work change and its model.
  std::vector<double> t, energy, energy_model, work, work_model;
};

/// The estimate on arrays (t uniform with step dt): the blade's kinetic and strain energy [J], interface_work [J]
/// cumulative (negative = lost to the air), one input per mode, the fit window [s]. Throws AnalysisError when the
/// window holds too few samples or the fit is singular.
InterfaceWorkEstimate estimate_interface_work(const std::vector<double>& t, double dt,
                                              const std::vector<double>& kinetic, const std::vector<double>& strain,
                                              const std::vector<double>& interface_work,
                                              const std::vector<InterfaceWorkModeInput>& modes, double window_begin,
                                              double window_end, const InterfaceWorkOptions& options = {});

/// The estimate for a run: the run's blade energy and interface_work columns, the filtered modes of `report` (from
/// analyse_modes on the same series) and the union of their fit windows, or [window_begin, window_end] when given
/// (window_end > window_begin). A history without interface_work (a vacuum run) or blade energy columns gives
/// available = false with the reason in note; that is not an error.
InterfaceWorkEstimate estimate_interface_work(const Series& series, const ModesReport& report,
                                              const InterfaceWorkOptions& options = {}, double window_begin = 0,
                                              double window_end = 0);

}  // namespace tamale::post
