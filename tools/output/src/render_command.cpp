#include "umbra/output/render_command.hpp"

#include "umbra/model/error.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/output/mask_writer.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <stdexcept>

namespace umbra {

namespace {

// The built-in 5 x 7 font: row r of a glyph is 5 bits, the most significant of them the leftmost
// pixel. Generated from a visual table (classic LCD-style glyphs); upper case, digits and the
// punctuation a legend needs. A font of our own keeps pictures identical on every machine, with no
// font files to find.
constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 7;
const std::map<char, std::array<unsigned char, kGlyphHeight>>& font() {
  static const std::map<char, std::array<unsigned char, kGlyphHeight>> glyphs = {
      {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}}, {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}},
      {'"', {0x0a, 0x0a, 0x0a, 0x00, 0x00, 0x00, 0x00}}, {'#', {0x0a, 0x0a, 0x1f, 0x0a, 0x1f, 0x0a, 0x0a}},
      {'$', {0x04, 0x0f, 0x14, 0x0e, 0x05, 0x1e, 0x04}}, {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
      {'&', {0x0c, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0d}}, {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}},
      {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
      {'*', {0x00, 0x04, 0x15, 0x0e, 0x15, 0x04, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
      {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}}, {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
      {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
      {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
      {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
      {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
      {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
      {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}}, {';', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x04, 0x08}},
      {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}}, {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}},
      {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}}, {'?', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
      {'@', {0x0e, 0x11, 0x17, 0x15, 0x17, 0x10, 0x0e}}, {'A', {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
      {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}}, {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}},
      {'D', {0x1c, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1c}}, {'E', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}},
      {'F', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}}, {'G', {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}},
      {'H', {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}, {'I', {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
      {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}}, {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}}, {'M', {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}}, {'O', {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
      {'P', {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}}, {'Q', {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}},
      {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}}, {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}},
      {'T', {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}}, {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
      {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}}, {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}},
      {'X', {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}}, {'Y', {0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}},
      {'Z', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}}, {'[', {0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e}},
      {']', {0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e}}, {'^', {0x04, 0x0a, 0x11, 0x00, 0x00, 0x00, 0x00}},
      {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}}, {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'~', {0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00}},
  };
  return glyphs;
}

// sRGB transfer function (IEC 61966-2-1): PNGs are viewed as sRGB, the renderer works in linear light.
float linear_to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

constexpr std::array<float, 3> kLegendText = {0.92f, 0.92f, 0.92f};
constexpr std::array<float, 3> kOutlineColour = {1.0f, 0.05f, 0.85f};  // magenta: unlike anything rendered

Scenario load(const RenderArgs& a, std::ostream& err) {
  Scenario s = a.scenario_file.empty() ? default_scenario() : load_scenario(a.scenario_file);
  for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
  return s;
}

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

bool have_program(const std::string& name) {
  const std::string cmd = "command -v " + name + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// A box-filtered copy `factor` times smaller (for the contact sheet's thumbnails).
Image downscale(const Image& in, int factor) {
  Image out(std::max(1, in.width / factor), std::max(1, in.height / factor));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      float* o = out.at(x, y);
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const float* p = in.at(std::min(in.width - 1, x * factor + dx), std::min(in.height - 1, y * factor + dy));
          for (int d = 0; d < 3; ++d) o[d] += p[d];
        }
      }
      for (int d = 0; d < 3; ++d) o[d] /= static_cast<float>(factor * factor);
    }
  }
  return out;
}

}  // namespace

std::array<int, 2> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192) {
    throw InputError("--size", "", "'" + text + "': expected WxH, each 16 ... 8192 pixels (e.g. 1024x768)");
  }
  return {w, h};
}

std::vector<unsigned char> to_srgb8(const Image& image) {
  std::vector<unsigned char> bytes(image.rgb.size());
  for (size_t k = 0; k < bytes.size(); ++k) {
    bytes[k] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(image.rgb[k])));
  }
  return bytes;
}

void write_image(const Image& image, const std::filesystem::path& file) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) throw OutputError(file.parent_path().string() + ": cannot create folder: " + ec.message());
  }
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool exr = ext == ".exr";
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) throw OutputError(file.string() + ": cannot create image writer: " + OIIO::geterror());
  const OIIO::TypeDesc format = exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(image.width, image.height, 3, format);
  if (!exr) spec.attribute("oiio:ColorSpace", "sRGB");
  if (!out->open(file.string(), spec)) throw OutputError(file.string() + ": " + out->geterror());
  bool ok = false;
  if (exr) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, image.rgb.data());
  } else {
    const std::vector<unsigned char> bytes = to_srgb8(image);
    ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  if (!ok) throw OutputError(file.string() + ": " + out->geterror());
  if (!out->close()) throw OutputError(file.string() + ": " + out->geterror());
}

