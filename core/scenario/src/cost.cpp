#include "umbra/scenario/cost.hpp"

#include "internal/cost_figures.hpp"
#include "internal/series_row.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/model/receiver.hpp"

#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

namespace umbra {

namespace {

// --- Memory: what a solve holds besides the scenario it reads ----------------------------------

// A cell's lit fraction in a result (PanelIllumination::cell_lit_fraction).
constexpr std::uint64_t kCellBytes = sizeof(double);
// A solver's set-up per body triangle: Embree's BVH with the solver's vertex and index copies, or
// the projection's faces, edges and normal and box hierarchies. Measured on a 100k-triangle sphere
// (tests/cost_test.cpp): 88 bytes in use a triangle for the ray tracer, 164 for the projection.
constexpr std::uint64_t kSolverBytesPerTriangle = 256;
// Per panel and per receiver: results, poses, rings of the shadow, a face group's geometry.
constexpr std::uint64_t kPanelBytes = 4096;
constexpr std::uint64_t kReceiverBytes = 1024;
// A receiver sample in the ray tracer's batch: its point (24 bytes) and its share of the chunks.
constexpr std::uint64_t kFaceSampleBytes = 32;
// The ray tracer traces receiver samples in batches of this many (a larger triangle alone).
constexpr long long kFaceBatchSamples = 1LL << 20;
// A step's state and results besides the cells, per panel and per receiver, in a run's batch.
constexpr std::uint64_t kStepPanelBytes = 512;
constexpr std::uint64_t kStepReceiverBytes = 256;

// --- Output: the widths of what the documents and rows print ------------------------------------

// nlohmann::json prints a double as its shortest round-trip digits: at most 17 of them, as
// "0.000" + 17 digits or d.dddd...e-XX for a lit fraction in [0, 1] (22 characters), at most 24
// characters for any double ("-1.2345678901234567e-100").
constexpr size_t kJsonFractionChars = 22;
// The parts of a snapshot's document other than the cell arrays, with every number at 24
// characters and dump(2)'s indentation: the root (scenario, time, vectors, srp), one panel entry,
// one receiver entry (five numbers and four vectors, each vector element on its own line).
constexpr size_t kSnapshotRootBytes = 1536;
constexpr size_t kSnapshotPanelBytes = 448;
constexpr size_t kSnapshotFaceBytes = 768;
// The same for a comparison's document (compare_json.cpp).
constexpr size_t kCompareRootBytes = 512;
constexpr size_t kComparePanelBytes = 512;
constexpr size_t kCompareFaceBytes = 640;
constexpr size_t kCompareSrpBytes = 1280;
// A name in a document, escaped: at most 6 characters per byte (\u00XX).
constexpr size_t kJsonEscape = 6;

// CsvLine prints numbers with std::to_chars as printf's %.<p>g: p digits and a point, or for a
// magnitude below 1e-4 "0.000" + p digits or "d.ddd...e-XX": at most p + 5 characters and a sign.
// (A magnitude below 1e-99 would take one more; no quantity of a row is that small but zero.)
constexpr size_t general_chars(int precision, bool can_be_negative) {
  return static_cast<size_t>(precision) + 5 + (can_be_negative ? 1 : 0);
}
constexpr size_t kUnitChars = general_chars(12, true);  // a unit vector's component, %.12g
constexpr size_t kValueChars = general_chars(9, false);  // a fraction, area, angle or flux, %.9g
constexpr size_t kSignedChars = general_chars(9, true);  // a force, torque, power or hinge angle
constexpr size_t kRoundTripChars = 24;  // the shortest round-trip text of any double: -2.2250738585072014e-308
// iso8601_utc(3): "2026-03-20T06:00:00.000Z".
constexpr size_t kUtcChars = 24;
// The commas of a row of a file: its columns' count (the row schemas, series_row.cpp) less one.
template <class Schema>
size_t commas(const Schema& schema) {
  return schema.size() - 1;
}

size_t chars_general(double v, int precision) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  return r.ec == std::errc() ? static_cast<size_t>(r.ptr - buf) : sizeof buf;
}

size_t digits(unsigned long long v) {
  size_t n = 1;
  while (v >= 10) {
    v /= 10;
    ++n;
  }
  return n;
}

long long saturating(double v) {
  constexpr double kMax = static_cast<double>(std::numeric_limits<long long>::max());
  return v >= kMax ? std::numeric_limits<long long>::max() : static_cast<long long>(v);
}

std::uint64_t saturating_bytes(double v) {
  constexpr double kMax = static_cast<double>(std::numeric_limits<std::uint64_t>::max());
  return v >= kMax ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(v);
}

// "7.0e10" for large figures, the integer below 100 000.
std::string figure(double v) {
  char buf[48];
  if (std::abs(v) < 1e5) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.1e", v);
  std::string s(buf);
  const size_t e = s.find('e');
  std::string exponent = s.substr(e + 1);
  if (!exponent.empty() && exponent[0] == '+') exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return s.substr(0, e + 1) + exponent;
}

// The widest number among a ray-traced panel's cells: m / k^2 for m = 0 ... k^2, as the kernel
// computes them (m * (1 / k^2)), times the Earth's sunlit fraction f when it is below 1
// (apply_sunlit_fraction).
size_t widest_cell_chars(int k, double f) {
  const double inv = 1.0 / (static_cast<double>(k) * k);
  size_t chars = 3;  // "0.0", the dark panels'
  for (int m = 0; m <= k * k; ++m) {
    double c = m * inv;
    if (f < 1.0) c *= std::clamp(f, 0.0, 1.0);
    chars = std::max(chars, nlohmann::json(c).dump().size());
  }
  return chars;
}

// The same for an instant whose sunlit fraction is known (otherwise any fraction's width).
size_t raytrace_cell_chars(int k, std::optional<double> sunlit) {
  if (!sunlit) return kJsonFractionChars;
  if (*sunlit < 1.0 || k < 1 || k > Limits::kMaxSamplesPerCell) return widest_cell_chars(k, *sunlit);
  // In full sunlight, nearly every instant asked, the width depends on k alone: worked out once.
  static const std::array<size_t, Limits::kMaxSamplesPerCell + 1> kFullSun = [] {
    std::array<size_t, Limits::kMaxSamplesPerCell + 1> chars{};
    for (int j = 1; j <= Limits::kMaxSamplesPerCell; ++j) chars[static_cast<size_t>(j)] = widest_cell_chars(j, 1.0);
    return chars;
  }();
  return kFullSun[static_cast<size_t>(k)];
}

// Receiver samples of every receiver, and the largest one triangle takes.
void count_receiver_samples(const Spacecraft& spacecraft, const std::vector<Receiver>& receivers,
                            double samples_per_m2, long long& total, long long& largest) {
  auto samples = [&](double area_m2) {
    const long long n = triangle_subdivisions(area_m2, samples_per_m2);
    return n * n;
  };
  total = 0;
  largest = 0;
  for (const Receiver& r : receivers) {
    if (r.kind == ReceiverKind::body_face) {
      for (const Triangle3& t : r.triangles) {
        const long long n = samples(0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm());
        total += n;
        largest = std::max(largest, n);
      }
    } else {
      // A panel side is its rectangle as two triangles.
      const long long n = samples(0.5 * spacecraft.panels[static_cast<size_t>(r.index)].area_m2());
      total += 2 * n;
      largest = std::max(largest, n);
    }
  }
}

// The largest |coordinate| of the spacecraft's GCRF position over the run: sampled at 65 instants
// and doubled, so that the digits printed never outnumber the bound's (a bound for any orbit whose
// distance varies by less than 2x between the samples, i.e. every closed Earth orbit sampled over
// its period or more, and every short run).
double largest_position(const Scenario& scenario, const SpacecraftConfig& sc) {
  if (scenario.sun.fixed() || !sc.propagator || !scenario.epoch) return 0.0;
  constexpr int kSamples = 64;
  double largest = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const Epoch t = *scenario.epoch + scenario.duration_s * i / kSamples;
    const Vec3 r = sc.propagator->state_gcrf(t).r_m;
    if (r.allFinite()) largest = std::max(largest, r.cwiseAbs().maxCoeff());
  }
  return 2.0 * largest;
}

