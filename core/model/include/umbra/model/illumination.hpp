#pragma once
// Result types and the ShadowSolver interface that both algorithms implement, so every caller
// (CLI, tests, benchmarks, image export) can switch algorithms and compare them on identical input.

#include "umbra/model/geometry.hpp"
#include "umbra/model/radiation_source.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"

#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// Everything that changes from one time step to the next, expressed in the body frame.
struct BodyFrameState {
  Vec3 sun_body = Vec3::UnitZ();  ///< unit vector from the spacecraft toward the Sun, body frame
  double sunlit_fraction = 1.0;   ///< fraction of the solar disk not hidden by the Earth, [0, 1]
  /// Angular radius of the solar disk [rad]. 0 is the paper's point Sun (parallel rays), which
  /// every solver assumes; SunDiskSolver (sun_disk.hpp) turns a positive value into a penumbra.
  double sun_angular_radius_rad = 0.0;
  /// Current pose of each panel relative to its scenario pose (steering). Empty: all identity.
  std::vector<Eigen::Isometry3d> panel_poses;
  /// The Earth's albedo and infrared as weighted parallel directions, body frame
  /// (radiation_source.hpp; flight's EarthRadiation builds it). Empty: no Earth light, and the
  /// results' `earth_*` fields stay zero. Independent of sunlit_fraction: the albedo comes from
  /// the Earth's sunlit points, which the source's weights already account for.
  DirectionalSource earth;
};

/// The paper's panel outputs, eq. (5)-(7), plus incidence and per-cell detail.
struct PanelIllumination {
  std::string name;
  double area_m2 = 0;         ///< P_a: panel area [m^2]
  double shadow_area_m2 = 0;  ///< S_a: area not reached by sunlight [m^2]
  double lit_area_m2 = 0;     ///< I_a = P_a - S_a [m^2]
  double lit_fraction = 0;    ///< I_r = I_a / P_a, in [0, 1]
  double incidence_rad = 0;   ///< angle between the Sun and the lit-face normal, [0, pi]
  int cells_u = 0;            ///< M
  int cells_v = 0;            ///< N
  /// Lit fraction of each cell in [0, 1], index j*M + i; empty when per-cell detail was not asked.
  std::vector<double> cell_lit_fraction;
  /// The Earth's light (BodyFrameState::earth) on each side, mean over the side's area, the
  /// spacecraft's own shadows included [W/m^2 per band]; zero without an Earth source.
  BandIrradiance earth_front;
  BandIrradiance earth_back;
};

/// One receiver's light (receiver.hpp): a body face group or a panel side.
struct FaceIllumination {
  std::string name;
  double area_m2 = 0;       ///< the receiver's area [m^2]
  double lit_area_m2 = 0;   ///< sunlit area, the other parts' and panels' shadows taken off [m^2]
  double lit_fraction = 0;  ///< lit_area_m2 / area_m2, in [0, 1]
  double incidence_rad = 0; ///< angle between the Sun and the receiving side's normal, [0, pi]
  Vec3 normal_body = Vec3::UnitZ();     ///< the receiving side's unit normal at this step, body frame
  Vec3 lit_centroid_m = Vec3::Zero();   ///< centroid of the lit area, body frame; the receiver's centroid when none is lit
  /// The Earth's light (BodyFrameState::earth) on the receiving side, mean over its area, the
  /// other parts' shadows included [W/m^2 per band]; zero without an Earth source.
  BandIrradiance earth;
};

/// One solver step's result: every panel of the spacecraft, in scenario order.
struct Illumination {
  Vec3 sun_body = Vec3::UnitZ();
  double sunlit_fraction = 1.0;
  std::vector<PanelIllumination> panels;
  /// With SolveOptions::faces: every receiver (ShadowSolver::receivers()), in that order; else empty.
  std::vector<FaceIllumination> faces;
};

struct SolveOptions {
  bool cells = true;   ///< fill cell_lit_fraction
  bool faces = false;  ///< fill Illumination::faces: every receiver's lit area and centroid
};

/// What ShadowSolver::solve hands an algorithm for one step, after the checks every solver shares.
struct SolveStep {
  const BodyFrameState& state;  ///< as the caller gave it (sun_body possibly not unit)
  /// The Sun direction every algorithm uses: sun_body / |sun_body|, or zero when sun_body is zero
  /// or not finite (then every panel is dark and `lit` is all false).
  Vec3 sun;
  const SolveOptions& options;
  /// The panels at this step's pose (BodyFrameState::panel_poses applied), scenario order.
  const std::vector<Panel>& panels;
  /// Per panel: the Sun is in front of it and the spacecraft not fully eclipsed, so the algorithm
  /// must set its shadow_area_m2 (and, with options.cells, its cell_lit_fraction). The other panels
  /// are already complete (entirely dark) and must be left as they are.
  const std::vector<char>& lit;
  /// With options.faces: the receivers (ShadowSolver::receivers()) and, per receiver, whether the
  /// Sun is in front of its receiving side (and the spacecraft not fully eclipsed): the algorithm
  /// must then set its lit_area_m2 and lit_centroid_m (before the Earth's penumbra). Empty otherwise.
  const std::vector<Receiver>& receivers;
  const std::vector<char>& face_lit;
};

