// The renderer (raytrace's SceneRenderer) and `umbra render`'s pieces: a scene with a known
// picture, the sun view against the exact projection solver within a derived pixel bound, and
// bit-identical output for any thread count.

#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/tools/cli.hpp"
#include "umbra/output/render.hpp"
#include "render_command.hpp"  // tools/src: the render command itself
#include "umbra/output/report.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/compare.hpp"
#include "support/input_error.hpp"

namespace umbra {
namespace {

Spacecraft unit_cube() {
  Spacecraft sc;
  sc.parts.push_back({"cube", TriangleMesh::box(Vec3(1, 1, 1))});
  return sc;
}

// Pixels a straight segment from a to b [pixels] can pass through: at most |dx| + |dy| + 3 (the
// argument of core's raster_lit_fraction_bound, on the pixel grid), so at most that many pixel
// centres can be classified differently from the exact region on either side of it.
double pixels_crossed(const Vec2& a, const Vec2& b) { return std::abs(b.x() - a.x()) + std::abs(b.y() - a.y()) + 3.0; }

TEST(SceneRenderer, UnitCubeLitAlongZSeenFromZIsAUniformSquare) {
  const Spacecraft sc = unit_cube();
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  const Camera camera = view_camera("+z", sc, state, 240, 200);
  ASSERT_TRUE(camera.orthographic);
  SceneRenderer renderer(sc);
  const RenderResult r = renderer.render(state, camera);

  // The top face (z = 0.5) seen head-on: a square of side 1 m / pixel size, centred in the image.
  const double side_px = 1.0 / camera.pixel_size_m();
  long long body = 0;
  const float* lit = nullptr;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const PixelTag& tag = r.tags[static_cast<size_t>(y) * camera.width + x];
      if (tag.kind != PixelTag::Kind::body) {
        EXPECT_EQ(tag.kind, PixelTag::Kind::background);
        continue;
      }
      ++body;
      // Every pixel of the face faces the Sun head-on and nothing shades it: one colour exactly.
      if (lit == nullptr) lit = r.image.at(x, y);
      for (int d = 0; d < 3; ++d) ASSERT_EQ(r.image.at(x, y)[d], lit[d]) << x << "," << y;
      // Inside the square's pixel extent, with a pixel of slack for centres on its edge.
      EXPECT_LE(std::abs(x + 0.5 - camera.width / 2.0), side_px / 2 + 1);
      EXPECT_LE(std::abs(y + 0.5 - camera.height / 2.0), side_px / 2 + 1);
    }
  }
  // Centre sampling of a square: only pixels its four edges cross can be wrong.
  const double bound = 4 * (side_px + 3);
  EXPECT_NEAR(static_cast<double>(body), side_px * side_px, bound) << "side " << side_px << " px";
  ASSERT_NE(lit, nullptr);
  // Fully lit: brighter than the ambient term alone, and gold (red > green > blue).
  EXPECT_GT(lit[0], lit[1]);
  EXPECT_GT(lit[1], lit[2]);
}

TEST(SceneRenderer, FaceAwayFromTheSunIsAmbientOnly) {
  const Spacecraft sc = unit_cube();
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  SceneRenderer renderer(sc);
  RenderOptions options;
  const RenderResult top = renderer.render(state, view_camera("+z", sc, state, 64, 64), nullptr, options);
  const RenderResult bottom = renderer.render(state, view_camera("-z", sc, state, 64, 64), nullptr, options);
  const float* t = top.image.at(32, 32);
  const float* b = bottom.image.at(32, 32);
  EXPECT_NEAR(b[0] / t[0], options.ambient, 1e-6);
}

