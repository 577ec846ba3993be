// Tests of the ray tracer's adaptive mode (RaytraceOptions::adaptive) and of its culling of rays
// that cannot reach an occluder (RaytraceOptions::cull), both against the full, every-ray trace.
//
// The adaptive mode promises: a cell's result equals the full mode's wherever the cell's region
// (the 4-connected set of cells sharing its full-mode value) contains a traced cell, and every
// region that contains a lattice cell is found. The family tests check that on generated scenes,
// with the region analysis done here from the full mask: on fine grids (features many lattice
// pitches wide) the masks are equal cell for cell; on coarse grids no guaranteed cell differs.

#include "umbra/raytrace/embree_shadow_solver.hpp"

#include "umbra/model/error.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <queue>
#include <sstream>

#include "support/compare.hpp"
#include "support/rng.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

using test::Rng;
using test::sun_toward;

RaytraceOptions adaptive_options(int k, int spacing) {
  RaytraceOptions options;
  options.samples_per_cell = k;
  options.adaptive = true;
  options.adaptive_spacing = spacing;
  return options;
}

/// The lattice of the adaptive mode: cells (min(c S, M - 1), min(r S, N - 1)).
bool is_lattice_cell(int i, int j, int m, int n, int spacing) {
  return (i % spacing == 0 || i == m - 1) && (j % spacing == 0 || j == n - 1);
}

/// Marks every cell whose 4-connected region of equal full-mode value contains a lattice cell:
/// the cells the adaptive mode guarantees.
std::vector<char> guaranteed_cells(const std::vector<double>& full, int m, int n, int spacing) {
  std::vector<int> region(full.size(), -1);
  std::vector<char> has_lattice;
  int regions = 0;
  for (int start = 0; start < m * n; ++start) {
    if (region[start] >= 0) continue;
    has_lattice.push_back(0);
    std::queue<int> todo;
    todo.push(start);
    region[start] = regions;
    while (!todo.empty()) {
      const int c = todo.front();
      todo.pop();
      const int i = c % m;
      const int j = c / m;
      if (is_lattice_cell(i, j, m, n, spacing)) has_lattice[regions] = 1;
      const int neighbours[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& nb : neighbours) {
        if (nb[0] < 0 || nb[1] < 0 || nb[0] >= m || nb[1] >= n) continue;
        const int d = nb[1] * m + nb[0];
        if (region[d] < 0 && full[d] == full[c]) {
          region[d] = regions;
          todo.push(d);
        }
      }
    }
    ++regions;
  }
  std::vector<char> guaranteed(full.size());
  for (size_t c = 0; c < full.size(); ++c) guaranteed[c] = has_lattice[region[c]];
  return guaranteed;
}

/// One generated case: a panel in z = 0 (random size and grid), one to three random boxes above
/// it, sometimes an open triangle and a second panel as occluders, and a random Sun in front.
/// `fine`: grids of 8 to 12.5 mm cells, so that the lattice pitch (at most 8 cells, 10 cm) is well
/// under the 0.2 m that the smallest box casts; otherwise 16 to 155 cells a side, where features
/// narrower than the pitch are common.
struct Case {
  Spacecraft craft;
  Vec3 sun;
  int k = 1;
  int spacing = 8;
  std::string describe;
};

