#pragma once
// `umbra run --report`: one self-contained HTML page (report.html) in the run's output folder:
// the scenario summary, the curves (power too with an electrical model), the eclipse intervals,
// per-panel energy and mean lit fraction, the electrical energy, energy per orbit and mismatch loss
// of panels with an electrical layout, and the render and shadow masks at the worst-shadowed step.
// Every image is embedded as a base64 data URI and nothing is fetched, so the page reads the same
// offline and when mailed. Curves and renders are shown at their own size and open full size over
// the page when clicked (#fig-<name>).

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/run_summary.hpp"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace umbra {

/// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string base64_encode(const std::vector<unsigned char>& bytes);

/// Writes `dir`/report.html from the run's outputs already in `dir` (summary.json's content as
/// `summary`, curves/*.png, masks/*.png) and renders the worst-shadowed step (`worst`, from
/// RunSummary::worst()) with `method`, also saved as `dir`/render_worst_iso.png and
/// render_worst_sun.png. Missing curves (no
/// matplotlib) are noted in the page, not fatal. Returns the page's path; throws OutputError.
std::filesystem::path write_report(const Scenario& scenario, SolverMethod method, const nlohmann::json& summary,
                                   const WorstStep& worst, const std::filesystem::path& dir);

}  // namespace umbra
