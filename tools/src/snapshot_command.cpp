#include "commands.hpp"

#include "umbra/output/mask_writer.hpp"
#include "umbra/output/result_json.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/tools/cli.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace umbra::cli {

int snapshot_command(const SnapshotArgs& a, std::ostream& out, std::ostream& err) {
  const Scenario s = load(a.common.scenario_file, err);
  InstantRequest request;
  request.spacecraft = a.spacecraft.empty() ? 0 : s.spacecraft_index(a.spacecraft);
  request.at = parse_instant(a.at, s);
  request.method = method_for(a.common.method, s);
  request.cells = a.cells || !a.masks_dir.empty();
  request.faces = a.faces;
  const Instant instant = solve_instant(s, request);
  if (!a.masks_dir.empty()) write_masks(instant.illumination, a.masks_dir);
  out << snapshot_to_json(s, request.spacecraft, instant, a.cells).dump(2) << "\n";
  return kExitOk;
}

}  // namespace umbra::cli
