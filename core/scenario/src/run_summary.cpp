#include "umbra/scenario/run_summary.hpp"

#include "internal/budget_stats.hpp"
#include "internal/daily_stats.hpp"
#include "internal/series_row.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/model/error.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace umbra {

namespace {

struct FaceTotals {
  double lit_fraction_sum = 0;
  double lit_time_s = 0;
  bool has_flux = false;
  double absorbed_J_m2 = 0;  // time integral of the absorbed flux
  double peak_absorbed_w_m2 = 0;
};

struct SrpTotals {
  bool any = false;
  double torque_Nms = 0;  // time integral of |torque|
  double peak_Nm = -1;
  std::string peak_utc;
  double peak_t_s = 0;
  bool inertial = true;
  Vec3 momentum_gcrf_Nms = Vec3::Zero();
};

struct PanelTotals {
  double lit_fraction_sum = 0;  // over all steps
  double min_lit_fraction = 1;
  long long sunlit_steps = 0;  // steps with the Sun up and in front, and the self-shadow alone over them
  double sunlit_lit_fraction_sum = 0;
  double min_sunlit_lit_fraction = 1;
  double lit_time_s = 0;           // time with some light on the panel
  double sun_behind_time_s = 0;    // time with the Sun up but behind the panel's plane
  double energy_J = 0;             // incident on the lit area
  double unshadowed_energy_J = 0;  // what the whole panel would get without self-shadow
  bool has_power = false;
  double electrical_energy_J = 0;        // delivered at the operating point (power.hpp)
  double ideal_electrical_energy_J = 0;  // the same with the lit area spread evenly (no mismatch)
};

struct SpacecraftTotals {
  std::vector<PanelTotals> panels;
  std::vector<FaceTotals> faces;
  SrpTotals srp;
  std::vector<Receiver> receivers;  // add_step(): the solver's, to print faces and SRP as RunFiles does
  std::vector<std::string> face_names;
  std::vector<double> face_areas;
  double sunlit_time_s = 0;
  long long steps = 0;
  std::vector<EclipseInterval> eclipses;
  bool in_eclipse = false;
  EclipseInterval open;  // the interval under way (in_eclipse)
  double last_t_s = 0;
  double last_sunlit = 1;
  bool any_step = false;
  std::optional<double> min_beta_deg, max_beta_deg;
  std::unique_ptr<SpacecraftTimeline> timeline;  // made at the first eclipse change, to refine it
};

// The interval under way, closed at its refined exit, or (exit none) at the run's last step.
EclipseInterval closed_eclipse(const SpacecraftTotals& tot, const std::optional<std::string>& exit_utc,
                               const std::optional<double>& exit_t_s) {
  EclipseInterval e = tot.open;
  e.exit_utc = exit_utc;
  e.exit_t_s = exit_t_s;
  e.ends_after_run = !exit_t_s.has_value();
  e.duration_s = exit_t_s.value_or(tot.last_t_s) - e.entry_t_s;
  e.umbra = e.min_sunlit_fraction <= 0.0;
  return e;
}

// The instant in (lo, hi] where `after` becomes true, to 1 ms: `after` is false at lo and true at
// hi (the two steps that bracket the change). Bisection needs no derivative of the shadow
// function, which is flat (0 or 1) outside the penumbra; 30 s takes 15 evaluations. The midpoint
// of the last bracket, rounded to the ms (as the UTC is printed), is within 1 ms of the change.
template <class After>
double refine_change(double lo, double hi, After after) {
  constexpr double kTolerance_s = 1e-3;
  while (hi - lo > kTolerance_s) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // no double between them
    (after(mid) ? hi : lo) = mid;
  }
  return std::round(0.5 * (lo + hi) * 1e3) / 1e3;
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

struct RunSummary::State {
  State(const Scenario& s, std::vector<std::vector<std::string>> face_names)
      : scenario(&s), budget(s), daily(s), face_daily(s, std::move(face_names)) {}
  const Scenario* scenario = nullptr;
  internal::BudgetStats budget;         // the Earth's light, the temperatures, the battery
  internal::DailyStats daily;           // daily.csv
  internal::FaceDailyStats face_daily;  // faces_daily.csv
  std::vector<SpacecraftTotals> totals;
  WorstStep worst;
  internal::CsvLine line;

