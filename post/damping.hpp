// The paper's analysis chain (pp. 7-9) for one run (modes: peaks -> bands -> filtered responses -> extrema ->
// natural frequency (Table 2) and envelope fit) and for a vacuum/in-flow pair (the two-pass fit and
// zeta_a = zeta_tot - zeta_v, eq. 22, Table 4), each with the matrix-pencil estimate beside it.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "post/envelope_fit.hpp"
#include "post/extrema.hpp"
#include "post/interface_work.hpp"
#include "post/matrix_pencil.hpp"
#include "post/mode_filter.hpp"
#include "post/series.hpp"
#include "post/spectrum.hpp"

namespace tamale::post {

/// A time interval [begin, end] in seconds.
struct Window {
  double begin = 0;
  double end = 0;
};

struct AnalysisOptions {
  std::string column = "tip_le_normal";
  std::vector<std::string> names;                ///< labels of the modes in frequency order (default mode1, ...)
  std::map<std::string, Window> fit_windows;     ///< by name or 1-based index; default: paper p. 8-9 windows
  std::map<std::string, Window> frequency_windows;
  SpectrumOptions spectrum;
  PeakOptions peaks;
  FilterOptions filter;
  PencilOptions pencil;
  InterfaceWorkOptions interface_work;           ///< the third estimator (damping only)
  std::size_t min_extrema = 15;                  ///< fewer in a window: warning (the paper's own minimum, p. 8)
  double disagreement_factor = 2;                ///< warn if |zeta - zeta_alt| > this * combined uncertainty
  /// Warn if the extrema frequency and the spectral peak differ by more than this fraction of the spectrum's
  /// resolution 1/T (the peak is refined well below it on a clean mode; a larger gap means the band holds beating
  /// or a second mode, or the window sees a different frequency than the whole record).
  double peak_mismatch_resolutions = 0.25;
  /// damping: warn if the two runs' first-pass A differ by more than this fraction of their mean (the paper fixes
  /// A at the mean because both runs get the same impulse; aerodynamic damping during the 0.1 ms impulse changes
  /// A by well under this).
  double amplitude_mismatch = 0.2;
  /// damping: the flow run's peak search keeps up to this many peaks more than max_modes (the lowest in frequency,
  /// as max_modes keeps them), and each vacuum mode takes, as its flow mode, the flow peak nearest its frequency
  /// inside its band, with the vacuum mode's name and windows; the other flow peaks are analysed only if they can be
  /// (a failure drops them with a warning) and match no vacuum mode. 0: the flow run is searched as the vacuum run.
  /// For a flow response less a baseline, whose residual forcing (the passage's limit cycle) can put a stronger peak
  /// beside a weak mode in its band (cases/transonic-rotor/README.md, the torsion study).
  std::size_t flow_extra_modes = 0;
  /// analyse_modes: the bands are named after another run's modes (damping's flow run after its vacuum run's): each
  /// (name, band) names the band whose peak lies inside that band and nearest its peak; the other bands are
  /// "modeN" (N their 1-based index) and are not requested (a failure drops them). Empty: `names` in frequency order.
  std::vector<std::pair<std::string, Band>> names_by_band;
};

/// The paper's default windows for the mode at `index` (0: first bending, 1: first torsion; higher modes take the
/// torsion windows scaled by f_torsion / f). Frequency windows p. 8, fit windows p. 9. analyse_modes passes 0 for a
/// mode named "bending" and 1 for one named "torsion" wherever they sit in frequency order.
Window default_frequency_window(std::size_t index, double frequency_hz, double second_mode_hz);
Window default_fit_window(std::size_t index, double frequency_hz, double second_mode_hz);

struct ModeResult {
  std::string name;
  Band band;                          ///< filter band and refined spectral peak
  FrequencyEstimate frequency;        ///< from extrema in frequency_window (Table 2)
  Window frequency_window;
  Window fit_window;
  std::vector<Extremum> fit_extrema;  ///< peaks/troughs in fit_window
  EnvelopeFit fit;                    ///< A and zeta free (the paper's first pass)
  PencilEstimate alt;                 ///< matrix pencil on the unfiltered signal in fit_window; NaN if it failed
  double peak_relative_psd = 0;       ///< the band's spectral peak relative to the strongest peak
  std::vector<double> response;       ///< the filtered modal response on the series' t grid
  std::vector<std::string> warnings;
};

struct ModesReport {
  std::string source;
  std::string column;
  std::map<std::string, std::string> metadata;
  bool resampled = false;
  double dt = 0, duration = 0;
  Spectrum spectrum;
  std::vector<double> t;                   ///< the uniform time grid [s]
  std::vector<ModeResult> modes;           ///< sorted by frequency
  std::vector<RejectedPeak> rejected_peaks;///< spectral peaks not analysed (too weak, beyond --max-modes, ...)
  std::vector<std::string> warnings;       ///< run-level and every mode's, prefixed by the mode name
};

/// Modes of one history: the significant spectral peaks (PeakOptions), filtered, frequency and damping per mode.
/// The second estimator failing on a mode is a warning (alt = NaN). The paper's method failing (too few extrema,
/// window outside the signal) is an AnalysisError for a mode the user asked for (named by --names, given a window,
/// or counted by max_modes); an automatically found mode beyond those is dropped with a warning. Also throws if no
/// peak is found or no mode survives; InputError for a missing column.
ModesReport analyse_modes(const Series& series, const AnalysisOptions& options = {});

/// The impulse a run was given (eqs. 20-21): which terms act (mode: bending, torsion, both, none; empty when unknown)
/// and their forces [N].
struct ImpulseForces {
  std::string mode;
  double bending = std::numeric_limits<double>::quiet_NaN();
  double torsion = std::numeric_limits<double>::quiet_NaN();
  /// Whether eq. (21)'s torsion term loads a mode of this kind (torsion or not): the only term when the impulse has one.
  bool torsion_term(bool torsion_mode) const { return mode == "torsion" || (mode == "both" && torsion_mode); }
  /// The force of the term that loads a mode of this kind.
  double loading(bool torsion_mode) const { return torsion_term(torsion_mode) ? torsion : bending; }
};

struct DampingMode {
  std::string name;
  ModeResult vacuum, flow;             ///< first pass (A, zeta free) of each run
  double amplitude_fixed = 0;          ///< mean of the two first-pass A (paper p. 8)
  EnvelopeFit vacuum_fixed, flow_fixed;///< second pass, zeta alone: zeta_v and zeta_tot
  double zeta_aero = 0;                ///< eq. (22)
  double zeta_aero_std = 0;            ///< sqrt(std_v^2 + std_tot^2)
  double zeta_aero_alt = 0;            ///< matrix pencil: zeta_alt(flow) - zeta_alt(vacuum)
  double zeta_aero_alt_std = 0;
  /// The third estimator (interface_work.hpp): zeta_a from the energy the air takes, flow run alone; NaN when the
  /// flow history has no interface columns or the estimate failed (DampingReport::interface_work.note says why).
  double zeta_aero_iw = std::numeric_limits<double>::quiet_NaN();
  double zeta_aero_iw_std = std::numeric_limits<double>::quiet_NaN();
  /// Scaled to the paper's blade (issue 12): at equal impulse and equal aerodynamic damping force, zeta scales as
  /// 1/(modal mass), and the modal mass as 1/A (A = impulse/(m omega), zeta = c/(2 m omega) = c A/(2 impulse)). So
  /// zeta on the paper's blade = zeta_ours * A_paper / A_ours, A_ours the flow run's first-pass A at the paper's
  /// 5 N impulse (A * 5 N / F, F the force of eqs. (20)-(21) that loads this mode: impulse_force_n for the bending
  /// term, impulse_torsion_force_n for the torsion term). NaN when that force or the mode's paper A is unknown.
  double paper_amplitude = std::numeric_limits<double>::quiet_NaN();             ///< [m]
  double scaling_force_n = std::numeric_limits<double>::quiet_NaN();             ///< F [N]
  double amplitude_at_paper_impulse = std::numeric_limits<double>::quiet_NaN();  ///< A_ours [m]
  double mass_scale = std::numeric_limits<double>::quiet_NaN();                  ///< A_paper / A_ours
  double zeta_aero_scaled = std::numeric_limits<double>::quiet_NaN();
  double zeta_aero_alt_scaled = std::numeric_limits<double>::quiet_NaN();
  double zeta_aero_iw_scaled = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> warnings;
};

struct DampingReport {
  ModesReport vacuum, flow;
  std::vector<DampingMode> modes;      ///< matched by frequency order, sorted by frequency
  InterfaceWorkEstimate interface_work;///< the flow run's third estimate (per mode in modes[].zeta_aero_iw)
  ImpulseForces flow_impulse, vacuum_impulse;  ///< each run's impulse (eqs. 20-21), NaN forces where unknown
  std::vector<std::string> notes;      ///< how the scaled zeta_a was obtained or why it is missing
  std::vector<std::string> warnings;
};

/// The paper's impulse force amplitude (p. 6: f = 5 N) and tip amplitudes A of Table 4 (first row, cm -> m).
inline constexpr double kPaperImpulseForceN = 5.0;
inline constexpr double kPaperAmplitudeBendingM = 0.0383e-2;
inline constexpr double kPaperAmplitudeTorsionM = 0.0129e-2;

/// A run's whole impulse: mode and the forces of eq. (20)'s bending and eq. (21)'s torsion term [N], from the
/// history's `# impulse_mode:`, `# impulse_force_n:` and `# impulse_torsion_force_n:` metadata, else run.json's
/// parameters.impulse beside the history; a force is NaN when neither has it (or not as a finite number), except the
/// torsion force, which defaults to the bending force (impulse.torsion_force_n's default).
ImpulseForces impulse_forces_of(const Series& series);

/// The two-pass damping of the paper (p. 8) for every mode found in both runs. A vacuum mode is matched by the flow
/// mode whose spectral peak lies in its band; an unmatched mode is a warning, or an AnalysisError if it is named.
DampingReport analyse_damping(const Series& vacuum, const Series& flow, const AnalysisOptions& options = {});

/// A number as the warnings of the analyses print it (the stream's default: six significant digits).
std::string format_number(double v);

}  // namespace tamale::post