// The sun view against the exact solver. Let a panel's rectangle cover T pixel centres and its
// visible (lit) part L. The exact areas in pixels are A and A_lit = f A. Centre sampling of a
// region errs only in pixels its boundary crosses: |T - A| <= B_border (the rectangle's edges) and
// |L - A_lit| <= B_border + B_shadow (the lit part is bounded by the rectangle and the shadow's
// boundary). Then |L/T - f| = |(L - A_lit) - f (T - A)| / T <= ((1 + f) B_border + B_shadow) / T.
void expect_sun_view_matches(const Scenario& s, const StepState& st, const std::string& label) {
  StepRenderer renderer(s, 0, SolverMethod::projection);
  const StepRender r = renderer.render(st, "sun", 800, 600, 1, false);
  const Spacecraft& sc = s.spacecraft[0].spacecraft;
  ASSERT_EQ(r.sun_view_lit_fraction.size(), sc.panels.size());
  for (size_t p = 0; p < sc.panels.size(); ++p) {
    const Panel panel = st.body.panel_poses.empty() ? sc.panels[p] : sc.panels[p].transformed(st.body.panel_poses[p]);
    // The picture is geometry; the solver's fraction carries the Earth's penumbra on top.
    const double rendered =
        r.sun_view_lit_fraction[p] < 0 ? -1.0 : r.sun_view_lit_fraction[p] * st.body.sunlit_fraction;
    const double exact = r.result.panels[p].lit_fraction;
    auto to_px = [&](const Vec2& q) -> Vec2 { return r.camera.project(panel.point(q.x(), q.y()))->head<2>(); };
    double border = 0;
    const std::array<Vec3, 4> c = panel.corners();
    for (int k = 0; k < 4; ++k) {
      border += pixels_crossed(r.camera.project(c[k])->head<2>(), r.camera.project(c[(k + 1) % 4])->head<2>());
    }
    double shadow = 0;
    for (const auto& seg : r.shadow_segments[p]) shadow += pixels_crossed(to_px(seg[0]), to_px(seg[1]));
    if (rendered < 0) {
      // Edge-on to the Sun: no pixel centre crosses it, and it gets no light either.
      EXPECT_EQ(exact, 0.0) << label << " " << panel.name;
      continue;
    }
    // T from the rendered fraction's own denominator: the projected area in pixels, within B_border.
    const Vec2 e1 = r.camera.project(c[1])->head<2>() - r.camera.project(c[0])->head<2>();
    const Vec2 e2 = r.camera.project(c[3])->head<2>() - r.camera.project(c[0])->head<2>();
    const double area_px = std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    const double t_px = area_px - border;
    if (t_px <= 0) continue;  // too small to say anything in pixels
    const double bound = ((1 + exact) * border + shadow) / t_px;
    EXPECT_NEAR(rendered, exact, bound) << label << " " << panel.name << ": " << area_px << " px, border " << border
                                        << ", shadow boundary " << shadow;
    // The bound is a few percent here, not vacuous.
    EXPECT_LT(bound, 0.1) << label << " " << panel.name;
  }
}

TEST(SunView, VisiblePanelPixelsMatchTheProjectionLitFraction) {
  const Scenario fixed = load_scenario(std::filesystem::path(UMBRA_TEST_DATA_DIR) / "fixed_sun_smallsat.json");
  expect_sun_view_matches(fixed, SpacecraftTimeline(fixed, 0).state(0, {}), "fixed");

  // The default scenario over its orbit: tracking panels, the shadow moving across the +y wing.
  const Scenario s = default_scenario();
  const SpacecraftTimeline timeline(s, 0);
  int checked = 0;
  for (long long k = 0; k < timeline.step_count(); k += 7) {
    const StepState st = timeline.state(k, {});
    if (st.body.sunlit_fraction < 1.0) continue;  // eclipse: nothing to see from the Sun
    expect_sun_view_matches(s, st, "step " + std::to_string(k));
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(SceneRenderer, SameBytesWithOneAndTwoThreads) {
  const Scenario s = default_scenario();
  const StepState st = SpacecraftTimeline(s, 0).state(0, {});
  auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    StepRenderer renderer(s, 0, SolverMethod::raytrace);
    const StepRender r = renderer.render(st, "iso", 320, 240, 2);
    const auto file = std::filesystem::path(::testing::TempDir()) / ("render_" + std::to_string(threads) + ".png");
    write_image(r.image, file);
    return test::read_file(file);
  };
  const std::string one = render(1);
  const std::string two = render(2);
  ASSERT_FALSE(one.empty());
  EXPECT_TRUE(test::same_bytes(one, two));
}

// A 2 m x 1 m panel of 4 x 1 cells in the z = 0 plane, lit head-on, with a hand-made result.
struct HeadOnStrip {
  explicit HeadOnStrip(std::vector<double> cell_lit_fraction) {
    sc.panels.push_back(Panel::from_corner("p", Vec3(-1, -0.5, 0), Vec3::UnitX(), Vec3::UnitY(), 2, 1, 4, 1));
    state.sun_body = Vec3::UnitZ();
    result.panels.resize(1);
    result.panels[0].cells_u = 4;
    result.panels[0].cells_v = 1;
    result.panels[0].cell_lit_fraction = std::move(cell_lit_fraction);
  }
  // The strip seen head-on from the Sun's side, 200 x 100 pixels.
  Camera camera() const { return view_camera("+z", sc, state, 200, 100); }
  RenderResult render(const RenderOptions& options = {}) const {
    SceneRenderer renderer(sc);
    return renderer.render(state, camera(), &result, options);
  }
  // The pixel of the panel's point s_m along u, halfway across.
  const float* pixel(const RenderResult& r, double s_m) const {
    const Vec3 px = *camera().project(sc.panels[0].point(s_m, 0.5));
    return r.image.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
  }
  Spacecraft sc;
  BodyFrameState state;
  Illumination result;
};

TEST(SceneRenderer, PanelCellsShowTheSolversLitFraction) {
  // A panel seen head-on from the Sun's side with a hand-made result: left half of the cells lit,
  // right half dark. The picture must be bright on the left and ambient on the right.
  const HeadOnStrip strip({1.0, 1.0, 0.0, 0.5});
  const RenderResult r = strip.render();
  auto at = [&](double s_m) { return strip.pixel(r, s_m)[2]; };
  const float full = at(0.25), dark = at(1.25), half = at(1.75);
  RenderOptions o;
  EXPECT_NEAR(dark / full, o.ambient, 1e-6);
  EXPECT_NEAR(half / full, o.ambient + (1 - o.ambient) * 0.5, 1e-6);
}

// The receiver of `name` in the solver's result order.
size_t receiver_index(const ShadowSolver& solver, const std::string& name) {
  const std::vector<Receiver>& receivers = solver.receivers();
  for (size_t r = 0; r < receivers.size(); ++r) {
    if (receivers[r].name == name) return r;
  }
  ADD_FAILURE() << "no receiver " << name;
  return 0;
}

// `pixel` is `colour` times one shading factor `k`, to float rounding.
void expect_shaded(const float* pixel, const std::array<float, 3>& colour, double k, const std::string& what) {
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(pixel[d], colour[d] * k, 2e-6 * colour[d] + 1e-7) << what << ", channel " << d;
  }
}

