#pragma once
// Pictures of a spacecraft in sunlight, in memory: raytrace's SceneRenderer draws the body and the
// panels at their steered poses with each cell and body face coloured by the solver's lit
// fraction, and the legend, panel names and body axes are drawn over it (overlay.hpp). What a
// front end does with the picture is its own choice: encode_image (image_file.hpp) gives the bytes
// of an HTTP body, write_image a file; `umbra render` picks file names, frames, the contact sheet
// and the video (tools/src/render_command.cpp).

#include "umbra/output/image_file.hpp"
#include "umbra/output/overlay.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

/// Parses "WxH" (each Limits::kMinImageSide ... kMaxImageSide pixels). Throws InputError naming
/// `--size`.
std::array<int, 2> parse_size(const std::string& text);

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
/// the legend. Builds the solvers and the renderer once, for every step it is given, after checking
/// that solve against the limits (check_limits, umbra/scenario/cost.hpp); render() refuses a size
/// outside Limits::kMinImageSide ... kMaxImageSide and samples outside 1 ... kMaxPixelSamples. Both
/// throw InputError.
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

/// One picture of one instant, as `umbra render` makes it without --frames and the service's
/// render process returns it.
struct RenderRequest {
  size_t spacecraft = 0;
  std::optional<Epoch> at;             ///< none: the scenario's start
  std::optional<SolverMethod> method;  ///< none: the scenario's solver.method
  std::string view = "iso";            ///< one of view_names() (scene_renderer.hpp)
  int width = 1024;
  int height = 768;
  int samples = 2;  ///< s x s samples per pixel (anti-aliasing)
};

/// Places the instant as a run has it (steering replayed) and renders it with the legend. Throws
/// InputError for a spacecraft, size, sample count or view outside the limits, and as
/// StepRenderer's solve does.
StepRender render_instant(const Scenario& scenario, const RenderRequest& request);

/// Per panel, in a render through `camera`: pixels tagged as the panel's lit face over pixels whose
/// centre ray crosses the panel's rectangle (seen or hidden); -1 for a panel no centre ray crosses.
/// In the `sun` view this is the rendered lit fraction, to compare with the solvers'.
std::vector<double> panel_pixel_lit_fraction(const Camera& camera, const std::vector<Panel>& panels,
                                             const std::vector<PixelTag>& tags);

}  // namespace umbra
