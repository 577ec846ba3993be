#include "internal/series_row.hpp"

#include "umbra/flight/orbit.hpp"
#include "umbra/model/earth_absorption.hpp"
#include "umbra/model/error.hpp"
#include "umbra/scenario/panel_power.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace umbra::internal {

CsvLine& CsvLine::number(double v, Format format) {
  separator();
  char buf[352];  // %.12f of the largest double is 309 digits + 13
  const auto r = format.precision < 0 ? std::to_chars(buf, buf + sizeof buf, v)
                                      : std::to_chars(buf, buf + sizeof buf, v, format.style, format.precision);
  UMBRA_CHECK(r.ec == std::errc());
  text_.append(buf, r.ptr);
  return *this;
}

CsvLine& CsvLine::integer(size_t v) {
  separator();
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  text_.append(buf, r.ptr);
  return *this;
}

CsvLine& CsvLine::value(const Value& v, Format format) {
  if (const double* x = std::get_if<double>(&v)) return number(*x, format);
  if (const std::string_view* s = std::get_if<std::string_view>(&v)) return text(*s);
  if (const size_t* i = std::get_if<size_t>(&v)) return integer(*i);
  return text("");
}

double read_number(std::string_view field) {
  // from_chars reads what to_chars wrote (inf and nan included) to the same double, as strtod would.
  double v = 0;
  if (std::from_chars(field.data(), field.data() + field.size(), v).ec != std::errc()) return 0;
  return v;
}

namespace {

double deg(double rad) { return rad * kRadToDeg; }

// What a fixed Sun cannot say (no time, no orbit, no inertial frame) is an empty field.
template <class Source>
Value inertial(const Source& s, double v) {
  return s.utc.empty() ? Value() : Value(v);
}

// The panel's power at the operating point and evenly lit; none without an electrical layout.
const PanelPower* power(const SeriesSource& s, const std::vector<std::optional<PanelPower>>& of) {
  const size_t i = s.panel;
  const StepState& st = s.state;
  const bool has = i < st.power.size() && st.power[i] && i < st.power_ideal.size() && st.power_ideal[i];
  return has ? &*of[i] : nullptr;
}

Value power_w(const SeriesSource& s, const std::vector<std::optional<PanelPower>>& of) {
  const PanelPower* p = power(s, of);
  return p ? Value(p->power_w) : Value();
}

// An SRP figure in GCRF: none for a fixed Sun; the acceleration also none without a mass.
Value srp_gcrf(const SrpSource& s, double v) { return s.srp.inertial ? Value(v) : Value(); }
Value srp_acceleration(const SrpSource& s, int k) {
  const std::optional<Vec3>& a = s.srp.acceleration_gcrf_m_s2;
  return s.srp.inertial && a ? Value((*a)[k]) : Value();
}

// GCRF torque of an srp.csv row, present when its fields are.
Vec3& torque_gcrf(SrpRow& r) {
  if (!r.torque_gcrf_Nm) r.torque_gcrf_Nm = Vec3::Zero();
  return *r.torque_gcrf_Nm;
}

template <int K>
void read_torque_gcrf(std::string_view f, SrpRow& r) {
  if (!f.empty()) torque_gcrf(r)[K] = read_number(f);
}

template <int K>
void read_torque_body(std::string_view f, SrpRow& r) {
  r.torque_body_Nm[K] = read_number(f);
}

}  // namespace