int draw_text(Image& image, int x, int y, const std::string& text, int scale, const std::array<float, 3>& colour) {
  static const std::array<unsigned char, kGlyphHeight> kUnknown = {0x1f, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1f};
  const int advance = (kGlyphWidth + 1) * scale;
  int pen = x;
  for (char raw : text) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
    const auto it = font().find(ch);
    const auto& glyph = it != font().end() ? it->second : kUnknown;
    for (int r = 0; r < kGlyphHeight; ++r) {
      for (int c = 0; c < kGlyphWidth; ++c) {
        if (((glyph[r] >> (kGlyphWidth - 1 - c)) & 1) == 0) continue;
        for (int sy = 0; sy < scale; ++sy) {
          for (int sx = 0; sx < scale; ++sx) {
            const int px = pen + c * scale + sx;
            const int py = y + r * scale + sy;
            if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
            std::copy(colour.begin(), colour.end(), image.at(px, py));
          }
        }
      }
    }
    pen += advance;
  }
  return pen - x;
}

void draw_legend(Image& image, const std::vector<std::string>& lines, int scale) {
  const int pad = 4 * scale;
  const int line_h = (kGlyphHeight + 3) * scale;
  size_t longest = 0;
  for (const std::string& l : lines) longest = std::max(longest, l.size());
  const int box_w = std::min(image.width, static_cast<int>(longest) * (kGlyphWidth + 1) * scale + 2 * pad);
  const int box_h = std::min(image.height, static_cast<int>(lines.size()) * line_h + 2 * pad - 3 * scale);
  // Darken rather than cover, so the picture still shows through the legend's box.
  for (int y = 0; y < box_h; ++y) {
    for (int x = 0; x < box_w; ++x) {
      float* p = image.at(x, y);
      for (int d = 0; d < 3; ++d) p[d] *= 0.3f;
    }
  }
  for (size_t i = 0; i < lines.size(); ++i) {
    draw_text(image, pad, pad + static_cast<int>(i) * line_h, lines[i], scale, kLegendText);
  }
}

void draw_line(Image& image, const Vec2& a, const Vec2& b, const std::array<float, 3>& colour, double radius) {
  const double length = (b - a).norm();
  const int steps = static_cast<int>(std::ceil(2.0 * length)) + 1;
  const int r = static_cast<int>(std::ceil(radius));
  for (int s = 0; s <= steps; ++s) {
    const Vec2 p = a + (static_cast<double>(s) / steps) * (b - a);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > radius * radius + 0.25) continue;
        const int x = static_cast<int>(std::floor(p.x())) + dx;
        const int y = static_cast<int>(std::floor(p.y())) + dy;
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        std::copy(colour.begin(), colour.end(), image.at(x, y));
      }
    }
  }
}

std::vector<double> panel_pixel_lit_fraction(const Camera& camera, const std::vector<Panel>& panels,
                                             const std::vector<PixelTag>& tags) {
  std::vector<long long> seen(panels.size(), 0), crossed(panels.size(), 0);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      Vec3 origin, dir;
      camera.ray(x + 0.5, y + 0.5, origin, dir);
      const PixelTag& tag = tags[static_cast<size_t>(y) * camera.width + x];
      for (size_t p = 0; p < panels.size(); ++p) {
        // Does this centre ray cross panel p's rectangle at all (whatever stands in front of it)?
        const Panel& panel = panels[p];
        const double denom = panel.normal().dot(dir);
        if (denom == 0) continue;
        const double t = panel.normal().dot(panel.origin_m - origin) / denom;
        if (t <= 0) continue;
        const Vec2 st = panel.coordinates(origin + t * dir);
        if (st.x() < 0 || st.x() > panel.length_m || st.y() < 0 || st.y() > panel.width_m) continue;
        ++crossed[p];
        if (tag.kind == PixelTag::Kind::panel_front && tag.panel == static_cast<int>(p)) ++seen[p];
      }
    }
  }
  std::vector<double> f(panels.size(), -1.0);
  for (size_t p = 0; p < panels.size(); ++p) {
    if (crossed[p] > 0) f[p] = static_cast<double>(seen[p]) / static_cast<double>(crossed[p]);
  }
  return f;
}

