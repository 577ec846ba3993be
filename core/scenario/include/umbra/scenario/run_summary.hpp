#pragma once
// The statistics of a run, accumulated step by step in bounded memory: per spacecraft the sunlit
// time and the Earth's eclipse intervals, per panel the mean and minimum lit fraction, the lit
// time, incident and unshadowed energy and their ratio, electrical energy and mismatch loss, and
// the worst-shadowed step. Every front end (CLI, service, Python, MPI ranks) gets the same numbers
// from here.
//
// The figures are built from the time series as it is written (timeseries.csv's values, at their
// printed precision), not from the solver's doubles: summary.json then agrees with
// timeseries.csv to the last digit, and a resumed run rebuilds its totals from the partial file
// bit for bit, so its summary equals an uninterrupted run's.

#include "umbra/flight/power_budget.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

/// One row of timeseries.csv as printed (the fields the statistics need).
struct TimeseriesRow {
  long long step = 0;
  size_t spacecraft = 0;
  size_t panel = 0;
  std::string time_utc;
  double t_s = 0;
  double sunlit_fraction = 0;
  double incidence_deg = 0;
  double shadow_area_m2 = 0;
  double lit_area_m2 = 0;
  double lit_fraction = 0;
  double irradiance_w_m2 = 0;
  bool has_power = false;  ///< the panel has an electrical layout (power fields not empty)
  double power_w = 0;
  double power_ideal_w = 0;
  /// With earth_radiation: the Earth's albedo and infrared on the panel's front, mean over it.
  std::optional<double> albedo_w_m2;
  std::optional<double> earth_ir_w_m2;
  /// A panel with a "thermal" key: its temperature at the end of the step (resume restores it).
  std::optional<double> temperature_c;
  /// The orbit's beta angle [deg] (beta_deg, the partial file's optional column); none for a fixed Sun.
  std::optional<double> beta_deg;
};

/// One row of power_budget.csv as printed (a spacecraft with a power_system).
struct PowerBudgetRow {
  long long step = 0;
  size_t spacecraft = 0;
  std::string time_utc;
  double t_s = 0;
  double array_power_w = 0;  ///< the step's array power, printed to round-trip
  double soc = 0;            ///< the state of charge at the end of the step, printed to round-trip
};

/// One row of faces.csv as printed.
struct FaceRow {
  long long step = 0;
  size_t spacecraft = 0;
  size_t face = 0;  ///< index among the spacecraft's body-face receivers (faces.csv's order)
  std::string time_utc;
  double t_s = 0;
  double sun_incidence_deg = 0;
  double lit_area_m2 = 0;
  double lit_fraction = 0;
  std::optional<double> absorbed_flux_w_m2;  ///< none without optical properties
};

/// One row of srp.csv as printed.
struct SrpRow {
  long long step = 0;
  size_t spacecraft = 0;
  std::string time_utc;
  double t_s = 0;
  Vec3 torque_body_Nm = Vec3::Zero();
  std::optional<Vec3> torque_gcrf_Nm;  ///< none for a fixed Sun
};

/// One eclipse of the Earth's shadow. The steps say which pair of steps brackets each change; the
/// instants themselves are refined between them by bisection on the continuous shadow function
/// (SpacecraftTimeline::sunlit_fraction_at, the same Sun and orbit as the steps) to 1 ms, so they
/// do not depend on the step, nor on where a resumed run was cut.
struct EclipseInterval {
  std::string entry_utc;  ///< the first instant with any of the solar disk hidden (ms); the run's start if cut by it
  std::optional<std::string> exit_utc;  ///< the instant the whole disk is back; none if the run ends in shadow
  double entry_t_s = 0;                 ///< entry, seconds since the epoch
  std::optional<double> exit_t_s;
  double duration_s = 0;  ///< exit - entry, or to the run's last step when it ends in shadow
  bool umbra = false;     ///< the disk was hidden entirely at some step
  double min_sunlit_fraction = 1;
  bool starts_before_run = false;  ///< the run starts in this eclipse: entry is the run's start, not the entry
  bool ends_after_run = false;     ///< the run ends in it: no exit
  /// The umbra inside the interval (the whole disk hidden; the same as entry and exit for the
  /// cylindrical model): its refined start and end, none where no step saw it or the run cuts it.
  std::optional<double> umbra_entry_t_s, umbra_exit_t_s;
  std::optional<std::string> umbra_entry_utc, umbra_exit_utc;
};