// timeseries.csv: one row per (step, spacecraft, panel). A new column is one line here (and its
// reader, when the statistics need it, one field of TimeseriesRow); its name says its unit. The
// columns of the Earth's light and the temperature come only with their scenario keys.
namespace {

std::vector<RowSchema<SeriesSource, TimeseriesRow>::Column> series_columns(bool earth, bool thermal, bool optional) {
  using S = SeriesSource;
  using R = TimeseriesRow;
  std::vector<RowSchema<S, R>::Column> columns({
      {"time_utc", kText, [](const S& s) -> Value { return s.utc; }, into<&R::time_utc>},
      {"t_s", fixed(3), [](const S& s) -> Value { return s.state.t_s; }, into<&R::t_s>},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"panel", kText, [](const S& s) -> Value { return s.result.name; }},
      {"sunlit_fraction", general(9), [](const S& s) -> Value { return s.state.body.sunlit_fraction; },
       into<&R::sunlit_fraction>},
      {"sun_gcrf_x", general(12), [](const S& s) { return inertial(s, s.state.sun_gcrf.x()); }},
      {"sun_gcrf_y", general(12), [](const S& s) { return inertial(s, s.state.sun_gcrf.y()); }},
      {"sun_gcrf_z", general(12), [](const S& s) { return inertial(s, s.state.sun_gcrf.z()); }},
      {"sc_gcrf_x_m", fixed(6), [](const S& s) { return inertial(s, s.state.sc_gcrf.r_m.x()); }},
      {"sc_gcrf_y_m", fixed(6), [](const S& s) { return inertial(s, s.state.sc_gcrf.r_m.y()); }},
      {"sc_gcrf_z_m", fixed(6), [](const S& s) { return inertial(s, s.state.sc_gcrf.r_m.z()); }},
      {"sun_body_x", general(12), [](const S& s) -> Value { return s.state.body.sun_body.x(); }},
      {"sun_body_y", general(12), [](const S& s) -> Value { return s.state.body.sun_body.y(); }},
      {"sun_body_z", general(12), [](const S& s) -> Value { return s.state.body.sun_body.z(); }},
      {"sun_panel_incidence_deg", general(9), [](const S& s) -> Value { return deg(s.result.incidence_rad); },
       into<&R::incidence_deg>},
      {"hinge_deg", general(9), [](const S& s) -> Value { return deg(s.state.hinges[s.panel].angle_rad); }},
      {"hinge2_deg", general(9), [](const S& s) -> Value { return deg(s.state.hinges[s.panel].angle2_rad); }},
      {"shadow_area_m2", general(9), [](const S& s) -> Value { return s.result.shadow_area_m2; },
       into<&R::shadow_area_m2>},
      {"lit_area_m2", general(9), [](const S& s) -> Value { return s.result.lit_area_m2; }, into<&R::lit_area_m2>},
      {"lit_fraction", general(9), [](const S& s) -> Value { return s.result.lit_fraction; }, into<&R::lit_fraction>},
      {"irradiance_w_m2", general(9),
       [](const S& s) -> Value { return panel_irradiance_w_m2(s.state, s.result); }, into<&R::irradiance_w_m2>},
      {"power_w", general(9), [](const S& s) { return power_w(s, s.state.power); },
       [](std::string_view f, R& r) {
         r.has_power = !f.empty();
         r.power_w = read_number(f);
       }},
      {"power_ideal_w", general(9), [](const S& s) { return power_w(s, s.state.power_ideal); },
       [](std::string_view f, R& r) { r.power_ideal_w = read_number(f); }},
  });
  // The Earth's light on the front, mean over it (the spacecraft's shadows included).
  if (earth) {
    columns.push_back({"albedo_w_m2", general(9), [](const S& s) -> Value { return s.result.earth_front.solar_w_m2; },
                       into<&R::albedo_w_m2>});
    columns.push_back({"earth_ir_w_m2", general(9),
                       [](const S& s) -> Value { return s.result.earth_front.infrared_w_m2; },
                       into<&R::earth_ir_w_m2>});
  }
  // The plate's temperature at the end of the step, printed to round-trip (resume continues from
  // it); empty for a panel without a "thermal" key.
  if (thermal) {
    columns.push_back({"temperature_c", kRoundTrip,
                       [](const S& s) {
                         const auto& t = s.state.temperature_c;
                         return s.panel < t.size() && t[s.panel] ? Value(*t[s.panel]) : Value();
                       },
                       into<&R::temperature_c>});
  }
  // The orbit's beta angle, the Sun's elevation above the orbit plane (beta_angle, orbit.hpp): the
  // same for every panel of the spacecraft; empty for a fixed Sun. Optional, so the default table is
  // what it was before it; the summary's range reads it from the partial file.
  if (optional) {
    RowSchema<S, R>::Column beta{
        "beta_deg", general(9),
        [](const S& s) {
          return inertial(s, deg(beta_angle(s.state.sc_gcrf.r_m, s.state.sc_gcrf.v_mps, s.state.sun_gcrf)));
        },
        into<&R::beta_deg>};
    beta.optional = true;
    columns.push_back(beta);
  }
  return columns;
}

