#pragma once
// RunSummary's daily aggregates (daily.csv, issue 28 item 18): per day of the run, spacecraft and
// panel the electrical energy, the mean, minimum and maximum power, the mean lit fraction and the
// eclipse time, built like the other figures from the timeseries rows as printed, so a resumed run
// rebuilds them from its partial file. Day d holds the steps with floor(t_s / 86400) = d.

#include "umbra/scenario/run_summary.hpp"

#include <optional>
#include <string>
#include <vector>

namespace umbra::internal {

inline constexpr double kDayS = 86400.0;

/// A run writes daily.csv when it is longer than one day (and has a time: not a fixed Sun).
bool writes_daily(const Scenario& scenario);

/// One day of one panel.
struct DayFigures {
  long long day = 0;
  size_t spacecraft = 0;
  size_t panel = 0;
  long long steps = 0;
  bool partial_day = false;         ///< the run does not cover the whole day (its first or last)
  std::optional<double> energy_wh;  ///< the trapezoid integral of power_w; none without an electrical layout
  std::optional<double> mean_power_w, min_power_w, max_power_w;  ///< over the day's steps
  double mean_lit_fraction = 0;                                  ///< over the day's steps (eclipse steps count as 0)
  double eclipse_time_s = 0;  ///< the spacecraft's: the trapezoid integral of 1 - sunlit_fraction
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
  struct Sums {
    long long steps = 0;
    bool has_power = false;
    double energy_J = 0, power_sum = 0, power_min = 0, power_max = 0;
    double lit_sum = 0, eclipse_s = 0;
  };
  const Scenario* scenario_;
  std::vector<std::vector<std::vector<Sums>>> sums_;  // [spacecraft][panel][day]
};

}  // namespace umbra::internal