TEST(SceneRenderer, BodyFacesShowTheirReceiversLitFraction) {
  // A unit cube, and a plate 0.5 m above its top face, beyond its +x edge: the Sun from +x+z at
  // 45 degrees casts the plate's shadow on the top face's +x half (x in [0, 0.5]), so the face
  // group cube:+z is half lit, while the camera looking down from +z sees the whole face beside
  // the plate. A UV sphere of 224 facets off to -x is not split into receivers (more than
  // kMaxFaceGroupsPerPart normals).
  Spacecraft sc = unit_cube();
  sc.parts.push_back({"ball", TriangleMesh::uv_ellipsoid(Vec3(0.4, 0.4, 0.4), 16, 8, Vec3(-1.5, 0, 0)), false, {}});
  sc.panels.push_back(Panel::from_corner("plate", Vec3(0.5, -0.6, 1.0), Vec3::UnitX(), Vec3::UnitY(), 1.0, 1.2, 1, 1));
  BodyFrameState state;
  state.sun_body = Vec3(1, 0, 1).normalized();
  ContourProjectionSolver solver(sc);
  Illumination result = solver.solve(state, SolveOptions{true, true});
  ASSERT_EQ(result.faces.size(), solver.receivers().size());
  const size_t top = receiver_index(solver, "cube:+z");
  ASSERT_NEAR(result.faces[top].lit_fraction, 0.5, 1e-9);
  for (const Receiver& r : solver.receivers()) {
    if (r.kind == ReceiverKind::body_face) {
      EXPECT_EQ(r.index, 0) << r.name << ": the ball has no receivers";
    }
  }

  SceneRenderer renderer(sc);
  const Camera camera = view_camera("+z", sc, state, 240, 160);
  RenderOptions options;
  options.sun_arrow = false;
  const RenderResult faces = renderer.render(state, camera, &result, options);
  const RenderResult neutral = renderer.render(state, camera, nullptr, options);
  auto pixel = [&](const RenderResult& r, const Vec3& p) {
    const Vec3 px = *camera.project(p);
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    EXPECT_EQ(r.tags[static_cast<size_t>(y) * camera.width + x].kind, PixelTag::Kind::body) << p.transpose();
    return r.image.at(x, y);
  };
  const Vec3 lit_half(-0.25, 0, 0.5), shaded_half(0.25, 0, 0.5), ball_top(-1.5, 0.05, 0.4);
  // The face has one lit fraction, so both halves have its colour on the bus's scale; each is
  // shaded as the body is: the Sun at 45 degrees on the lit half, the ambient term alone in the shadow.
  const std::array<float, 3> half = body_face_colour(result.faces[top].lit_fraction);
  const double k_lit = options.ambient + (1 - options.ambient) * std::sqrt(0.5);
  expect_shaded(pixel(faces, lit_half), half, k_lit, "lit half");
  expect_shaded(pixel(faces, shaded_half), half, options.ambient, "shaded half");
  // Not the neutral body colour; the ball, which is no receiver, keeps it exactly.
  EXPECT_NE(pixel(faces, lit_half)[2], pixel(neutral, lit_half)[2]);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(pixel(faces, ball_top)[d], pixel(neutral, ball_top)[d]);

  // The colour follows the receiver's lit fraction, not the shading: the same picture with the
  // face fully lit and fully dark.
  Illumination all = result, none = result;
  all.faces[top].lit_fraction = 1.0;
  none.faces[top].lit_fraction = 0.0;
  const RenderResult lit = renderer.render(state, camera, &all, options);
  const RenderResult dark = renderer.render(state, camera, &none, options);
  expect_shaded(pixel(lit, lit_half), body_face_colour(1.0), k_lit, "fully lit face");
  expect_shaded(pixel(dark, lit_half), body_face_colour(0.0), k_lit, "fully dark face");
  EXPECT_GT(pixel(lit, lit_half)[2], 2 * pixel(dark, lit_half)[2]);

  // A result without faces (or for another spacecraft) leaves the body neutral.
  Illumination cells_only = result;
  cells_only.faces.clear();
  const RenderResult old = renderer.render(state, camera, &cells_only, options);
  EXPECT_EQ(old.image.rgb, neutral.image.rgb);
}

