#include "internal/orbit_reader.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/oem.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/sgp4.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/flight/tle.hpp"

#include <cctype>
#include <cmath>
#include <memory>
#include <stdexcept>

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
  node.at("type").as_choice({"keplerian", "sun_synchronous", "tle", "oem"});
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

// A local solar time: "HH:MM" or "HH:MM:SS" (24 h clock), or a number of hours, in [0, 24).
double parse_local_time(const JsonNode& node) {
  double hours = 0;
  if (node.json().is_number()) {
    hours = node.as_number();
  } else {
    const std::string text = node.as_string();
    // Two or three fields of digits separated by ':', each of two digits.
    double fields[3] = {0, 0, 0};
    size_t count = 0, pos = 0;
    bool ok = true;
    while (ok && count < 3) {
      const size_t end = text.find(':', pos);
      const std::string field = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      ok = field.size() == 2 && std::isdigit(static_cast<unsigned char>(field[0])) &&
           std::isdigit(static_cast<unsigned char>(field[1]));
      if (ok) fields[count++] = std::stod(field);
      if (end == std::string::npos) break;
      pos = end + 1;
      ok = ok && count < 3;
    }
    if (!ok || count < 2 || fields[0] > 23 || fields[1] > 59 || fields[2] > 59)
      node.fail("must be a local solar time \"HH:MM\" or \"HH:MM:SS\" (24 h clock, e.g. \"10:30\") or a number "
                "of hours");
    hours = fields[0] + fields[1] / 60.0 + fields[2] / 3600.0;
  }
  if (hours < 0 || hours >= 24) node.fail("must be a local solar time in [0, 24) hours");
  return hours;
}

// `"type": "sun_synchronous"`: a mean altitude and the local time of a node give the elements at
// the epoch. The inclination is the J2 sun-synchronous one (sun_synchronous_inclination), the
// RAAN the one that puts the ascending node at that local mean solar time (raan_for_local_time),
// and J2 is on, so the node keeps that local time over the run.
KeplerianElements parse_sun_synchronous(const JsonNode& node, const Epoch& epoch) {
  node.expect_object({"type", "altitude_km", "ltan", "ltdn", "e", "argp_deg", "arg_lat_deg"});
  if (node.has("ltan") == node.has("ltdn"))
    node.fail("needs exactly one of \"ltan\" (local time of the ascending node, \"10:30\") and \"ltdn\"");
  KeplerianElements el;
  const JsonNode altitude = node.at("altitude_km");
  el.a_m = kEarthEquatorialRadius_m + altitude.as_positive() * 1e3;
  if (auto e = node.find("e")) {
    el.e = e->as_number();
    if (el.e < 0.0 || el.e >= 1.0) e->fail("must be in [0, 1) (closed orbits only)");
  }
  if (el.a_m * (1.0 - el.e) < kEarthEquatorialRadius_m) {
    (node.has("e") ? node.at("e") : altitude)
        .fail("perigee radius " + std::to_string(el.a_m * (1.0 - el.e)) + " m is inside the Earth");
  }
  try {
    el.i_rad = sun_synchronous_inclination(el.a_m, el.e);
  } catch (const std::invalid_argument& err) {
    altitude.fail(err.what());
  }
  const bool ascending = node.has("ltan");
  const double local_time = parse_local_time(node.at(ascending ? "ltan" : "ltdn"));
  el.raan_rad = raan_for_local_time(ascending ? local_time : std::fmod(local_time + 12.0, 24.0), epoch);
  el.argp_rad = node.has("argp_deg") ? node.at("argp_deg").as_number() * kDegToRad : 0.0;
  const double arg_lat = node.has("arg_lat_deg") ? node.at("arg_lat_deg").as_number() * kDegToRad : 0.0;
  el.ta_rad = arg_lat - el.argp_rad;
  return el;
}

}  // namespace

void parse_orbit(const JsonNode& orbit, const FileResolver& files, const Epoch& epoch,
                 std::vector<std::string>& warnings, SpacecraftConfig& sc) {
  if (orbit.has("type") && orbit.at("type").json() == "tle") {
    sc.propagator = parse_tle_orbit(orbit, files, epoch, warnings);  // `sc.orbit` stays empty
  } else if (orbit.has("type") && orbit.at("type").json() == "oem") {
    sc.propagator = parse_oem_orbit(orbit, files);  // `sc.orbit` stays empty
  } else if (orbit.has("type") && orbit.at("type").json() == "sun_synchronous") {
    sc.orbit = parse_sun_synchronous(orbit, epoch);
    sc.j2 = true;
    sc.propagator = std::make_shared<KeplerianPropagator>(*sc.orbit, epoch, sc.j2);
  } else {
    sc.orbit = parse_keplerian(orbit, sc.j2);
    sc.propagator = std::make_shared<KeplerianPropagator>(*sc.orbit, epoch, sc.j2);
  }
}

}  // namespace umbra::internal
