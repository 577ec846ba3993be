#include "umbra/raytrace/scene_renderer.hpp"

#include "internal/embree_handles.hpp"
#include "internal/spacecraft_geometry.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/receiver.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace umbra {

using raytrace_internal::body_part_first_face;
using raytrace_internal::EmbreeDevice;
using raytrace_internal::GeometryHandle;
using raytrace_internal::make_body_geometry;
using raytrace_internal::make_panel_geometry;
using raytrace_internal::PosedPanels;
using raytrace_internal::SceneHandle;

namespace {

// Linear-light colours, two materials that cannot be mistaken for each other: gold foil for the bus
// (body parts, and the lit-fraction scale of the body's face groups: body_face_colour) and dark
// blue solar cells (the lit-fraction scale of the cells: cell_colour) with light grey gaps between
// cells where they are big enough to see; the white substrate on a panel's back, a silver frame
// on its edge, near-black space; the Sun arrow is yellow.
constexpr std::array<float, 3> kBodyColour = {0.80f, 0.55f, 0.18f};
constexpr std::array<float, 3> kCellColour = {0.035f, 0.08f, 0.36f};
constexpr std::array<float, 3> kCellGapColour = {0.42f, 0.44f, 0.48f};
constexpr std::array<float, 3> kPanelBackColour = {0.70f, 0.70f, 0.68f};
constexpr std::array<float, 3> kFrameColour = {0.55f, 0.57f, 0.60f};
constexpr std::array<float, 3> kBackground = {0.012f, 0.016f, 0.030f};
constexpr std::array<float, 3> kSunArrowColour = {1.0f, 0.78f, 0.08f};

// Shadow rays leave a hit this far (relative to the spacecraft's extent) along the face normal, for
// the reason the solver gives for its kOriginOffsetRel (a float ulp of the centred coordinates is
// 1.2e-7 L). A primary hit point is itself rounded in float along the view ray, so the margin is
// ten times the solver's: still 0.1 mm on a 1 m spacecraft, far below a pixel.
constexpr double kShadowOffsetRel = 1e-4;

// The gaps between cells are drawn where a cell spans at least this many pixels (finer grids would
// turn the panel grey), each gap about one pixel wide.
constexpr double kCellGridMinPixels = 6.0;

// Views are framed on the bounding sphere with this margin, so nothing touches the image border.
constexpr double kFrameMargin = 1.08;
// Half the vertical field of view of the `iso` pinhole camera: a moderate telephoto, so the
// perspective reads as 3D without distorting the panels much.
constexpr double kIsoHalfFov_rad = 18.0 * kDegToRad;

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 0 ? Vec3(v / n) : fallback;
}

// A colour under light `light` (0: ambient only, 1: the Sun head-on, unshadowed).
std::array<float, 3> shaded(const std::array<float, 3>& base, double light, double ambient) {
  const double k = ambient + (1.0 - ambient) * light;
  return {static_cast<float>(base[0] * k), static_cast<float>(base[1] * k), static_cast<float>(base[2] * k)};
}

Eigen::AlignedBox3d posed_bounds(const Spacecraft& spacecraft, const std::vector<Panel>& panels) {
  Eigen::AlignedBox3d box;
  for (const BodyPart& part : spacecraft.parts) box.extend(part.mesh.bounds());
  for (const Panel& p : panels) {
    for (const Vec3& c : p.corners()) box.extend(c);
  }
  return box;
}

std::vector<Panel> posed_panels(const Spacecraft& spacecraft, const BodyFrameState& state) {
  std::vector<Panel> panels = spacecraft.panels;
  if (!state.panel_poses.empty()) {
    UMBRA_CHECK_OP(state.panel_poses.size(), ==, panels.size());
    for (size_t p = 0; p < panels.size(); ++p) panels[p] = spacecraft.panels[p].transformed(state.panel_poses[p]);
  }
  return panels;
}

}  // namespace

std::array<float, 3> cell_colour(double f, double ambient) {
  return shaded(kCellColour, std::clamp(f, 0.0, 1.0), ambient);
}

std::array<float, 3> body_face_colour(double f, double ambient) {
  return shaded(kBodyColour, std::clamp(f, 0.0, 1.0), ambient);
}

// ---------------------------------------------------------------------------------------------
// Camera