TEST(SceneRenderer, TwoSidedPartShowsTheSideTheCameraSees) {
  // A two-sided sheet lit from +z: its front (`sheet:+z`) fully lit, its back dark. From
  // -z the camera sees the back: the dark end of the scale, shaded by the ambient term.
  Spacecraft sc;
  sc.parts.push_back({"sheet",
                      TriangleMesh::from_triangles({Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)},
                                                   {{0, 1, 2}, {0, 2, 3}}),
                      /*two_sided=*/true, std::nullopt});
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  ContourProjectionSolver solver(sc);
  const Illumination result = solver.solve(state, SolveOptions{true, true});
  const size_t front = receiver_index(solver, "sheet:+z"), back = receiver_index(solver, "sheet:+z:back");
  ASSERT_NEAR(result.faces[front].lit_fraction, 1.0, 1e-12);
  ASSERT_EQ(result.faces[back].lit_fraction, 0.0);
  SceneRenderer renderer(sc);
  RenderOptions options;
  options.sun_arrow = false;
  const RenderResult above = renderer.render(state, view_camera("+z", sc, state, 64, 64), &result, options);
  const RenderResult below = renderer.render(state, view_camera("-z", sc, state, 64, 64), &result, options);
  expect_shaded(above.image.at(32, 32), body_face_colour(result.faces[front].lit_fraction), 1.0, "front from +z");
  expect_shaded(below.image.at(32, 32), body_face_colour(0.0), options.ambient, "back from -z");
}

TEST(RenderCommand, EachStepColoursTheBodyFacesByItsOwnResult) {
  // What `render` and `render --frames` draw: every step solved with its receivers, and the bus's
  // faces drawn on the lit-fraction scale in the bus's gold, never in the cells' blue.
  const Scenario s = default_scenario();
  const SpacecraftTimeline timeline(s, 0);
  const size_t receivers = make_receivers(s.spacecraft[0].spacecraft).size();
  StepRenderer renderer(s, 0, SolverMethod::raytrace);
  for (const long long k : {0LL, timeline.step_count() / 3}) {
    const StepRender r = renderer.render(timeline.state(k, {}), "iso", 160, 120, 1, false);
    ASSERT_EQ(r.result.faces.size(), receivers) << "step " << k;
    long long body = 0, gold = 0;
    for (size_t i = 0; i < r.tags.size(); ++i) {
      const float* p = r.image.rgb.data() + 3 * i;
      // Not the yellow Sun arrow drawn over the body (its red is 1, above any shaded colour).
      if (r.tags[i].kind != PixelTag::Kind::body || p[0] == 1.0f) continue;
      ++body;
      gold += p[0] > p[1] && p[1] > p[2];
    }
    EXPECT_GT(body, 0) << "step " << k;
    EXPECT_EQ(gold, body) << "step " << k;
  }
}

// The mean colour of the pixels whose centre ray saw `kind`, as chromaticity (r, g, b) / (r + g + b):
// the hue whatever the brightness, so a lit and a shadowed part of one material agree.
std::array<double, 3> mean_chromaticity(const StepRender& r, PixelTag::Kind kind, long long& count) {
  std::array<double, 3> sum{0, 0, 0};
  count = 0;
  for (size_t i = 0; i < r.tags.size(); ++i) {
    const float* p = r.image.rgb.data() + 3 * i;
    if (r.tags[i].kind != kind || p[0] == 1.0f) continue;  // not the Sun arrow over it
    const double total = static_cast<double>(p[0]) + p[1] + p[2];
    if (total <= 0) continue;
    for (int d = 0; d < 3; ++d) sum[d] += p[d] / total;
    ++count;
  }
  for (double& v : sum) v /= std::max(1LL, count);
  return sum;
}

TEST(RenderCommand, BodyAndSolarCellsAreDistinctMaterials) {
  // Issue 28: in `umbra render` and the report the bus and the panels were the same blue (the
  // body's faces on the cells' scale) and merged into one shape. In the default scenario's iso
  // view, at a sunlit step and in eclipse, the body's pixels are gold (red over blue) and the
  // cells' dark blue (blue over red), their mean hues far apart.
  const Scenario s = default_scenario();
  const SpacecraftTimeline timeline(s, 0);
  StepRenderer renderer(s, 0, SolverMethod::raytrace);
  int eclipse = 0;
  for (const long long k : {0LL, timeline.step_count() / 2}) {
    const StepState st = timeline.state(k, {});
    eclipse += st.body.sunlit_fraction < 1.0;
    const StepRender r = renderer.render(st, "iso", 320, 240, 1, false);
    long long body = 0, cells = 0;
    const std::array<double, 3> b = mean_chromaticity(r, PixelTag::Kind::body, body);
    const std::array<double, 3> c = mean_chromaticity(r, PixelTag::Kind::panel_front, cells);
    ASSERT_GT(body, 500) << "step " << k;
    ASSERT_GT(cells, 500) << "step " << k;
    EXPECT_GT(b[0], b[2] + 0.3) << "step " << k << ": the body is gold";
    EXPECT_GT(c[2], c[0] + 0.3) << "step " << k << ": the cells are blue";
    const double distance = std::hypot(b[0] - c[0], b[1] - c[1], b[2] - c[2]);
    EXPECT_GT(distance, 0.5) << "step " << k;
  }
  EXPECT_EQ(eclipse, 1);  // the default orbit's middle step is in eclipse, its first is not
}