SolverMethod method_of(const Scenario& scenario, const std::optional<SolverMethod>& method) {
  return method.value_or(scenario.solver.method);
}

int disk_directions(const Scenario& scenario) { return scenario.solver.sun_disk ? scenario.solver.sun_disk_samples : 1; }

// One solver's set-up and scratch: its hierarchies, per-panel and per-receiver state, the
// ray tracer's receiver batch, the adaptive mode's counts, the solar disk's sum of results.
std::uint64_t solver_bytes(const internal::CraftFigures& f, const SolverConfig& solver, SolverMethod method,
                           bool cells, bool faces) {
  double bytes = static_cast<double>(f.triangles) * kSolverBytesPerTriangle + f.panels * static_cast<double>(kPanelBytes) +
                 static_cast<double>(f.receivers) * kReceiverBytes;
  if (method == SolverMethod::raytrace) {
    if (faces) {
      const long long batch = std::min(f.receiver_samples, std::max(kFaceBatchSamples, f.largest_triangle_samples));
      bytes += static_cast<double>(batch) * kFaceSampleBytes;
    }
    // Counts and a row template per cell of the panel being traced.
    if (solver.adaptive) bytes += static_cast<double>(f.largest_panel_cells) * 12.0;
  }
  // The solar disk sums the directions' results and keeps the last one.
  if (solver.sun_disk && cells) bytes += 2.0 * static_cast<double>(f.cells) * kCellBytes;
  return saturating_bytes(bytes);
}