  PanelPowerSummary power_summary(const PanelTotals& pt, const SpacecraftConfig& cfg) const {
    // Energy per day and per orbit: the run's energy scaled to those spans (the run's mean power
    // times the span), so a run of a few orbits or days reads directly.
    const double span_s = scenario->duration_s;
    const double wh = pt.electrical_energy_J / 3600.0, ideal_wh = pt.ideal_electrical_energy_J / 3600.0;
    const double period_s =
        cfg.orbit ? 2.0 * std::acos(-1.0) * std::sqrt(std::pow(cfg.orbit->a_m, 3) / kEarthMu_m3s2) : 0.0;
    PanelPowerSummary s;
    s.energy_Wh = wh;
    s.ideal_energy_Wh = ideal_wh;
    s.mismatch_loss_fraction = ideal_wh > 0 ? 1.0 - wh / ideal_wh : 0.0;
    if (span_s > 0) {
      s.mean_power_w = pt.electrical_energy_J / span_s;
      s.energy_per_day_Wh = wh * 86400.0 / span_s;
    }
    if (period_s > 0) s.orbit_period_s = period_s;
    if (span_s > 0 && period_s > 0) s.energy_per_orbit_Wh = wh * period_s / span_s;
    return s;
  }
};

RunSummary::RunSummary(const Scenario& scenario) {
  std::vector<SpacecraftTotals> totals;
  std::vector<std::vector<std::string>> face_names;
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    SpacecraftTotals t;
    t.panels.resize(sc.spacecraft.panels.size());
    t.receivers = make_receivers(sc.spacecraft);
    for (const Receiver& r : t.receivers) {
      if (r.kind != ReceiverKind::body_face) continue;
      t.face_names.push_back(r.name);
      t.face_areas.push_back(r.area_m2);
    }
    t.faces.resize(t.face_names.size());
    face_names.push_back(t.face_names);
    totals.push_back(std::move(t));
  }
  state_ = std::make_unique<State>(scenario, std::move(face_names));
  state_->totals = std::move(totals);
}

RunSummary::~RunSummary() = default;
RunSummary::RunSummary(RunSummary&&) noexcept = default;
RunSummary& RunSummary::operator=(RunSummary&&) noexcept = default;

const WorstStep& RunSummary::worst() const { return state_->worst; }

void RunSummary::add_step(size_t sc, const StepState& state, const Illumination& result) {
  const Scenario& s = *state_->scenario;
  const std::vector<Receiver>& receivers = state_->totals[sc].receivers;
  // Faces not solved would read as faces never lit: refuse rather than sum zeros.
  if (result.faces.size() != receivers.size())
    throw std::invalid_argument("RunSummary::add_step: the step was solved without faces (use run_options())");
  // Each row as RunFiles prints it, read back as RunFiles and resume read it.
  internal::print_step_rows(s, sc, receivers, state, result, false, state_->line,
                            [&](internal::RowFile file, size_t index, std::string_view line) {
                              const bool read =
                                  internal::add_printed_row(s, *this, file, line, sc, index).has_value();
                              UMBRA_CHECK(read);
                            });
}

namespace {

// Trapezoid weights: the run's ends stand for half a step each.
double step_weight_s(const Scenario& s, long long step) {
  const long long last = s.step_count() - 1;
  return last == 0 ? 0.0 : (step == 0 || step == last ? 0.5 : 1.0) * s.step_s;
}

}  // namespace

void RunSummary::add(const FaceRow& r) {
  const Scenario& s = *state_->scenario;
  const double dt = step_weight_s(s, r.step);
  state_->face_daily.add(r);
  FaceTotals& ft = state_->totals[r.spacecraft].faces[r.face];
  ft.lit_fraction_sum += r.lit_fraction;
  if (r.lit_area_m2 > 0) ft.lit_time_s += dt;
  if (r.absorbed_flux_w_m2) {
    ft.has_flux = true;
    ft.absorbed_J_m2 += *r.absorbed_flux_w_m2 * dt;
    ft.peak_absorbed_w_m2 = std::max(ft.peak_absorbed_w_m2, *r.absorbed_flux_w_m2);
  }
}

void RunSummary::add(const SrpRow& r) {
  const Scenario& s = *state_->scenario;
  const double dt = step_weight_s(s, r.step);
  SrpTotals& st = state_->totals[r.spacecraft].srp;
  st.any = true;
  const double magnitude = r.torque_body_Nm.norm();
  st.torque_Nms += magnitude * dt;
  if (magnitude > st.peak_Nm) {
    st.peak_Nm = magnitude;
    st.peak_utc = r.time_utc;
    st.peak_t_s = r.t_s;
  }
  if (r.torque_gcrf_Nm) {
    st.momentum_gcrf_Nms += *r.torque_gcrf_Nm * dt;
  } else {
    st.inertial = false;
  }
}

