#include "internal/orbit_reader.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/oem.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/sgp4.hpp"
#include "umbra/flight/tle.hpp"

#include <cctype>
#include <cmath>
#include <memory>

namespace umbra::internal {

namespace {

// Catalogues print names in capitals ("SENTINEL-2A"); users type them as they like. A name is
// matched ignoring ASCII case; an exact match wins over one that differs only in case.
std::string tle_name_as_listed(const std::vector<TleElements>& sets, const std::string& wanted) {
  const auto trimmed = [](std::string_view text) {
    const size_t b = text.find_first_not_of(" \t\n\r\v\f"), e = text.find_last_not_of(" \t\n\r\v\f");
    return std::string(b == std::string_view::npos ? std::string_view() : text.substr(b, e - b + 1));
  };
  const auto folded = [&](std::string_view text) {
    std::string out = trimmed(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string exact = trimmed(wanted), key = folded(wanted);
  for (const TleElements& t : sets) {
    if (trimmed(t.name) == exact) return exact;
  }
  for (const TleElements& t : sets) {
    if (folded(t.name) == key) return t.name;
  }
  return wanted;
}

// `"type": "tle"`: the two lines inline, or a TLE file (relative to the scenario's folder) and a
// pick by "name" or "catalog". TLE errors keep the key path ("orbit.line2: checksum is 7, expected 3
// (column 69)"). SGP4 degrades by km per day away from the element set's epoch, so a run that
// starts far from it gets a warning.
std::shared_ptr<const Propagator> parse_tle_orbit(const JsonNode& node, const FileResolver& files, const Epoch& epoch,
                                                  std::vector<std::string>& warnings) {
  node.expect_object({"type", "line1", "line2", "file", "text", "name", "catalog"});
  TleElements tle;
  if (node.has("file") || node.has("text")) {
    for (const char* key : {"line1", "line2"}) {
      if (node.has(key)) node.at(key).fail("give either \"line1\" and \"line2\" or \"file\" / \"text\", not both");
    }
    const FileSource source = file_source(node, files, "TLE");
    const JsonNode& file = source.key;
    const ResolvedFile& resolved = source.file;
    const std::filesystem::path path = resolved.bytes ? std::filesystem::path(resolved.display) : resolved.path;
    std::vector<TleElements> sets;
    try {
      if (resolved.bytes) {
        TleParseOptions options;
        options.source = resolved.display;
        sets = parse_tle_text(*resolved.bytes, options);
        if (sets.empty()) throw InputError(resolved.display, "", "no element sets in the file");
      } else {
        sets = load_tle_file(path);
      }
    } catch (const InputError& e) {
      file.fail(display_path(path) + (e.location().empty() ? "" : ": " + e.location()) + ": " + e.message());
    }
    if (node.has("name") && node.has("catalog"))
      node.at("catalog").fail("give either \"name\" or \"catalog\", not both");
    if (auto name = node.find("name")) {
      try {
        tle = find_tle_by_name(sets, tle_name_as_listed(sets, name->as_string()), display_path(path));
      } catch (const InputError& e) {
        name->fail(display_path(path) + ": " + e.message());
      }
    } else if (auto catalog = node.find("catalog")) {
      const long long number = catalog->as_integer();
      if (number < 1 || number > 339999) catalog->fail("must be a catalogue number in 1..339999");
      try {
        tle = find_tle_by_catalog(sets, static_cast<int>(number), display_path(path));
      } catch (const InputError& e) {
        catalog->fail(display_path(path) + ": " + e.message());
      }
    } else if (sets.size() == 1) {
      tle = sets.front();
    } else {
      node.fail("the file '" + display_path(path) + "' holds " + std::to_string(sets.size()) +
                " element sets: pick one with \"name\" or \"catalog\"");
    }
  } else {
    for (const char* key : {"name", "catalog"}) {
      if (node.has(key)) node.at(key).fail("picks an element set from a \"file\"; there is none");
    }
    const JsonNode line1 = node.at("line1");
    const JsonNode line2 = node.at("line2");
    try {
      tle = parse_tle(line1.as_string(), line2.as_string(), TleParseOptions{true, node.source(), 1});
    } catch (const TleError& e) {
      (e.tle_line() == 1 ? line1 : line2).fail(e.reason());
    }
  }
  // Sgp4Error is an InputError naming this file and key, at construction and during the run.
  std::shared_ptr<const Propagator> propagator = std::make_shared<TlePropagator>(tle, node.source(), node.path());
  const double days = std::fabs(epoch - tle.epoch) / 86400.0;
  if (days > 30.0) {
    warnings.push_back(node.path() + ": the run starts " + std::to_string(static_cast<long long>(days)) +
                       " days from the TLE epoch " + tle.epoch.iso8601_utc(0) +
                       "; SGP4 errors grow by about a kilometre per day, use a newer element set");
  }
  return propagator;
}

std::shared_ptr<const Propagator> parse_oem_orbit(const JsonNode& node, const FileResolver& files) {
  const FileSource source = parse_ccsds_file(node, files, "OEM");
  const ResolvedFile& file = source.file;
  try {
    return std::make_shared<OemPropagator>(file.bytes ? parse_oem(*file.bytes, file.display) : read_oem(file.path),
                                           file.display);
  } catch (const InputError& e) {
    fail_in_file(source.key, file.display, e);
  }
}

KeplerianElements parse_keplerian(const JsonNode& node, bool& j2) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  node.at("type").as_choice({"keplerian", "tle", "oem"});
  node.expect_object({"type", "a_m", "e", "i_deg", "raan_deg", "argp_deg", "ta_deg", "j2"});
  KeplerianElements el;
  el.a_m = node.at("a_m").as_positive();
  const JsonNode e = node.at("e");
  el.e = e.as_number();
  if (el.e < 0.0 || el.e >= 1.0) e.fail("must be in [0, 1) (closed orbits only)");
  const JsonNode inc = node.at("i_deg");
  el.i_rad = inc.as_number() * kDegToRad;
  if (inc.as_number() < 0.0 || inc.as_number() > 180.0) inc.fail("must be in [0, 180] degrees");
  el.raan_rad = node.at("raan_deg").as_number() * kDegToRad;
  el.argp_rad = node.at("argp_deg").as_number() * kDegToRad;
  el.ta_rad = node.at("ta_deg").as_number() * kDegToRad;
  if (auto flag = node.find("j2")) {
    if (!flag->json().is_boolean()) flag->fail("must be true or false");
    j2 = flag->json().get<bool>();
  }
  if (el.a_m * (1.0 - el.e) < kEarthEquatorialRadius_m) {
    node.at("a_m").fail("perigee radius " + std::to_string(el.a_m * (1.0 - el.e)) + " m is inside the Earth");
  }
  return el;
}

}  // namespace

void parse_orbit(const JsonNode& orbit, const FileResolver& files, const Epoch& epoch,
                 std::vector<std::string>& warnings, SpacecraftConfig& sc) {
  if (orbit.has("type") && orbit.at("type").json() == "tle") {
    sc.propagator = parse_tle_orbit(orbit, files, epoch, warnings);  // `sc.orbit` stays empty
  } else if (orbit.has("type") && orbit.at("type").json() == "oem") {
    sc.propagator = parse_oem_orbit(orbit, files);  // `sc.orbit` stays empty
  } else {
    sc.orbit = parse_keplerian(orbit, sc.j2);
    sc.propagator = std::make_shared<KeplerianPropagator>(*sc.orbit, epoch, sc.j2);
  }
}

}  // namespace umbra::internal