void add_craft(WorkEstimate& e, const internal::CraftFigures& f) {
  e.cells += f.cells;
  e.panels += f.panels;
  e.largest_panel_cells = std::max(e.largest_panel_cells, f.largest_panel_cells);
}

// The ray tracer's work: the panel rays and (with faces) the receivers' samples.
void add_rays(WorkEstimate& e, const internal::CraftFigures& f, int k, int directions, bool faces) {
  const double d = directions;
  e.panel_rays = saturating(static_cast<double>(e.panel_rays) + static_cast<double>(f.cells) * k * k * d);
  if (faces) e.face_samples = saturating(static_cast<double>(e.face_samples) + static_cast<double>(f.receiver_samples) * d);
}

// Sum over steps [first, end) of the width of t_s printed "%.3f": 5 characters ("0.000") and one
// per decade t reaches once rounded to the millisecond.
double time_field_chars(long long first, long long end, double step_s) {
  if (end <= first) return 0.0;
  double chars = 5.0 * static_cast<double>(end - first);
  for (double decade = 10.0; decade <= (end - 1) * step_s + 1.0; decade *= 10.0) {
    // Steps whose time is at least decade - 0.0005 print one more digit (a little slack is counted
    // as more, never fewer).
    const double k = std::ceil((decade - 5e-4) / step_s - 1e-9);
    const long long from = std::max(first, static_cast<long long>(std::max(0.0, k)));
    if (from < end) chars += static_cast<double>(end - from);
  }
  return chars;
}

}  // namespace

long long receiver_samples(const Spacecraft& spacecraft, double samples_per_m2) {
  long long total = 0, largest = 0;
  count_receiver_samples(spacecraft, make_receivers(spacecraft), samples_per_m2, total, largest);
  return total;
}