void RunSummary::add(const TimeseriesRow& r) {
  State& m = *state_;
  const Scenario& s = *m.scenario;
  const double dt = step_weight_s(s, r.step);
  SpacecraftTotals& tot = m.totals[r.spacecraft];
  const double area = s.spacecraft[r.spacecraft].spacecraft.panels[r.panel].area_m2();
  // irradiance = flux * cos(incidence) * sunlit fraction, so flux * cos = irradiance / sunlit.
  const double flux_cos = r.sunlit_fraction > 0 ? r.irradiance_w_m2 / r.sunlit_fraction : 0.0;

  m.budget.add(r);
  m.daily.add(r, dt);
  PanelTotals& pt = tot.panels[r.panel];
  pt.lit_fraction_sum += r.lit_fraction;
  pt.min_lit_fraction = std::min(pt.min_lit_fraction, r.lit_fraction);
  // Self-shadow is what the spacecraft's own parts hide of a panel facing the Sun: the Earth's
  // shadow is divided out (penumbra) or left out (umbra), and the Sun behind the panel is its own
  // figure, not a panel in shadow.
  const bool sun_in_front = r.incidence_deg < 90.0;
  if (r.sunlit_fraction > 0 && !sun_in_front) pt.sun_behind_time_s += dt;
  if (r.sunlit_fraction > 0 && sun_in_front) {
    const double self = std::min(1.0, r.lit_fraction / r.sunlit_fraction);
    ++pt.sunlit_steps;
    pt.sunlit_lit_fraction_sum += self;
    pt.min_sunlit_lit_fraction = std::min(pt.min_sunlit_lit_fraction, self);
  }
  if (r.lit_area_m2 > 0) pt.lit_time_s += dt;
  pt.energy_J += flux_cos * r.lit_area_m2 * dt;
  pt.unshadowed_energy_J += r.irradiance_w_m2 * area * dt;
  if (r.has_power) {
    pt.has_power = true;
    pt.electrical_energy_J += r.power_w * dt;
    pt.ideal_electrical_energy_J += r.power_ideal_w * dt;
  }
  const double shadow = 1.0 - r.lit_fraction;
  if (r.sunlit_fraction >= 1.0 && r.incidence_deg < 90.0 && shadow > m.worst.shadow_fraction) {
    m.worst = {r.step, r.spacecraft, r.panel, shadow};
  }
  if (r.panel != 0) return;

  // Per spacecraft, once a step. Eclipse intervals: the steps find the pair that brackets each
  // change (any of the solar disk hidden, all of it hidden), refine_change the instant between.
  ++tot.steps;
  tot.sunlit_time_s += dt * r.sunlit_fraction;
  if (r.beta_deg) {
    tot.min_beta_deg = std::min(tot.min_beta_deg.value_or(*r.beta_deg), *r.beta_deg);
    tot.max_beta_deg = std::max(tot.max_beta_deg.value_or(*r.beta_deg), *r.beta_deg);
  }
  const bool eclipsed = r.sunlit_fraction < 1.0, umbra = r.sunlit_fraction <= 0.0;
  const bool first = !tot.any_step;
  const bool was_eclipsed = !first && tot.last_sunlit < 1.0, was_umbra = !first && tot.last_sunlit <= 0.0;
  // The change lies between the previous step and this one.
  auto refine = [&](auto after) {
    if (!tot.timeline) tot.timeline = std::make_unique<SpacecraftTimeline>(s, r.spacecraft);
    const SpacecraftTimeline& tl = *tot.timeline;
    return refine_change(tot.last_t_s, r.t_s, [&](double t) { return after(tl.sunlit_fraction_at(t)); });
  };
  auto utc = [&](double t_s) { return (tot.timeline->start() + t_s).iso8601_utc(3); };
  if (eclipsed && !tot.in_eclipse) {
    tot.in_eclipse = true;
    tot.open = {};
    tot.open.starts_before_run = first;
    if (first) {
      tot.open.entry_utc = r.time_utc;
      tot.open.entry_t_s = r.t_s;
    } else {
      tot.open.entry_t_s = refine([](double f) { return f < 1.0; });
      tot.open.entry_utc = utc(tot.open.entry_t_s);
    }
  }
  if (umbra && !was_umbra && !first && !tot.open.umbra_entry_t_s) {
    tot.open.umbra_entry_t_s = refine([](double f) { return f <= 0.0; });
    tot.open.umbra_entry_utc = utc(*tot.open.umbra_entry_t_s);
  }
  if (!umbra && was_umbra) {
    tot.open.umbra_exit_t_s = refine([](double f) { return f > 0.0; });
    tot.open.umbra_exit_utc = utc(*tot.open.umbra_exit_t_s);
  }
  if (eclipsed) tot.open.min_sunlit_fraction = std::min(tot.open.min_sunlit_fraction, r.sunlit_fraction);
  if (!eclipsed && was_eclipsed) {
    const double exit_t_s = refine([](double f) { return f >= 1.0; });
    tot.eclipses.push_back(closed_eclipse(tot, utc(exit_t_s), exit_t_s));
    tot.in_eclipse = false;
  }
  tot.last_t_s = r.t_s;
  tot.last_sunlit = r.sunlit_fraction;
  tot.any_step = true;
}