TEST(SceneRenderer, CellGapsAreDrawnWhereCellsAreBigEnough) {
  // The 4 x 1 strip seen head-on, 200 px wide: 50 px cells show their gaps at 0.5, 1 and 1.5 m
  // (light grey, brighter than the cells beside them), a 400 x 1 grid of 0.5 px cells none.
  for (const int cells_u : {4, 400}) {
    HeadOnStrip strip(std::vector<double>(static_cast<size_t>(cells_u), 1.0));
    strip.sc.panels[0] = Panel::from_corner("p", Vec3(-1, -0.5, 0), Vec3::UnitX(), Vec3::UnitY(), 2, 1, cells_u, 1);
    strip.result.panels[0].cells_u = cells_u;
    SceneRenderer renderer(strip.sc);
    const Camera camera = view_camera("+z", strip.sc, strip.state, 200, 100);
    RenderOptions options;
    options.sun_arrow = false;
    const RenderResult r = renderer.render(strip.state, camera, &strip.result, options);
    const Panel& panel = strip.sc.panels[0];
    const auto red = [&](double s_m) {
      const Vec3 px = *camera.project(panel.point(s_m, 0.5));
      return r.image.at(static_cast<int>(px.x()), static_cast<int>(px.y()))[0];
    };
    const float cell = red(0.25);
    EXPECT_NEAR(cell, cell_colour(1.0)[0], 1e-6);
    int gaps = 0;
    for (const double s_m : {0.5, 1.0, 1.5}) {
      // The pixel column whose centre is nearest the boundary.
      const Vec3 px = *camera.project(panel.point(s_m, 0.5));
      const int x = static_cast<int>(std::lround(px.x() - 0.5));
      const int y = static_cast<int>(px.y());
      gaps += r.image.at(x, y)[0] > 2 * cell;
    }
    EXPECT_EQ(gaps, cells_u == 4 ? 3 : 0) << cells_u << " cells";
  }
}

TEST(RenderCommand, ExrIsFloatRgbAndPngIs8Bit) {
  Image image(20, 16);
  for (size_t k = 0; k < image.rgb.size(); ++k) image.rgb[k] = 0.25f;
  const auto dir = std::filesystem::path(::testing::TempDir());
  write_image(image, dir / "t.exr");
  write_image(image, dir / "t.png");
  auto in = OIIO::ImageInput::open((dir / "t.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 3);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  std::vector<float> back(image.rgb.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, back.data()));
  EXPECT_EQ(back[0], 0.25f);
  auto png = OIIO::ImageInput::open((dir / "t.png").string());
  ASSERT_TRUE(png);
  EXPECT_EQ(png->spec().format, OIIO::TypeDesc::UINT8);
  // 0.25 linear is 137 in sRGB (1.055 * 0.25^(1/2.4) - 0.055 = 0.5371).
  std::vector<unsigned char> bytes(image.rgb.size());
  ASSERT_TRUE(png->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, bytes.data()));
  EXPECT_EQ(bytes[0], 137);
}

// The bytes a front end sends (encode_image) are the file's (write_image): PNG and JPEG byte for
// byte; EXR's header carries the time it was written (capDate), so its pixels are compared.
TEST(ImageFile, EncodedBytesAreTheFilesBytes) {
  const Scenario s = default_scenario();
  RenderRequest request;
  request.at = parse_instant("1200", s);
  request.width = 160;
  request.height = 120;
  request.samples = 1;
  const StepRender r = render_instant(s, request);
  const auto dir = std::filesystem::path(::testing::TempDir());
  for (const char* name : {"e.png", "e.jpg"}) {
    write_image(r.image, dir / name);
    const std::vector<unsigned char> bytes = encode_image(r.image, *image_format_of(dir / name));
    EXPECT_TRUE(test::same_bytes(std::string(bytes.begin(), bytes.end()), test::read_file(dir / name))) << name;
  }
  const std::vector<unsigned char> exr = encode_image(r.image, ImageFormat::exr);
  std::ofstream(dir / "e.exr", std::ios::binary).write(reinterpret_cast<const char*>(exr.data()),
                                                        static_cast<std::streamsize>(exr.size()));
  auto in = OIIO::ImageInput::open((dir / "e.exr").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  std::vector<float> back(r.image.rgb.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, back.data()));
  EXPECT_EQ(back, r.image.rgb);
  EXPECT_EQ(image_format_of("A.JPEG"), ImageFormat::jpeg);
  EXPECT_EQ(image_format_of("a.tif"), std::nullopt);
  EXPECT_EQ(media_type(ImageFormat::png), "image/png");
}

// render_instant is the StepRenderer's picture of the instant, steering replayed as a run has it.
TEST(RenderInstant, IsTheStepRenderersPictureAndRefusesBeyondTheLimits) {
  const Scenario s = default_scenario();
  RenderRequest request;
  request.at = parse_instant("1200", s);
  request.view = "sun";
  request.width = 200;
  request.height = 150;
  request.samples = 1;
  const StepRender direct = StepRenderer(s, 0, s.solver.method)
                                .render(SpacecraftTimeline(s, 0).replayed_state_at(*request.at), "sun", 200, 150, 1);
  EXPECT_EQ(render_instant(s, request).image.rgb, direct.image.rgb);

  RenderRequest bad = request;
  bad.samples = Limits::kMaxPixelSamples + 1;
  EXPECT_TRUE(test::throws_input_error([&] { (void)render_instant(s, bad); },
                                       {.words = {"9 x 9 samples per pixel", "Limits::kMaxPixelSamples"}}));
  bad = request;
  bad.width = Limits::kMaxImageSide + 1;
  EXPECT_TRUE(test::throws_input_error([&] { (void)render_instant(s, bad); }, {.words = {"Limits::kMaxImageSide"}}));
  bad = request;
  bad.view = "top";
  EXPECT_TRUE(test::throws_input_error([&] { (void)render_instant(s, bad); }, {.words = {"view 'top'"}}));
  bad = request;
  bad.spacecraft = 3;
  EXPECT_TRUE(test::throws_input_error([&] { (void)render_instant(s, bad); }, {.location = "spacecraft"}));
}

// Sum of the picture's values inside a rectangle.
double ink(const Image& image, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      for (int d = 0; d < 3; ++d) sum += image.at(x, y)[d];
    }
  }
  return sum;
}