/// A shadow algorithm bound to one spacecraft. Implementations build their acceleration data
/// (BVH, edge adjacency) once in the constructor; solve() is then called once per time step and
/// must not rebuild it.
///
/// solve() is the one entry point and it is not virtual, so no caller and no algorithm can skip a
/// step of the contract: it checks the panel poses, normalises the Sun (the same rule for every
/// algorithm), poses the panels and fills the fields every solver shares (area, incidence, grid,
/// the dark panels), calls the algorithm (solve_lit_panels) for the panels the Sun can reach,
/// finishes their totals from their shadow areas (clamped into [0, P_a]) and applies the Earth's
/// penumbra (apply_sunlit_fraction). The result is complete: lit areas, lit fractions and cells
/// already carry the sunlit fraction.
///
/// solve() parallelises internally and may update per-step state (panel poses in a BVH), so one
/// solver is not called from several threads at once; use one solver per thread.
class ShadowSolver {
 public:
  virtual ~ShadowSolver() = default;
  /// Short method name as used in scenario files and on the command line (`raytrace`, ...).
  virtual std::string_view method() const = 0;

  /// Solves one step into `out` (its buffers are reused across calls to avoid reallocation).
  /// Throws InternalError when state.panel_poses is neither empty nor one pose per panel.
  void solve(const BodyFrameState& state, const SolveOptions& options, Illumination& out);
  Illumination solve(const BodyFrameState& state, const SolveOptions& options = {});

  /// The panels at their scenario pose, as the solver was built with them.
  const std::vector<Panel>& panels() const { return panels_; }
  /// Every surface that receives light (make_receivers() of the spacecraft), in result order.
  const std::vector<Receiver>& receivers() const { return receivers_; }

 protected:
  explicit ShadowSolver(const Spacecraft& spacecraft);
  ShadowSolver(const ShadowSolver&) = default;
  ShadowSolver& operator=(const ShadowSolver&) = default;
  ShadowSolver(ShadowSolver&&) noexcept = default;
  ShadowSolver& operator=(ShadowSolver&&) noexcept = default;

 private:
  /// The algorithm: for every panel k with step.lit[k], set out.panels[k].shadow_area_m2 (and the
  /// cells when asked); out.panels is already sized and prepared.
  virtual void solve_lit_panels(const SolveStep& step, Illumination& out) = 0;

  std::vector<Panel> panels_;
  std::vector<Panel> posed_;
  std::vector<char> lit_;
  std::vector<Receiver> receivers_;
  std::vector<char> face_lit_;
  std::vector<Triangle3> triangles_;  // scratch: one receiver's triangles at the step's pose
};

/// Fills the fields common to every solver for a panel (area, incidence, grid size) and decides
/// the trivial case: returns false when the Sun is behind the panel or in its plane (or the
/// spacecraft is fully eclipsed), in which case the panel is set entirely dark and the solver has
/// nothing more to do.
bool prepare_panel_result(const Panel& panel, const BodyFrameState& state, const SolveOptions& options,
                          PanelIllumination& out);

/// Sets the totals from the shadow area, clamped into [0, P_a] so rounding never leaks outside.
void finish_panel_result(double shadow_area_m2, PanelIllumination& out);

/// The penumbra rule: the lit area (and every cell's lit fraction) scales by the fraction of the
/// solar disk that the Earth leaves visible. Full eclipse is already dark (prepare_panel_result).
/// ShadowSolver::solve applies it; no other caller should.
void apply_sunlit_fraction(double sunlit_fraction, Illumination& result);

/// The same rule for a receiver: incidence, and dark (lit area 0 at its centroid) when the Sun is
/// not in front of its receiving side or the spacecraft is fully eclipsed; returns whether lit.
bool prepare_face_result(const Receiver& receiver, const Vec3& normal, std::span<const Triangle3> triangles,
                         const BodyFrameState& state, FaceIllumination& out);

/// Upper bound on |lit_fraction(raster) - lit_fraction(exact)| for a panel sampled at the centres
/// of a (k*M) x (k*N) grid, given the exact shadow boundary inside the panel as 2D segments in
/// panel coordinates [m]. A sample can be wrong only in a sub-cell the boundary passes through, and
/// a straight segment of extent (du, dv) passes through at most du/hu + dv/hv + 3 sub-cells of a
/// grid of pitch (hu, hv); the bound sums that over the boundary, times the sub-cell area. It
/// shrinks like 1/M as the grid is refined.
double raster_lit_fraction_bound(const Panel& panel, int samples_per_cell,
                                 const std::vector<std::array<Vec2, 2>>& boundary_segments);

std::ostream& operator<<(std::ostream& os, const PanelIllumination& result);

}  // namespace umbra