struct PanelPowerSummary {
  double energy_Wh = 0;        ///< delivered at the operating point
  double ideal_energy_Wh = 0;  ///< the same with the lit area spread evenly (no mismatch)
  double mismatch_loss_fraction = 0;
  std::optional<double> mean_power_w;  ///< none for a run of one instant
  std::optional<double> energy_per_day_Wh;
  std::optional<double> orbit_period_s;  ///< Keplerian orbits only
  std::optional<double> energy_per_orbit_Wh;
};

/// The Earth's albedo and infrared on a panel's front over a span (means over its steps, peaks).
struct EarthLightFigures {
  double mean_albedo_w_m2 = 0;
  double peak_albedo_w_m2 = 0;
  double mean_earth_ir_w_m2 = 0;
  double peak_earth_ir_w_m2 = 0;
};
struct EarthLightSummary {
  EarthLightFigures run;
  /// Orbit k: the steps beginning in [k P, (k + 1) P) (P the Keplerian period; the whole run is
  /// one orbit without one), as the battery's orbits.
  std::vector<EarthLightFigures> orbits;
};

struct PanelSummary {
  std::string name;
  double mean_lit_fraction = 0;  ///< over all steps (eclipse steps count as 0)
  double min_lit_fraction = 1;   ///< over all steps (0 whenever the run has an eclipse)
  /// The self-shadow alone: over the steps with the Sun up (sunlit fraction > 0: outside the
  /// umbra; in the penumbra the lit fraction is divided by the sunlit fraction) and in front of
  /// the panel (incidence < 90 deg), the lit fraction over the sunlit fraction. The Sun behind the
  /// panel is not self-shadow (sun_behind_time_s). None when the Sun is never up in front.
  std::optional<double> mean_lit_fraction_sunlit;
  std::optional<double> min_lit_fraction_sunlit;
  double sun_behind_time_s = 0;  ///< time with the Sun up but behind the panel's plane
  double lit_time_s = 0;            ///< time with some light on the panel
  double incident_energy_Wh = 0;    ///< sunlight reaching the lit area
  double unshadowed_energy_Wh = 0;  ///< what the whole panel would get without self-shadow
  /// incident / unshadowed: the share of the light reaching the panel's plane that self-shadow
  /// lets through to the cells. None when no light reaches the plane (0 / 0: a run of one
  /// instant, or one in eclipse throughout).
  std::optional<double> energy_weighted_lit_fraction;
  std::optional<PanelPowerSummary> power;  ///< panels with an electrical layout
  /// With earth_radiation: the Earth's light on the front (timeseries.csv's albedo_w_m2 and
  /// earth_ir_w_m2), means over the steps and peaks, over the run and per orbit [W/m^2].
  std::optional<EarthLightSummary> earth;
  /// A thermal panel: its lowest and highest temperature over the run [C].
  std::optional<double> min_temperature_c, max_temperature_c;
};

/// The battery over the run (a spacecraft with a power_system): PowerBudgetSummary's figures.
struct BatterySummary {
  double min_soc = 1;
  double t_min_soc_s = 0;
  std::string min_soc_utc;                      ///< empty for a fixed Sun
  double max_depth_of_discharge = 0;            ///< the largest of any orbit
  std::optional<double> first_below_min_soc_s;  ///< since the run's start, if it fell below min_soc
  std::vector<OrbitPowerBudget> orbits;
};

