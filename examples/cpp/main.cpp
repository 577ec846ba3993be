// Each panel's lit fraction at one instant, through Umbra's run API (umbra/scenario/run.hpp): the
// smallest C++ program on the installed library (CMakeLists.txt beside this file).
//
//   lit_fractions                       the embedded default scenario at its start
//   lit_fractions SCENARIO.json [AT]    a scenario file at AT (ISO-8601 UTC or seconds after its epoch)
//
// Prints `name<TAB>lit fraction` per panel of the first spacecraft; bad input exits 2 with the
// file and key path, as `umbra` does.
#include <umbra/model/error.hpp>
#include <umbra/scenario/run.hpp>
#include <umbra/scenario/scenario.hpp>
#include <umbra/version.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  try {
    const umbra::Scenario scenario = argc > 1 ? umbra::load_scenario(argv[1]) : umbra::default_scenario();
    umbra::InstantRequest request;  // spacecraft 0, the scenario's own solver
    if (argc > 2) request.at = umbra::parse_instant(argv[2], scenario, "AT");
    const umbra::Instant instant = umbra::solve_instant(scenario, request);
    std::printf("# umbra %s: %s\n", UMBRA_VERSION, scenario.source.c_str());
    for (const umbra::PanelIllumination& panel : instant.illumination.panels)
      std::printf("%s\t%.4f\n", panel.name.c_str(), panel.lit_fraction);
    return 0;
  } catch (const umbra::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
