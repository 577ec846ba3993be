#include "umbra/scenario/simulation.hpp"

#include "internal/carried_state.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/sun_disk.hpp"
#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/panel_power.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace umbra {

SpacecraftTimeline::SpacecraftTimeline(const Scenario& scenario, size_t spacecraft_index)
    : scenario_(&scenario), config_(&scenario.spacecraft.at(spacecraft_index)), steps_(scenario.step_count()) {
  if (!scenario.sun.fixed()) {
    UMBRA_CHECK(scenario.epoch.has_value());
    UMBRA_CHECK(config_->propagator != nullptr);
    sun_ = make_sun_model(scenario.sun.model);
    // A run with many steps per ephemeris node reads the Sun from nodes (InterpolatedSun, within
    // a metre of the model): ERFA's ephemeris was most of a long run's time.
    const double nodes = scenario.duration_s / InterpolatedSun::kDefaultNodeSpacing_s + 2.0;
    if (static_cast<double>(steps_) > 3.0 * nodes) {
      sun_ = std::make_unique<InterpolatedSun>(std::move(sun_), *scenario.epoch, scenario.duration_s);
    }
    propagator_ = config_->propagator;
  }
  // ERFA fills its leap-second table on first use, which is not thread-safe: touch it here, before
  // any step runs on a worker thread.
  (void)start().utc();
  sequential_ = config_->attitude.rate_limited() ||
                std::any_of(config_->steering.begin(), config_->steering.end(),
                            [](const Steering& s) { return s.type != Steering::Type::fixed && s.rate_limited(); });
}

Epoch SpacecraftTimeline::start() const { return scenario_->epoch.value_or(Epoch::from_utc(2000, 1, 1, 12, 0, 0.0)); }

StepState SpacecraftTimeline::state(long long k, const StepCarry& previous) const {
  const double t_s = static_cast<double>(k) * scenario_->step_s;
  StepState st = evaluate(start() + t_s, t_s, previous, scenario_->step_s);
  st.index = k;
  return st;
}

StepState SpacecraftTimeline::state_at(const Epoch& t, const StepCarry& previous) const {
  const double t_s = t - start();
  StepState st = evaluate(t, t_s, previous, std::max(0.0, t_s - previous.t_s));
  st.index = -1;
  return st;
}

StepState SpacecraftTimeline::replayed_state(long long k) const { return TimelineWalk(*this).at(k); }

StepState TimelineWalk::at(long long k) {
  if (k < next_) throw std::invalid_argument("TimelineWalk: each step must come after the last one");
  if (!timeline_->sequential_steering()) {
    next_ = k + 1;
    return timeline_->state(k, {});
  }
  for (; next_ < k; ++next_) carry_ = timeline_->state(next_, carry_).carry();
  StepState st = timeline_->state(k, carry_);
  carry_ = st.carry();
  next_ = k + 1;
  return st;
}

StepState SpacecraftTimeline::replayed_state_at(const Epoch& t) const {
  StepCarry previous;
  if (sequential_) {
    const double since = t - start();
    const long long k = std::llround(since / scenario_->step_s);
    // An instant on a step is that step as the run has it, bit for bit.
    if (k >= 0 && k < steps_ && start() + static_cast<double>(k) * scenario_->step_s == t) {
      StepState st = replayed_state(k);
      st.index = -1;
      return st;
    }
    // Otherwise the run's steps before t, then the turn since the last of them; an instant before
    // the run starts has no history.
    const long long last = std::min(steps_ - 1, static_cast<long long>(std::ceil(since / scenario_->step_s)) - 1);
    for (long long j = 0; j <= last; ++j) previous = state(j, previous).carry();
  }
  return state_at(t, previous);
}