Camera Camera::look(const Vec3& eye, const Vec3& forward, const Vec3& up_hint, bool orthographic, double half_height,
                    int width, int height) {
  UMBRA_CHECK(width > 0 && height > 0 && half_height > 0);
  Camera c;
  c.eye = eye;
  c.forward = forward.normalized();
  c.right = c.forward.cross(up_hint).normalized();
  UMBRA_CHECK(c.right.allFinite());
  c.up = c.right.cross(c.forward);
  c.orthographic = orthographic;
  c.half_height = half_height;
  c.half_width = half_height * width / height;
  c.width = width;
  c.height = height;
  return c;
}

void Camera::ray(double px, double py, Vec3& origin, Vec3& direction) const {
  const double a = (2.0 * px / width - 1.0) * half_width;
  const double b = (1.0 - 2.0 * py / height) * half_height;
  if (orthographic) {
    origin = eye + a * right + b * up;
    direction = forward;
  } else {
    origin = eye;
    direction = (forward + a * right + b * up).normalized();
  }
}

std::optional<Vec3> Camera::project(const Vec3& p) const {
  const Vec3 d = p - eye;
  const double z = d.dot(forward);
  double a = d.dot(right);
  double b = d.dot(up);
  double depth = z;
  if (!orthographic) {
    if (z <= 0) return std::nullopt;
    a /= z;
    b /= z;
    depth = d.norm();
  }
  return Vec3((a / half_width + 1.0) * 0.5 * width, (1.0 - b / half_height) * 0.5 * height, depth);
}

std::ostream& operator<<(std::ostream& os, const Camera& c) {
  return os << "Camera{" << (c.orthographic ? "ortho" : "pinhole") << ", eye=(" << c.eye.transpose() << "), forward=("
            << c.forward.transpose() << "), up=(" << c.up.transpose() << "), half " << c.half_width << " x "
            << c.half_height << ", " << c.width << " x " << c.height << " px}";
}

const std::vector<std::string>& view_names() {
  static const std::vector<std::string> names(kViewNames.begin(), kViewNames.end());
  return names;
}

Camera view_camera(std::string_view view, const Spacecraft& spacecraft, const BodyFrameState& state, int width,
                   int height) {
  const std::vector<Panel> panels = posed_panels(spacecraft, state);
  const Eigen::AlignedBox3d box = posed_bounds(spacecraft, panels);
  const Vec3 centre = box.isEmpty() ? Vec3(Vec3::Zero()) : Vec3(box.center());
  const double radius = box.isEmpty() ? 1.0 : std::max(0.5 * box.diagonal().norm(), 1e-6);
  const double aspect = static_cast<double>(width) / height;
  // Fit the bounding sphere in the shorter image side.
  const double fit = kFrameMargin * std::max(1.0, 1.0 / aspect);

  auto axis_up = [](const Vec3& forward) {
    return std::abs(forward.z()) > 0.9 ? Vec3(Vec3::UnitY()) : Vec3(Vec3::UnitZ());
  };
  auto ortho_from = [&](const Vec3& toward_viewer) {
    const Vec3 forward = -toward_viewer.normalized();
    // The image plane stands outside the bounding sphere, so every depth is positive.
    const Vec3 eye = centre - forward * (3.0 * radius);
    return Camera::look(eye, forward, axis_up(forward), true, radius * fit, width, height);
  };

  if (view.size() == 2 && (view[0] == '+' || view[0] == '-') && view[1] >= 'x' && view[1] <= 'z') {
    Vec3 axis = Vec3::Zero();
    axis[view[1] - 'x'] = view[0] == '+' ? 1.0 : -1.0;
    return ortho_from(axis);
  }
  if (view == "sun") return ortho_from(unit_or(state.sun_body, Vec3::UnitZ()));
  if (view == "iso") {
    // From the side the panels' lit faces face (area-weighted mean normal at the current poses),
    // turned 40 degrees or so sideways and raised a little: a three-quarter view of the cells.
    Vec3 n = Vec3::Zero();
    for (const Panel& p : panels) n += p.area_m2() * p.normal();
    n = unit_or(n, Vec3(1, 1, 1).normalized());
    const Vec3 up = std::abs(n.z()) > 0.9 ? Vec3(Vec3::UnitY()) : Vec3(Vec3::UnitZ());
    const Vec3 lift = (up - up.dot(n) * n).normalized();
    const Vec3 side = n.cross(lift).normalized();
    const Vec3 toward_viewer = (n + 0.75 * side + 0.45 * lift).normalized();
    const double tan_half = std::tan(kIsoHalfFov_rad);
    const double half_angle = std::atan(tan_half * std::min(1.0, aspect));
    const double distance = kFrameMargin * radius / std::sin(half_angle);
    // Body +z up on screen, as spacecraft drawings have it, unless the view looks almost along it.
    const Vec3 screen_up = std::abs(toward_viewer.z()) > 0.95 ? up : Vec3(Vec3::UnitZ());
    return Camera::look(centre + distance * toward_viewer, -toward_viewer, screen_up, false, tan_half, width, height);
  }
  throw std::invalid_argument("unknown view '" + std::string(view) + "' (one of: " + join_names(kViewNames) + ")");
}