Case generate(unsigned seed, bool fine = false) {
  Rng rng(seed);
  Case c;
  const double length = rng.uniform(1.0, 3.0);
  const double width = rng.uniform(0.5, 2.0);
  const double pitch = rng.uniform(0.008, 0.0125);
  const int m = fine ? static_cast<int>(std::ceil(length / pitch)) : rng.integer(16, 155);
  const int n = fine ? static_cast<int>(std::ceil(width / pitch)) : rng.integer(16, 155);
  c.craft.panels.push_back(Panel::from_corner("p", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), length, width, m, n));
  const int boxes = rng.integer(1, 3);
  for (int b = 0; b < boxes; ++b) {
    const Vec3 size = rng.uniform_vec3(0.2, 0.8);
    const Vec3 centre = rng.uniform_vec3(Vec3(-0.3, -0.3, 0.6), Vec3(length + 0.3, width + 0.3, 1.5));
    c.craft.parts.push_back({"box", TriangleMesh::box(size, centre, rng.rotation())});
  }
  if (rng.integer(0, 2) == 0) {
    const Vec3 a = rng.uniform_vec3(Vec3(0, 0, 0.3), Vec3(length, width, 1.0));
    const Vec3 b = a + rng.uniform_vec3(Vec3(0.3, -0.2, -0.1), Vec3(0.8, 0.2, 0.1));
    const Vec3 d = a + rng.uniform_vec3(Vec3(-0.2, 0.3, -0.1), Vec3(0.2, 0.8, 0.1));
    c.craft.parts.push_back({"triangle", TriangleMesh::from_triangles({a, b, d}, {{0, 1, 2}})});
  }
  if (rng.integer(0, 2) == 0) {
    // A second panel, tilted, partly over the first: panel-on-panel shadowing.
    const Mat3 r = Eigen::AngleAxisd(rng.uniform(-0.5, 0.5), Vec3::UnitY()).toRotationMatrix();
    const Vec3 corner = rng.uniform_vec3(Vec3(0, 0, 0.2), Vec3(length / 2, width / 2, 0.6));
    const double q_length = rng.uniform(0.4, 1.0);
    const double q_width = rng.uniform(0.3, 0.8);
    const int q_m = rng.integer(8, 47);
    const int q_n = rng.integer(8, 47);
    c.craft.panels.push_back(
        Panel::from_corner("q", corner, r * Vec3::UnitX(), Vec3::UnitY(), q_length, q_width, q_m, q_n));
  }
  // Sun in front of the panel, at least 12 degrees above its plane.
  const double elevation = rng.uniform(0.2, 1.0);
  const double azimuth = rng.uniform(0, 2 * std::numbers::pi);
  const double horizontal = std::sqrt(1 - elevation * elevation);
  c.sun = Vec3(horizontal * std::cos(azimuth), horizontal * std::sin(azimuth), elevation);
  c.k = rng.integer(0, 3) == 0 ? 2 : 1;
  const int spacings[] = {4, 8, 8, 16};
  c.spacing = spacings[rng.integer(0, fine ? 2 : 3)];
  std::ostringstream os;
  os << "seed " << seed << ": " << m << " x " << n << " cells, " << c.craft.parts.size() << " parts, "
     << c.craft.panels.size() << " panels, k " << c.k << ", spacing " << c.spacing << ", sun " << c.sun.transpose();
  c.describe = os.str();
  return c;
}

/// Solves a case in the full and the adaptive mode; returns, per panel the Sun reaches, the number
/// of cells that differ and the number that differ although guaranteed (must be 0).
struct Comparison {
  int panels = 0;
  int differing_cells = 0;
  int differing_guaranteed_cells = 0;
  long long full_rays = 0;
  long long adaptive_rays = 0;
};

