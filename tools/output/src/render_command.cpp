#include "umbra/output/render_command.hpp"

#include "umbra/model/error.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/output/mask_writer.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace umbra {

namespace {

// sRGB transfer function (IEC 61966-2-1): PNGs are viewed as sRGB, the renderer works in linear light.
float linear_to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

constexpr std::array<float, 3> kLegendText = {0.92f, 0.92f, 0.92f};
constexpr std::array<float, 3> kPanelNameText = {1.0f, 1.0f, 1.0f};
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

const std::filesystem::path& text_font_file() {
  // A named file, not a font looked up by family: the same glyphs on every machine, so pictures
  // (and the tests that compare them) do not depend on what else is installed.
  static const std::filesystem::path font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font, ec)) {
    throw OutputError(font.string() + ": font for the pictures' text not found: install the Debian package " +
                      "fonts-dejavu-core (tools/setup.sh does)");
  }
  return font;
}

namespace {
// DejaVu Sans's ascender and descender (hhea: 1901 and 483 of 2048 units per em): a line's height
// is the same whatever its text, so lines of a legend are evenly spaced.
constexpr double kFontAscent = 1901.0 / 2048.0;
constexpr double kFontDescent = 483.0 / 2048.0;
int ascent_px(int size_px) { return static_cast<int>(std::ceil(kFontAscent * size_px)); }

// The ink's box of `text` relative to its pen position on the baseline (y down).
OIIO::ROI ink_box(const std::string& text, int size_px) {
  const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size_px, text_font_file().string());
  if (!box.defined()) throw OutputError(text_font_file().string() + ": cannot lay out text: " + OIIO::geterror());
  return box;
}
}  // namespace

TextExtent measure_text(const std::string& text, int size_px) {
  TextExtent e;
  e.line_height = ascent_px(size_px) + static_cast<int>(std::ceil(kFontDescent * size_px));
  if (!text.empty()) e.width = std::max(0, ink_box(text, size_px).xend);
  return e;
}

int draw_text(Image& image, int x, int y, const std::string& text, int size_px, const std::array<float, 3>& colour,
              int shadow) {
  if (text.empty()) return 0;
  const std::string font = text_font_file().string();
  const int baseline = y + ascent_px(size_px);
  const OIIO::ROI ink = ink_box(text, size_px);
  // Text wholly outside the picture is not drawn (OpenImageIO asserts on an empty region).
  if (x + ink.xend + shadow <= 0 || x + ink.xbegin - shadow >= image.width || baseline + ink.yend + shadow <= 0 ||
      baseline + ink.ybegin - shadow >= image.height) {
    return std::max(0, ink.xend);
  }
  // A view of the picture's own pixels: OpenImageIO composites the glyphs' coverage into them.
  OIIO::ImageBuf view(OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT), image.rgb.data());
  // One thread: the composite is then computed in one fixed order, the same bytes every time.
  if (!OIIO::ImageBufAlgo::render_text(view, x, baseline, text, size_px, font, colour,
                                       OIIO::ImageBufAlgo::TextAlignX::Left, OIIO::ImageBufAlgo::TextAlignY::Baseline,
                                       shadow, OIIO::ROI(), 1)) {
    throw OutputError(font + ": cannot draw text: " + view.geterror());
  }
  return std::max(0, ink.xend);
}

CoverageMap::CoverageMap(const std::vector<PixelTag>& tags, int image_width, int image_height)
    : width_(image_width), height_(image_height), sums_((image_width + 1) * static_cast<size_t>(image_height + 1), 0) {
  if (tags.size() != static_cast<size_t>(image_width) * static_cast<size_t>(image_height)) return;
  const size_t stride = static_cast<size_t>(width_) + 1;
  for (int y = 0; y < height_; ++y) {
    long long row = 0;
    for (int x = 0; x < width_; ++x) {
      row += tags[static_cast<size_t>(y) * width_ + x].kind != PixelTag::Kind::background;
      sums_[(y + 1) * stride + x + 1] = sums_[y * stride + x + 1] + row;
    }
  }
}