// ---------------------------------------------------------------------------------------------
// Renderer

struct SceneRenderer::Impl {
  std::shared_ptr<EmbreeDevice> device;  // first member: destroyed last, after the scene
  Vec3 centre = Vec3::Zero();
  double extent_m = 1.0;  // largest side of the bounding box [m]
  double radius_m = 1.0;  // half its diagonal [m]
  SceneHandle scene;
  GeometryHandle body;
  PosedPanels panels;  // current: the poses of the last render
  unsigned body_id = RTC_INVALID_GEOMETRY_ID;
  std::vector<int> geometry_panel;  // Embree geometry id -> panel index, -1 for the body
  // Body primitive ID -> the receiver (make_receivers order, = Illumination::faces) of the side its
  // winding's normal faces, and of the other side (two-sided parts only); -1: none (a part with too
  // many normals to be split into face receivers).
  std::vector<int> face_front, face_back;
  std::vector<Vec3> face_normal;  // per receiver: its receiving side's normal (body faces only)
  size_t receiver_count = 0;

  void apply_poses(const std::vector<Eigen::Isometry3d>& poses);
};

void SceneRenderer::Impl::apply_poses(const std::vector<Eigen::Isometry3d>& poses) {
  if (panels.apply(poses, centre)) {
    rtcCommitScene(scene.get());
    device->check("rtcCommitScene (renderer panel poses)");
  }
}

SceneRenderer::SceneRenderer(const Spacecraft& spacecraft) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = EmbreeDevice::shared();
  m.panels = PosedPanels(spacecraft.panels);
  const Eigen::AlignedBox3d box = spacecraft.bounds();
  if (!box.isEmpty()) {
    // Centred, as in the solver, so float error is a fraction of the spacecraft's size.
    m.centre = box.center();
    m.extent_m = std::max(box.diagonal().maxCoeff(), 1e-9);
    m.radius_m = 0.5 * box.diagonal().norm();
  }

  const RTCDevice device = m.device->get();
  m.scene = SceneHandle(rtcNewScene(device));
  m.device->check("rtcNewScene (renderer)");
  // The solver's scene settings (see EmbreeShadowSolver's constructor): ROBUST for watertight hits
  // on shared edges, LOW top-level quality so a panel move rebuilds only that panel.
  rtcSetSceneFlags(m.scene.get(), RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene.get(), RTC_BUILD_QUALITY_LOW);

  m.body = make_body_geometry(*m.device, spacecraft, m.centre, RTC_BUILD_QUALITY_MEDIUM, "renderer");

  // Which face receiver each body triangle belongs to, once: a hit's colour is then one lookup.
  const std::vector<Receiver> receivers = make_receivers(spacecraft);
  const std::vector<unsigned> first = body_part_first_face(spacecraft);
  m.receiver_count = receivers.size();
  m.face_front.assign(first.back(), -1);
  m.face_back.assign(first.back(), -1);
  m.face_normal.assign(receivers.size(), Vec3::Zero());
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& receiver = receivers[r];
    if (receiver.kind != ReceiverKind::body_face) continue;
    m.face_normal[r] = receiver.normal;
    const auto part = static_cast<size_t>(receiver.index);
    const std::vector<Vec3>& winding_normals = spacecraft.parts[part].mesh.face_normals();
    for (const int f : receiver.faces) {
      // A two-sided part's `:back` receiver faces against its triangles' winding.
      const bool back = winding_normals[static_cast<size_t>(f)].dot(receiver.normal) < 0;
      (back ? m.face_back : m.face_front)[first[part] + static_cast<unsigned>(f)] = static_cast<int>(r);
    }
  }
  if (m.body) {
    m.body_id = rtcAttachGeometry(m.scene.get(), m.body.get());
    m.device->check("renderer body geometry");
  }

  for (size_t p = 0; p < m.panels.scenario.size(); ++p) {
    GeometryHandle geometry =
        make_panel_geometry(*m.device, m.panels.scenario[p], m.centre, RTC_BUILD_QUALITY_REFIT, "renderer");
    const unsigned id = rtcAttachGeometry(m.scene.get(), geometry.get());
    m.device->check("renderer panel geometry");
    if (m.geometry_panel.size() <= id) m.geometry_panel.resize(id + 1, -1);
    m.geometry_panel[id] = static_cast<int>(p);
    m.panels.geometry.push_back(std::move(geometry));
  }
  rtcCommitScene(m.scene.get());
  m.device->check("rtcCommitScene (renderer)");
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const std::vector<Panel>& SceneRenderer::current_panels() const { return impl_->panels.current; }