struct StepRenderer::Impl {
  const Scenario* scenario = nullptr;
  size_t index = 0;
  SolverMethod method = SolverMethod::raytrace;
  std::unique_ptr<ShadowSolver> solver;
  std::unique_ptr<ContourProjectionSolver> projection;  // the sun view's outline
  std::unique_ptr<SceneRenderer> renderer;
  std::optional<Camera> fixed_camera;
};

StepRenderer::StepRenderer(const Scenario& scenario, size_t spacecraft_index, SolverMethod method)
    : impl_(std::make_unique<Impl>()) {
  impl_->scenario = &scenario;
  impl_->index = spacecraft_index;
  impl_->method = method;
  const Spacecraft& sc = scenario.spacecraft[spacecraft_index].spacecraft;
  impl_->solver = make_solver(method, scenario, sc);
  impl_->renderer = std::make_unique<SceneRenderer>(sc);
}

StepRenderer::~StepRenderer() = default;

void StepRenderer::fix_camera(const std::optional<Camera>& camera) { impl_->fixed_camera = camera; }

StepRender StepRenderer::render(const StepState& state, const std::string& view, int width, int height, int samples,
                                bool legend) {
  Impl& m = *impl_;
  const Scenario& s = *m.scenario;
  const Spacecraft& sc = s.spacecraft[m.index].spacecraft;
  StepRender out;
  m.solver->solve(state.body, SolveOptions{true}, out.result);

  out.camera = m.fixed_camera ? *m.fixed_camera : view_camera(view, sc, state.body, width, height);
  RenderOptions options;
  options.samples_per_pixel_side = samples;
  RenderResult r = m.renderer->render(state.body, out.camera, &out.result, options);
  out.image = std::move(r.image);
  out.tags = std::move(r.tags);
  const std::vector<Panel>& panels = m.renderer->current_panels();

  if (view == "sun") {
    // The two algorithms side by side: the rendered picture (Embree, first hits along the Sun) and
    // the projection solver's exact shadow boundary, mapped panel (s, t) -> body -> image.
    if (!m.projection) m.projection = std::make_unique<ContourProjectionSolver>(sc);
    m.projection->solve(state.body, SolveOptions{false});
    const std::vector<ShadowRegion>& shadows = m.projection->last_shadow();
    const double radius = std::max(0.6, height / 700.0);
    for (size_t p = 0; p < panels.size() && p < shadows.size(); ++p) {
      out.shadow_segments.push_back(shadows[p].boundary_segments(panels[p]));
      for (const auto& seg : out.shadow_segments.back()) {
        const auto a = out.camera.project(panels[p].point(seg[0].x(), seg[0].y()));
        const auto b = out.camera.project(panels[p].point(seg[1].x(), seg[1].y()));
        if (a && b) draw_line(out.image, a->head<2>(), b->head<2>(), kOutlineColour, radius);
      }
    }
    // Geometry only: the picture knows nothing of the Earth's penumbra, which the solvers'
    // lit fractions carry (ShadowSolver::solve applies it).
    out.sun_view_lit_fraction = panel_pixel_lit_fraction(out.camera, panels, out.tags);
  }

  if (legend) {
    std::vector<std::string> lines;
    std::string title = s.name;
    if (s.spacecraft.size() > 1) title += " / " + s.spacecraft[m.index].name;
    lines.push_back(title);
    if (s.sun.fixed()) {
      lines.push_back("fixed sun");
    } else {
      lines.push_back(state.t.iso8601_utc(0) + "  t+" + format("%.0f s", state.t_s));
    }
    lines.push_back("view " + view + "  method " + std::string(to_string(m.method)) + "  sunlit " +
                    format("%.3f", state.body.sunlit_fraction));
    for (size_t p = 0; p < out.result.panels.size(); ++p) {
      const PanelIllumination& pr = out.result.panels[p];
      std::string line = pr.name + "  inc " + format("%5.1f deg", pr.incidence_rad * kRadToDeg) + "  lit " +
                         format("%.4f", pr.lit_fraction);
      if (p < out.sun_view_lit_fraction.size() && out.sun_view_lit_fraction[p] >= 0) {
        line += "  px " + format("%.4f", out.sun_view_lit_fraction[p]);
      }
      lines.push_back(line);
    }
    if (view == "sun") lines.push_back("magenta: projection shadow outline");
    draw_legend(out.image, lines, std::max(1, (height + 200) / 400));
  }
  return out;
}

