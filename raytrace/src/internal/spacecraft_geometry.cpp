#include "internal/spacecraft_geometry.hpp"

#include "internal/ray_start.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace umbra::raytrace_internal {

GeometryHandle make_body_geometry(EmbreeDevice& device, const Spacecraft& spacecraft, const Vec3& centre,
                                  RTCBuildQuality quality, const char* what) {
  size_t vertex_count = 0;
  size_t face_count = 0;
  for (const BodyPart& part : spacecraft.parts) {
    vertex_count += part.mesh.vertices().size();
    face_count += part.mesh.faces().size();
  }
  if (face_count == 0) return {};
  // Parts are written straight into one Embree buffer (not through Spacecraft::merged_body(), which
  // would also build the merged mesh's edge adjacency for nothing).
  UMBRA_CHECK_OP(vertex_count, <, static_cast<size_t>(std::numeric_limits<unsigned>::max()));
  const std::string label = std::string(what) + " body";
  GeometryHandle body(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  device.check(label.c_str());
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(body.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), vertex_count));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(body.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), face_count));
  device.check(label.c_str());
  UMBRA_CHECK(vertices != nullptr && indices != nullptr);
  size_t v_out = 0;
  size_t f_out = 0;
  for (const BodyPart& part : spacecraft.parts) {
    const auto first = static_cast<unsigned>(v_out);
    for (const Vec3& v : part.mesh.vertices()) {
      const Vec3 p = v - centre;
      for (int d = 0; d < 3; ++d) vertices[3 * v_out + d] = static_cast<float>(p[d]);
      ++v_out;
    }
    for (const TriangleMesh::Face& f : part.mesh.faces()) {
      for (int d = 0; d < 3; ++d) indices[3 * f_out + d] = first + static_cast<unsigned>(f[d]);
      ++f_out;
    }
  }
  rtcSetGeometryBuildQuality(body.get(), quality);
  rtcCommitGeometry(body.get());
  device.check(label.c_str());
  return body;
}

std::vector<unsigned> body_part_first_face(const Spacecraft& spacecraft) {
  std::vector<unsigned> first;
  first.reserve(spacecraft.parts.size() + 1);
  size_t total = 0;
  for (const BodyPart& part : spacecraft.parts) {
    first.push_back(static_cast<unsigned>(total));
    total += part.mesh.faces().size();
  }
  UMBRA_CHECK_OP(total, <, static_cast<size_t>(std::numeric_limits<unsigned>::max()));
  first.push_back(static_cast<unsigned>(total));
  return first;
}

GeometryHandle make_panel_geometry(EmbreeDevice& device, const Panel& panel, const Vec3& centre,
                                   RTCBuildQuality quality, const char* what) {
  const std::string label = std::string(what) + " panel";
  GeometryHandle geometry(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  device.check(label.c_str());
  void* vertices =
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4);
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 2));
  device.check(label.c_str());
  UMBRA_CHECK(vertices != nullptr && indices != nullptr);
  constexpr std::array<unsigned, 6> kQuad = {0, 1, 2, 0, 2, 3};  // corners() order: a convex quad
  std::copy(kQuad.begin(), kQuad.end(), indices);
  rtcSetGeometryBuildQuality(geometry.get(), quality);
  write_panel_vertices(geometry.get(), panel, centre);
  device.check(label.c_str());
  return geometry;
}

void write_panel_vertices(RTCGeometry geometry, const Panel& panel, const Vec3& centre) {
  auto* vertices = static_cast<float*>(rtcGetGeometryBufferData(geometry, RTC_BUFFER_TYPE_VERTEX, 0));
  UMBRA_CHECK(vertices != nullptr);
  const std::array<Vec3, 4> corners = panel.corners();
  for (int c = 0; c < 4; ++c) {
    const Vec3 p = corners[c] - centre;
    for (int d = 0; d < 3; ++d) vertices[3 * c + d] = static_cast<float>(p[d]);
  }
  rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(geometry);
}