namespace {

/// One sample's result: colour, what it hit, and the depth along its ray (infinity: nothing).
struct Sample {
  std::array<float, 3> rgb = kBackground;
  PixelTag tag;
  double depth = std::numeric_limits<double>::infinity();
};

/// What the per-pixel kernel needs, as plain data.
struct ShadeContext {
  RTCScene scene = nullptr;
  const std::vector<int>* geometry_panel = nullptr;
  const std::vector<Panel>* panels = nullptr;
  const Illumination* illumination = nullptr;
  // The solver's face receivers, when the result has them for this spacecraft; else null.
  const std::vector<FaceIllumination>* faces = nullptr;
  const std::vector<int>* face_front = nullptr;
  const std::vector<int>* face_back = nullptr;
  const std::vector<Vec3>* face_normal = nullptr;
  Vec3 centre;
  Vec3 sun;             // unit, body frame
  double sunlit = 1.0;  // fraction of the solar disk the Earth leaves
  double offset_m = 0;  // shadow-ray lift
  double ambient = 0.12;
  double footprint_rel = 0;  // metres per pixel per metre of depth (pinhole) ...
  double footprint_abs = 0;  // ... or metres per pixel (orthographic)
};

bool occluded_toward_sun(const ShadeContext& c, const Vec3& from_c) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = static_cast<float>(from_c.x());
  ray.org_y = static_cast<float>(from_c.y());
  ray.org_z = static_cast<float>(from_c.z());
  ray.dir_x = static_cast<float>(c.sun.x());
  ray.dir_y = static_cast<float>(c.sun.y());
  ray.dir_z = static_cast<float>(c.sun.z());
  ray.tnear = 0.0f;
  ray.tfar = std::numeric_limits<float>::infinity();
  ray.time = 0.0f;
  ray.mask = ~0u;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(c.scene, &context, &ray);
  return ray.tfar < 0.0f;  // rtcOccluded sets tfar to -inf when blocked
}

