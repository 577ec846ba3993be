#pragma once
// `umbra render`: pictures of the spacecraft rendered by raytrace's SceneRenderer, with a legend,
// written through OpenImageIO (PNG 8-bit sRGB; EXR float linear for `.exr`). Also the pieces other
// outputs reuse: image writing, a built-in 5 x 7 bitmap font (no font library, no font files, so a
// picture's text is the same on every machine), and the render of one step for the run report.

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/raytrace/scene_renderer.hpp"

#include <array>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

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
};

/// Runs `umbra render`; returns the exit code. Throws InputError for bad arguments, OutputError
/// when an image cannot be written.
int render_command(const RenderArgs& args, std::ostream& out, std::ostream& err);

/// Parses "WxH" (each 16 ... 8192). Throws InputError naming `--size`.
std::array<int, 2> parse_size(const std::string& text);

/// Writes `image` to `file`: `.exr` as float linear RGB, anything else (PNG) as 8-bit sRGB.
/// Creates the folder. Throws OutputError with OpenImageIO's message.
void write_image(const Image& image, const std::filesystem::path& file);

/// The image encoded as 8-bit sRGB bytes, 3 per pixel (what write_image puts in a PNG).
std::vector<unsigned char> to_srgb8(const Image& image);

/// Draws `text` with the built-in 5 x 7 font at (x, y) (top-left), each font pixel `scale` image
/// pixels; lower case is drawn as upper case; unknown characters as a box. Returns the advance.
int draw_text(Image& image, int x, int y, const std::string& text, int scale, const std::array<float, 3>& colour);

/// Draws lines of text in a darkened box in the top-left corner.
void draw_legend(Image& image, const std::vector<std::string>& lines, int scale);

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
};

/// Renders steps of one spacecraft: solves each with `method` (per-cell detail, penumbra applied),
/// renders the view, overlays the projection solver's shadow outline in the `sun` view, and draws
/// the legend. Builds the solvers and the renderer once, for every step it is given.
class StepRenderer {
 public:
  StepRenderer(const Scenario& scenario, size_t spacecraft_index, SolverMethod method);
  ~StepRenderer();
  StepRenderer(const StepRenderer&) = delete;
  StepRenderer& operator=(const StepRenderer&) = delete;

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