StepState SpacecraftTimeline::evaluate(const Epoch& t, double t_s, const StepCarry& previous, double elapsed_s) const {
  StepState st;
  st.t_s = t_s;
  st.t = t;

  Vec3 sun_from_sc_gcrf = Vec3::Zero();
  if (sun_) {
    const Vec3 r_sun = sun_->position_gcrf_m(st.t);
    st.sun_gcrf = r_sun.normalized();
    st.sc_gcrf = propagator_->state_gcrf(st.t);
    const Vec3 to_sun = r_sun - st.sc_gcrf.r_m;
    st.sun_distance_m = to_sun.norm();
    sun_from_sc_gcrf = to_sun / st.sun_distance_m;
    st.body.sunlit_fraction = sunlit_fraction(st.sc_gcrf.r_m, r_sun, scenario_->eclipse);
    const AttitudeProfile& attitude = config_->attitude;
    st.q_body_gcrf = attitude.target(st.t, t_s, st.body.sunlit_fraction, st.sc_gcrf.r_m, st.sc_gcrf.v_mps,
                                     sun_from_sc_gcrf);
    // A rate-limited attitude turns from the step before toward its law (the first step starts on
    // it); a mode that began since that step starts its slew when it begins.
    if (attitude.rate_limited() && previous.q_body_gcrf) {
      const double began_s = attitude.mode_at(t_s).from_s;
      const double turning_s = began_s > t_s - elapsed_s ? t_s - began_s : elapsed_s;
      st.q_body_gcrf = slew_toward(*previous.q_body_gcrf, st.q_body_gcrf, attitude.max_rate_rad_s * turning_s);
    }
    st.body.sun_body = (st.q_body_gcrf * sun_from_sc_gcrf).normalized();
    // The Earth's albedo and infrared, seen from this position, turned into the body frame.
    if (scenario_->earth_radiation) {
      const EarthRadiationInput in = EarthRadiationInput::at(st.t, st.sc_gcrf.r_m, r_sun);
      const DirectionalSource earth_gcrf = scenario_->earth_radiation->source->source_gcrf(in);
      earth_gcrf.rotate_into(st.q_body_gcrf.toRotationMatrix(), st.body.earth);
    }
  } else {
    // A Sun fixed in the body frame: no orbit, no eclipse, the same geometry at every step.
    st.sun_gcrf = Vec3::Zero();
    st.body.sunlit_fraction = 1.0;
    st.body.sun_body = scenario_->sun.direction_body;
  }
  steer_panels(st, previous, elapsed_s);
  return st;
}

double SpacecraftTimeline::sunlit_fraction_at(double t_s) const {
  if (!sun_) return 1.0;
  const Epoch t = start() + t_s;
  return sunlit_fraction(propagator_->state_gcrf(t).r_m, sun_->position_gcrf_m(t), scenario_->eclipse);
}

StepState SpacecraftTimeline::state_toward(const Vec3& sun_body) const {
  StepState st;
  st.index = -1;
  st.t = start();
  st.sun_gcrf = Vec3::Zero();
  st.body.sunlit_fraction = 1.0;
  st.body.sun_body = sun_body;
  steer_panels(st, {}, 0.0);
  return st;
}

// The Sun's disk and the panels' hinges for the Sun in st.body.sun_body at st.sun_distance_m.
void SpacecraftTimeline::steer_panels(StepState& st, const StepCarry& previous, double elapsed_s) const {
  // The finite solar disk: its angular radius at this step's distance (1 au for a fixed Sun).
  if (scenario_->solver.sun_disk) st.body.sun_angular_radius_rad = sun_angular_radius(st.sun_distance_m);

  const auto& panels = config_->spacecraft.panels;
  st.hinges.resize(panels.size());
  bool moved = false;
  for (size_t i = 0; i < panels.size(); ++i) {
    const Steering& steering = config_->steering[i];
    if (steering.type == Steering::Type::fixed) continue;
    // The first step (or any step without a rate limit) turns straight to the best angle.
    const bool limited = steering.rate_limited() && i < previous.hinges.size();
    const HingeAngles start = limited ? previous.hinges[i] : HingeAngles{};
    const double max_step = limited ? steering.max_rate_rad_s * elapsed_s : std::numeric_limits<double>::infinity();
    st.hinges[i] = steer(panels[i], steering, st.body.sun_body, start, max_step);
    moved = true;
  }
  if (moved) {
    st.body.panel_poses.resize(panels.size());
    for (size_t i = 0; i < panels.size(); ++i)
      st.body.panel_poses[i] = steering_pose(config_->steering[i], st.hinges[i]);
  }
}

double solar_flux_w_m2(const StepState& state) {
  const double au = kAstronomicalUnit_m / state.sun_distance_m;
  return kSolarFluxAt1Au_W_m2 * au * au;
}