Sample shade(const ShadeContext& c, const Vec3& origin, const Vec3& dir) {
  Sample out;
  const Vec3 org_c = origin - c.centre;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(org_c.x());
  rh.ray.org_y = static_cast<float>(org_c.y());
  rh.ray.org_z = static_cast<float>(org_c.z());
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(c.scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;

  const double t = rh.ray.tfar;
  out.depth = t;
  const Vec3 hit_c = org_c + t * dir;
  Vec3 n = unit_or(Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), -dir);
  if (n.dot(dir) > 0) n = -n;  // two-sided: the face toward the viewer
  const double cos_sun = std::max(0.0, n.dot(c.sun));
  // Direct light on this face: its cosine, the Earth's share, and the occlusion ray (the solver's
  // test: anything between the point and the Sun blocks, from either side).
  auto direct = [&]() {
    if (cos_sun <= 0 || c.sunlit <= 0) return 0.0;
    return occluded_toward_sun(c, hit_c + c.offset_m * n) ? 0.0 : cos_sun * c.sunlit;
  };

  const int panel_index = rh.hit.geomID < c.geometry_panel->size() ? (*c.geometry_panel)[rh.hit.geomID] : -1;
  std::array<float, 3> base = kBodyColour;
  double light = 0;
  if (panel_index < 0) {
    out.tag.kind = PixelTag::Kind::body;
    light = direct();
    if (c.faces != nullptr && rh.hit.primID < c.face_front->size()) {
      // The face group's lit fraction from the solver, on the cells' scale, under the body's own
      // shading: the side the camera sees (its receiving normal toward the viewer), or none.
      int r = (*c.face_front)[rh.hit.primID];
      if (r >= 0 && (*c.face_normal)[static_cast<size_t>(r)].dot(dir) >= 0) r = (*c.face_back)[rh.hit.primID];
      if (r >= 0) base = body_face_colour((*c.faces)[static_cast<size_t>(r)].lit_fraction, c.ambient);
    }
  } else {
    const Panel& panel = (*c.panels)[static_cast<size_t>(panel_index)];
    out.tag.panel = static_cast<int16_t>(panel_index);
    const bool front = panel.normal().dot(dir) < 0;
    out.tag.kind = front ? PixelTag::Kind::panel_front : PixelTag::Kind::panel_back;
    const Vec2 st = panel.coordinates(hit_c + c.centre);
    const PanelIllumination* result = nullptr;
    if (c.illumination != nullptr && static_cast<size_t>(panel_index) < c.illumination->panels.size()) {
      result = &c.illumination->panels[static_cast<size_t>(panel_index)];
      if (result->cell_lit_fraction.size() != static_cast<size_t>(panel.cell_count())) result = nullptr;
    }
    const double footprint = c.footprint_abs + c.footprint_rel * t;
    if (front) {
      base = kCellColour;
      // The gaps between cells, where a cell is big enough on screen to show them: the grid the
      // colours below are given on.
      const double du = panel.cell_length_m(), dv = panel.cell_width_m();
      if (std::min(du, dv) >= kCellGridMinPixels * footprint) {
        const double gu = std::abs(st.x() - du * std::round(st.x() / du));
        const double gv = std::abs(st.y() - dv * std::round(st.y() / dv));
        if (std::min(gu, gv) < 0.5 * footprint) base = kCellGapColour;
      }
      if (result != nullptr) {
        // The solver's answer, cell by cell: a half-shadowed cell is drawn half as bright. The
        // cell fraction already carries the Earth's share (ShadowSolver::solve applies it).
        const int i = std::clamp(static_cast<int>(std::floor(st.x() / panel.cell_length_m())), 0, panel.cells_u - 1);
        const int j = std::clamp(static_cast<int>(std::floor(st.y() / panel.cell_width_m())), 0, panel.cells_v - 1);
        light = cos_sun * result->cell_lit_fraction[static_cast<size_t>(j) * panel.cells_u + i];
      } else {
        light = direct();
      }
    } else {
      base = kPanelBackColour;
      light = direct();
    }
    // A frame about one pixel wide on the panel's edge, so a panel seen against the bus or in
    // shadow still shows its outline.
    const double edge = std::min({st.x(), panel.length_m - st.x(), st.y(), panel.width_m - st.y()});
    if (edge < 1.2 * footprint) base = kFrameColour;
  }
  out.rgb = shaded(base, light, c.ambient);
  return out;
}

/// Draws a 3D segment as a depth-tested line of `radius` pixels (a disc stamped every half pixel).
void draw_segment(const Camera& camera, const Vec3& a, const Vec3& b, const std::array<float, 3>& colour, double radius,
                  const std::vector<double>& depth, Image& image) {
  const auto pa = camera.project(a);
  const auto pb = camera.project(b);
  if (!pa || !pb) return;
  const double length_px = (pa->head<2>() - pb->head<2>()).norm();
  const int steps = static_cast<int>(std::ceil(2.0 * length_px)) + 1;
  const int r = static_cast<int>(std::ceil(radius));
  for (int s = 0; s <= steps; ++s) {
    const double f = static_cast<double>(s) / steps;
    const auto p = camera.project(a + f * (b - a));
    if (!p) continue;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > radius * radius + 0.25) continue;
        const int x = static_cast<int>(std::floor(p->x())) + dx;
        const int y = static_cast<int>(std::floor(p->y())) + dy;
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        // In front of whatever the pixel shows (with a little slack so it is not hidden by the
        // very surface it starts on).
        if (p->z() > depth[static_cast<size_t>(y) * image.width + x] * (1.0 + 1e-6)) continue;
        std::copy(colour.begin(), colour.end(), image.at(x, y));
      }
    }
  }
}

}  // namespace