long long CoverageMap::covered(const PixelRect& r) const {
  const int x0 = std::clamp(r.x, 0, width_), x1 = std::clamp(r.x + r.width, 0, width_);
  const int y0 = std::clamp(r.y, 0, height_), y1 = std::clamp(r.y + r.height, 0, height_);
  const size_t stride = static_cast<size_t>(width_) + 1;
  return sums_[y1 * stride + x1] - sums_[y0 * stride + x1] - sums_[y1 * stride + x0] + sums_[y0 * stride + x0];
}

Placement least_covering_place(const CoverageMap& map, int width, int height, const std::vector<PixelRect>& taken) {
  const int W = map.width(), H = map.height();
  width = std::min(width, W);
  height = std::min(height, H);
  std::vector<PixelRect> places = {{0, 0, width, height},
                                   {W - width, 0, width, height},
                                   {0, H - height, width, height},
                                   {W - width, H - height, width, height}};
  // Along the edges, in steps of a few pixels: fine enough to find a gap beside the spacecraft.
  const int step_x = std::max(1, W / 64), step_y = std::max(1, H / 64);
  for (int x = step_x; x < W - width; x += step_x) places.push_back({x, 0, width, height});
  for (int x = step_x; x < W - width; x += step_x) places.push_back({x, H - height, width, height});
  for (int y = step_y; y < H - height; y += step_y) places.push_back({0, y, width, height});
  for (int y = step_y; y < H - height; y += step_y) places.push_back({W - width, y, width, height});
  Placement best{places[0], -1};
  for (const PixelRect& r : places) {
    if (std::any_of(taken.begin(), taken.end(), [&](const PixelRect& t) { return t.overlaps(r); })) continue;
    const long long c = map.covered(r);
    if (best.covered < 0 || c < best.covered) best = {r, c};
    if (c == 0) break;
  }
  best.covered = std::max(0LL, best.covered);
  return best;
}

namespace {
constexpr const char* kScaleCaption = "Cells and body faces: lit fraction, head-on";
int legend_pad(int size_px) { return std::max(3, size_px / 2); }
int scale_bar_width(int size_px) { return 12 * size_px; }
int scale_bar_height(int size_px) { return std::max(4, size_px); }
}  // namespace

std::array<int, 2> legend_size(const std::vector<std::string>& lines, int size_px, bool colour_scale) {
  const int pad = legend_pad(size_px);
  const int line_h = measure_text("", size_px).line_height;
  int w = 0;
  for (const std::string& l : lines) w = std::max(w, measure_text(l, size_px).width);
  int h = static_cast<int>(lines.size()) * line_h;
  if (colour_scale) {
    w = std::max({w, measure_text(kScaleCaption, size_px).width, scale_bar_width(size_px)});
    h += line_h / 2 + line_h + scale_bar_height(size_px) + line_h;  // a gap, the caption, the bar, the ticks
  }
  return {w + 2 * pad, h + 2 * pad};
}