TEST(RenderCommand, TextIsDejaVuSansInMixedCaseAndSizesParse) {
  EXPECT_EQ(text_font_file().filename(), "DejaVuSans.ttf");
  Image upper(120, 40), lower(120, 40);
  const int w = draw_text(upper, 2, 2, "ABC", 20, {1, 1, 1});
  draw_text(lower, 2, 2, "abc", 20, {1, 1, 1});
  // The width DejaVu Sans gives "ABC" at 20 px (advances 1401 + 1405 + 1430 of 2048 units per em).
  EXPECT_NEAR(w, 20.0 * (1401 + 1405 + 1430) / 2048, 2.0);
  EXPECT_EQ(measure_text("ABC", 20).width, w);
  EXPECT_GT(ink(upper, 0, 0, 120, 40), 0);
  // Lower case stays lower case (the old bitmap font drew everything in capitals).
  EXPECT_NE(upper.rgb, lower.rgb);
  // Ink only in the line's box: from the top-left corner given, one line high, as wide as measured.
  const int line = measure_text("", 20).line_height;
  EXPECT_EQ(ink(upper, 0, 0, 120, 40), ink(upper, 0, 0, 2 + w + 2, 2 + line));
  // Partly or wholly outside the picture: clipped, never a crash (OpenImageIO asserts on a text
  // region that misses the picture), and nothing drawn when it misses.
  for (int y = -40; y <= 60; y += 5) {
    for (int x = -100; x <= 140; x += 20) {
      Image small(64, 48);
      draw_text(small, x, y, "gyA", 14, {1, 1, 1}, 1);
      if (y >= 48 || x >= 64 || y <= -30) {
        EXPECT_EQ(ink(small, 0, 0, 64, 48), 0.0) << x << "," << y;
      }
    }
  }
  EXPECT_EQ(parse_size("1024x768"), (std::array<int, 2>{1024, 768}));
  EXPECT_THROW(parse_size("1024"), InputError);
  EXPECT_THROW(parse_size("8x8"), InputError);
}

TEST(RenderCommand, ColourScaleIsTheRenderersCellColour) {
  // A panel seen head-on, lit head-on, its four cells at lit fractions 1, 0.25, 0.5, 0: each cell's
  // pixels must be the colour scale's colour at that fraction.
  const HeadOnStrip strip({1.0, 0.25, 0.5, 0.0});
  RenderOptions options;
  options.sun_arrow = false;
  const RenderResult r = strip.render(options);
  for (int cell = 0; cell < 4; ++cell) {
    const float* p = strip.pixel(r, 0.5 * cell + 0.25);
    const std::array<float, 3> expected = cell_colour(strip.result.panels[0].cell_lit_fraction[cell]);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(p[d], expected[d], 1e-6) << "cell " << cell;
  }
  EXPECT_LT(cell_colour(0.0)[2], cell_colour(1.0)[2]);
}