bool any_thermal(const Scenario& scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
      if (sc.thermal_of(i)) return true;
    }
  }
  return false;
}

}  // namespace

namespace {

const RowSchema<SeriesSource, TimeseriesRow>& series_schema(const Scenario& scenario, bool optional) {
  using Schema = RowSchema<SeriesSource, TimeseriesRow>;
  static const std::array<Schema, 8> schemas{
      Schema(series_columns(false, false, false)), Schema(series_columns(true, false, false)),
      Schema(series_columns(false, true, false)),  Schema(series_columns(true, true, false)),
      Schema(series_columns(false, false, true)),  Schema(series_columns(true, false, true)),
      Schema(series_columns(false, true, true)),   Schema(series_columns(true, true, true))};
  const bool e = scenario.earth_radiation.has_value(), t = any_thermal(scenario);
  return schemas[(e ? 1 : 0) + (t ? 2 : 0) + (optional ? 4 : 0)];
}

}  // namespace

const RowSchema<SeriesSource, TimeseriesRow>& series_schema(const Scenario& scenario) {
  return series_schema(scenario, true);
}

const RowSchema<SeriesSource, TimeseriesRow>& default_series_schema(const Scenario& scenario) {
  return series_schema(scenario, false);
}

// power_budget.csv: one row per (step, spacecraft with a power_system): the step's means [W] and
// the state of charge at its end. The array power and the state of charge round-trip, so the
// statistics integrate the step again exactly and a resumed run continues from the last one.
const RowSchema<BudgetSource, PowerBudgetRow>& budget_schema() {
  using S = BudgetSource;
  using R = PowerBudgetRow;
  static const RowSchema<S, R> schema({
      {"time_utc", kText, [](const S& s) -> Value { return s.utc; }, into<&R::time_utc>},
      {"t_s", fixed(3), [](const S& s) -> Value { return s.state.t_s; }, into<&R::t_s>},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"array_power_w", kRoundTrip, [](const S& s) -> Value { return s.step.array_power_w; }, into<&R::array_power_w>},
      {"bus_power_w", general(9), [](const S& s) -> Value { return s.step.bus_power_w; }},
      {"load_w", general(9), [](const S& s) -> Value { return s.step.load_w; }},
      {"battery_power_w", general(9), [](const S& s) -> Value { return s.step.battery_power_w; }},
      {"shunt_w", general(9), [](const S& s) -> Value { return s.step.shunt_w; }},
      {"unmet_w", general(9), [](const S& s) -> Value { return s.step.unmet_w; }},
      {"soc", kRoundTrip, [](const S& s) -> Value { return s.step.soc_end; }, into<&R::soc>},
  });
  return schema;
}