namespace internal {

CraftFigures craft_figures(const Scenario& scenario, size_t index) {
  check_spacecraft(scenario, index);
  const SpacecraftConfig& sc = scenario.spacecraft[index];
  const Spacecraft& craft = sc.spacecraft;
  CraftFigures f;
  f.panels = static_cast<int>(craft.panels.size());
  for (size_t i = 0; i < craft.panels.size(); ++i) {
    const Panel& p = craft.panels[i];
    f.cells += p.cell_count();
    f.largest_panel_cells = std::max<long long>(f.largest_panel_cells, p.cell_count());
    f.panel_name_bytes += p.name.size();
    CraftFigures::PanelRow row;
    row.name = p.name.size();
    const Steering::Type type = i < sc.steering.size() ? sc.steering[i].type : Steering::Type::fixed;
    row.turning_hinges = type == Steering::Type::fixed ? 0 : type == Steering::Type::single_axis ? 1 : 2;
    if (const PanelElectrical* e = sc.electrical_of(i)) {
      row.power = true;
      row.strings = e->strings.size();
    }
    f.panel_rows.push_back(row);
  }
  for (const BodyPart& part : craft.parts) f.triangles += static_cast<long long>(part.mesh.faces().size());
  const std::vector<Receiver> receivers = make_receivers(craft);
  f.receivers = receivers.size();
  count_receiver_samples(craft, receivers, scenario.solver.face_samples_per_m2, f.receiver_samples,
                         f.largest_triangle_samples);
  for (const Receiver& r : receivers) {
    f.receiver_name_bytes += r.name.size();
    if (r.kind != ReceiverKind::body_face) continue;
    // name and area_m2 (the receiver's own, printed %.9g) are the same on every row.
    f.face_rows.push_back({r.name.size() + chars_general(r.area_m2, 9), r.optical.has_value()});
  }
  f.srp = craft.srp.has_value();
  f.mass = f.srp && craft.srp->mass_kg.has_value();
  f.largest_position_m = largest_position(scenario, sc);
  return f;
}

WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request, const CraftFigures& f,
                              const StepState* state) {
  const SolverMethod method = method_of(scenario, request.method);
  WorkEstimate e;
  e.source = scenario.source;
  e.cells_asked = request.cells;
  add_craft(e, f);
  const bool ray = method == SolverMethod::raytrace;
  e.samples_per_cell = ray ? scenario.solver.samples_per_cell : 0;
  e.sun_disk_directions = disk_directions(scenario);
  if (ray) add_rays(e, f, e.samples_per_cell, e.sun_disk_directions, request.faces);

  double memory = static_cast<double>(solver_bytes(f, scenario.solver, method, request.cells, request.faces));
  if (request.cells) memory += static_cast<double>(f.cells) * kCellBytes;
  e.memory_bytes = saturating_bytes(memory);

  const SpacecraftConfig& sc = scenario.spacecraft[request.spacecraft];
  double bytes = kSnapshotRootBytes + kJsonEscape * (scenario.name.size() + sc.name.size());
  bytes += static_cast<double>(f.panels) * kSnapshotPanelBytes + static_cast<double>(f.panel_name_bytes);
  if (request.cells) {
    std::optional<double> sunlit;
    if (scenario.sun.fixed() || scenario.eclipse.model == EclipseModel::none) sunlit = 1.0;
    if (state) sunlit = state->body.sunlit_fraction;
    const size_t number =
        ray && !scenario.solver.sun_disk ? raytrace_cell_chars(e.samples_per_cell, sunlit) : kJsonFractionChars;
    // Each element on its own line: 8 spaces of indentation, the number, ",\n".
    bytes += static_cast<double>(f.cells) * static_cast<double>(number + 10);
  }
  if (request.faces) {
    bytes += static_cast<double>(f.receivers) * kSnapshotFaceBytes + static_cast<double>(f.receiver_name_bytes);
  }
  e.output_bytes = saturating_bytes(bytes);
  return e;
}

}  // namespace internal

