#pragma once
// RunSummary's figures of the Earth's light, the panels' temperatures and the battery (issue 27),
// built like the others from the rows as printed: timeseries.csv's albedo_w_m2, earth_ir_w_m2 and
// temperature_c, power_budget.csv's array power and state of charge. The battery's step is
// integrated again from the previous row's state of charge and the row's array power (both printed
// to round-trip, so it is the run's step bit for bit) into a PowerBudgetSummary, which gives the
// per-orbit figures without printing them per step. The last values read are the carried state a
// resumed run continues from.

#include "umbra/scenario/run_summary.hpp"

#include <vector>

namespace umbra::internal {

/// Orbit k of a step starting at t_s: floor(t_s / period), 0 without a period.
int orbit_of(double t_s, double period_s);

/// The Keplerian period of a spacecraft's orbit [s]; 0 without Keplerian elements.
double orbit_period_s(const SpacecraftConfig& sc);

class BudgetStats {
 public:
  explicit BudgetStats(const Scenario& scenario);

  void add(const TimeseriesRow& row);
  void add(const PowerBudgetRow& row);

  CarriedState carried(size_t sc) const;
  /// Fills the panels' `earth` and temperature figures and the spacecraft's `battery`.
  void fill(size_t sc, SpacecraftSummary& out) const;

 private:
  struct Sums {
    double albedo = 0, albedo_peak = 0, ir = 0, ir_peak = 0;
    long long steps = 0;
    void add(double a, double i);
    EarthLightFigures figures() const;
  };
  struct Panel {
    Sums run;
    std::vector<Sums> orbits;
    bool earth = false;
    std::optional<double> temperature_c;  ///< the last row's
    std::optional<double> min_c, max_c;
  };
  struct Craft {
    double period_s = 0;
    std::vector<Panel> panels;
    std::optional<PowerBudgetSummary> battery;
    std::optional<double> soc;  ///< the last row's
  };
  const Scenario* scenario_;
  std::vector<Craft> craft_;
};

}  // namespace umbra::internal