void RunSummary::add(const PowerBudgetRow& r) { state_->budget.add(r); }

std::string RunSummary::daily_csv() const { return state_->daily.csv(); }
std::string RunSummary::faces_daily_csv() const { return state_->face_daily.csv(); }

CarriedState RunSummary::carried(size_t sc) const { return state_->budget.carried(sc); }

std::vector<SpacecraftSummary> RunSummary::spacecraft() const {
  const State& m = *state_;
  std::vector<SpacecraftSummary> out;
  for (size_t s = 0; s < m.totals.size(); ++s) {
    const SpacecraftTotals& tot = m.totals[s];
    // Still in shadow when the run ends: the interval has an entry but no exit.
    std::vector<EclipseInterval> eclipses = tot.eclipses;
    // Still in shadow when the run ends: the interval has an entry but no exit.
    if (tot.in_eclipse) eclipses.push_back(closed_eclipse(tot, std::nullopt, std::nullopt));
    const SpacecraftConfig& cfg = m.scenario->spacecraft[s];
    SpacecraftSummary sc;
    sc.name = cfg.name;
    sc.steps = tot.steps;
    sc.sunlit_time_s = tot.sunlit_time_s;
    sc.eclipse_intervals = std::move(eclipses);
    for (const EclipseInterval& e : sc.eclipse_intervals) sc.eclipse_total_s += e.duration_s;
    sc.min_beta_deg = tot.min_beta_deg;
    sc.max_beta_deg = tot.max_beta_deg;
    for (size_t i = 0; i < tot.panels.size(); ++i) {
      const PanelTotals& pt = tot.panels[i];
      PanelSummary p;
      p.name = cfg.spacecraft.panels[i].name;
      p.mean_lit_fraction = tot.steps ? pt.lit_fraction_sum / static_cast<double>(tot.steps) : 0.0;
      p.min_lit_fraction = pt.min_lit_fraction;
      p.lit_time_s = pt.lit_time_s;
      p.sun_behind_time_s = pt.sun_behind_time_s;
      p.incident_energy_Wh = pt.energy_J / 3600.0;
      p.unshadowed_energy_Wh = pt.unshadowed_energy_J / 3600.0;
      if (pt.unshadowed_energy_J > 0) p.energy_weighted_lit_fraction = pt.energy_J / pt.unshadowed_energy_J;
      if (pt.sunlit_steps > 0) {
        p.mean_lit_fraction_sunlit = pt.sunlit_lit_fraction_sum / static_cast<double>(pt.sunlit_steps);
        p.min_lit_fraction_sunlit = pt.min_sunlit_lit_fraction;
      }
      if (pt.has_power) p.power = m.power_summary(pt, cfg);
      sc.panels.push_back(std::move(p));
    }
    const double span_s = m.scenario->duration_s;
    for (size_t f = 0; f < tot.faces.size(); ++f) {
      const FaceTotals& ft = tot.faces[f];
      FaceSummary face;
      face.name = tot.face_names[f];
      face.area_m2 = tot.face_areas[f];
      face.lit_time_s = ft.lit_time_s;
      face.mean_lit_fraction = tot.steps ? ft.lit_fraction_sum / static_cast<double>(tot.steps) : 0.0;
      if (ft.has_flux) {
        // A run of one instant has no span to average over: its one value is the mean.
        face.mean_absorbed_flux_w_m2 = span_s > 0 ? ft.absorbed_J_m2 / span_s : ft.peak_absorbed_w_m2;
        face.peak_absorbed_flux_w_m2 = ft.peak_absorbed_w_m2;
      }
      sc.faces.push_back(std::move(face));
    }
    if (tot.srp.any) {
      SrpSummary srp;
      srp.mean_torque_Nm = span_s > 0 ? tot.srp.torque_Nms / span_s : tot.srp.peak_Nm;
      srp.peak_torque_Nm = tot.srp.peak_Nm;
      srp.peak_utc = tot.srp.peak_utc;
      srp.peak_t_s = tot.srp.peak_t_s;
      if (tot.srp.inertial) srp.momentum_gcrf_Nms = tot.srp.momentum_gcrf_Nms;
      sc.srp = srp;
    }
    m.budget.fill(s, sc);
    out.push_back(std::move(sc));
  }
  return out;
}