WorkEstimate internal::estimate_unplaced_instant(const Scenario& scenario, const InstantRequest& request,
                                                 const CraftFigures& f) {
  // The ray tracer's cells print as widely as the Earth's sunlit fraction makes them: place the
  // instant to know it (as the solve will).
  const bool placed = request.cells && method_of(scenario, request.method) == SolverMethod::raytrace &&
                      !scenario.solver.sun_disk && !scenario.sun.fixed() &&
                      scenario.eclipse.model != EclipseModel::none;
  if (placed) {
    const Instant at = place_instant(scenario, request);
    return estimate_instant(scenario, request, f, &at.state);
  }
  if (request.step && (*request.step < 0 || *request.step >= scenario.step_count())) {
    (void)place_instant(scenario, request);  // throws, naming the run's steps
  }
  return estimate_instant(scenario, request, f, nullptr);
}

WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request) {
  return internal::estimate_unplaced_instant(scenario, request,
                                             internal::craft_figures(scenario, request.spacecraft));
}

WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request, const StepState& state) {
  return internal::estimate_instant(scenario, request, internal::craft_figures(scenario, request.spacecraft), &state);
}

WorkEstimate estimate_compare(const Scenario& scenario, size_t spacecraft, int samples_per_cell) {
  const internal::CraftFigures f = internal::craft_figures(scenario, spacecraft);
  WorkEstimate e;
  e.source = scenario.source;
  e.cells_asked = true;
  add_craft(e, f);
  // compare_solvers builds both solvers itself, for a point Sun (no solar disk), with cells and faces.
  e.samples_per_cell = samples_per_cell != 0 ? samples_per_cell : scenario.solver.samples_per_cell;
  add_rays(e, f, e.samples_per_cell, 1, true);
  SolverConfig point_sun = scenario.solver;
  point_sun.sun_disk = false;
  point_sun.adaptive = false;
  const double memory = static_cast<double>(solver_bytes(f, point_sun, SolverMethod::raytrace, true, true)) +
                        static_cast<double>(solver_bytes(f, point_sun, SolverMethod::projection, true, true)) +
                        2.0 * static_cast<double>(f.cells) * kCellBytes;
  e.memory_bytes = saturating_bytes(memory);
  const SpacecraftConfig& sc = scenario.spacecraft[spacecraft];
  const double bytes = kCompareRootBytes + kCompareSrpBytes + kJsonEscape * (scenario.name.size() + sc.name.size()) +
                       static_cast<double>(f.panels) * kComparePanelBytes + static_cast<double>(f.panel_name_bytes) +
                       static_cast<double>(f.receivers) * kCompareFaceBytes + static_cast<double>(f.receiver_name_bytes);
  e.output_bytes = saturating_bytes(bytes);
  return e;
}