RenderResult SceneRenderer::render(const BodyFrameState& state, const Camera& camera, const Illumination* illumination,
                                   const RenderOptions& options) {
  Impl& m = *impl_;
  UMBRA_CHECK(options.samples_per_pixel_side >= 1 && options.samples_per_pixel_side <= 8);
  UMBRA_CHECK(camera.width > 0 && camera.height > 0);
  m.apply_poses(state.panel_poses);

  ShadeContext c;
  c.scene = m.scene.get();
  c.geometry_panel = &m.geometry_panel;
  c.panels = &m.panels.current;
  c.illumination = illumination;
  if (illumination != nullptr && illumination->faces.size() == m.receiver_count && m.receiver_count > 0) {
    c.faces = &illumination->faces;
    c.face_front = &m.face_front;
    c.face_back = &m.face_back;
    c.face_normal = &m.face_normal;
  }
  c.centre = m.centre;
  c.sun = unit_or(state.sun_body, Vec3::Zero());
  c.sunlit = state.sunlit_fraction;
  c.offset_m = kShadowOffsetRel * m.extent_m;
  c.ambient = options.ambient;
  if (camera.orthographic) {
    c.footprint_abs = 2.0 * camera.half_height / camera.height;
  } else {
    c.footprint_rel = 2.0 * camera.half_height / camera.height;
  }

  const int w = camera.width;
  const int h = camera.height;
  const int s = options.samples_per_pixel_side;
  const int centre_sample = s / 2;  // (a, b) of the centre sample when s is odd
  RenderResult result;
  result.image = Image(w, h);
  result.tags.assign(static_cast<size_t>(w) * h, PixelTag{});
  std::vector<double> depth(static_cast<size_t>(w) * h, std::numeric_limits<double>::infinity());

  // Rows in parallel; each pixel is computed on its own with its samples summed in a fixed order,
  // so the image is bit-identical whatever the thread count or schedule.
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 4), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < w; ++x) {
        std::array<double, 3> sum{0, 0, 0};
        const size_t index = static_cast<size_t>(y) * w + x;
        for (int b = 0; b < s; ++b) {
          for (int a = 0; a < s; ++a) {
            Vec3 origin, dir;
            camera.ray(x + (a + 0.5) / s, y + (b + 0.5) / s, origin, dir);
            const Sample sample = shade(c, origin, dir);
            for (int d = 0; d < 3; ++d) sum[d] += sample.rgb[d];
            if (a == centre_sample && b == centre_sample && s % 2 == 1) {
              result.tags[index] = sample.tag;
              depth[index] = sample.depth;
            }
          }
        }
        if (s % 2 == 0) {
          // No sample sits at the centre: one more ray for the tag, so tags always describe pixel
          // centres (what the sun-view check counts) whatever the anti-aliasing.
          Vec3 origin, dir;
          camera.ray(x + 0.5, y + 0.5, origin, dir);
          const Sample sample = shade(c, origin, dir);
          result.tags[index] = sample.tag;
          depth[index] = sample.depth;
        }
        float* px = result.image.at(x, y);
        for (int d = 0; d < 3; ++d) px[d] = static_cast<float>(sum[d] / (s * s));
      }
    }
  });

  if (options.sun_arrow && c.sun.norm() > 0 && std::abs(camera.forward.dot(c.sun)) < 0.995) {
    // From the centre of the spacecraft toward the Sun, to just inside the framed bounding sphere:
    // the shaft leaves the body on its Sun-facing side, so its visible part shows the direction.
    const double length = 0.95 * m.radius_m;
    const Vec3 from = m.centre;
    const Vec3 tip = from + length * c.sun;
    const Vec3 back = tip - 0.16 * length * c.sun;
    const Vec3 side = unit_or(c.sun.cross(camera.forward), Vec3::UnitX()) * (0.07 * length);
    const double radius = std::max(1.0, h / 400.0);
    draw_segment(camera, from, tip, kSunArrowColour, radius, depth, result.image);
    draw_segment(camera, tip, back + side, kSunArrowColour, radius, depth, result.image);
    draw_segment(camera, tip, back - side, kSunArrowColour, radius, depth, result.image);
  }
  return result;
}

}  // namespace umbra