namespace {

nlohmann::json earth_figures_json(const EarthLightFigures& f) {
  return {{"mean_albedo_w_m2", f.mean_albedo_w_m2},
          {"peak_albedo_w_m2", f.peak_albedo_w_m2},
          {"mean_earth_ir_w_m2", f.mean_earth_ir_w_m2},
          {"peak_earth_ir_w_m2", f.peak_earth_ir_w_m2}};
}

nlohmann::json earth_json(const EarthLightSummary& e) {
  nlohmann::json j = earth_figures_json(e.run);
  nlohmann::json orbits = nlohmann::json::array();
  for (size_t k = 0; k < e.orbits.size(); ++k) {
    orbits.push_back(earth_figures_json(e.orbits[k]));
    orbits.back()["orbit"] = k;
  }
  j["orbits"] = std::move(orbits);
  return j;
}

nlohmann::json battery_json(const BatterySummary& b) {
  nlohmann::json orbits = nlohmann::json::array();
  for (const OrbitPowerBudget& o : b.orbits) {
    orbits.push_back({{"orbit", o.orbit},
                      {"t_begin_s", o.t_begin_s},
                      {"t_end_s", o.t_end_s},
                      {"complete", o.complete},
                      {"min_soc", o.soc_min},
                      {"min_soc_t_s", o.t_soc_min_s},
                      {"depth_of_discharge", o.depth_of_discharge},
                      {"bus_energy_Wh", o.bus_energy_wh},
                      {"load_energy_Wh", o.load_energy_wh},
                      {"margin_Wh", o.margin_wh},
                      {"shunt_energy_Wh", o.shunt_energy_wh},
                      {"unmet_energy_Wh", o.unmet_energy_wh}});
  }
  return {{"min_soc", b.min_soc},
          {"min_soc_t_s", b.t_min_soc_s},
          {"min_soc_utc", b.min_soc_utc.empty() ? nlohmann::json(nullptr) : nlohmann::json(b.min_soc_utc)},
          {"max_depth_of_discharge", b.max_depth_of_discharge},
          {"first_below_min_soc_t_s", optional_number(b.first_below_min_soc_s)},
          {"orbits", std::move(orbits)}};
}

}  // namespace

