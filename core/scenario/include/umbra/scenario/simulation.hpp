#pragma once
// The time loop: epoch -> Sun (SunModel) and spacecraft state (Propagator) -> Earth eclipse ->
// attitude -> Sun in the body frame -> panel steering -> ShadowSolver -> rows. Steps are
// independent (unless a panel's slew rate is limited, which only makes the cheap steering pass
// sequential), so they are solved in parallel batches and handed to the sink in time order.

#include "umbra/model/illumination.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/flight/sun.hpp"

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

/// What a step takes over from the step before when steps are sequential
/// (SpacecraftTimeline::sequential_steering()): the hinges of rate-limited panels and the attitude
/// of a rate-limited slew, and when that step was. Empty ({}) for the first step, or when nothing
/// is rate-limited: then each step turns straight to its laws.
struct StepCarry {
  std::vector<HingeAngles> hinges;                ///< per panel; empty: none
  std::optional<Eigen::Quaterniond> q_body_gcrf;  ///< the attitude; none: none
  double t_s = 0;                                 ///< that step's time, seconds since the epoch
};

/// Everything about one spacecraft at one step except the solver's result.
struct StepState {
  long long index = 0;
  Epoch t;
  double t_s = 0;                               ///< seconds since the scenario epoch
  Vec3 sun_gcrf = Vec3::UnitX();                ///< unit vector Earth centre -> Sun, GCRF (fixed Sun: NaN-free zero)
  double sun_distance_m = kAstronomicalUnit_m;  ///< spacecraft -> Sun distance [m]
  StateVector sc_gcrf;                          ///< spacecraft position and velocity, GCRF (zero for a fixed Sun)
  Eigen::Quaterniond q_body_gcrf = Eigen::Quaterniond::Identity();
  std::vector<HingeAngles> hinges;  ///< per panel
  BodyFrameState body;              ///< what the solver sees: sun_body, sunlit fraction, poses
  /// Per panel, filled by run_simulation after the solve for panels with an electrical layout
  /// (empty optional otherwise): the power at the operating point and with the lit area spread
  /// evenly (PanelPowerModel::evaluate / evaluate_ideal).
  std::vector<std::optional<PanelPower>> power;
  std::vector<std::optional<PanelPower>> power_ideal;
  /// With srp.bounces > 1, filled after the solve (SrpTracer): the light the surfaces reflect onto
  /// each other, which step_srp adds to the direct light's force.
  std::optional<ReflectedSrp> reflections;
  /// Filled in step order (the carried state, below) for a spacecraft with panels that have a
  /// "thermal" key: per panel, the plate's temperature at the end of the step [C] (empty optional
  /// for the others). Such a panel's `power` was computed at its temperature at the start of the
  /// step: the previous step's value here (initial_c at the first step).
  std::vector<std::optional<double>> temperature_c;
  /// With a `power_system`: the step's budget (array power = the sum of `power`), its state of
  /// charge at the end of the step.
  std::optional<PowerBudgetStep> power_budget;

  /// What the next step needs of this one when steps are sequential.
  StepCarry carry() const { return {hinges, q_body_gcrf, t_s}; }
};

/// What a run carries from one step of a spacecraft to the next: its thermal panels' temperatures
/// and its battery's state of charge, as after the last step written. A resumed run restores it
/// (RunOptions::carried), read back from the last rows it wrote: the values are carried as they are
/// printed (the temperature in C, printed to round-trip), so a resumed run continues bit for bit.
struct CarriedState {
  std::vector<std::optional<double>> temperature_c;  ///< per panel; set for the panels with a "thermal" key
  std::optional<double> soc;                         ///< with a power_system
};

/// The state before the first step: every thermal panel at its initial_c, the battery at its initial_soc.
CarriedState initial_carried_state(const SpacecraftConfig& sc);

/// Irradiance on a plane facing the Sun at the state's Sun distance, before any shadow or
/// eclipse [W/m^2]: kSolarFluxAt1Au_W_m2 scaled by the inverse square of the distance in au.
double solar_flux_w_m2(const StepState& state);

/// The geometry of one spacecraft over the run: builds its SunModel and Propagator once.
class SpacecraftTimeline {
 public:
  SpacecraftTimeline(const Scenario& scenario, size_t spacecraft_index);

  long long step_count() const { return steps_; }
  /// True when some panel's slew rate or the attitude's is limited, so step k needs step k-1's
  /// hinge angles or attitude (StepCarry).
  bool sequential_steering() const { return sequential_; }
  /// The state at step k; `previous` is step k-1's carry (empty for the first step or when
  /// nothing is rate-limited). The rate limits allow one step_s of turning.
  StepState state(long long k, const StepCarry& previous) const;
  /// The state at any instant (for snapshots); index is -1. With a carry, the rate limits allow
  /// the time since its step of turning.
  StepState state_at(const Epoch& t, const StepCarry& previous = {}) const;
  /// The state at step k as a run from step 0 reaches it: rate-limited steering is replayed over
  /// the steps before (cheap, no solver), so the hinges are where the run has them.
  StepState replayed_state(long long k) const;
  /// The same at any instant: steering replayed over the run's steps before t (index -1).
  StepState replayed_state_at(const Epoch& t) const;
  /// The scenario epoch, or J2000 for a fixed-Sun scenario that has none.
  Epoch start() const;
  /// The state of a Sun fixed at the unit `sun_body` in the body frame, as a fixed-Sun scenario's
  /// first step has it: 1 au away, no eclipse, every panel turned straight to its steering law's
  /// best angle (rate limits do not apply: there is no step before). Index -1, at start().
  StepState state_toward(const Vec3& sun_body) const;
  /// The Earth's shadow alone at t_s seconds since the epoch: the sunlit fraction a step there
  /// would have, from the same Sun and orbit (1 for a fixed Sun). Cheap (no attitude, no panels):
  /// what the eclipse times are refined on between steps (RunSummary).
  double sunlit_fraction_at(double t_s) const;