int render_command(const RenderArgs& a, std::ostream& out, std::ostream& err) {
  const Scenario s = load(a, err);
  const size_t index = a.spacecraft.empty() ? 0 : s.spacecraft_index(a.spacecraft);
  const std::array<int, 2> size = parse_size(a.size);
  const std::vector<std::string>& views = view_names();
  if (std::find(views.begin(), views.end(), a.view) == views.end()) {
    std::string names;
    for (const std::string& v : views) names += (names.empty() ? "" : ", ") + v;
    throw InputError("--view", "", "'" + a.view + "': unknown view (one of: " + names + ")");
  }
  if (!a.video.empty() && a.frames_dir.empty()) throw InputError("--video", "", "needs --frames DIR for its frames");
  const SolverMethod method = a.method.empty() ? s.solver.method : *parse_solver_method(a.method);
  const SpacecraftTimeline timeline(s, index);
  StepRenderer renderer(s, index, method);

  if (a.frames_dir.empty()) {
    const StepState st = timeline.replayed_state_at(parse_instant(a.at, s).value_or(timeline.start()));
    const auto t0 = std::chrono::steady_clock::now();
    const StepRender r = renderer.render(st, a.view, size[0], size[1], a.samples);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    write_image(r.image, a.out);
    out << "wrote " << a.out << " (" << size[0] << "x" << size[1] << ", view " << a.view << ", " << format("%.0f", ms)
        << " ms)\n";
    for (size_t p = 0; p < r.sun_view_lit_fraction.size(); ++p) {
      out << "  " << r.result.panels[p].name << ": lit " << format("%.6f", r.result.panels[p].lit_fraction)
          << ", sun-view pixels (before the Earth's penumbra) " << format("%.6f", r.sun_view_lit_fraction[p]) << "\n";
    }
    return 0;
  }

  // One frame per step (every k-th), then a contact sheet of them all and, if asked, a video.
  const std::filesystem::path dir(a.frames_dir);
  const int every = std::max(1, a.every);
  std::vector<Image> thumbs;
  // Thumbnails about 256 pixels wide, whatever the frame size.
  const int factor = std::max(1, size[0] / 256);
  TimelineWalk walk(timeline);
  int frame = 0;
  for (long long k = 0; k < timeline.step_count(); k += every) {
    const StepState st = walk.at(k);
    const StepRender r = renderer.render(st, a.view, size[0], size[1], a.samples);
    // The first frame's camera for all (except from the Sun, whose view moves with it by design).
    if (frame == 0 && a.view != "sun") renderer.fix_camera(r.camera);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame++);
    write_image(r.image, dir / name);
    thumbs.push_back(downscale(r.image, factor));
  }
  const int columns = std::min<int>(8, static_cast<int>(thumbs.size()));
  const int rows = (static_cast<int>(thumbs.size()) + columns - 1) / columns;
  const int tw = thumbs.front().width, th = thumbs.front().height, gap = 2;
  Image sheet(columns * (tw + gap) + gap, rows * (th + gap) + gap);
  for (size_t f = 0; f < thumbs.size(); ++f) {
    const int x0 = gap + static_cast<int>(f % columns) * (tw + gap);
    const int y0 = gap + static_cast<int>(f / columns) * (th + gap);
    for (int y = 0; y < th; ++y) {
      for (int x = 0; x < tw; ++x) std::copy(thumbs[f].at(x, y), thumbs[f].at(x, y) + 3, sheet.at(x0 + x, y0 + y));
    }
  }
  write_image(sheet, dir / "contact_sheet.png");
  out << "wrote " << frame << " frame(s) and contact_sheet.png to " << dir.string() << "\n";

  if (!a.video.empty()) {
    if (!have_program("ffmpeg")) {
      err << "warning: ffmpeg not found (apt-get install ffmpeg); no video written\n";
      return 0;
    }
    // yuv420p for players that know nothing else; it needs even sizes, hence the scale filter.
    const std::string cmd = "ffmpeg -y -loglevel error -framerate 12 -i '" + (dir / "frame_%05d.png").string() +
                            "' -vf 'scale=trunc(iw/2)*2:trunc(ih/2)*2' -c:v libx264 -pix_fmt yuv420p '" + a.video +
                            "' 2>&1";
    if (std::system(cmd.c_str()) != 0) throw OutputError(a.video + ": ffmpeg failed");
    out << "wrote " << a.video << "\n";
  }
  return 0;
}

}  // namespace umbra