std::string RunSummary::json(const RunInfo& info) const {
  const Scenario& s = *state_->scenario;
  nlohmann::json spacecraft = nlohmann::json::array();
  for (const SpacecraftSummary& sc : this->spacecraft()) {
    nlohmann::json eclipses = nlohmann::json::array();
    for (const EclipseInterval& e : sc.eclipse_intervals) {
      const auto text = [](const std::optional<std::string>& v) {
        return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
      };
      eclipses.push_back({{"entry_utc", e.entry_utc},
                          {"exit_utc", text(e.exit_utc)},
                          {"entry_t_s", e.entry_t_s},
                          {"exit_t_s", optional_number(e.exit_t_s)},
                          {"duration_s", e.duration_s},
                          {"starts_before_run", e.starts_before_run},
                          {"ends_after_run", e.ends_after_run},
                          {"umbra", e.umbra},
                          {"umbra_entry_utc", text(e.umbra_entry_utc)},
                          {"umbra_exit_utc", text(e.umbra_exit_utc)},
                          {"umbra_entry_t_s", optional_number(e.umbra_entry_t_s)},
                          {"umbra_exit_t_s", optional_number(e.umbra_exit_t_s)},
                          {"min_sunlit_fraction", e.min_sunlit_fraction}});
    }
    nlohmann::json panels = nlohmann::json::array();
    for (const PanelSummary& p : sc.panels) {
      panels.push_back({
          {"name", p.name},
          {"mean_lit_fraction", p.mean_lit_fraction},
          {"min_lit_fraction", p.min_lit_fraction},
          {"lit_time_s", p.lit_time_s},
          {"incident_energy_Wh", p.incident_energy_Wh},
          {"unshadowed_energy_Wh", p.unshadowed_energy_Wh},
          {"energy_weighted_lit_fraction", optional_number(p.energy_weighted_lit_fraction)},
          {"mean_lit_fraction_sunlit", optional_number(p.mean_lit_fraction_sunlit)},
          {"min_lit_fraction_sunlit", optional_number(p.min_lit_fraction_sunlit)},
          {"sun_behind_time_s", p.sun_behind_time_s},
      });
      if (p.power) {
        const PanelPowerSummary& w = *p.power;
        panels.back()["power"] = {
            {"energy_Wh", w.energy_Wh},
            {"ideal_energy_Wh", w.ideal_energy_Wh},
            {"mismatch_loss_fraction", w.mismatch_loss_fraction},
            {"mean_power_w", optional_number(w.mean_power_w)},
            {"energy_per_day_Wh", optional_number(w.energy_per_day_Wh)},
            {"orbit_period_s", optional_number(w.orbit_period_s)},
            {"energy_per_orbit_Wh", optional_number(w.energy_per_orbit_Wh)},
        };
      }
      if (p.earth) panels.back()["earth_radiation"] = earth_json(*p.earth);
      if (p.min_temperature_c) {
        panels.back()["temperature_c"] = {{"min", *p.min_temperature_c}, {"max", *p.max_temperature_c}};
      }
    }
    nlohmann::json faces = nlohmann::json::array();
    for (const FaceSummary& f : sc.faces) {
      faces.push_back({{"name", f.name},
                       {"area_m2", f.area_m2},
                       {"lit_time_s", f.lit_time_s},
                       {"mean_lit_fraction", f.mean_lit_fraction},
                       {"mean_absorbed_flux_w_m2", optional_number(f.mean_absorbed_flux_w_m2)},
                       {"peak_absorbed_flux_w_m2", optional_number(f.peak_absorbed_flux_w_m2)}});
    }
    spacecraft.push_back({{"name", sc.name},
                          {"steps", sc.steps},
                          {"sunlit_time_s", sc.sunlit_time_s},
                          {"eclipse_intervals", std::move(eclipses)},
                          {"eclipse_total_s", sc.eclipse_total_s},
                          {"panels", std::move(panels)},
                          {"faces", std::move(faces)},
                          {"min_beta_deg", optional_number(sc.min_beta_deg)},
                          {"max_beta_deg", optional_number(sc.max_beta_deg)}});
    if (sc.srp) {
      nlohmann::json momentum = nullptr;
      if (sc.srp->momentum_gcrf_Nms) {
        const Vec3& h = *sc.srp->momentum_gcrf_Nms;
        momentum = {{"gcrf_Nms", {h.x(), h.y(), h.z()}}, {"magnitude_Nms", h.norm()}};
      }
      spacecraft.back()["srp"] = {{"mean_torque_Nm", sc.srp->mean_torque_Nm},
                                  {"peak_torque_Nm", sc.srp->peak_torque_Nm},
                                  {"peak_torque_utc", sc.srp->peak_utc},
                                  {"peak_torque_t_s", sc.srp->peak_t_s},
                                  {"momentum", std::move(momentum)}};
    }
    if (sc.battery) spacecraft.back()["battery"] = battery_json(*sc.battery);
  }
  nlohmann::json summary = {
      {"scenario", s.name},
      {"epoch_utc", s.epoch ? nlohmann::json(s.epoch->iso8601_utc(3)) : nlohmann::json(nullptr)},
      {"duration_s", s.duration_s},
      {"step_s", s.step_s},
      {"steps", s.step_count()},
      {"sun_model", std::string(to_string(s.sun.model))},
      {"solar_flux_1au_W_m2", kSolarFluxAt1Au_W_m2},
      {"spacecraft", std::move(spacecraft)},
      {"method", std::string(to_string(info.method))},
      {"source", info.source},
      {"run_seconds", info.run_seconds},
  };
  return summary.dump(2) + "\n";
}

}  // namespace umbra