 private:
  const Scenario* scenario_;
  const SpacecraftConfig* config_;
  StepState evaluate(const Epoch& t, double t_s, const StepCarry& previous, double elapsed_s) const;
  /// Rate-limited hinges turn from previous.hinges by at most their rate x elapsed_s.
  void steer_panels(StepState& st, const StepCarry& previous, double elapsed_s) const;
  std::unique_ptr<SunModel> sun_;
  std::shared_ptr<const Propagator> propagator_;
  long long steps_ = 1;
  bool sequential_ = false;
};

/// The states of one timeline at increasing steps, as a run from step 0 reaches them: rate-limited
/// steering is carried (and replayed over skipped steps) from one call to the next, so walking a
/// run every k-th step (render --frames) costs one cheap steering pass, not one per frame.
class TimelineWalk {
 public:
  explicit TimelineWalk(const SpacecraftTimeline& timeline) : timeline_(&timeline) {}
  /// The state at step k; k must come after the previous call's. Throws std::invalid_argument.
  StepState at(long long k);

 private:
  const SpacecraftTimeline* timeline_;
  long long next_ = 0;  ///< first step whose carry is not yet in `carry_`
  StepCarry carry_;     ///< step next_ - 1's
};

/// Receives the results in time order, spacecraft by spacecraft within a step.
class StepSink {
 public:
  virtual ~StepSink() = default;
  virtual void write(size_t spacecraft_index, const StepState& state, const Illumination& result) = 0;
};

using SolverFactory = std::function<std::unique_ptr<ShadowSolver>(const Spacecraft&)>;

struct RunOptions {
  SolveOptions solve{false};  ///< per-cell results only when asked (a year of masks is large)
  int batch_steps = 256;      ///< steps solved in parallel before they are written
  long long first_step = 0;   ///< resume: steps before this were written by an earlier run
  /// Checked between batches: when it becomes true the run stops after the batch in hand
  /// (Ctrl-C). May be null.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each batch with (steps done, steps in all); may be empty.
  std::function<void(long long, long long)> progress;
  /// Electrical power of the panels with a layout: evaluated on the worker threads right after
  /// each solve, into StepState::power (needs solve.cells for exact mismatch; without cells the
  /// panel's lit fraction is spread evenly). `power_strings` adds every string's operating point.
  bool power = true;
  bool power_strings = false;
  /// The solver `make_solver` builds, for the run's cost estimate (estimate_run, cost.hpp) and its
  /// limits; none: the scenario's solver.method.
  std::optional<SolverMethod> method;
  /// Resume (first_step > 0) of a scenario whose spacecraft carry a state (SpacecraftConfig::
  /// carries_state): that state after step first_step - 1, one entry per spacecraft. Empty: the
  /// initial state (initial_carried_state), right only for a run from step 0.
  std::vector<CarriedState> carried;
};

/// Steps a StepRunner solves at once: options.batch_steps, fewer when their per-cell results would
/// hold more than 256 MiB (at least one).
long long run_batch_steps(const Scenario& scenario, const RunOptions& options);

/// The time loop as a stream: each call to next_batch() solves the next batch of steps of every
/// spacecraft in parallel and hands them to the sink in time order, so a caller can pull a run
/// batch by batch (Python's iterator, a service job between progress reports) in bounded memory.
/// Memory: one batch of results plus one solver per spacecraft per worker thread, independent of
/// the run's length. The constructor checks the run against the limits (check_limits of
/// estimate_run, cost.hpp) and throws InputError before anything is solved.
class StepRunner {
 public:
  StepRunner(const Scenario& scenario, SolverFactory make_solver, const RunOptions& options = {});
  ~StepRunner();
  StepRunner(const StepRunner&) = delete;
  StepRunner& operator=(const StepRunner&) = delete;

  long long total_steps() const;
  /// Steps written so far (including those before options.first_step).
  long long done() const;
  bool finished() const { return done() >= total_steps(); }
  /// Solves and writes the next batch, of at most `max_steps` steps (at least 1): a caller that
  /// hands the run on at a given step (MPI's step blocks) stops there exactly. False when the run
  /// was already complete or is cancelled (options.cancel), in which case nothing is written.
  bool next_batch(StepSink& sink, long long max_steps = std::numeric_limits<long long>::max());
  /// Spacecraft `spacecraft`'s carried state after the last step written (before any: the state it
  /// started from), for one that carries_state(); empty otherwise. A StepRunner built with
  /// first_step = done() and this in RunOptions::carried continues the run bit for bit, as a
  /// resumed run does from the rows.
  CarriedState carried(size_t spacecraft) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs every spacecraft of the scenario over its span (StepRunner to the end) and returns the
/// number of steps written (fewer than step_count() only when cancelled).
long long run_simulation(const Scenario& scenario, const SolverFactory& make_solver, StepSink& sink,
                         const RunOptions& options = {});

}  // namespace umbra