/// Where sensors, radiators and cold equipment go (the paper's "subject to sun"): per body face
/// receiver, over the run.
struct FaceSummary {
  std::string name;
  double area_m2 = 0;
  double lit_time_s = 0;         ///< time with some light on the face
  double mean_lit_fraction = 0;  ///< over all steps (eclipse steps count as 0)
  std::optional<double> mean_absorbed_flux_w_m2;  ///< with optical properties
  std::optional<double> peak_absorbed_flux_w_m2;
};

/// SRP torque over the run (spacecraft with an `srp` block): what sizes the reaction wheels.
struct SrpSummary {
  double mean_torque_Nm = 0;  ///< time-weighted mean of |torque|
  double peak_torque_Nm = 0;
  std::string peak_utc;
  double peak_t_s = 0;
  /// Angular momentum the SRP torque accumulates over the run, the integral of torque in GCRF
  /// (trapezoid rule, as the energies) [N m s]; none for a fixed Sun (no inertial frame).
  std::optional<Vec3> momentum_gcrf_Nms;
};

struct SpacecraftSummary {
  std::string name;
  long long steps = 0;
  double sunlit_time_s = 0;
  std::vector<EclipseInterval> eclipse_intervals;
  double eclipse_total_s = 0;  ///< the intervals' durations summed (inside the run)
  std::vector<PanelSummary> panels;
  std::vector<FaceSummary> faces;
  std::optional<SrpSummary> srp;
  std::optional<BatterySummary> battery;  ///< with a power_system
  /// The range of the beta angle (the Sun's elevation above the orbit plane, beta_angle() in
  /// orbit.hpp) over the run's steps; none for a fixed Sun.
  std::optional<double> min_beta_deg, max_beta_deg;
};

/// The worst-shadowed sunlit step: largest shadow fraction with the whole Sun up and in front of
/// the panel (for the masks and the report); step -1 when no panel is ever shadowed so.
struct WorstStep {
  long long step = -1;
  size_t spacecraft = 0;
  size_t panel = 0;
  double shadow_fraction = 0;
};

/// What summary.json says about how the run was made.
struct RunInfo {
  SolverMethod method = SolverMethod::raytrace;
  std::string source;      ///< the scenario's source
  double run_seconds = 0;  ///< the solve's wall time, summed over the segments of a resumed run
};

class RunSummary {
 public:
  explicit RunSummary(const Scenario& scenario);
  ~RunSummary();
  RunSummary(RunSummary&&) noexcept;
  RunSummary& operator=(RunSummary&&) noexcept;

  /// Adds one step of one spacecraft (rows in step order, spacecraft by spacecraft). The rows are
  /// the values timeseries.csv, faces.csv and srp.csv print for them, so the result equals
  /// RunFiles' summary. The step must be solved with faces (run_options()); throws
  /// std::invalid_argument otherwise.
  void add_step(size_t spacecraft, const StepState& state, const Illumination& result);
  /// Adds one row as printed (RunFiles and resume feed these).
  void add(const TimeseriesRow& row);
  void add(const FaceRow& row);
  void add(const SrpRow& row);
  void add(const PowerBudgetRow& row);

  /// The state after the last step added of spacecraft `sc` (its thermal panels' temperatures, its
  /// state of charge), as its rows printed them: what a resumed run continues from.
  CarriedState carried(size_t sc) const;

  const WorstStep& worst() const;
  /// The figures so far; an eclipse still open is closed at the last step added.
  std::vector<SpacecraftSummary> spacecraft() const;
  /// summary.json's text (two-space indent, keys sorted, newline at the end).
  std::string json(const RunInfo& info) const;
  /// daily.csv's text: per (day of the run, spacecraft, panel) the energy, the mean, minimum and
  /// maximum power, the mean lit fraction, the eclipse time and the daily ranges the per-day curves
  /// draw (RunFiles writes it for runs longer than a day; the columns are in docs/cli.md).
  std::string daily_csv() const;
  /// faces_daily.csv's text: per (day of the run, spacecraft, body face group) the mean, minimum and
  /// maximum of the Sun incidence, lit fraction and absorbed flux the per-day face curves draw
  /// (written with daily.csv; the columns are in docs/cli.md).
  std::string faces_daily_csv() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace umbra