WorkEstimate estimate_run(const Scenario& scenario, const RunOptions& options) {
  const SolverMethod method = method_of(scenario, options.method);
  const bool ray = method == SolverMethod::raytrace;
  const long long total = scenario.step_count();
  const long long first = std::clamp(options.first_step, 0LL, total);
  WorkEstimate e;
  e.source = scenario.source;
  e.steps = total - first;
  e.cells_asked = options.solve.cells;
  e.samples_per_cell = ray ? scenario.solver.samples_per_cell : 0;
  e.sun_disk_directions = disk_directions(scenario);

  const bool fixed = scenario.sun.fixed();
  const size_t utc = fixed ? 0 : kUtcChars;
  const size_t sunlit = fixed || scenario.eclipse.model == EclipseModel::none ? 1 : kValueChars;
  double row_chars = 0;      // every row of a step, over every file and spacecraft, but t_s
  double rows_per_step = 0;  // rows of a step (each prints t_s)
  double solvers = 0, step_bytes = 0;
  bool any_srp = false, any_budget = false;
  // The Earth's light and the temperature: columns of every panel's row when the scenario has them.
  const size_t earth_chars = scenario.earth_radiation ? 2 * kValueChars : 0;
  bool thermal = false;
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) thermal = thermal || sc.thermal_of(i);
  }
  for (size_t i = 0; i < scenario.spacecraft.size(); ++i) {
    const internal::CraftFigures f = internal::craft_figures(scenario, i);
    add_craft(e, f);
    if (ray) add_rays(e, f, e.samples_per_cell, e.sun_disk_directions, options.solve.faces);
    solvers += static_cast<double>(solver_bytes(f, scenario.solver, method, options.solve.cells, options.solve.faces));
    step_bytes += static_cast<double>(f.panels) * kStepPanelBytes + static_cast<double>(f.receivers) * kStepReceiverBytes;
    if (options.solve.cells) step_bytes += static_cast<double>(f.cells) * kCellBytes;

    const size_t name = scenario.spacecraft[i].name.size();
    const size_t lead = utc + name;  // time_utc and spacecraft (t_s apart)
    // The inertial fields: the Sun's direction and the spacecraft's position ("%.6f").
    const size_t position = 1 + digits(static_cast<unsigned long long>(f.largest_position_m)) + 7;
    const size_t gcrf = fixed ? 0 : 3 * kUnitChars + 3 * position;
    for (const internal::CraftFigures::PanelRow& p : f.panel_rows) {
      const bool power = p.power && options.power;
      const size_t hinges = (p.turning_hinges >= 1 ? kSignedChars : 1) + (p.turning_hinges >= 2 ? kSignedChars : 1);
      row_chars +=
          static_cast<double>(lead + p.name + sunlit + gcrf + 3 * kUnitChars + kValueChars + hinges + 4 * kValueChars +
                              (power ? 2 * kSignedChars : 0) + earth_chars + (thermal ? kRoundTripChars : 0) +
                              commas(internal::series_schema(scenario)) + 1);
      rows_per_step += 1;
      if (power && options.power_strings) {
        for (size_t k = 0; k < p.strings; ++k)
          row_chars +=
              static_cast<double>(lead + p.name + digits(k) + 3 * kSignedChars + commas(internal::string_schema()) + 1);
        rows_per_step += static_cast<double>(p.strings);
      }
    }
    for (const internal::CraftFigures::FaceRow& face : f.face_rows) {
      // With earth_radiation the absorbed albedo and IR (at most two figures, with optics only).
      const size_t optical = face.optical ? (scenario.earth_radiation ? 3 : 1) * kValueChars : 0;
      row_chars += static_cast<double>(lead + face.fixed + 3 * kValueChars + optical +
                                       commas(internal::face_schema(scenario)) + 1);
      rows_per_step += 1;
    }
    if (f.srp) {
      any_srp = true;
      const size_t inertial = fixed ? 0 : 6 * kSignedChars + (f.mass ? 3 * kSignedChars : 0);
      // The Earth radiation pressure: body force and torque, and in GCRF unless the Sun is fixed.
      const size_t erp = scenario.earth_radiation ? (fixed ? 6 : 12) * kSignedChars : 0;
      row_chars +=
          static_cast<double>(lead + 6 * kSignedChars + inertial + erp + commas(internal::srp_schema(scenario)) + 1);
      rows_per_step += 1;
    }
    if (scenario.spacecraft[i].power_system) {
      any_budget = true;
      row_chars +=
          static_cast<double>(lead + 2 * kRoundTripChars + 5 * kSignedChars + commas(internal::budget_schema()) + 1);
      rows_per_step += 1;
    }
  }
  const double threads = std::max(1, tbb::this_task_arena::max_concurrency());
  const double batch = static_cast<double>(std::min<long long>(std::max<long long>(1, e.steps), run_batch_steps(scenario, options)));
  e.memory_bytes = saturating_bytes(threads * solvers + batch * step_bytes + batch * (row_chars + 8.0 * rows_per_step));

  double bytes = static_cast<double>(e.steps) * row_chars +
                 rows_per_step * time_field_chars(first, total, scenario.step_s);
  if (first == 0 && e.steps > 0) {
    using internal::header, internal::RowFile;
    bytes += static_cast<double>(header(RowFile::series, scenario).size() + header(RowFile::faces, scenario).size());
    if (any_srp) bytes += static_cast<double>(header(RowFile::srp, scenario).size());
    if (options.power_strings) bytes += static_cast<double>(header(RowFile::strings, scenario).size());
    if (any_budget) bytes += static_cast<double>(header(RowFile::power_budget, scenario).size());
  }
  e.output_bytes = saturating_bytes(bytes);
  return e;
}

