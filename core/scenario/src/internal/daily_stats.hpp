#pragma once
// RunSummary's daily aggregates (daily.csv, issue 28 item 18): per day of the run, spacecraft and
// panel the electrical energy, the mean, minimum and maximum power, the mean lit fraction and the
// eclipse time, and the daily statistics the per-day curves draw (tools/plot/curves.py: the mean,
// minimum and maximum of the self-shadow area, lit area, Sun-panel incidence, ideal power, the
// Earth's light and the temperature), built like the other figures from the timeseries rows as
// printed, so a resumed run rebuilds them from its partial file and the curves need not read the
// whole table. Day d holds the steps with floor(t_s / 86400) = d. FaceDailyStats does the same for
// the body face groups (faces_daily.csv): what the per-day face curves draw, from faces.csv's rows.

#include "umbra/scenario/run_summary.hpp"

#include <optional>
#include <string>
#include <vector>

namespace umbra::internal {

inline constexpr double kDayS = 86400.0;

/// A run writes daily.csv when it is longer than one day (and has a time: not a fixed Sun).
bool writes_daily(const Scenario& scenario);

/// The self-shadow area [m^2] of a printed row: what the spacecraft's own parts shade of the panel
/// where the Sun is in front of it (incidence below 90 deg) and not wholly eclipsed; in the penumbra
/// the row's lit area carries the Earth's share f of the disk, so the geometrically lit area is
/// lit / f. None elsewhere, where shadow_area_m2 is the whole panel because no sunlight reaches it.
std::optional<double> self_shadow_area_m2(const TimeseriesRow& row);

/// A figure's mean, minimum and maximum over the day's steps that have it (none when none has).
struct DayRange {
  std::optional<double> mean, min, max;
};

/// A figure's count, sum, minimum and maximum over the steps added (those that have it).
struct DayExtent {
  long long count = 0;
  double sum = 0, min = 0, max = 0;
  void add(double v);
  void add(const std::optional<double>& v) {
    if (v) add(*v);
  }
  DayRange range() const;
};

/// Whether day `day` of the run is partial: the run's last step comes before the day's last one.
bool partial_day(const Scenario& scenario, long long day);

/// How many of the run's steps a day holds, and the first and last of them.
struct DaySteps {
  long long steps = 0;
  double first_t_s = 0, last_t_s = 0;
  void add_step(double t_s);
};

/// One day of one body face group (faces_daily.csv), each figure over the day's steps that have it.
struct FaceDayFigures {
  long long day = 0;
  size_t spacecraft = 0;
  size_t face = 0;  ///< index among the spacecraft's body-face receivers (faces.csv's order)
  long long steps = 0;
  bool partial_day = false;
  double first_t_s = 0, last_t_s = 0;  ///< the day's first and last step in the run
  DayRange sun_incidence_deg, lit_fraction;
  DayRange absorbed_flux_w_m2;  ///< none without optical properties
};

/// faces_daily.csv's aggregates, from faces.csv's rows as printed (RunSummary::add(FaceRow)).
class FaceDailyStats {
 public:
  /// `face_names`: per spacecraft its body face groups' names, in faces.csv's order.
  FaceDailyStats(const Scenario& scenario, std::vector<std::vector<std::string>> face_names);

  void add(const FaceRow& row);

  /// Every day so far, day by day, then spacecraft and face in faces.csv's order.
  std::vector<FaceDayFigures> days() const;

  /// faces_daily.csv's text, header first.
  std::string csv() const;

 private:
  struct Sums : DaySteps {
    DayExtent incidence, lit_fraction, absorbed_flux;
  };
  const Scenario* scenario_;
  std::vector<std::vector<std::string>> face_names_;
  std::vector<std::vector<std::vector<Sums>>> sums_;  // [spacecraft][face][day]
};

/// One day of one panel.
struct DayFigures {
  long long day = 0;
  size_t spacecraft = 0;
  size_t panel = 0;
  long long steps = 0;
  bool partial_day = false;         ///< the run does not cover the whole day (its first or last)
  std::optional<double> energy_wh;  ///< the trapezoid integral of power_w; none without an electrical layout
  DayRange power_w;                 ///< over the day's steps; none without an electrical layout
  double mean_lit_fraction = 0;     ///< over the day's steps (eclipse steps count as 0)
  double eclipse_time_s = 0;  ///< the spacecraft's: the trapezoid integral of 1 - sunlit_fraction
  double first_t_s = 0, last_t_s = 0;  ///< the day's first and last step in the run
  // What the per-day curves draw, each over the day's steps that have it.
  DayRange power_ideal_w;            ///< the lit area spread evenly; none without an electrical layout
  DayRange self_shadow_area_m2;      ///< self_shadow_area_m2(): none on a day the Sun is never in front
  DayRange lit_area_m2;
  DayRange sun_panel_incidence_deg;
  DayRange albedo_w_m2, earth_ir_w_m2;  ///< with earth_radiation
  DayRange temperature_c;               ///< a panel with a "thermal" key
};

class DailyStats {
 public:
  explicit DailyStats(const Scenario& scenario);

  /// A printed timeseries row and its step's trapezoid weight [s].
  void add(const TimeseriesRow& row, double weight_s);

  /// Every day so far, day by day, then spacecraft and panel in the scenario's order.
  std::vector<DayFigures> days() const;

  /// daily.csv's text, header first.
  std::string csv() const;

 private:
  using Extent = DayExtent;
  struct Sums : DaySteps {
    bool has_power = false;
    double energy_J = 0;
    double lit_sum = 0, eclipse_s = 0;
    Extent power, power_ideal, self_shadow, lit_area, incidence, albedo, earth_ir, temperature;
  };
  const Scenario* scenario_;
  std::vector<std::vector<std::vector<Sums>>> sums_;  // [spacecraft][panel][day]
};

}  // namespace umbra::internal