Comparison compare(const Case& c) {
  RaytraceOptions full_options;
  full_options.samples_per_cell = c.k;
  EmbreeShadowSolver full(c.craft, full_options);
  EmbreeShadowSolver adaptive(c.craft, adaptive_options(c.k, c.spacing));
  const Illumination a = adaptive.solve(sun_toward(c.sun));
  const Illumination f = full.solve(sun_toward(c.sun));
  Comparison result;
  result.full_rays = full.last_ray_count();
  result.adaptive_rays = adaptive.last_ray_count();
  for (size_t p = 0; p < c.craft.panels.size(); ++p) {
    const Panel& panel = c.craft.panels[p];
    const std::vector<double>& fm = f.panels[p].cell_lit_fraction;
    const std::vector<double>& am = a.panels[p].cell_lit_fraction;
    EXPECT_EQ(am.size(), fm.size());
    if (am.size() != fm.size()) continue;
    ++result.panels;
    const std::vector<char> guaranteed = guaranteed_cells(fm, panel.cells_u, panel.cells_v, c.spacing);
    int differ = 0;
    for (size_t cell = 0; cell < fm.size(); ++cell) {
      if (am[cell] == fm[cell]) continue;
      ++differ;
      result.differing_guaranteed_cells += guaranteed[cell] != 0 ? 1 : 0;
    }
    result.differing_cells += differ;
    // Equal masks give equal totals: both are sums of the same integer counts.
    if (differ == 0) {
      EXPECT_EQ(a.panels[p].lit_fraction, f.panels[p].lit_fraction) << c.describe << ", panel " << p;
    }
  }
  return result;
}

// The generated family on grids of about 1 cm cells, where every feature of the scenes is several
// lattice pitches wide: the adaptive mask equals the full mask, cell for cell, in every case, from
// far fewer rays.
TEST(AdaptiveRaytrace, EqualsFullMaskOnGeneratedFamily) {
  long long full_rays = 0;
  long long adaptive_rays = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Case c = generate(seed, true);
    const Comparison r = compare(c);
    EXPECT_EQ(r.differing_cells, 0) << c.describe;
    full_rays += r.full_rays;
    adaptive_rays += r.adaptive_rays;
  }
  EXPECT_LT(adaptive_rays * 3, full_rays) << adaptive_rays << " of " << full_rays;
}

// The generated family on coarse grids too (16 to 155 cells a side, lattice pitch up to 16 cells,
// so up to a third of the panel), where a shadow sliver can fit between lattice cells: no
// guaranteed cell ever differs, and whole masks are equal in most cases (109 of these 120; the
// others miss a sliver at a panel edge or between two shadows, smaller than the pitch).
TEST(AdaptiveRaytrace, KeepsItsGuaranteeOnCoarseGrids) {
  constexpr int kCases = 120;
  int equal_cases = 0;
  for (unsigned seed = 1; seed <= kCases; ++seed) {
    const Case c = generate(seed);
    const Comparison r = compare(c);
    EXPECT_EQ(r.differing_guaranteed_cells, 0) << c.describe;
    EXPECT_GE(r.panels, 1);
    equal_cases += r.differing_cells == 0 ? 1 : 0;
  }
  EXPECT_GE(equal_cases, kCases * 85 / 100) << equal_cases << " of " << kCases;
}

// The default scenario's geometry (the 1 x 1 x 1.5 m bus shading the root of the 2 m x 1 m wing)
// at 1000 x 1000 cells: the same mask, cell for cell, from a tenth of the rays or fewer (the
// shadow's straight edges cross about 1500 cells; the lattice at pitch 8 is 1/64 of the grid).
TEST(AdaptiveRaytrace, DefaultSceneTracesAFractionOfTheRays) {
  const Spacecraft craft = test::bus_and_wing(1000);
  const BodyFrameState sun = sun_toward(test::default_sun());
  EmbreeShadowSolver full(craft);
  EmbreeShadowSolver adaptive(craft, adaptive_options(1, 8));
  const Illumination f = full.solve(sun);
  const Illumination a = adaptive.solve(sun);
  EXPECT_TRUE(test::same_values(a.panels[0].cell_lit_fraction, f.panels[0].cell_lit_fraction));
  EXPECT_EQ(a.panels[0].lit_fraction, f.panels[0].lit_fraction);
  EXPECT_GT(f.panels[0].lit_fraction, 0.5);
  EXPECT_LT(f.panels[0].lit_fraction, 0.9);
  EXPECT_EQ(full.last_ray_count(), 1000 * 1000);
  EXPECT_LE(adaptive.last_ray_count() * 10, full.last_ray_count()) << adaptive.last_ray_count();
  // Totals only: the same numbers without the cell buffer.
  const Illumination totals = adaptive.solve(sun, SolveOptions{false});
  EXPECT_TRUE(totals.panels[0].cell_lit_fraction.empty());
  EXPECT_EQ(totals.panels[0].lit_fraction, f.panels[0].lit_fraction);
}

