#pragma once
// The scenario file: JSON, SI units, angles in degrees. parse_scenario() validates every key where
// it enters and throws InputError naming the file and the key path (`panels[0].cells[1]`), so
// nothing downstream has to re-check user input.

#include "umbra/flight/attitude.hpp"
#include "umbra/flight/earth_radiation.hpp"
#include "umbra/flight/eclipse.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/power.hpp"
#include "umbra/flight/power_budget.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/flight/thermal.hpp"
#include "umbra/model/enum_names.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/flight/time.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// The shadow algorithm: Algorithm 1 (EmbreeShadowSolver) or Algorithm 2 (ContourProjectionSolver).
/// A new one is a row here and a case in make_solver (solver_factory.cpp); docs/architecture.md.
enum class SolverMethod { raytrace, projection };
/// Their names, in scenario files (`solver.method`), on the command line (`--method`), in requests
/// and in outputs; each solver's ShadowSolver::method() is its row's name.
inline constexpr auto kSolverMethodNames =
    enum_names<SolverMethod>({{SolverMethod::raytrace, "raytrace"}, {SolverMethod::projection, "projection"}});

std::string_view to_string(SolverMethod method);
/// A name of kSolverMethodNames; nullopt for anything else.
std::optional<SolverMethod> parse_solver_method(std::string_view name);

/// Where the Sun is (SunModelKind, sun.hpp).
struct SunConfig {
  SunModelKind model = SunModelKind::fixed;
  Vec3 direction_body = Vec3::UnitZ();  ///< fixed only: unit vector toward the Sun, body frame
  bool fixed() const { return model == SunModelKind::fixed; }
};

struct SolverConfig {
  SolverMethod method = SolverMethod::raytrace;
  int samples_per_cell = 1;  ///< k: k x k stratified ray samples per cell (ray tracing)
  bool adaptive = false;     ///< ray tracing: coarse lattice first, refine where it disagrees
  int adaptive_spacing = 8;  ///< lattice pitch [cells], a multiple of 4
  /// The Sun as a disk of its true angular radius (SunDiskSolver, sun_disk.hpp) instead of the
  /// paper's parallel rays: penumbrae, at sun_disk_samples solves per step.
  bool sun_disk = false;
  int sun_disk_samples = 64;        ///< D directions over the disk, 1 ... kMaxSunDiskSamples
  std::uint64_t sun_disk_seed = 0;  ///< jitter of the directions
  /// Ray tracing: stratified samples per m^2 of every receiver (body faces, panel sides) when faces
  /// are solved (every run: faces.csv, srp.csv). 400 is a 5 cm pitch, which keeps a run's face rays
  /// near its panel rays for a small bus; the error bound (triangle_sample_area_bound) shrinks like
  /// 1 / sqrt(density). The projection is exact and ignores it.
  double face_samples_per_m2 = kDefaultFaceSamplesPerM2;
};

/// What `earth_radiation.albedo.model` and `earth_radiation.ir.model` name (earth_surface.hpp):
/// one value everywhere, Knocke's zonal model, or a latitude/longitude map read from a CSV file.
enum class EarthSurfaceModel { constant, knocke, grid };
inline constexpr auto kEarthSurfaceModelNames = enum_names<EarthSurfaceModel>(
    {{EarthSurfaceModel::constant, "constant"}, {EarthSurfaceModel::knocke, "knocke"}, {EarthSurfaceModel::grid, "grid"}});

/// `earth_radiation` (top level): the Earth's albedo and infrared as a light source, the same
/// Earth for every spacecraft (the spacecraft see it from their own positions). Absent: no Earth
/// light, and every output is what it was before the key existed.
struct EarthRadiationConfig {
  std::optional<EarthSurfaceModel> albedo;  ///< none: no albedo
  std::optional<EarthSurfaceModel> ir;      ///< none: no infrared
  int directions = kDefaultEarthDirections;  ///< of the cap quadrature, 1 ... Limits::kMaxEarthDirections
  /// Built once when the scenario is read (a grid file parsed once); immutable, read by every worker.
  std::shared_ptr<const EarthRadiation> source;
};

