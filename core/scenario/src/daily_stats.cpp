#include "internal/daily_stats.hpp"

#include "internal/series_row.hpp"

#include <algorithm>
#include <cmath>

namespace umbra::internal {

bool writes_daily(const Scenario& scenario) { return !scenario.sun.fixed() && scenario.duration_s > kDayS; }

std::optional<double> self_shadow_area_m2(const TimeseriesRow& r) {
  const double f = r.sunlit_fraction;
  if (!(f > 0.0 && r.incidence_deg < 90.0)) return std::nullopt;
  if (f >= 1.0) return r.shadow_area_m2;  // the row's own value, not recomputed: exact
  const double area = r.shadow_area_m2 + r.lit_area_m2;
  return std::clamp(area - r.lit_area_m2 / f, 0.0, area);
}

void DayExtent::add(double v) {
  min = count > 0 ? std::min(min, v) : v;
  max = count > 0 ? std::max(max, v) : v;
  sum += v;
  ++count;
}

DayRange DayExtent::range() const {
  if (count == 0) return {};
  return {sum / static_cast<double>(count), min, max};
}

bool partial_day(const Scenario& s, long long day) {
  // Whole when the day's last step is in the run (its steps are every step of the day).
  const double last_t_s = static_cast<double>(s.step_count() - 1) * s.step_s;
  return last_t_s < (static_cast<double>(day) + 1.0) * kDayS - s.step_s;
}

void DaySteps::add_step(double t_s) {
  first_t_s = steps > 0 ? std::min(first_t_s, t_s) : t_s;
  last_t_s = steps > 0 ? std::max(last_t_s, t_s) : t_s;
  ++steps;
}

namespace {

// The sums of the day of a step at t_s among one panel's or face's days, made when the day is new.
template <class Sums>
Sums& day_sums(std::vector<Sums>& days, double t_s) {
  const size_t day = static_cast<size_t>(std::max(0.0, std::floor(t_s / kDayS)));
  if (days.size() <= day) days.resize(day + 1);
  return days[day];
}

// Calls visit(day, spacecraft, item, sums) for every day of every panel or face that has steps, day
// by day, then spacecraft and item in their order: the rows' order of daily.csv and faces_daily.csv.
template <class Sums, class Visit>
void for_each_day(const std::vector<std::vector<std::vector<Sums>>>& sums, const Visit& visit) {
  size_t count = 0;
  for (const auto& items : sums) {
    for (const auto& days : items) count = std::max(count, days.size());
  }
  for (size_t day = 0; day < count; ++day) {
    for (size_t sc = 0; sc < sums.size(); ++sc) {
      for (size_t item = 0; item < sums[sc].size(); ++item) {
        if (day < sums[sc][item].size() && sums[sc][item][day].steps > 0)
          visit(static_cast<long long>(day), sc, item, sums[sc][item][day]);
      }
    }
  }
}

// The first instant of day `day` in UTC, or empty for a run without an epoch.
std::string day_start_utc(const Scenario& s, long long day) {
  return s.epoch ? (*s.epoch + static_cast<double>(day) * kDayS).iso8601_utc(3) : std::string();
}

}  // namespace

DailyStats::DailyStats(const Scenario& scenario) : scenario_(&scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) sums_.emplace_back(sc.spacecraft.panels.size());
}

void DailyStats::add(const TimeseriesRow& r, double weight_s) {
  Sums& d = day_sums(sums_[r.spacecraft][r.panel], r.t_s);
  if (r.has_power) {
    d.has_power = true;
    d.power.add(r.power_w);
    d.power_ideal.add(r.power_ideal_w);
    d.energy_J += r.power_w * weight_s;
  }
  d.add_step(r.t_s);
  d.lit_sum += r.lit_fraction;
  d.eclipse_s += (1.0 - r.sunlit_fraction) * weight_s;
  d.self_shadow.add(self_shadow_area_m2(r));
  d.lit_area.add(r.lit_area_m2);
  d.incidence.add(r.incidence_deg);
  d.albedo.add(r.albedo_w_m2);
  d.earth_ir.add(r.earth_ir_w_m2);
  d.temperature.add(r.temperature_c);
}

std::vector<DayFigures> DailyStats::days() const {
  std::vector<DayFigures> out;
  for_each_day(sums_, [&](long long day, size_t sc, size_t p, const Sums& d) {
    DayFigures f;
    f.day = day;
    f.spacecraft = sc;
    f.panel = p;
    f.steps = d.steps;
    f.partial_day = partial_day(*scenario_, day);
    if (d.has_power) f.energy_wh = d.energy_J / 3600.0;
    f.power_w = d.power.range();
    f.mean_lit_fraction = d.lit_sum / static_cast<double>(d.steps);
    f.eclipse_time_s = d.eclipse_s;
    f.first_t_s = d.first_t_s;
    f.last_t_s = d.last_t_s;
    f.power_ideal_w = d.power_ideal.range();
    f.self_shadow_area_m2 = d.self_shadow.range();
    f.lit_area_m2 = d.lit_area.range();
    f.sun_panel_incidence_deg = d.incidence.range();
    f.albedo_w_m2 = d.albedo.range();
    f.earth_ir_w_m2 = d.earth_ir.range();
    f.temperature_c = d.temperature.range();
    out.push_back(f);
  });
  return out;
}

std::string DailyStats::csv() const {
  const Scenario& s = *scenario_;
  const auto& schema = daily_schema(s);
  std::string text = schema.header();
  CsvLine line;
  for (const DayFigures& f : days()) {
    const SpacecraftConfig& sc = s.spacecraft[f.spacecraft];
    schema.print(line, {day_start_utc(s, f.day), sc.name, sc.spacecraft.panels[f.panel].name, f});
    text.append(line.fields());
    text.push_back('\n');
  }
  return text;
}

FaceDailyStats::FaceDailyStats(const Scenario& scenario, std::vector<std::vector<std::string>> face_names)
    : scenario_(&scenario), face_names_(std::move(face_names)) {
  for (const auto& names : face_names_) sums_.emplace_back(names.size());
}

void FaceDailyStats::add(const FaceRow& r) {
  Sums& d = day_sums(sums_[r.spacecraft][r.face], r.t_s);
  d.add_step(r.t_s);
  d.incidence.add(r.sun_incidence_deg);
  d.lit_fraction.add(r.lit_fraction);
  d.absorbed_flux.add(r.absorbed_flux_w_m2);
}

std::vector<FaceDayFigures> FaceDailyStats::days() const {
  std::vector<FaceDayFigures> out;
  for_each_day(sums_, [&](long long day, size_t sc, size_t face, const Sums& d) {
    FaceDayFigures f;
    f.day = day;
    f.spacecraft = sc;
    f.face = face;
    f.steps = d.steps;
    f.partial_day = partial_day(*scenario_, day);
    f.first_t_s = d.first_t_s;
    f.last_t_s = d.last_t_s;
    f.sun_incidence_deg = d.incidence.range();
    f.lit_fraction = d.lit_fraction.range();
    f.absorbed_flux_w_m2 = d.absorbed_flux.range();
    out.push_back(f);
  });
  return out;
}

std::string FaceDailyStats::csv() const {
  const Scenario& s = *scenario_;
  const auto& schema = face_daily_schema();
  std::string text = schema.header();
  CsvLine line;
  for (const FaceDayFigures& f : days()) {
    schema.print(line, {day_start_utc(s, f.day), s.spacecraft[f.spacecraft].name, face_names_[f.spacecraft][f.face], f});
    text.append(line.fields());
    text.push_back('\n');
  }
  return text;
}

}  // namespace umbra::internal