long long run_batch_steps(const Scenario& scenario, const RunOptions& options) {
  long long batch = std::max(1, options.batch_steps);
  // A batch holds every one of its steps' results; with per-cell detail that is 8 bytes per cell
  // per step, so a 4096 x 4096 panel would need 34 GiB for 256 steps. Cap the batch so its cells
  // stay within kMaxBatchCellBytes (one step always fits: the limits bound a step's cells).
  if (options.solve.cells) {
    constexpr long long kMaxBatchCellBytes = 256LL << 20;
    long long cells_per_step = 0;
    for (const SpacecraftConfig& sc : scenario.spacecraft) {
      for (const Panel& p : sc.spacecraft.panels) cells_per_step += p.cell_count();
    }
    const long long bytes_per_step = std::max(1LL, cells_per_step) * static_cast<long long>(sizeof(double));
    batch = std::clamp(kMaxBatchCellBytes / bytes_per_step, 1LL, batch);
  }
  return batch;
}

struct StepRunner::Impl {
  const Scenario& scenario;
  SolverFactory make_solver;
  RunOptions options;
  size_t n_sc = 0;
  long long total = 0;
  long long batch = 1;
  long long next = 0;
  std::vector<SpacecraftTimeline> timelines;
  std::vector<SpacecraftPower> power_models;
  // One solver per spacecraft per worker thread: ShadowSolver::solve is not re-entrant. The same
  // for the reflection tracers of the spacecraft whose SRP follows reflected light.
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<ShadowSolver>>> solvers;
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<SrpTracer>>> tracers;
  std::vector<std::vector<StepState>> states;
  std::vector<std::vector<Illumination>> results;
  std::vector<StepCarry> last_carry;
  // The carried state (temperatures, state of charge) of each spacecraft that has one, advanced in
  // step order as the steps are handed to the sink.
  std::vector<std::unique_ptr<internal::StateCarrier>> carriers;

  Impl(const Scenario& s, SolverFactory factory, const RunOptions& o)
      : scenario(s),
        make_solver(std::move(factory)),
        options(o),
        n_sc(s.spacecraft.size()),
        total(s.step_count()),
        solvers([n = s.spacecraft.size()] { return std::vector<std::unique_ptr<ShadowSolver>>(n); }),
        tracers([n = s.spacecraft.size()] { return std::vector<std::unique_ptr<SrpTracer>>(n); }) {
    check_limits(estimate_run(scenario, options), "the run");
    timelines.reserve(n_sc);
    for (size_t i = 0; i < n_sc; ++i) timelines.emplace_back(scenario, i);
    batch = run_batch_steps(scenario, options);
    // The electrical models, built once (the cell fit, the strings) and shared read-only by the
    // workers: evaluating them is as costly as a projection step, so it runs in the parallel batch.
    // Panels with a "thermal" key are left to the carried state, which evaluates them in step order
    // at their temperature.
    power_models.resize(n_sc);
    for (size_t sc = 0; sc < n_sc && options.power; ++sc) power_models[sc] = SpacecraftPower(scenario.spacecraft[sc]);
    carriers.resize(n_sc);
    for (size_t sc = 0; sc < n_sc; ++sc) {
      const SpacecraftConfig& cfg = scenario.spacecraft[sc];
      if (!cfg.carries_state()) continue;
      const bool resumed = options.first_step > 0 && sc < options.carried.size();
      UMBRA_CHECK(options.first_step <= 0 || resumed);
      carriers[sc] = std::make_unique<internal::StateCarrier>(scenario, cfg, options.power,
                                                              resumed ? options.carried[sc] : initial_carried_state(cfg));
    }
    states.resize(n_sc);
    results.resize(n_sc);
    last_carry.resize(n_sc);
    next = std::clamp(options.first_step, 0LL, total);
    // A resumed run replays the (cheap, solver-free) steering pass of the steps already written, so
    // rate-limited hinges continue exactly where an uninterrupted run would have them.
    for (size_t sc = 0; sc < n_sc; ++sc) {
      if (!timelines[sc].sequential_steering()) continue;
      for (long long k = 0; k < next; ++k) last_carry[sc] = timelines[sc].state(k, last_carry[sc]).carry();
    }
  }

