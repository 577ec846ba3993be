#include "internal/earth_radiation_reader.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/model/limits.hpp"

#include <memory>
#include <stdexcept>
#include <string>

namespace umbra::internal {

namespace {

// A grid model's map: the "file" (through the resolver) or "text" key of the model's node, parsed
// once. Errors inside the file name the key first, then the file and its line.
std::shared_ptr<const EarthGrid> read_grid(const JsonNode& node, const FileResolver& files) {
  const FileSource source = file_source(node, files, "Earth grid");
  try {
    if (source.file.bytes) return std::make_shared<const EarthGrid>(EarthGrid::parse(*source.file.bytes, source.file.display));
    std::error_code ec;
    if (!std::filesystem::is_regular_file(source.file.path, ec)) {
      source.key.fail("Earth grid file '" + source.file.display + "' not found");
    }
    return std::make_shared<const EarthGrid>(EarthGrid::read(source.file.path.string()));
  } catch (const InputError& e) {
    if (e.file() == node.source()) throw;  // already at a key of the scenario
    fail_in_file(source.key, source.file.display, e);
  }
}

// "albedo": {"model": "constant", "value": a} | {"model": "knocke"} | {"model": "grid", "file": csv}.
std::shared_ptr<const AlbedoModel> parse_albedo(const JsonNode& node, const FileResolver& files,
                                                EarthSurfaceModel& kind) {
  if (!node.json().is_object()) node.fail("must be an object {\"model\": \"constant\", \"value\": 0.3}");
  kind = node.at("model").as_choice(kEarthSurfaceModelNames);
  switch (kind) {
    case EarthSurfaceModel::constant: {
      node.expect_object({"model", "value"});
      const JsonNode value = node.at("value");
      const double a = value.as_number();
      if (a < 0 || a > 1) value.fail("must be within [0, 1] (the share of the sunlight the Earth reflects)");
      return std::make_shared<const ConstantAlbedo>(a);
    }
    case EarthSurfaceModel::knocke:
      node.expect_object({"model"});
      return std::make_shared<const KnockeAlbedo>();
    case EarthSurfaceModel::grid:
      node.expect_object({"model", "file", "text"});
      return std::make_shared<const GridAlbedo>(read_grid(node, files));
  }
  node.fail("unknown model");
}

// "ir": {"model": "constant", "olr_w_m2": M} | {"model": "knocke"} | {"model": "grid", "file": csv}
// (the map's emissivity column, as exitance e S / 4).
std::shared_ptr<const EmissionModel> parse_ir(const JsonNode& node, const FileResolver& files, EarthSurfaceModel& kind) {
  if (!node.json().is_object()) node.fail("must be an object {\"model\": \"constant\", \"olr_w_m2\": 237}");
  kind = node.at("model").as_choice(kEarthSurfaceModelNames);
  switch (kind) {
    case EarthSurfaceModel::constant: {
      node.expect_object({"model", "olr_w_m2"});
      const JsonNode olr = node.at("olr_w_m2");
      const double m = olr.as_number();
      if (m < 0 || m > 1e4) olr.fail("must be within [0, 10000] W/m^2 (the CERES global mean is 237)");
      return std::make_shared<const ConstantEmission>(m);
    }
    case EarthSurfaceModel::knocke:
      node.expect_object({"model"});
      return std::make_shared<const KnockeEmission>();
    case EarthSurfaceModel::grid: {
      node.expect_object({"model", "file", "text"});
      std::shared_ptr<const EarthGrid> grid = read_grid(node, files);
      if (!grid->has_emissivity()) {
        node.at(node.has("text") ? "text" : "file").fail("the map has no emissivity column (latitude_deg,longitude_deg,albedo,emissivity)");
      }
      return std::make_shared<const GridEmission>(std::move(grid));
    }
  }
  node.fail("unknown model");
}

}  // namespace

void parse_earth_radiation(const JsonNode& root, const FileResolver& files, Scenario& s) {
  const std::optional<JsonNode> node = root.find("earth_radiation");
  if (!node) return;
  node->expect_object({"albedo", "ir", "directions"});
  if (s.sun.fixed()) {
    node->fail("needs a moving Sun and an orbit: set sun.model to \"precise\" or \"paper\" with an epoch");
  }
  EarthRadiationConfig c;
  std::shared_ptr<const AlbedoModel> albedo;
  std::shared_ptr<const EmissionModel> ir;
  if (auto a = node->find("albedo")) {
    EarthSurfaceModel kind{};
    albedo = parse_albedo(*a, files, kind);
    c.albedo = kind;
  }
  if (auto e = node->find("ir")) {
    EarthSurfaceModel kind{};
    ir = parse_ir(*e, files, kind);
    c.ir = kind;
  }
  if (!albedo && !ir) node->fail("needs \"albedo\", \"ir\" or both");
  if (auto d = node->find("directions")) c.directions = d->as_positive_int(Limits::kMaxEarthDirections);
  c.source = std::make_shared<const EarthRadiation>(std::move(albedo), std::move(ir), c.directions);
  s.earth_radiation = std::move(c);
}

}  // namespace umbra::internal