TEST(RenderCommand, LegendPlaceAvoidsTheSpacecraft) {
  // The spacecraft fills the top-left quarter of a 40 x 30 picture and one pixel at the top right.
  std::vector<PixelTag> tags(40 * 30);
  for (int y = 0; y < 15; ++y) {
    for (int x = 0; x < 20; ++x) tags[y * 40 + x].kind = PixelTag::Kind::body;
  }
  tags[39].kind = PixelTag::Kind::panel_front;
  const CoverageMap map(tags, 40, 30);
  EXPECT_EQ(map.covered({0, 0, 40, 30}), 20 * 15 + 1);
  EXPECT_EQ(map.covered({10, 10, 20, 20}), 10 * 5);
  const Placement a = least_covering_place(map, 10, 8);
  EXPECT_EQ(a.rect.x, 0);  // bottom-left: empty, and before bottom-right
  EXPECT_EQ(a.rect.y, 22);
  EXPECT_EQ(a.covered, 0);
  const Placement b = least_covering_place(map, 10, 8, {a.rect});
  EXPECT_EQ(b.rect.x, 30);
  EXPECT_EQ(b.rect.y, 22);
  // Full-height spacecraft everywhere but a 10-pixel gap 4 pixels from the left: no corner is free,
  // the gap along the edges is.
  std::vector<PixelTag> middle(40 * 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      if (x < 4 || x >= 14) middle[y * 40 + x].kind = PixelTag::Kind::body;
    }
  }
  const Placement gap = least_covering_place(CoverageMap(middle, 40, 30), 10, 30);
  EXPECT_EQ(gap.covered, 0);
  EXPECT_EQ(gap.rect.x, 4);
  // No tags: the top-left corner.
  EXPECT_EQ(least_covering_place(CoverageMap({}, 40, 30), 10, 8).rect.y, 0);
}

TEST(RenderCommand, BodyAxesPointAsTheCameraSeesThem) {
  // Seen from +z (looking down -z, image right = +x, image up = +y): x to the right, y upward,
  // z toward the viewer (no length across the picture).
  const Spacecraft sc = unit_cube();
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  const Camera camera = view_camera("+z", sc, state, 200, 200);
  ASSERT_TRUE(camera.right.isApprox(Vec3::UnitX()));
  ASSERT_TRUE(camera.up.isApprox(Vec3::UnitY()));
  Image image(200, 200);
  draw_body_axes(image, camera, PixelRect{0, 0, 200, 200}, 16);
  const auto is = [&](int x, int y, int axis) {
    const float* p = image.at(x, y);
    return std::equal(p, p + 3, kAxisColours[axis].begin());
  };
  EXPECT_TRUE(is(100 + 40, 100, 0));  // red, right of the centre
  EXPECT_TRUE(is(100, 100 - 40, 1));  // green, above it
  EXPECT_FALSE(is(100 - 40, 100, 0));
  EXPECT_FALSE(is(100, 100 + 40, 1));
}

TEST(RenderCommand, SunViewLegendLeavesTheSpacecraftVisible) {
  // The legend goes to the corner where it covers no pixel of the spacecraft, and the picture
  // shows the panel names: it differs from the bare render below each panel.
  const Scenario s = load_scenario(std::filesystem::path(UMBRA_TEST_DATA_DIR) / "fixed_sun_smallsat.json");
  const StepState st = SpacecraftTimeline(s, 0).state(0, {});
  StepRenderer renderer(s, 0, SolverMethod::raytrace);
  const StepRender with = renderer.render(st, "sun", 800, 600, 1, true);
  const StepRender bare = renderer.render(st, "sun", 800, 600, 1, false);
  ASSERT_GT(with.legend.width, 100);
  ASSERT_GT(with.legend.height, 50);
  long long covered = 0;
  for (int y = with.legend.y; y < with.legend.y + with.legend.height; ++y) {
    for (int x = with.legend.x; x < with.legend.x + with.legend.width; ++x) {
      covered += with.tags[static_cast<size_t>(y) * 800 + x].kind != PixelTag::Kind::background;
    }
  }
  EXPECT_EQ(covered, 0);
  EXPECT_EQ(bare.legend.width, 0);
  const int line = measure_text("", std::clamp(600 / 42, 10, 48)).line_height;
  int named = 0;
  for (const Panel& p : s.spacecraft[0].spacecraft.panels) {
    double y_max = 0, cx = 0;
    for (const Vec3& c : p.corners()) {
      const Vec3 q = *with.camera.project(c);
      y_max = std::max(y_max, q.y());
      cx += q.x() / 4;
    }
    const int y0 = static_cast<int>(std::ceil(y_max)) + 2;
    if (y0 + line > 600) continue;  // drawn above it instead
    if (with.legend.overlaps(PixelRect{static_cast<int>(cx) - 20, y0, 40, line})) continue;
    ++named;
    EXPECT_NE(ink(with.image, static_cast<int>(cx) - 20, y0, static_cast<int>(cx) + 20, y0 + line),
              ink(bare.image, static_cast<int>(cx) - 20, y0, static_cast<int>(cx) + 20, y0 + line))
        << p.name;
  }
  EXPECT_GT(named, 0);
}

