#pragma once
// POST /app/scene, for the browser app's 3D view: what the solvers see of one spacecraft at one
// instant, as geometry to draw: the body parts' triangles and the panels posed by their steering
// (body frame), the Sun's and the Earth's directions, and the run's time span for the time slider.
// The request is a snapshot's ({"inputs": {"scenario", "at", "spacecraft"}}), validated by the
// same parse_execution, so an invalid scenario is the same 400 naming the same key.

#include "http_server.hpp"
#include "umbra/serve/execution.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string_view>

namespace umbra::serve {

/// The body triangles sent at most: a larger mesh is drawn by the app as its bounding box
/// (`"parts_omitted": true`), which keeps an answer for a CAD model of millions of faces small.
constexpr long long kMaxSceneTriangles = 1'000'000;

/// The scene of `e` (its scenario, spacecraft and instant) as JSON.
nlohmann::json scene_json(const Execution& e);

/// The reply to POST /app/scene with `body`; a 400 problem naming the key for invalid input.
Reply scene_reply(std::string_view body, ScenarioCache& cache, const FileResolver& files);

}  // namespace umbra::serve
