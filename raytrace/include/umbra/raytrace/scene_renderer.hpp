#pragma once
// A picture of the spacecraft as the solvers see it (the paper's Fig. 2): primary rays through an
// Embree scene of the body and the panels at their current poses, Lambert shading by the Sun,
// shadows from occlusion rays toward the Sun (a triangle blocks from either side, as in the
// solver), and each panel's lit face coloured by its cells' lit fractions from a solver result,
// each body face group (receiver.hpp) by its lit fraction, on the same brightness scale in the
// bus's own gold (the two materials never look alike).
// Embree stays behind the module's wall: this header includes no Embree header.

#include "umbra/model/enum_names.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <array>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// An RGB float image, linear light, rows top to bottom, 3 floats per pixel. A plain value type;
/// files are written by the tools (OpenImageIO), not here.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  ///< size 3 * width * height, pixel (x, y) at 3 * (y * width + x)

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(3 * static_cast<size_t>(w) * static_cast<size_t>(h), 0.0f) {}
  float* at(int x, int y) { return rgb.data() + 3 * (static_cast<size_t>(y) * width + x); }
  const float* at(int x, int y) const { return rgb.data() + 3 * (static_cast<size_t>(y) * width + x); }
};

/// A pinhole or orthographic camera in the body frame. Pixel (x, y) (x right, y down, centres at
/// +0.5) looks through the image plane point right * a + up * b, with (a, b) in [-1, 1] scaled by
/// half_width / half_height: metres for an orthographic camera, tan(half angle) for a pinhole.
struct Camera {
  Vec3 eye = Vec3::Zero();        ///< pinhole, or the centre of the orthographic image plane [m]
  Vec3 forward = -Vec3::UnitZ();  ///< unit viewing direction
  Vec3 right = Vec3::UnitX();     ///< unit, image x
  Vec3 up = Vec3::UnitY();        ///< unit, image -y
  bool orthographic = true;
  double half_width = 1.0;
  double half_height = 1.0;
  int width = 640;  ///< image size [pixels]
  int height = 480;

  /// A camera at `eye` looking along `forward`, `up_hint` giving the image's up (need not be
  /// orthogonal to forward, must not be parallel to it). half_height as above; the width follows
  /// from the image's aspect ratio, so pixels are square.
  static Camera look(const Vec3& eye, const Vec3& forward, const Vec3& up_hint, bool orthographic, double half_height,
                     int width, int height);

  /// The ray through image point (px, py) in pixels (pixel centres at +0.5): origin and unit direction.
  void ray(double px, double py, Vec3& origin, Vec3& direction) const;
  /// Image position [pixels] of a body-frame point and its depth along its ray (the distance the
  /// ray travels to it); nullopt when the point is behind a pinhole camera.
  std::optional<Vec3> project(const Vec3& p) const;
  /// Metres per pixel of an orthographic camera (square pixels).
  double pixel_size_m() const { return 2.0 * half_height / height; }
};

/// The named views of `umbra render --view`: `iso` (three-quarter view from the side the panels'
/// lit faces face), `+x`, `-x`, `+y`, `-y`, `+z`, `-z` (orthographic, looking from that side toward
/// the spacecraft) and `sun` (orthographic from the Sun: the visible part of each panel is exactly its
/// lit area). The one list of them: messages and help texts show it through join_names.
inline constexpr std::array<std::string_view, 8> kViewNames = {"iso", "sun", "+x", "-x", "+y", "-y", "+z", "-z"};
/// kViewNames as strings (for CLI11 and JSON).
const std::vector<std::string>& view_names();

/// The camera of a named view framing the whole spacecraft (body and panels at the state's poses).
/// Throws std::invalid_argument for an unknown name.
Camera view_camera(std::string_view view, const Spacecraft& spacecraft, const BodyFrameState& state, int width,
                   int height);

/// What each pixel's centre ray saw first, for checks of the picture against the solvers.
struct PixelTag {
  enum class Kind : uint8_t { background = 0, body = 1, panel_front = 2, panel_back = 3 };
  Kind kind = Kind::background;
  int16_t panel = -1;  ///< panel index for panel_front / panel_back
};

struct RenderOptions {
  /// s: s x s stratified samples per pixel, averaged (anti-aliasing); tags always describe the
  /// pixel centre (for even s one more ray is traced there). 1..8.
  int samples_per_pixel_side = 1;
  bool sun_arrow = true;  ///< a depth-tested arrow from the spacecraft toward the Sun (not in a view along it)
  double ambient = 0.12;  ///< light reaching faces the Sun does not, so shadowed parts stay readable
};

/// The colour scale of the cells' lit fractions: the linear colour the renderer gives a panel cell
/// of lit fraction `f` (clamped to 0 ... 1) lit head-on and unshadowed, with `ambient` as in
/// RenderOptions: dark blue, brighter with more light. A cell at incidence theta is drawn
/// cell_colour(cos(theta) f).
std::array<float, 3> cell_colour(double f, double ambient = RenderOptions{}.ambient);

/// The same scale in the bus's gold for a body face receiver of lit fraction `f`: its pixel is
/// body_face_colour(f) times the body's shading (ambient + (1 - ambient) times the direct light on
/// the pixel). The brightness reads as on the cells' scale; the two materials never look alike.
std::array<float, 3> body_face_colour(double f, double ambient = RenderOptions{}.ambient);

struct RenderResult {
  Image image;
  std::vector<PixelTag> tags;  ///< width * height, row-major like the image
};

/// Embree renderer bound to one spacecraft: the body's BVH is built once; each render() moves the
/// panels to the state's poses. Not thread-safe (render() updates the panel geometry); render()
/// itself runs on all cores through oneTBB, and its output is bit-identical for any thread count
/// (every pixel is computed on its own, in a fixed order of samples).
class SceneRenderer {
 public:
  explicit SceneRenderer(const Spacecraft& spacecraft);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;

  /// Renders `state` (Sun in the body frame, sunlit fraction, panel poses) through `camera`.
  /// `illumination` (optional) colours each panel's lit face by its cells' lit fractions, which is
  /// how a solver's result is shown; a panel without per-cell data (or with no result at all) is
  /// shaded by the renderer's own occlusion rays instead. When it has faces (SolveOptions::faces:
  /// one per make_receivers() receiver of this spacecraft), each body triangle of a face receiver
  /// is coloured by that receiver's lit fraction (the side the camera sees: a two-sided part's
  /// back is its `:back` receiver), shaded as the body is; the triangles of parts that are not
  /// receivers (more than kMaxFaceGroupsPerPart normals), the unreceiving side of a one-sided
  /// part, and the whole body without faces, keep the body's neutral colour.
  RenderResult render(const BodyFrameState& state, const Camera& camera, const Illumination* illumination = nullptr,
                      const RenderOptions& options = {});

  /// The panels at the poses of the last render() (scenario poses before the first).
  const std::vector<Panel>& current_panels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::ostream& operator<<(std::ostream& os, const Camera& camera);

}  // namespace umbra
