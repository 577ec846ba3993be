// The renderer (raytrace's SceneRenderer) and `umbra render`'s pieces: a scene with a known
// picture, the sun view against the exact projection solver within a derived pixel bound, and
// bit-identical output for any thread count.

#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/tools/cli.hpp"
#include "umbra/output/render_command.hpp"
#include "umbra/output/report.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/compare.hpp"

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

TEST(SceneRenderer, PanelCellsShowTheSolversLitFraction) {
  // A panel seen head-on from the Sun's side with a hand-made result: left half of the cells lit,
  // right half dark. The picture must be bright on the left and ambient on the right.
  Spacecraft sc;
  const Panel panel = Panel::from_corner("p", Vec3(-1, -0.5, 0), Vec3::UnitX(), Vec3::UnitY(), 2, 1, 4, 1);
  sc.panels.push_back(panel);
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  Illumination result;
  result.panels.resize(1);
  result.panels[0].cells_u = 4;
  result.panels[0].cells_v = 1;
  result.panels[0].cell_lit_fraction = {1.0, 1.0, 0.0, 0.5};
  SceneRenderer renderer(sc);
  const Camera camera = view_camera("+z", sc, state, 200, 100);
  const RenderResult r = renderer.render(state, camera, &result);
  auto at = [&](double s_m) {
    const Vec3 px = *camera.project(panel.point(s_m, 0.5));
    return r.image.at(static_cast<int>(px.x()), static_cast<int>(px.y()))[2];
  };
  const float full = at(0.25), dark = at(1.25), half = at(1.75);
  RenderOptions o;
  EXPECT_NEAR(dark / full, o.ambient, 1e-6);
  EXPECT_NEAR(half / full, o.ambient + (1 - o.ambient) * 0.5, 1e-6);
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

TEST(RenderCommand, FontDrawsGlyphsAndSizesParse) {
  Image image(64, 16);
  EXPECT_EQ(draw_text(image, 1, 1, "Ab9", 1, {1, 1, 1}), 18);
  float ink = 0;
  for (float v : image.rgb) ink += v;
  EXPECT_GT(ink, 0);
  EXPECT_EQ(parse_size("1024x768"), (std::array<int, 2>{1024, 768}));
  EXPECT_THROW(parse_size("1024"), InputError);
  EXPECT_THROW(parse_size("8x8"), InputError);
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
  EXPECT_GT(image_size(dir / "frames" / "contact_sheet.png")[0], 4 * 64);
  EXPECT_EQ(cli({"render", "--view", "sideways"}), 2);
  EXPECT_EQ(cli({"render", "--size", "100"}), 2);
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