  // Every spacecraft's state at each step of the batch (the steering may depend on the last step).
  void place_batch(long long start, long long count) {
    for (size_t sc = 0; sc < n_sc; ++sc) {
      states[sc].resize(static_cast<size_t>(count));
      results[sc].resize(static_cast<size_t>(count));
      const SpacecraftTimeline& tl = timelines[sc];
      if (tl.sequential_steering()) {
        for (long long k = 0; k < count; ++k) {
          states[sc][static_cast<size_t>(k)] = tl.state(start + k, last_carry[sc]);
          last_carry[sc] = states[sc][static_cast<size_t>(k)].carry();
        }
      } else {
        tbb::parallel_for(0LL, count,
                          [&](long long k) { states[sc][static_cast<size_t>(k)] = tl.state(start + k, {}); });
      }
    }
  }

  // The solves of batch steps [begin, end), every spacecraft's, in parallel.
  void solve_steps(long long begin, long long end) {
    const auto n = static_cast<long long>(n_sc);
    tbb::parallel_for(begin * n, end * n, [&](long long job) {
      const size_t sc = static_cast<size_t>(job % static_cast<long long>(n_sc));
      const size_t k = static_cast<size_t>(job / static_cast<long long>(n_sc));
      auto& mine = solvers.local();
      if (!mine[sc]) mine[sc] = make_solver(scenario.spacecraft[sc].spacecraft);
      // Isolation keeps this thread from picking up another outer step (and re-entering its own
      // solver) while it waits inside the solver's nested parallel loop.
      tbb::this_task_arena::isolate([&] { mine[sc]->solve(states[sc][k].body, options.solve, results[sc][k]); });
      power_models[sc].evaluate(states[sc][k], results[sc][k], options.power_strings);
      if (options.solve.faces && traces_reflections(scenario.spacecraft[sc])) {
        auto& tracer = tracers.local()[sc];
        if (!tracer) tracer = std::make_unique<SrpTracer>(scenario, scenario.spacecraft[sc]);
        tbb::this_task_arena::isolate([&] { tracer->trace(states[sc][k], results[sc][k]); });
      }
    });
  }
};

StepRunner::StepRunner(const Scenario& scenario, SolverFactory make_solver, const RunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, std::move(make_solver), options)) {}
StepRunner::~StepRunner() = default;

long long StepRunner::total_steps() const { return impl_->total; }
long long StepRunner::done() const { return impl_->next; }

CarriedState StepRunner::carried(size_t spacecraft) const {
  const auto& carrier = impl_->carriers.at(spacecraft);
  return carrier ? carrier->state() : CarriedState{};
}

bool StepRunner::next_batch(StepSink& sink, long long max_steps) {
  Impl& m = *impl_;
  if (m.next >= m.total) return false;
  if (m.options.cancel && m.options.cancel->load()) return false;
  const long long start = m.next;
  const long long count = std::min({m.batch, m.total - start, std::max(1LL, max_steps)});
  m.place_batch(start, count);
  // The batch in chunks, each written (in time order, by one task) while the next is solved: the
  // writing (a CSV row per panel and face per step) overlaps the solves instead of leaving the
  // other threads idle after them.
  constexpr long long kChunks = 8;
  const long long chunk = (count + kChunks - 1) / kChunks;
  auto write = [&](long long begin, long long end) {
    for (long long k = begin; k < end; ++k) {
      for (size_t sc = 0; sc < m.n_sc; ++sc) {
        StepState& state = m.states[sc][static_cast<size_t>(k)];
        if (m.carriers[sc]) m.carriers[sc]->advance(state, m.results[sc][static_cast<size_t>(k)]);
        sink.write(sc, state, m.results[sc][static_cast<size_t>(k)]);
      }
    }
  };
  m.solve_steps(0, std::min(chunk, count));
  for (long long begin = 0; begin < count; begin += chunk) {
    const long long end = std::min(begin + chunk, count);
    if (end == count) {
      write(begin, end);
      break;
    }
    tbb::task_group writer;
    writer.run([&write, begin, end] { write(begin, end); });
    m.solve_steps(end, std::min(end + chunk, count));
    writer.wait();
  }
  m.next = start + count;
  if (m.options.progress) m.options.progress(m.next, m.total);
  return true;
}

long long run_simulation(const Scenario& scenario, const SolverFactory& make_solver, StepSink& sink,
                         const RunOptions& options) {
  StepRunner runner(scenario, make_solver, options);
  while (runner.next_batch(sink)) {
  }
  return runner.done();
}

}  // namespace umbra