// faces.csv: one row per (step, spacecraft, body face group); with earth_radiation also the Earth's
// light each face absorbs.
namespace {

std::vector<RowSchema<FaceSource, FaceRow>::Column> face_columns(bool earth) {
  using S = FaceSource;
  using R = FaceRow;
  std::vector<RowSchema<S, R>::Column> columns({
      {"time_utc", kText, [](const S& s) -> Value { return s.utc; }, into<&R::time_utc>},
      {"t_s", fixed(3), [](const S& s) -> Value { return s.state.t_s; }, into<&R::t_s>},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"face", kText, [](const S& s) -> Value { return s.face.name; }},
      {"area_m2", general(9), [](const S& s) -> Value { return s.face.area_m2; }},
      {"sun_incidence_deg", general(9), [](const S& s) -> Value { return deg(s.face.incidence_rad); },
       into<&R::sun_incidence_deg>},
      {"lit_area_m2", general(9), [](const S& s) -> Value { return s.face.lit_area_m2; }, into<&R::lit_area_m2>},
      {"lit_fraction", general(9), [](const S& s) -> Value { return s.face.lit_fraction; }, into<&R::lit_fraction>},
      // No optical properties: no absorbed flux (an invented absorptance would be an invented heat load).
      {"absorbed_flux_w_m2", general(9),
       [](const S& s) {
         return s.optical ? Value(absorbed_flux_w_m2(s.face, *s.optical, solar_flux_w_m2(s.state))) : Value();
       },
       into<&R::absorbed_flux_w_m2>},
  });
  // model/earth_absorption.hpp: empty without optical properties, the IR also without an emissivity.
  if (earth) {
    columns.push_back({"absorbed_albedo_w_m2", general(9), [](const S& s) {
                         return s.optical ? Value(absorbed_earth_light(s.face, *s.optical).albedo_w_m2) : Value();
                       }});
    columns.push_back({"absorbed_earth_ir_w_m2", general(9), [](const S& s) {
                         const auto ir = s.optical ? absorbed_earth_light(s.face, *s.optical).infrared_w_m2
                                                   : std::optional<double>();
                         return ir ? Value(*ir) : Value();
                       }});
  }
  return columns;
}

}  // namespace

const RowSchema<FaceSource, FaceRow>& face_schema(const Scenario& scenario) {
  static const RowSchema<FaceSource, FaceRow> plain(face_columns(false)), earth(face_columns(true));
  return scenario.earth_radiation ? earth : plain;
}

