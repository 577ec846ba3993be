#pragma once
// What is drawn over a rendered picture: text in one named font (DejaVu Sans from Debian's
// fonts-dejavu-core, through OpenImageIO's FreeType renderer, so a picture's text is the same on
// every machine), the legend with the colour scale, the body axes and lines, and where to place a
// box so it hides least of the spacecraft.

#include "umbra/raytrace/scene_renderer.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace umbra {

/// The font file of every picture's text: DejaVu Sans at its Debian path. Throws OutputError
/// naming the package when it is not installed.
const std::filesystem::path& text_font_file();

/// The extent [pixels] of `text` in the text font at `size_px` (the em size): its advance width, and
/// the height of a line (ascent + descent of the font, the same for any text).
struct TextExtent {
  int width = 0;
  int line_height = 0;
};
TextExtent measure_text(const std::string& text, int size_px);

/// Draws `text` in the text font, `size_px` high (the em size), its line's top-left corner at
/// (x, y), anti-aliased over the picture; `shadow` > 0 draws a dark halo that many pixels wide
/// first, for text over a busy picture. Returns the advance width. Throws OutputError for a
/// missing font.
int draw_text(Image& image, int x, int y, const std::string& text, int size_px, const std::array<float, 3>& colour,
              int shadow = 0);

/// A rectangle of pixels: top-left corner and size.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool overlaps(const PixelRect& o) const {
    return x < o.x + o.width && o.x < x + width && y < o.y + o.height && o.y < y + height;
  }
};

/// Which pixels of a picture show the spacecraft (`tags` not background), summed for any rectangle
/// in constant time (a summed-area table); no tags: none do.
class CoverageMap {
 public:
  CoverageMap(const std::vector<PixelTag>& tags, int image_width, int image_height);
  /// Pixels of `r` (clipped to the picture) that show the spacecraft.
  long long covered(const PixelRect& r) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  std::vector<long long> sums_;  // (width + 1) x (height + 1), row-major
};

/// Where a `width` x `height` box hides the fewest pixels of the spacecraft, skipping places that
/// overlap `taken`: the four corners first (top-left, top-right, bottom-left, bottom-right), then
/// places along the top, bottom, left and right edges; the first of equals wins.
struct Placement {
  PixelRect rect;
  long long covered = 0;  ///< spacecraft pixels under it
};
Placement least_covering_place(const CoverageMap& map, int width, int height, const std::vector<PixelRect>& taken = {});

/// The legend's box for `lines` at `size_px`, with room for the cell colour scale when
/// `colour_scale`.
std::array<int, 2> legend_size(const std::vector<std::string>& lines, int size_px, bool colour_scale);

/// Draws the legend in `box` (from legend_size): lines of text in a darkened box and, when
/// `colour_scale`, a bar of the renderer's cell_colour (scene_renderer.hpp: the scale of panel cells
/// and body faces) from 0 to 1 with its ticks.
void draw_legend(Image& image, const PixelRect& box, const std::vector<std::string>& lines, int size_px,
                 bool colour_scale);

/// Draws the body frame's axes as seen through `camera` in `box`: x red, y green, z blue, each
/// foreshortened as the camera sees it and labelled at its tip.
void draw_body_axes(Image& image, const Camera& camera, const PixelRect& box, int size_px);

/// The linear colours of the body axes x, y, z.
inline constexpr std::array<std::array<float, 3>, 3> kAxisColours = {
    {{0.90f, 0.08f, 0.06f}, {0.10f, 0.80f, 0.12f}, {0.20f, 0.40f, 1.00f}}};

/// Draws a 2D line [pixels] of half-width `radius` (no depth test: an overlay).
void draw_line(Image& image, const Vec2& a, const Vec2& b, const std::array<float, 3>& colour, double radius);

}  // namespace umbra