PosedPanels::PosedPanels(const std::vector<Panel>& panels)
    : scenario(panels), current(panels), applied_poses(panels.size(), Eigen::Isometry3d::Identity()) {}

bool PosedPanels::apply(const std::vector<Eigen::Isometry3d>& poses, const Vec3& centre) {
  if (!poses.empty()) UMBRA_CHECK_OP(poses.size(), ==, scenario.size());
  static const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();
  bool changed = false;
  for (size_t p = 0; p < scenario.size(); ++p) {
    const Eigen::Isometry3d& pose = poses.empty() ? kIdentity : poses[p];
    if (pose.matrix() == applied_poses[p].matrix()) continue;
    applied_poses[p] = pose;
    current[p] = scenario[p].transformed(pose);
    write_panel_vertices(geometry[p].get(), current[p], centre);
    changed = true;
  }
  return changed;
}

SpacecraftScenes make_spacecraft_scenes(EmbreeDevice& device, const Spacecraft& spacecraft, const char* what) {
  SpacecraftScenes out;
  out.panels = PosedPanels(spacecraft.panels);
  // Embree works in float. Centring on the bounding box makes the float error a fraction of the
  // spacecraft's size, wherever the body-frame origin happens to be.
  const Eigen::AlignedBox3d box = spacecraft.bounds();
  if (!box.isEmpty()) {
    out.centre = box.center();
    out.extent_m = box.diagonal().maxCoeff();
    out.origin_offset_m = kOriginOffsetRel * out.extent_m;
  }
  // Two scenes, traced one after the other. The body's is static: Embree builds one BVH over all
  // its triangles, once, and rays traverse it exactly as they would in a hand-written Embree
  // program. Measured against the previous layout (one DYNAMIC scene of LOW quality, whose top
  // level joins a per-geometry BVH of the body and of each panel), that top level cost 20% of the
  // rays' time on a 12-triangle body (bench/: ray.raw16dyn against ray.raw16, BENCHMARKS.md). The
  // panels' scene is tiny (two triangles each) and is rebuilt whole when a panel moves, and a
  // panel's rays enter it only from the cells that another panel's footprint along the Sun covers
  // (cull_range(), PanelJob::panel_cells), which most configurations (wings on opposite sides of
  // the bus) never have.
  // ROBUST makes the triangle test watertight, so rays through shared edges and edge-on triangles
  // are not lost. Embree 3 does not cull back faces unless built to (Debian's is not), so
  // triangles block light from either side.
  const RTCDevice rtc = device.get();
  out.body_scene = SceneHandle(rtcNewScene(rtc));
  out.panel_scene = SceneHandle(rtcNewScene(rtc));
  device.check("rtcNewScene");
  rtcSetSceneFlags(out.body_scene.get(), RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneFlags(out.panel_scene.get(), RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);

  out.body = make_body_geometry(device, spacecraft, out.centre, RTC_BUILD_QUALITY_MEDIUM, what);
  if (out.body) {
    rtcAttachGeometry(out.body_scene.get(), out.body.get());
    device.check("body geometry");
  }
  rtcCommitScene(out.body_scene.get());
  device.check("rtcCommitScene (body)");

  // Each panel is its own geometry, so that steering rewrites only its four vertices.
  out.panels.geometry.reserve(out.panels.scenario.size());
  for (const Panel& panel : out.panels.scenario) {
    GeometryHandle geometry = make_panel_geometry(device, panel, out.centre, RTC_BUILD_QUALITY_MEDIUM, what);
    rtcAttachGeometry(out.panel_scene.get(), geometry.get());
    device.check("panel geometry");
    out.panels.geometry.push_back(std::move(geometry));
  }
  rtcCommitScene(out.panel_scene.get());
  device.check("rtcCommitScene (panels)");
  return out;
}

}  // namespace umbra::raytrace_internal