void check_limits(const WorkEstimate& e, std::string_view what) {
  const std::string per = e.steps > 1 ? " per step" : "";
  const auto refuse = [&](const std::string& asks, const std::string& limit) {
    throw InputError(e.source, "", std::string(what) + " asks for " + asks + "; the limit is " + limit);
  };
  const int k = e.samples_per_cell;
  if (k < 0 || k > Limits::kMaxSamplesPerCell) {
    refuse(std::to_string(k) + " x " + std::to_string(k) + " samples per cell",
           "1 ... " + std::to_string(Limits::kMaxSamplesPerCell) + " (Limits::kMaxSamplesPerCell)");
  }
  const double k2 = static_cast<double>(k) * k;
  const std::string disk =
      e.sun_disk_directions > 1 ? " x " + std::to_string(e.sun_disk_directions) + " sun-disk directions" : "";
  const std::string over = e.panels == 1 ? " on one panel" : " over " + std::to_string(e.panels) + " panels";
  if (k > 0 && static_cast<double>(e.largest_panel_cells) * k2 > static_cast<double>(Limits::kMaxSamplesPerPanel)) {
    refuse(figure(static_cast<double>(e.largest_panel_cells) * k2) + " rays on one panel (" +
               figure(static_cast<double>(e.largest_panel_cells)) + " cells x " + std::to_string(k) + "^2 samples)",
           figure(static_cast<double>(Limits::kMaxSamplesPerPanel)) + " (Limits::kMaxSamplesPerPanel)");
  }
  if (e.panel_rays > Limits::kMaxRaysPerSolve) {
    refuse(figure(static_cast<double>(e.panel_rays)) + " rays" + per + " (" + figure(static_cast<double>(e.cells)) +
               " cells" + over + " x " + std::to_string(k) + "^2 samples per cell" + disk + ")",
           figure(static_cast<double>(Limits::kMaxRaysPerSolve)) + " (Limits::kMaxRaysPerSolve)");
  }
  if (e.face_samples > Limits::kMaxFaceSamplesPerSolve) {
    refuse(figure(static_cast<double>(e.face_samples)) + " receiver samples" + per + " (" +
               figure(static_cast<double>(e.face_samples) / e.sun_disk_directions) +
               " over the body faces and panel sides at solver.face_samples_per_m2" + disk + ")",
           figure(static_cast<double>(Limits::kMaxFaceSamplesPerSolve)) + " (Limits::kMaxFaceSamplesPerSolve)");
  }
  if (e.cells_asked && e.cells > Limits::kMaxCellsPerSolve) {
    refuse(figure(static_cast<double>(e.cells)) + " per-cell results" + per + " (" + over.substr(1) + ")",
           figure(static_cast<double>(Limits::kMaxCellsPerSolve)) + " (Limits::kMaxCellsPerSolve)");
  }
  const double cell_steps = static_cast<double>(e.cells) * static_cast<double>(e.steps);
  if (e.cells_asked && cell_steps > static_cast<double>(Limits::kMaxCellStepsPerRun)) {
    refuse(figure(cell_steps) + " per-cell results (" + figure(static_cast<double>(e.steps)) + " steps x " +
               figure(static_cast<double>(e.cells)) + " cells)",
           figure(static_cast<double>(Limits::kMaxCellStepsPerRun)) + " (Limits::kMaxCellStepsPerRun)");
  }
  if (e.output_bytes > Limits::kMaxRunOutputBytes) {
    refuse(figure(static_cast<double>(e.output_bytes)) + " bytes of output (" + figure(static_cast<double>(e.steps)) +
               " steps)",
           figure(static_cast<double>(Limits::kMaxRunOutputBytes)) + " (Limits::kMaxRunOutputBytes)");
  }
}

}  // namespace umbra