/// One spacecraft of the scenario: its rigid body and panels, how it flies and how it points.
struct SpacecraftConfig {
  std::string name;
  Spacecraft spacecraft;
  std::vector<Steering> steering;          ///< one per panel, in panel order
  std::optional<KeplerianElements> orbit;  ///< a `keplerian` orbit's elements at the epoch
  bool j2 = false;                         ///< J2 secular drift of the Keplerian orbit
  /// The trajectory, built once when the scenario is read (Keplerian, TLE, ephemeris file);
  /// required unless the Sun is `fixed`. Shared and immutable: every worker thread reads it.
  std::shared_ptr<const Propagator> propagator;
  /// How the body points: one law (default nadir, LVLH), an eclipse switch or a schedule of
  /// modes, with instantaneous or rate-limited turns between them (attitude.hpp).
  AttitudeProfile attitude;
  std::vector<std::string> steering_keys;  ///< key path of each panel (for messages)
  /// Electrical layout of panel i (its "electrical" key) at index i; shorter than the panels, or
  /// an empty entry, when a panel has none (then no power is computed for it). Use electrical_of().
  std::vector<std::optional<PanelElectrical>> electrical;
  const PanelElectrical* electrical_of(size_t panel) const {
    return panel < electrical.size() && electrical[panel] ? &*electrical[panel] : nullptr;
  }
  /// Thermal properties of panel i (its "thermal" key) at index i, like `electrical`: a panel with
  /// one carries a temperature from step to step, which its electrical model then uses. Use thermal_of().
  std::vector<std::optional<ThinPlateThermal>> thermal;
  const ThinPlateThermal* thermal_of(size_t panel) const {
    return panel < thermal.size() && thermal[panel] ? &*thermal[panel] : nullptr;
  }
  /// `power_system`: the regulator, the load and the battery that the panels' power feeds.
  std::optional<PowerSystem> power_system;
  /// Whether a step depends on the step before through a carried state (a panel temperature or the
  /// battery's state of charge), which a run integrates in step order.
  bool carries_state() const;
  std::string key_path;  ///< "" (top level) or "spacecraft[i]", for messages
};

/// A file the scenario read through its FileResolver (a `"file"` key: mesh, TLE, OEM, AEM), as a
/// resumed run checks it: the same key, the same name, the same bytes.
struct ScenarioInput {
  std::string key;   ///< key path, e.g. "body[0].file"
  std::string name;  ///< the reference as written, e.g. "bus.obj"
  std::string hash;  ///< of the content: "fnv1a64:" and 16 hex digits ("unreadable" if it could not be read)
};

struct Scenario {
  std::string name;
  std::string source;          ///< file the scenario came from, or `<default scenario>`
  std::optional<Epoch> epoch;  ///< start of the run; required unless the Sun is `fixed`
  double duration_s = 0.0;     ///< span of the run [s]; 0 is a single step
  double step_s = 60.0;        ///< time step [s]
  SunConfig sun;
  EclipseOptions eclipse;
  std::optional<EarthRadiationConfig> earth_radiation;
  SolverConfig solver;
  std::vector<SpacecraftConfig> spacecraft;  ///< at least one
  std::vector<std::string> warnings;         ///< non-fatal findings (dropped degenerate triangles, ...)
  /// FNV-1a state over the JSON text the scenario was parsed from (run_fingerprint continues it).
  std::uint64_t text_hash = 0;
  /// Every file the scenario read, in the order read (inline data is in the text).
  std::vector<ScenarioInput> inputs;

  /// Number of time steps: floor(duration / step) + 1.
  long long step_count() const;
  /// Index of the spacecraft called `name`; throws InputError naming the scenario if none is.
  size_t spacecraft_index(const std::string& name) const;
};

/// A file that a scenario names (a `"file"` key: mesh, TLE, OEM or AEM), as its resolver found it:
/// on disk, or bytes the caller holds (an upload to the service, a buffer in Python).
struct ResolvedFile {
  std::filesystem::path path;        ///< the file on disk; empty when `bytes` is set
  std::optional<std::string> bytes;  ///< the content itself
  std::string display;               ///< how messages name it (for bytes: e.g. "upload:3f2a")
  /// For mesh bytes: the format Assimp should assume ("glb", "stl", ...); empty: the extension
  /// of `display`.
  std::string format;
};

/// What a `"file"` key refers to. Called with the key's text and the kind of file ("mesh", "TLE",
/// "OEM", "AEM"); throws InputError (its message is put after the key path) to refuse a reference,
/// as a service does for paths on the server.
using FileResolver = std::function<ResolvedFile(const std::string& reference, std::string_view kind)>;

/// Today's rule for files: relative references resolve against `base_dir`, absolute ones as given.
FileResolver directory_resolver(std::filesystem::path base_dir);

/// Parses and validates scenario JSON. `source` names the input in error messages; every `"file"`
/// key goes through `files`.
Scenario parse_scenario(std::string_view json_text, const std::string& source, const FileResolver& files);
/// The same with directory_resolver(base_dir).
Scenario parse_scenario(std::string_view json_text, const std::string& source, const std::filesystem::path& base_dir);

/// Reads a scenario file (size-limited) and parses it; its files resolve against its folder.
Scenario load_scenario(const std::filesystem::path& file);

/// The embedded default scenario as JSON text: a nadir-pointing box bus with two Sun-tracking
/// wings in a sun-synchronous orbit, over one orbit, where the bus shadows the root of one wing.
std::string_view default_scenario_json();

/// The default scenario, parsed.
Scenario default_scenario();

}  // namespace umbra