// srp.csv: one row per (step, spacecraft with an `srp` block); the GCRF fields are empty for a
// fixed Sun, the acceleration without a mass. With earth_radiation the Earth radiation pressure
// (StepSrp::erp) follows in columns of its own, not in the Sun's totals.
namespace {

std::vector<RowSchema<SrpSource, SrpRow>::Column> srp_columns(bool earth) {
  using S = SrpSource;
  using R = SrpRow;
  std::vector<RowSchema<S, R>::Column> columns({
      {"time_utc", kText, [](const S& s) -> Value { return s.utc; }, into<&R::time_utc>},
      {"t_s", fixed(3), [](const S& s) -> Value { return s.state.t_s; }, into<&R::t_s>},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"force_body_x_N", general(9), [](const S& s) -> Value { return s.srp.body.total.force_N.x(); }},
      {"force_body_y_N", general(9), [](const S& s) -> Value { return s.srp.body.total.force_N.y(); }},
      {"force_body_z_N", general(9), [](const S& s) -> Value { return s.srp.body.total.force_N.z(); }},
      {"torque_body_x_Nm", general(9), [](const S& s) -> Value { return s.srp.body.total.torque_Nm.x(); },
       read_torque_body<0>},
      {"torque_body_y_Nm", general(9), [](const S& s) -> Value { return s.srp.body.total.torque_Nm.y(); },
       read_torque_body<1>},
      {"torque_body_z_Nm", general(9), [](const S& s) -> Value { return s.srp.body.total.torque_Nm.z(); },
       read_torque_body<2>},
      {"force_gcrf_x_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.force_gcrf_N.x()); }},
      {"force_gcrf_y_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.force_gcrf_N.y()); }},
      {"force_gcrf_z_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.force_gcrf_N.z()); }},
      {"torque_gcrf_x_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.torque_gcrf_Nm.x()); },
       read_torque_gcrf<0>},
      {"torque_gcrf_y_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.torque_gcrf_Nm.y()); },
       read_torque_gcrf<1>},
      {"torque_gcrf_z_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.torque_gcrf_Nm.z()); },
       read_torque_gcrf<2>},
      {"accel_gcrf_x_m_s2", general(9), [](const S& s) { return srp_acceleration(s, 0); }},
      {"accel_gcrf_y_m_s2", general(9), [](const S& s) { return srp_acceleration(s, 1); }},
      {"accel_gcrf_z_m_s2", general(9), [](const S& s) { return srp_acceleration(s, 2); }},
  });
  if (earth) {
    columns.insert(columns.end(), {
        {"erp_force_body_x_N", general(9), [](const S& s) -> Value { return s.srp.erp.total.force_N.x(); }},
        {"erp_force_body_y_N", general(9), [](const S& s) -> Value { return s.srp.erp.total.force_N.y(); }},
        {"erp_force_body_z_N", general(9), [](const S& s) -> Value { return s.srp.erp.total.force_N.z(); }},
        {"erp_torque_body_x_Nm", general(9), [](const S& s) -> Value { return s.srp.erp.total.torque_Nm.x(); }},
        {"erp_torque_body_y_Nm", general(9), [](const S& s) -> Value { return s.srp.erp.total.torque_Nm.y(); }},
        {"erp_torque_body_z_Nm", general(9), [](const S& s) -> Value { return s.srp.erp.total.torque_Nm.z(); }},
        {"erp_force_gcrf_x_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_force_gcrf_N.x()); }},
        {"erp_force_gcrf_y_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_force_gcrf_N.y()); }},
        {"erp_force_gcrf_z_N", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_force_gcrf_N.z()); }},
        {"erp_torque_gcrf_x_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_torque_gcrf_Nm.x()); }},
        {"erp_torque_gcrf_y_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_torque_gcrf_Nm.y()); }},
        {"erp_torque_gcrf_z_Nm", general(9), [](const S& s) { return srp_gcrf(s, s.srp.erp_torque_gcrf_Nm.z()); }},
    });
  }
  return columns;
}

}  // namespace

const RowSchema<SrpSource, SrpRow>& srp_schema(const Scenario& scenario) {
  static const RowSchema<SrpSource, SrpRow> plain(srp_columns(false)), earth(srp_columns(true));
  return scenario.earth_radiation ? earth : plain;
}

// daily.csv: one row per (day, spacecraft, panel), from DailyStats when the run completes. The
// power columns are empty for a panel without an electrical layout, the self-shadow's on a day the
// Sun is never in front of the panel outside eclipse; the Earth's light and the temperature come
// only with their scenario keys, as in timeseries.csv.
namespace {

using DailyColumn = RowSchema<DailySource, DayFigures>::Column;

// The row source a column prints from (its value function's argument).
template <class F>
struct SourceOf;
template <class S>
struct SourceOf<Value (*)(const S&)> {
  using type = S;
};

template <class Source, auto Figure, std::optional<double> DayRange::*Stat>
Value day_stat(const Source& s) {
  const std::optional<double>& v = s.day.*Figure.*Stat;
  return v ? Value(*v) : Value();
}

// A figure's mean, min and max columns, named mean_<name>, min_<name>, max_<name>. The minimum and
// maximum are values of the day's rows, printed in their file's format (`rows`) so that they are
// those rows' own values (a temperature round-trips); the mean in 9 digits.
template <auto Figure, class Column>
void day_range(std::vector<Column>& columns, const std::array<const char*, 3>& names,
               Format rows = general(9)) {
  using Source = typename SourceOf<decltype(Column::value)>::type;
  columns.push_back({names[0], general(9), day_stat<Source, Figure, &DayRange::mean>});
  columns.push_back({names[1], rows, day_stat<Source, Figure, &DayRange::min>});
  columns.push_back({names[2], rows, day_stat<Source, Figure, &DayRange::max>});
}

std::vector<DailyColumn> daily_columns(bool earth, bool thermal) {
  using S = DailySource;
  using R = DayFigures;
  std::vector<DailyColumn> columns({
      {"day", kText, [](const S& s) -> Value { return static_cast<size_t>(s.day.day); }},
      {"day_start_utc", kText, [](const S& s) -> Value { return s.day_start_utc; }},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"panel", kText, [](const S& s) -> Value { return s.panel; }},
      {"steps", kText, [](const S& s) -> Value { return static_cast<size_t>(s.day.steps); }},
      {"partial_day", kText, [](const S& s) -> Value { return size_t{s.day.partial_day ? 1u : 0u}; }},
      {"energy_wh", general(9), [](const S& s) { return s.day.energy_wh ? Value(*s.day.energy_wh) : Value(); }},
  });
  day_range<&R::power_w>(columns, {"mean_power_w", "min_power_w", "max_power_w"});
  columns.push_back({"mean_lit_fraction", general(9), [](const S& s) -> Value { return s.day.mean_lit_fraction; }});
  columns.push_back({"eclipse_time_s", fixed(3), [](const S& s) -> Value { return s.day.eclipse_time_s; }});
  // The day's span (a partial day's too) and what the per-day curves draw.
  columns.push_back({"first_step_t_s", fixed(3), [](const S& s) -> Value { return s.day.first_t_s; }});
  columns.push_back({"last_step_t_s", fixed(3), [](const S& s) -> Value { return s.day.last_t_s; }});
  day_range<&R::power_ideal_w>(columns, {"mean_power_ideal_w", "min_power_ideal_w", "max_power_ideal_w"});
  day_range<&R::self_shadow_area_m2>(
      columns, {"mean_self_shadow_area_m2", "min_self_shadow_area_m2", "max_self_shadow_area_m2"});
  day_range<&R::lit_area_m2>(columns, {"mean_lit_area_m2", "min_lit_area_m2", "max_lit_area_m2"});
  day_range<&R::sun_panel_incidence_deg>(
      columns, {"mean_sun_panel_incidence_deg", "min_sun_panel_incidence_deg", "max_sun_panel_incidence_deg"});
  if (earth) {
    day_range<&R::albedo_w_m2>(columns, {"mean_albedo_w_m2", "min_albedo_w_m2", "max_albedo_w_m2"});
    day_range<&R::earth_ir_w_m2>(columns, {"mean_earth_ir_w_m2", "min_earth_ir_w_m2", "max_earth_ir_w_m2"});
  }
  if (thermal) {
    day_range<&R::temperature_c>(columns, {"mean_temperature_c", "min_temperature_c", "max_temperature_c"},
                                 kRoundTrip);
  }
  return columns;
}

}  // namespace

const RowSchema<DailySource, DayFigures>& daily_schema(const Scenario& scenario) {
  using Schema = RowSchema<DailySource, DayFigures>;
  static const std::array<Schema, 4> schemas{Schema(daily_columns(false, false)), Schema(daily_columns(true, false)),
                                             Schema(daily_columns(false, true)), Schema(daily_columns(true, true))};
  return schemas[(scenario.earth_radiation ? 1 : 0) + (any_thermal(scenario) ? 2 : 0)];
}

// faces_daily.csv: one row per (day, spacecraft, body face group), from FaceDailyStats when the run
// completes: the day's span and what the per-day face curves draw (the absorbed flux's columns
// empty for a face group without optical properties).
const RowSchema<FaceDailySource, FaceDayFigures>& face_daily_schema() {
  using S = FaceDailySource;
  using R = FaceDayFigures;
  static const RowSchema<S, R> schema([] {
    std::vector<RowSchema<S, R>::Column> columns({
        {"day", kText, [](const S& s) -> Value { return static_cast<size_t>(s.day.day); }},
        {"day_start_utc", kText, [](const S& s) -> Value { return s.day_start_utc; }},
        {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
        {"face", kText, [](const S& s) -> Value { return s.face; }},
        {"steps", kText, [](const S& s) -> Value { return static_cast<size_t>(s.day.steps); }},
        {"partial_day", kText, [](const S& s) -> Value { return size_t{s.day.partial_day ? 1u : 0u}; }},
        {"first_step_t_s", fixed(3), [](const S& s) -> Value { return s.day.first_t_s; }},
        {"last_step_t_s", fixed(3), [](const S& s) -> Value { return s.day.last_t_s; }},
    });
    day_range<&R::sun_incidence_deg>(columns,
                                     {"mean_sun_incidence_deg", "min_sun_incidence_deg", "max_sun_incidence_deg"});
    day_range<&R::lit_fraction>(columns, {"mean_lit_fraction", "min_lit_fraction", "max_lit_fraction"});
    day_range<&R::absorbed_flux_w_m2>(
        columns, {"mean_absorbed_flux_w_m2", "min_absorbed_flux_w_m2", "max_absorbed_flux_w_m2"});
    return columns;
  }());
  return schema;
}

// strings.csv (--strings): one row per (step, spacecraft, panel with an electrical layout, string).
const RowSchema<StringSource, StringRow>& string_schema() {
  using S = StringSource;
  using R = StringRow;
  static const RowSchema<S, R> schema({
      {"time_utc", kText, [](const S& s) -> Value { return s.utc; }},
      {"t_s", fixed(3), [](const S& s) -> Value { return s.state.t_s; }, into<&R::t_s>},
      {"spacecraft", kText, [](const S& s) -> Value { return s.spacecraft; }},
      {"panel", kText, [](const S& s) -> Value { return s.panel; }},
      {"string", kText, [](const S& s) -> Value { return s.string; }},
      {"voltage_v", general(9), [](const S& s) -> Value { return s.point.voltage_v; }},
      {"current_a", general(9), [](const S& s) -> Value { return s.point.current_a; }},
      {"power_w", general(9), [](const S& s) -> Value { return s.point.power_w; }},
  });
  return schema;
}

const char* file_name(RowFile file) {
  switch (file) {
    case RowFile::series: return "timeseries.csv";
    case RowFile::faces: return "faces.csv";
    case RowFile::srp: return "srp.csv";
    case RowFile::strings: return "strings.csv";
    case RowFile::power_budget: return "power_budget.csv";
  }
  UMBRA_CHECK(false);
}

const std::string& header(RowFile file, const Scenario& scenario) {
  switch (file) {
    case RowFile::series: return series_schema(scenario).header();
    case RowFile::faces: return face_schema(scenario).header();
    case RowFile::srp: return srp_schema(scenario).header();
    case RowFile::strings: return string_schema().header();
    case RowFile::power_budget: return budget_schema().header();
  }
  UMBRA_CHECK(false);
}

namespace {

template <class Source, class Row>
std::vector<ColumnInfo> infos(const RowSchema<Source, Row>& schema) {
  std::vector<ColumnInfo> out;
  for (const auto& c : schema.columns()) out.push_back({c.name, c.format, c.optional});
  return out;
}

}  // namespace

std::vector<ColumnInfo> columns_of(RowFile file, const Scenario& scenario) {
  switch (file) {
    case RowFile::series: return infos(series_schema(scenario));
    case RowFile::faces: return infos(face_schema(scenario));
    case RowFile::srp: return infos(srp_schema(scenario));
    case RowFile::strings: return infos(string_schema());
    case RowFile::power_budget: return infos(budget_schema());
  }
  UMBRA_CHECK(false);
}

size_t rows_per_step(RowFile file, const SpacecraftConfig& sc, const std::vector<Receiver>& receivers) {
  switch (file) {
    case RowFile::series: return sc.spacecraft.panels.size();
    case RowFile::faces:
      return static_cast<size_t>(std::count_if(receivers.begin(), receivers.end(),
                                               [](const Receiver& r) { return r.kind == ReceiverKind::body_face; }));
    case RowFile::srp: return sc.spacecraft.srp ? 1 : 0;
    case RowFile::power_budget: return sc.power_system ? 1 : 0;
    case RowFile::strings: {
      size_t n = 0;
      for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
        if (const PanelElectrical* e = sc.electrical_of(i)) n += e->strings.size();
      }
      return n;
    }
  }
  UMBRA_CHECK(false);
}

void print_step_rows(const Scenario& scenario, size_t sc, const std::vector<Receiver>& receivers, const StepState& st,
                     const Illumination& result, bool strings, CsvLine& line, const RowSink& sink) {
  const SpacecraftConfig& config = scenario.spacecraft[sc];
  UMBRA_CHECK_OP(result.faces.size(), ==, receivers.size());
  // A fixed Sun has no time: time_utc stays empty rather than an invented J2000.
  const std::string utc = scenario.sun.fixed() ? std::string() : st.t.iso8601_utc(3);
  size_t string_row = 0;
  for (size_t i = 0; i < result.panels.size(); ++i) {
    const PanelIllumination& p = result.panels[i];
    series_schema(scenario).print(line, {utc, st, config.name, i, p});
    sink(RowFile::series, i, line.fields());
    const bool has_power = i < st.power.size() && st.power[i] && i < st.power_ideal.size() && st.power_ideal[i];
    if (!strings || !has_power) continue;
    const std::vector<OperatingPoint>& points = st.power[i]->strings;
    for (size_t k = 0; k < points.size(); ++k) {
      string_schema().print(line, {utc, st, config.name, p.name, k, points[k]});
      sink(RowFile::strings, string_row++, line.fields());
    }
  }
  // faces.csv: the body's receivers; the panels' sides are in timeseries.csv (front) and srp.csv.
  size_t face = 0;
  for (size_t r = 0; r < receivers.size(); ++r) {
    if (receivers[r].kind != ReceiverKind::body_face) continue;
    face_schema(scenario).print(line, {utc, st, config.name, result.faces[r], receivers[r].optical});
    sink(RowFile::faces, face++, line.fields());
  }
  if (const auto srp = step_srp(scenario, config, receivers, st, result)) {
    srp_schema(scenario).print(line, {utc, st, config.name, *srp});
    sink(RowFile::srp, 0, line.fields());
  }
  if (config.power_system) {
    UMBRA_CHECK(st.power_budget.has_value());
    budget_schema().print(line, {utc, st, config.name, *st.power_budget});
    sink(RowFile::power_budget, 0, line.fields());
  }
}

namespace {

long long step_of(double t_s, double step_s) { return std::llround(t_s / step_s); }

template <class Source, class Row>
std::optional<Row> read_row(const RowSchema<Source, Row>& schema, std::string_view line, double step_s) {
  Row r;
  if (!schema.read(line, r)) return std::nullopt;
  r.step = step_of(r.t_s, step_s);
  return r;
}

}  // namespace

std::optional<long long> add_series_row(const RowSchema<SeriesSource, TimeseriesRow>& schema, const Scenario& scenario,
                                        RunSummary& summary, std::string_view line, size_t sc, size_t panel) {
  std::optional<TimeseriesRow> r = read_row(schema, line, scenario.step_s);
  if (!r) return std::nullopt;
  r->spacecraft = sc;
  r->panel = panel;
  summary.add(*r);
  return r->step;
}

std::optional<long long> add_printed_row(const Scenario& scenario, RunSummary& summary, RowFile file,
                                         std::string_view line, size_t sc, size_t index) {
  const double step_s = scenario.step_s;
  switch (file) {
    case RowFile::series: return add_series_row(series_schema(scenario), scenario, summary, line, sc, index);
    case RowFile::faces: {
      std::optional<FaceRow> r = read_row(face_schema(scenario), line, step_s);
      if (!r) return std::nullopt;
      r->spacecraft = sc;
      r->face = index;
      summary.add(*r);
      return r->step;
    }
    case RowFile::srp: {
      std::optional<SrpRow> r = read_row(srp_schema(scenario), line, step_s);
      if (!r) return std::nullopt;
      r->spacecraft = sc;
      summary.add(*r);
      return r->step;
    }
    case RowFile::strings: {
      const std::optional<StringRow> r = read_row(string_schema(), line, step_s);
      if (!r) return std::nullopt;
      return r->step;
    }
    case RowFile::power_budget: {
      std::optional<PowerBudgetRow> r = read_row(budget_schema(), line, step_s);
      if (!r) return std::nullopt;
      r->spacecraft = sc;
      summary.add(*r);
      return r->step;
    }
  }
  UMBRA_CHECK(false);
}

}  // namespace umbra::internal