// The stated limit: a shadow narrower than the pitch that falls between lattice cells is missed.
// A rod 2 cm wide (2 cells at 1 cm) over the floor, along u, its shadow on rows 3 and 4 (cell
// centres at 0.035 m and 0.045 m); the lattice at pitch 8 samples rows 0 and 8 only. With the Sun
// along the normal the shadow is the rod's footprint, y in [0.03, 0.05].
TEST(AdaptiveRaytrace, MissesAFeatureBetweenLatticeCells) {
  Spacecraft craft;
  craft.parts.push_back({"rod", TriangleMesh::box({1.5, 0.02, 0.02}, {0.5, 0.04, 0.5})});
  craft.panels.push_back(Panel::from_corner("floor", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1.0, 0.64, 100, 64));
  const BodyFrameState sun = sun_toward(Vec3::UnitZ());
  const Illumination f = EmbreeShadowSolver(craft).solve(sun);
  const Illumination a8 = EmbreeShadowSolver(craft, adaptive_options(1, 8)).solve(sun);
  const Illumination a4 = EmbreeShadowSolver(craft, adaptive_options(1, 4)).solve(sun);
  EXPECT_NEAR(f.panels[0].lit_fraction, 1.0 - 2.0 / 64.0, 1e-12);  // rows 3 and 4, every column
  EXPECT_EQ(a8.panels[0].lit_fraction, 1.0);                       // missed: no lattice cell is in it
  // At pitch 4, row 4 is a lattice row: found, and traced out to its whole extent.
  EXPECT_TRUE(test::same_values(a4.panels[0].cell_lit_fraction, f.panels[0].cell_lit_fraction));
}

// Grids smaller than one block, not multiples of the pitch, one cell wide: all exact here (every
// region of these scenes holds a lattice cell), and the reference single-ray path agrees.
TEST(AdaptiveRaytrace, OddGridSizes) {
  for (const auto& [m, n] :
       std::vector<std::pair<int, int>>{{1, 1}, {1, 37}, {37, 1}, {3, 5}, {9, 9}, {17, 33}, {64, 64}}) {
    Spacecraft craft;
    craft.parts.push_back({"box", TriangleMesh::box({1.2, 1.2, 0.5}, {0.4, 0.3, 1.0})});
    craft.panels.push_back(test::floor_panel(m, n));
    const BodyFrameState sun = sun_toward({0.3, 0.2, 1.0});
    const Illumination f = EmbreeShadowSolver(craft).solve(sun);
    RaytraceOptions singles = adaptive_options(1, 8);
    singles.use_packets = false;
    for (const RaytraceOptions& options : {adaptive_options(1, 8), adaptive_options(3, 4), singles}) {
      RaytraceOptions reference_options;
      reference_options.samples_per_cell = options.samples_per_cell;
      const Illumination ref = EmbreeShadowSolver(craft, reference_options).solve(sun);
      const Illumination a = EmbreeShadowSolver(craft, options).solve(sun);
      const std::vector<char> guaranteed =
          guaranteed_cells(ref.panels[0].cell_lit_fraction, m, n, options.adaptive_spacing);
      for (size_t c = 0; c < guaranteed.size(); ++c) {
        if (guaranteed[c] != 0) {
          EXPECT_EQ(a.panels[0].cell_lit_fraction[c], ref.panels[0].cell_lit_fraction[c])
              << m << " x " << n << " " << options;
        }
      }
    }
    if (m >= 9 && n >= 9) {
      EXPECT_LT(f.panels[0].lit_fraction, 1.0) << m << " x " << n;
    }
  }
}