int cli(std::vector<std::string> args, std::string* out_text = nullptr) {
  args.insert(args.begin(), "umbra");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  if (out_text != nullptr) *out_text = out.str() + err.str();
  return code;
}

std::array<int, 3> image_size(const std::filesystem::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) return {0, 0, 0};
  return {in->spec().width, in->spec().height, in->spec().nchannels};
}

std::vector<unsigned char> pixels(const std::filesystem::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<unsigned char> bytes(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, bytes.data())) return {};
  return bytes;
}

TEST(RenderCommand, WritesTheViewFramesAndContactSheet) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "render_cli";
  std::filesystem::remove_all(dir);
  const std::string scenario = std::string(UMBRA_TEST_DATA_DIR) + "/fixed_sun_smallsat.json";
  std::string text;
  ASSERT_EQ(cli({"render", scenario, "--out", (dir / "v.png").string(), "--size", "160x120", "--view", "sun"}, &text),
            0)
      << text;
  EXPECT_EQ(image_size(dir / "v.png"), (std::array<int, 3>{160, 120, 3}));
  // The default scenario spans an orbit: every 24th of its 96 steps gives 4 frames.
  ASSERT_EQ(cli({"render", "--frames", (dir / "frames").string(), "--every", "24", "--size", "64x48"}, &text), 0)
      << text;
  for (int f = 0; f < 4; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    EXPECT_EQ(image_size(dir / "frames" / name), (std::array<int, 3>{64, 48, 3})) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "frame_00004.png"));
  // Four 64 x 48 thumbnails (full size: frames under 256 pixels wide are not scaled) in one row,
  // 2-pixel gaps around them; streamed band by band, the same bytes as the frames.
  EXPECT_EQ(image_size(dir / "frames" / "contact_sheet.png"), (std::array<int, 3>{4 * (64 + 2) + 2, 48 + 4, 3}));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "contact_sheet.png.partial"));
  const std::vector<unsigned char> sheet = pixels(dir / "frames" / "contact_sheet.png");
  const int sheet_w = 4 * (64 + 2) + 2;
  for (int f = 0; f < 4; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    const std::vector<unsigned char> frame = pixels(dir / "frames" / name);
    long long differ = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64 * 3; ++x) {
        differ += frame[(y * 64) * 3 + x] != sheet[((2 + y) * sheet_w + 2 + f * 66) * 3 + x];
      }
    }
    EXPECT_EQ(differ, 0) << name;
  }
  EXPECT_EQ(cli({"render", "--view", "sideways"}), 2);
  EXPECT_EQ(cli({"render", "--size", "100"}), 2);
}

TEST(RenderCommand, FramesBeyondTheLimitAreRefusedWithAHint) {
  // A year at 60 s steps: 525 601 frames. Refused before anything is written.
  const auto dir = std::filesystem::path(::testing::TempDir()) / "render_year";
  std::filesystem::remove_all(dir);
  const std::string year = std::string(UMBRA_TEST_DATA_DIR) + "/../../examples/year_run.json";
  std::string text;
  EXPECT_EQ(cli({"render", year, "--frames", dir.string(), "--size", "64x48"}, &text), 2);
  EXPECT_NE(text.find("525601 frames"), std::string::npos) << text;
  EXPECT_NE(text.find("limit of 10000"), std::string::npos) << text;
  EXPECT_NE(text.find("--every 53"), std::string::npos) << text;  // ceil(525601 / 10000)
  EXPECT_FALSE(std::filesystem::exists(dir));
  // Just over the limit with --every is refused too; the hint's --every passes the check (not run
  // here: 9 918 frames take a while).
  EXPECT_EQ(cli({"render", year, "--frames", dir.string(), "--every", "52", "--size", "64x48"}, &text), 2);
  EXPECT_NE(text.find("10108 frames"), std::string::npos) << text;
}

TEST(RenderCommand, CancelledFramesStopWithExitThreeAndNoContactSheet) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "render_cancel";
  std::filesystem::remove_all(dir);
  const std::atomic<bool> stop{true};  // as if Ctrl-C came before the first frame
  cli::RenderArgs a;
  a.frames_dir = dir.string();
  a.every = 24;
  a.size = "64x48";
  a.cancel = &stop;
  std::ostringstream out, err;
  EXPECT_EQ(cli::render_command(a, out, err), kExitInterrupted);
  EXPECT_NE(err.str().find("interrupted after frame 0 of 4"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(dir / "contact_sheet.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "contact_sheet.png.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_00000.png"));
}

TEST(Report, Base64MatchesRfc4648Vectors) {
  auto b64 = [](const std::string& s) { return base64_encode(std::vector<unsigned char>(s.begin(), s.end())); };
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace umbra