void draw_legend(Image& image, const PixelRect& box, const std::vector<std::string>& lines, int size_px,
                 bool colour_scale) {
  const int x1 = std::min(image.width, box.x + box.width), y1 = std::min(image.height, box.y + box.height);
  // Darken rather than cover, so the picture still shows through the legend's box.
  for (int y = std::max(0, box.y); y < y1; ++y) {
    for (int x = std::max(0, box.x); x < x1; ++x) {
      float* p = image.at(x, y);
      for (int d = 0; d < 3; ++d) p[d] *= 0.3f;
    }
  }
  const int pad = legend_pad(size_px);
  const int line_h = measure_text("", size_px).line_height;
  int y = box.y + pad;
  for (const std::string& l : lines) {
    draw_text(image, box.x + pad, y, l, size_px, kLegendText);
    y += line_h;
  }
  if (!colour_scale) return;
  y += line_h / 2;
  draw_text(image, box.x + pad, y, kScaleCaption, size_px, kLegendText);
  y += line_h;
  const int bar_w = scale_bar_width(size_px), bar_h = scale_bar_height(size_px);
  for (int x = 0; x < bar_w; ++x) {
    const std::array<float, 3> c = cell_colour((x + 0.5) / bar_w);
    for (int dy = 0; dy < bar_h; ++dy) {
      const int px = box.x + pad + x, py = y + dy;
      if (px >= 0 && py >= 0 && px < image.width && py < image.height) std::copy(c.begin(), c.end(), image.at(px, py));
    }
  }
  y += bar_h;
  for (const auto& [f, label] : {std::pair{0.0, "0"}, std::pair{0.5, "0.5"}, std::pair{1.0, "1"}}) {
    const int w = measure_text(label, size_px).width;
    const int centre = box.x + pad + static_cast<int>(std::lround(f * bar_w));
    draw_text(image, std::clamp(centre - w / 2, box.x + pad, box.x + pad + bar_w - w), y, label, size_px, kLegendText);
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

void draw_body_axes(Image& image, const Camera& camera, const PixelRect& box, int size_px) {
  const Vec2 centre(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  const double length = 0.34 * std::min(box.width, box.height);
  const double radius = std::max(1.0, size_px / 9.0);
  // The axes pointing away from the viewer first, so the nearer ones are drawn over them.
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return camera.forward[a] > camera.forward[b] || (camera.forward[a] == camera.forward[b] && a < b);
  });
  static const std::array<const char*, 3> kNames = {"x", "y", "z"};
  for (int k : order) {
    // The axis direction as the camera turns it (image y points down); the length shows how much
    // of it lies across the view.
    const Vec2 along(camera.right[k], -camera.up[k]);
    const Vec2 tip = centre + length * along;
    draw_line(image, centre, tip, kAxisColours[k], radius);
    const TextExtent e = measure_text(kNames[k], size_px);
    const double reach = along.norm() > 0.2 ? length * along.norm() + 0.6 * size_px : 0.6 * size_px;
    const Vec2 dir = along.norm() > 0.2 ? Vec2(along.normalized()) : Vec2(0.7071, -0.7071);
    const Vec2 label = centre + reach * dir;
    draw_text(image, static_cast<int>(std::lround(label.x() - e.width / 2.0)),
              static_cast<int>(std::lround(label.y() - e.line_height / 2.0)), kNames[k], size_px, kAxisColours[k], 1);
  }
}

namespace {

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
// an interrupted render leaves no truncated picture.
class ContactSheetWriter {
 public:
  static constexpr int kGap = 2;

  ContactSheetWriter(std::filesystem::path file, long long count, int thumb_width, int thumb_height)
      : file_(std::move(file)),
        partial_(file_.string() + ".partial"),
        columns_(static_cast<int>(std::min<long long>(8, count))),
        rows_((count + columns_ - 1) / columns_),
        tw_(thumb_width),
        th_(thumb_height),
        band_(columns_ * (tw_ + kGap) + kGap, th_ + kGap) {
    std::error_code ec;
    std::filesystem::create_directories(file_.parent_path(), ec);
    if (ec) throw OutputError(file_.parent_path().string() + ": cannot create folder: " + ec.message());
    out_ = OIIO::ImageOutput::create(file_.string());
    if (!out_) throw OutputError(file_.string() + ": cannot create image writer: " + OIIO::geterror());
    const long long height = rows_ * (th_ + kGap) + kGap;
    if (height > std::numeric_limits<int>::max()) throw OutputError(file_.string() + ": contact sheet too tall");
    OIIO::ImageSpec spec(band_.width, static_cast<int>(height), 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // The writer is chosen by the final name's extension; it writes into the `.partial` file.
    if (!out_->open(partial_.string(), spec)) throw OutputError(partial_.string() + ": " + out_->geterror());
  }
  ~ContactSheetWriter() {
    if (out_ && !done_) {
      out_->close();
      std::error_code ec;
      std::filesystem::remove(partial_, ec);
    }
  }
  ContactSheetWriter(const ContactSheetWriter&) = delete;
  ContactSheetWriter& operator=(const ContactSheetWriter&) = delete;

  void add(const Image& thumb) {
    const int x0 = kGap + column_ * (tw_ + kGap);
    for (int y = 0; y < std::min(th_, thumb.height); ++y) {
      for (int x = 0; x < std::min(tw_, thumb.width); ++x)
        std::copy(thumb.at(x, y), thumb.at(x, y) + 3, band_.at(x0 + x, kGap + y));
    }
    if (++column_ == columns_) flush_band();
  }

  void finish() {
    if (column_ > 0) flush_band();
    // The bottom margin.
    write_rows(Image(band_.width, kGap));
    if (!out_->close()) throw OutputError(partial_.string() + ": " + out_->geterror());
    done_ = true;
    std::error_code ec;
    std::filesystem::rename(partial_, file_, ec);
    if (ec)
      throw OutputError(file_.string() + ": cannot rename from " + partial_.filename().string() + ": " + ec.message());
  }

 private:
  void flush_band() {
    write_rows(band_);
    std::fill(band_.rgb.begin(), band_.rgb.end(), 0.0f);
    column_ = 0;
  }
  void write_rows(const Image& rows) {
    const std::vector<unsigned char> bytes = to_srgb8(rows);
    if (!out_->write_scanlines(next_row_, next_row_ + rows.height, 0, OIIO::TypeDesc::UINT8, bytes.data())) {
      throw OutputError(partial_.string() + ": " + out_->geterror());
    }
    next_row_ += rows.height;
  }

  std::filesystem::path file_, partial_;
  int columns_;
  long long rows_;
  int tw_, th_;
  Image band_;  // the margin above a row of thumbnails, and the row
  std::unique_ptr<OIIO::ImageOutput> out_;
  int column_ = 0;
  int next_row_ = 0;
  bool done_ = false;
};

}  // namespace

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
  if (!a.frames_dir.empty()) {
    const long long every = std::max(1, a.every);
    const long long frames = (timeline.step_count() + every - 1) / every;
    if (frames > kMaxRenderFrames) {
      const long long enough = (timeline.step_count() + kMaxRenderFrames - 1) / kMaxRenderFrames;
      throw InputError("--frames", "",
                       std::to_string(frames) + " frames (" + std::to_string(timeline.step_count()) + " steps" +
                           (every > 1 ? ", one in " + std::to_string(every) : std::string()) +
                           ") is more than the limit of " + std::to_string(kMaxRenderFrames) + ": add --every " +
                           std::to_string(enough) + " (or more) to render every k-th step");
    }
  }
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

  // One frame per step (every k-th), streamed into a contact sheet, then, if asked, a video.
  const std::filesystem::path dir(a.frames_dir);
  const long long every = std::max(1, a.every);
  const long long frames = (timeline.step_count() + every - 1) / every;
  // Thumbnails about 256 pixels wide, whatever the frame size.
  const int factor = std::max(1, size[0] / 256);
  ContactSheetWriter sheet(dir / "contact_sheet.png", frames, std::max(1, size[0] / factor),
                           std::max(1, size[1] / factor));
  TimelineWalk walk(timeline);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  bool reported = false;
  long long frame = 0;
  for (long long k = 0; k < timeline.step_count(); k += every) {
    if (a.cancel != nullptr && a.cancel->load()) {
      if (reported) err << "\n";
      err << "umbra render: interrupted after frame " << frame << " of " << frames << "; the frames so far are in "
          << dir.string() << " (no contact sheet";
      if (!a.video.empty()) err << ", no video";
      err << ")\n";
      return kRenderInterrupted;
    }
    const StepState st = walk.at(k);
    const StepRender r = renderer.render(st, a.view, size[0], size[1], a.samples);
    // The first frame's camera for all (except from the Sun, whose view moves with it by design).
    if (frame == 0 && a.view != "sun") renderer.fix_camera(r.camera);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05lld.png", frame++);
    write_image(r.image, dir / name);
    sheet.add(downscale(r.image, factor));
    // As `run`: a progress line only for renders long enough to wonder about, at most twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - t0).count() >= 2.0 &&
        std::chrono::duration<double>(now - last_report).count() >= 0.5) {
      last_report = now;
      reported = true;
      char line[128];
      std::snprintf(line, sizeof line, "\rframe %lld / %lld (%.0f%%), %.1f s", frame, frames,
                    100.0 * static_cast<double>(frame) / static_cast<double>(frames),
                    std::chrono::duration<double>(now - t0).count());
      err << line << std::flush;
    }
  }
  if (reported) err << "\n";
  sheet.finish();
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
