#include "umbra/output/overlay.hpp"

#include "umbra/model/error.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace umbra {

namespace {
constexpr std::array<float, 3> kLegendText = {0.92f, 0.92f, 0.92f};
}  // namespace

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

}  // namespace umbra
