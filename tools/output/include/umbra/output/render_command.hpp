#pragma once
// `umbra render`: pictures of the spacecraft rendered by raytrace's SceneRenderer, with a legend,
// panel names, the body axes and a colour scale, written through OpenImageIO (PNG 8-bit sRGB; EXR
// float linear for `.exr`). Also the pieces other outputs reuse: image writing, text drawn by
// OpenImageIO's FreeType renderer with one named font file (DejaVu Sans from Debian's
// fonts-dejavu-core, so a picture's text is the same on every machine), and the render of one step
// for the run report.

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/raytrace/scene_renderer.hpp"

#include <array>
#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

/// `render --frames` refuses to start more frames than this (a year at 60 s steps would be 525 601
/// frames); `--every` thins them out.
inline constexpr long long kMaxRenderFrames = 10000;

/// What render_command returns when `cancel` stopped it (the CLI's kExitInterrupted).
inline constexpr int kRenderInterrupted = 3;

/// The arguments of `umbra render` (bound to the command line in cli.cpp).
struct RenderArgs {
  std::string scenario_file;  ///< empty: the embedded default
  std::string method;         ///< empty: the scenario's solver.method
  std::string at;             ///< ISO-8601 UTC instant, or seconds since the start; empty: the start
  std::string spacecraft;     ///< empty: the first
  std::string out = "view.png";
  std::string size = "1024x768";
  std::string view = "iso";
  int samples = 2;         ///< s x s samples per pixel (anti-aliasing)
  std::string frames_dir;  ///< non-empty: one frame per step (every `every`-th) and a contact sheet
  int every = 1;
  std::string video;  ///< with frames: assemble them into this file with ffmpeg, if installed
  /// With frames: checked before each frame; once true, the render stops (SIGINT/SIGTERM in the CLI).
  const std::atomic<bool>* cancel = nullptr;
};

/// Runs `umbra render`; returns the exit code (kRenderInterrupted when `cancel` stopped the frames,
/// which stay on disk, without the contact sheet or video). With frames, a progress line on `err`
/// once it has run for 2 s. Throws InputError for bad arguments (more than kMaxRenderFrames
/// frames, naming `--every`), OutputError when an image cannot be written or the font is missing.
int render_command(const RenderArgs& args, std::ostream& out, std::ostream& err);

/// Parses "WxH" (each 16 ... 8192). Throws InputError naming `--size`.
std::array<int, 2> parse_size(const std::string& text);

/// Writes `image` to `file`: `.exr` as float linear RGB, anything else (PNG) as 8-bit sRGB.
/// Creates the folder. Throws OutputError with OpenImageIO's message.
void write_image(const Image& image, const std::filesystem::path& file);

/// The image encoded as 8-bit sRGB bytes, 3 per pixel (what write_image puts in a PNG).
std::vector<unsigned char> to_srgb8(const Image& image);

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

/// One rendered step: the picture, the camera it was taken with, and the solver's result it shows.
struct StepRender {
  Image image;
  Camera camera;
  Illumination result;
  std::vector<PixelTag> tags;
  /// `sun` view only, per panel: the pixels where the panel is seen (its lit face first hit) over
  /// the pixels whose centre ray crosses the panel's rectangle at all: geometry only, before the
  /// Earth's penumbra that the solvers' lit fractions carry; -1 where no centre ray crosses it.
  std::vector<double> sun_view_lit_fraction;
  /// `sun` view only, per panel: the projection solver's exact shadow boundary [m, panel (s, t)].
  std::vector<std::vector<std::array<Vec2, 2>>> shadow_segments;
  /// Where the legend was drawn (empty without one): the corner where it hides least of the spacecraft.
  PixelRect legend;
};

/// Renders steps of one spacecraft: solves each with `method` (per-cell detail and every receiver,
/// so panel cells and body faces are coloured by their lit fractions; penumbra applied),
/// renders the view, overlays the projection solver's shadow outline in the `sun` view, and draws
/// the legend. Builds the solvers and the renderer once, for every step it is given.
class StepRenderer {
 public:
  StepRenderer(const Scenario& scenario, size_t spacecraft_index, SolverMethod method);
  ~StepRenderer();
  StepRenderer(const StepRenderer&) = delete;
  StepRenderer& operator=(const StepRenderer&) = delete;

  /// `legend`: the annotations (legend with the colour scale, panel names, body axes); without
  /// them, the picture is the renderer's alone.
  StepRender render(const StepState& state, const std::string& view, int width, int height, int samples,
                    bool legend = true);
  /// Keeps this camera for every later render instead of framing each step anew (an animation
  /// should not jump as the panels turn); nullopt goes back to the named view's camera.
  void fix_camera(const std::optional<Camera>& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Per panel, in a render through `camera`: pixels tagged as the panel's lit face over pixels whose
/// centre ray crosses the panel's rectangle (seen or hidden); -1 for a panel no centre ray crosses.
/// In the `sun` view this is the rendered lit fraction, to compare with the solvers'.
std::vector<double> panel_pixel_lit_fraction(const Camera& camera, const std::vector<Panel>& panels,
                                             const std::vector<PixelTag>& tags);

}  // namespace umbra