TEST(AdaptiveRaytrace, ThreadCountDoesNotChangeTheResult) {
  const Case c = generate(7, true);
  EmbreeShadowSolver solver(c.craft, adaptive_options(2, 8));
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    return solver.solve(sun_toward(c.sun));
  };
  const Illumination one = run(1);
  const Illumination two = run(2);
  for (size_t p = 0; p < one.panels.size(); ++p) {
    EXPECT_TRUE(test::same_values(one.panels[p].cell_lit_fraction, two.panels[p].cell_lit_fraction)) << "panel " << p;
    EXPECT_EQ(one.panels[p].lit_fraction, two.panels[p].lit_fraction);
  }
}

TEST(AdaptiveRaytrace, RejectsBadSpacing) {
  Spacecraft craft;
  craft.panels.push_back(Panel::from_corner("p", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1, 1, 8, 8));
  for (int spacing : {0, 2, 6, 2048}) {
    EXPECT_THROW(EmbreeShadowSolver(craft, adaptive_options(1, spacing)), InternalError) << spacing;
  }
  EXPECT_NO_THROW(EmbreeShadowSolver(craft, adaptive_options(1, 4)));
  RaytraceOptions off;  // the spacing is not looked at when the mode is off
  off.adaptive_spacing = 3;
  EXPECT_NO_THROW(EmbreeShadowSolver(craft, off));
}

// Culling changes nothing: on the generated family (oblique Suns down to 12 degrees, panels over
// panels), every cell equals the trace of every ray through every scene.
TEST(RaytraceCulling, MatchesTracingEveryRay) {
  for (unsigned seed = 500; seed < 560; ++seed) {
    const Case c = generate(seed);
    RaytraceOptions culled;
    culled.samples_per_cell = c.k;
    RaytraceOptions everything = culled;
    everything.cull = false;
    const Illumination a = EmbreeShadowSolver(c.craft, culled).solve(sun_toward(c.sun));
    const Illumination b = EmbreeShadowSolver(c.craft, everything).solve(sun_toward(c.sun));
    for (size_t p = 0; p < a.panels.size(); ++p) {
      EXPECT_TRUE(test::same_values(a.panels[p].cell_lit_fraction, b.panels[p].cell_lit_fraction))
          << c.describe << ", panel " << p;
    }
  }
}

// A grazing Sun (0.5 degrees above the panel) stretches a shadow far along the panel: the culling
// footprint must stretch with it. A post 5 cm square, 0.3 m tall, at the near end; its shadow runs
// 0.3 / tan(0.5 deg) = 34 m, past the far end of the 2 m panel.
TEST(RaytraceCulling, GrazingSunKeepsLongShadows) {
  Spacecraft craft;
  craft.parts.push_back({"post", TriangleMesh::box({0.05, 0.05, 0.3}, {-0.05, 0.495, 0.15})});
  craft.panels.push_back(Panel::from_corner("floor", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 2.0, 1.0, 200, 100));
  const double e = 0.5 * kDegToRad;
  const BodyFrameState sun = sun_toward({-std::cos(e), 0.0, std::sin(e)});
  RaytraceOptions everything;
  everything.cull = false;
  const PanelIllumination a = EmbreeShadowSolver(craft).solve(sun).panels[0];
  const PanelIllumination b = EmbreeShadowSolver(craft, everything).solve(sun).panels[0];
  EXPECT_TRUE(test::same_values(a.cell_lit_fraction, b.cell_lit_fraction));
  // The strip y in [0.47, 0.52] is dark along the whole length: rows 47 ... 51 (centres 0.475 ...
  // 0.515 m at pitch 1 cm).
  EXPECT_EQ(a.cell_lit_fraction[50 * 200 + 199], 0.0);
  EXPECT_NEAR(a.lit_fraction, 1.0 - 5.0 / 100.0, 1e-12);
}

}  // namespace
}  // namespace umbra
