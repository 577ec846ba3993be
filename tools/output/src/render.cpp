#include "umbra/output/render.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace umbra {

namespace {

constexpr std::array<float, 3> kPanelNameText = {1.0f, 1.0f, 1.0f};
constexpr std::array<float, 3> kOutlineColour = {1.0f, 0.05f, 0.85f};  // magenta: unlike anything rendered

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// Each panel's name just below its outline in the picture (above it at the bottom edge), centred on
// it, with a dark halo so it reads over the bus, the cells or space.
void draw_panel_names(Image& image, const Camera& camera, const std::vector<Panel>& panels, int size_px) {
  for (const Panel& panel : panels) {
    double x0 = image.width, x1 = 0, y0 = image.height, y1 = 0, cx = 0;
    bool seen = true;
    for (const Vec3& c : panel.corners()) {
      const auto p = camera.project(c);
      if (!p) {
        seen = false;
        break;
      }
      x0 = std::min(x0, p->x());
      x1 = std::max(x1, p->x());
      y0 = std::min(y0, p->y());
      y1 = std::max(y1, p->y());
      cx += 0.25 * p->x();
    }
    if (!seen || x1 < 0 || y1 < 0 || x0 > image.width || y0 > image.height) continue;
    const TextExtent e = measure_text(panel.name, size_px);
    int y = static_cast<int>(std::ceil(y1)) + 2;
    if (y + e.line_height > image.height) y = static_cast<int>(std::floor(y0)) - e.line_height - 2;
    y = std::clamp(y, 0, std::max(0, image.height - e.line_height));
    const int x = std::clamp(static_cast<int>(std::lround(cx - e.width / 2.0)), 0, std::max(0, image.width - e.width));
    draw_text(image, x, y, panel.name, size_px, kPanelNameText, 1);
  }
}

// The contact sheet of `render --frames`, written band by band as the thumbnails arrive: one row of
// thumbnails in memory, not all of them. Written to `<file>.partial` and renamed when complete, so

}  // namespace

std::array<int, 2> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  constexpr int lo = Limits::kMinImageSide, hi = Limits::kMaxImageSide;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < lo || h < lo ||
      w > hi || h > hi) {
    throw InputError("--size", "",
                     "'" + text + "': expected WxH, each " + std::to_string(lo) + " ... " + std::to_string(hi) +
                         " pixels (e.g. 1024x768)");
  }
  return {w, h};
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
  // Each render solves with cells and every receiver: that solve against the limits, before the
  // solver and the renderer are built.
  InstantRequest solve;
  solve.spacecraft = spacecraft_index;
  solve.method = method;
  solve.cells = true;
  solve.faces = true;
  check_limits(estimate_instant(scenario, solve), "render");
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
  if (width < Limits::kMinImageSide || height < Limits::kMinImageSide || width > Limits::kMaxImageSide ||
      height > Limits::kMaxImageSide) {
    throw InputError(s.source, "",
                     "render asks for a " + std::to_string(width) + " x " + std::to_string(height) +
                         " picture; the limit is " + std::to_string(Limits::kMinImageSide) + " ... " +
                         std::to_string(Limits::kMaxImageSide) + " pixels a side (Limits::kMaxImageSide)");
  }
  if (samples < 1 || samples > Limits::kMaxPixelSamples) {
    throw InputError(s.source, "",
                     "render asks for " + std::to_string(samples) + " x " + std::to_string(samples) +
                         " samples per pixel; the limit is 1 ... " + std::to_string(Limits::kMaxPixelSamples) +
                         " (Limits::kMaxPixelSamples)");
  }
  const std::vector<std::string>& views = view_names();
  if (std::find(views.begin(), views.end(), view) == views.end()) {
    std::string names;
    for (const std::string& v : views) names += (names.empty() ? "" : ", ") + v;
    throw InputError(s.source, "", "render asks for view '" + view + "', which is none of: " + names);
  }
  const Spacecraft& sc = s.spacecraft[m.index].spacecraft;
  StepRender out;
  // Cells and every receiver: the picture colours the body's face groups by their lit fractions.
  m.solver->solve(state.body, SolveOptions{/*cells=*/true, /*faces=*/true}, out.result);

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
      lines.push_back("Fixed Sun");
    } else {
      lines.push_back(state.t.iso8601_utc(0) + ", t+" + format("%.0f s", state.t_s));
    }
    lines.push_back("View " + view + ", method " + std::string(to_string(m.method)) + ", sunlit " +
                    format("%.3f", state.body.sunlit_fraction));
    for (size_t p = 0; p < out.result.panels.size(); ++p) {
      const PanelIllumination& pr = out.result.panels[p];
      std::string line = pr.name + ": incidence " + format("%.1f deg", pr.incidence_rad * kRadToDeg) + ", lit " +
                         format("%.4f", pr.lit_fraction);
      if (p < out.sun_view_lit_fraction.size() && out.sun_view_lit_fraction[p] >= 0) {
        line += ", pixels " + format("%.4f", out.sun_view_lit_fraction[p]);
      }
      lines.push_back(line);
    }
    if (view == "sun") lines.push_back("Magenta: projection shadow outline");
    // Readable at any size: about 18 pixels in a 768-pixel-high picture, down to 3/4 of that when
    // a smaller legend fits beside the spacecraft and the full-size one does not.
    const int size_px = std::clamp(height / 42, 10, 48);
    draw_panel_names(out.image, out.camera, panels, size_px);
    const CoverageMap coverage(out.tags, width, height);
    int legend_px = size_px;
    const std::array<int, 2> box = legend_size(lines, legend_px, true);
    Placement place = least_covering_place(coverage, box[0], box[1]);
    for (int px = size_px - 1; place.covered > 0 && px >= std::max(10, size_px * 3 / 4); --px) {
      const std::array<int, 2> smaller = legend_size(lines, px, true);
      const Placement p = least_covering_place(coverage, smaller[0], smaller[1]);
      if (p.covered == 0) {
        legend_px = px;
        place = p;
      }
    }
    out.legend = place.rect;
    draw_legend(out.image, out.legend, lines, legend_px, true);
    const int triad = 5 * size_px;
    draw_body_axes(out.image, out.camera, least_covering_place(coverage, triad, triad, {out.legend}).rect, size_px);
  }
  return out;
}

StepRender render_instant(const Scenario& scenario, const RenderRequest& request) {
  // The renderer first: it checks the spacecraft and the limits before anything is placed.
  StepRenderer renderer(scenario, request.spacecraft, request.method.value_or(scenario.solver.method));
  const SpacecraftTimeline timeline(scenario, request.spacecraft);
  const StepState state = timeline.replayed_state_at(request.at.value_or(timeline.start()));
  return renderer.render(state, request.view, request.width, request.height, request.samples);
}

}  // namespace umbra
