#include "app_scene.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/simulation.hpp"

#include <nlohmann/json.hpp>

namespace umbra::serve {

namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

Reply invalid_input(const std::string& detail) {
  return problem_reply(400, "/problems/invalid-input", "Bad Request", detail);
}

}  // namespace

json scene_json(const Execution& e) {
  const Scenario& s = e.scenario();
  const SpacecraftConfig& config = s.spacecraft[e.instant.spacecraft];
  const Spacecraft& craft = config.spacecraft;
  const SpacecraftTimeline timeline(s, e.instant.spacecraft);
  // The hinges where a run has them (rate-limited steering replayed), as the snapshot and the
  // render see them.
  const StepState st = timeline.replayed_state_at(e.instant.at.value_or(timeline.start()));

  json j;
  j["scenario"] = s.name;
  j["spacecraft"] = config.name;
  json names = json::array();
  for (const SpacecraftConfig& c : s.spacecraft) names.push_back(c.name);
  j["spacecraft_names"] = std::move(names);
  j["fixed_sun"] = s.sun.fixed();
  j["t_s"] = st.t_s;
  j["duration_s"] = s.duration_s;
  j["step_s"] = s.step_s;
  j["steps"] = s.step_count();
  j["sun_body"] = vec(st.body.sun_body);
  j["sunlit_fraction"] = st.body.sunlit_fraction;
  j["earth_body"] = nullptr;
  if (!s.sun.fixed()) {
    j["time_utc"] = st.t.iso8601_utc(3);
    j["epoch_utc"] = timeline.start().iso8601_utc(3);
    // Toward the Earth's centre, turned into the body frame as the Sun is (simulation.cpp).
    j["earth_body"] = vec((st.q_body_gcrf * (-st.sc_gcrf.r_m)).normalized());
    j["altitude_m"] = st.sc_gcrf.r_m.norm();
  }

  long long triangles = 0;
  for (const BodyPart& part : craft.parts) triangles += static_cast<long long>(part.mesh.faces().size());
  j["parts_omitted"] = triangles > kMaxSceneTriangles;
  json parts = json::array();
  for (const BodyPart& part : craft.parts) {
    json p = {{"name", part.label}, {"two_sided", part.two_sided}};
    const auto box = part.mesh.bounds();
    p["bounds_m"] = {{"min", vec(box.min())}, {"max", vec(box.max())}};
    if (triangles <= kMaxSceneTriangles) {
      json positions = json::array();
      for (const Vec3& v : part.mesh.vertices()) {
        positions.push_back(v.x());
        positions.push_back(v.y());
        positions.push_back(v.z());
      }
      json faces = json::array();
      for (const auto& f : part.mesh.faces()) {
        faces.push_back(f[0]);
        faces.push_back(f[1]);
        faces.push_back(f[2]);
      }
      p["positions_m"] = std::move(positions);
      p["triangles"] = std::move(faces);
    }
    parts.push_back(std::move(p));
  }
  j["parts"] = std::move(parts);

  json panels = json::array();
  for (size_t i = 0; i < craft.panels.size(); ++i) {
    const Panel posed = st.body.panel_poses.empty() ? craft.panels[i] : craft.panels[i].transformed(st.body.panel_poses[i]);
    json p = {{"name", posed.name},     {"origin_m", vec(posed.origin_m)}, {"u", vec(posed.u)},
              {"v", vec(posed.v)},      {"normal", vec(posed.normal())},   {"length_m", posed.length_m},
              {"width_m", posed.width_m}, {"cells", {posed.cells_u, posed.cells_v}}};
    if (i < st.hinges.size()) p["hinge_deg"] = st.hinges[i].angle_rad * kRadToDeg;
    panels.push_back(std::move(p));
  }
  j["panels"] = std::move(panels);
  const auto box = craft.bounds();
  j["bounds_m"] = {{"min", vec(box.min())}, {"max", vec(box.max())}};
  return j;
}

Reply scene_reply(std::string_view body, ScenarioCache& cache, const FileResolver& files) {
  try {
    const Execution e = parse_execution(Process::snapshot, body, cache, files);
    Reply r;
    r.body = scene_json(e).dump() + "\n";
    return r;
  } catch (const InputError& err) {
    return invalid_input(err.what());
  }
}

}  // namespace umbra::serve
