// ScenarioCore: a parsed, validated scenario (umbra.Scenario wraps one). Every parse goes
// through the library's parse_scenario with the GIL released; the text is kept, as the run's
// fingerprint covers it.
#include "arguments.hpp"
#include "bindings.hpp"
#include "convert.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/text_file.hpp"
#include "umbra/scenario/run.hpp"

#include <pybind11/stl.h>

#include <filesystem>
#include <string>
#include <vector>

namespace py = pybind11;

namespace umbra::python {

size_t ScenarioCore::spacecraft_argument(const std::string& function, long long index) const {
  if (index < 0 || index >= static_cast<long long>(s().spacecraft.size())) {
    argument_error(function, "spacecraft",
                   "no spacecraft number " + std::to_string(index) + " (the scenario has " +
                       std::to_string(s().spacecraft.size()) + ")");
  }
  return static_cast<size_t>(index);
}

std::optional<Epoch> ScenarioCore::instant(const std::string& function, const std::optional<std::string>& at) const {
  if (!at) return std::nullopt;
  try {
    return parse_instant(*at, s(), "at");
  } catch (const InputError& e) {
    argument_error(function, "at", e.message());
  }
}

namespace {

std::shared_ptr<ScenarioCore> make_core(std::string text, const std::string& source, const FileResolver& files) {
  auto core = std::make_shared<ScenarioCore>();
  {
    py::gil_scoped_release nogil;
    core->scenario = std::make_shared<const Scenario>(parse_scenario(text, source, files));
  }
  core->text = std::move(text);
  return core;
}

}  // namespace

ScenarioClass bind_scenario(py::module_& m) {
  ScenarioClass core(m, "ScenarioCore", "A parsed, validated scenario (use umbra.Scenario).");
  core.def_static(
      "default",
      [] {
        auto c = std::make_shared<ScenarioCore>();
        c->text = std::string(default_scenario_json());
        py::gil_scoped_release nogil;
        c->scenario = std::make_shared<const Scenario>(default_scenario());
        return c;
      },
      "The embedded default scenario.");
  core.def_static(
      "from_file",
      [](const std::string& path) {
        std::string text;
        {
          py::gil_scoped_release nogil;
          text = read_input_file(path, "scenario");
        }
        // As load_scenario(): the path as given names the source; files resolve against its folder.
        const std::filesystem::path file(path);
        return make_core(
            std::move(text), path,
            directory_resolver(file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path()));
      },
      py::arg("path"), "Reads and parses a scenario file.");
  core.def_static(
      "from_text",
      [](std::string text, const std::string& source, const std::string& base_dir) {
        return make_core(std::move(text), source, directory_resolver(base_dir));
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"), "Parses scenario JSON text.");
  core.def_static(
      "from_object",
      [](py::handle obj, const std::string& source, const std::string& base_dir) {
        std::string text = to_json(obj, source).dump(2);
        return make_core(std::move(text), source, directory_resolver(base_dir));
      },
      py::arg("obj"), py::arg("source"), py::arg("base_dir"),
      "Parses a scenario given as Python objects (dicts, lists, numbers, numpy arrays).");
  core.def_property_readonly("name", [](const ScenarioCore& c) { return c.s().name; });
  core.def_property_readonly("source", [](const ScenarioCore& c) { return c.s().source; });
  core.def_property_readonly("text", [](const ScenarioCore& c) { return c.text; });
  core.def_property_readonly("epoch_utc", [](const ScenarioCore& c) -> std::optional<std::string> {
    if (!c.s().epoch) return std::nullopt;
    return c.s().epoch->iso8601_utc(3);
  });
  core.def_property_readonly("duration_s", [](const ScenarioCore& c) { return c.s().duration_s; });
  core.def_property_readonly("step_s", [](const ScenarioCore& c) { return c.s().step_s; });
  core.def_property_readonly("step_count", [](const ScenarioCore& c) { return c.s().step_count(); });
  core.def_property_readonly("method",
                             [](const ScenarioCore& c) { return std::string(to_string(c.s().solver.method)); });
  core.def_property_readonly("samples_per_cell", [](const ScenarioCore& c) { return c.s().solver.samples_per_cell; });
  core.def_property_readonly("sun_model",
                             [](const ScenarioCore& c) { return std::string(to_string(c.s().sun.model)); });
  core.def_property_readonly("warnings", [](const ScenarioCore& c) { return c.s().warnings; });
  core.def_property_readonly("spacecraft", [](const ScenarioCore& c) {
    std::vector<std::string> names;
    for (const SpacecraftConfig& sc : c.s().spacecraft) names.push_back(sc.name);
    return names;
  });
  core.def(
      "panels",
      [](const ScenarioCore& c, long long spacecraft) {
        std::vector<py::dict> out;
        for (const Panel& p : c.s().spacecraft[c.spacecraft_argument("panels", spacecraft)].spacecraft.panels)
          out.push_back(panel_to_dict(p));
        return out;
      },
      py::arg("spacecraft"));
  core.def(
      "spacecraft_index", [](const ScenarioCore& c, const std::string& name) { return c.s().spacecraft_index(name); },
      py::arg("name"));
  return core;
}

}  // namespace umbra::python
