#include "internal/constellation.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/sgp4.hpp"
#include "umbra/flight/tle.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <fnmatch.h>

#include <cmath>
#include <map>
#include <set>

namespace umbra::internal {

namespace {

// Member names become parts of file rows and must stay what spacecraft names may be.
bool is_portable(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

int digits(int n) { return static_cast<int>(std::to_string(n).size()); }

std::string padded(int n, int width) {
  std::string s = std::to_string(n);
  return std::string(static_cast<size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') + s;
}

double wrap_deg(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0 ? w + 360.0 : w;
}

// "walker": {"total": T, "planes": P, "phasing": F, "a_m", "e", "i_deg", "raan0_deg", "argp_deg", "j2"}.
Constellation parse_walker(const JsonNode& walker, const std::string& prefix, const Epoch& epoch) {
  walker.expect_object({"total", "planes", "phasing", "a_m", "e", "i_deg", "raan0_deg", "argp_deg", "j2"});
  const int total = walker.at("total").as_positive_int(Limits::kMaxConstellationSpacecraft);
  const JsonNode planes_key = walker.at("planes");
  const int planes = planes_key.as_positive_int(Limits::kMaxConstellationSpacecraft);
  if (total % planes != 0) {
    planes_key.fail("must divide total (" + std::to_string(total) + " satellites in " + std::to_string(planes) +
                    " planes is not a whole number per plane)");
  }
  const JsonNode phasing_key = walker.at("phasing");
  const long long phasing = phasing_key.as_integer();
  if (phasing < 0 || phasing >= planes) {
    phasing_key.fail("must be an integer in [0, planes - 1] = [0, " + std::to_string(planes - 1) + "]");
  }
  const double a_m = walker.at("a_m").as_positive();
  const JsonNode e_key = walker.at("e");
  const double e = e_key.as_number();
  if (e < 0.0 || e >= 1.0) e_key.fail("must be in [0, 1) (closed orbits only)");
  if (a_m * (1.0 - e) < kEarthEquatorialRadius_m) {
    walker.at("a_m").fail("perigee radius " + std::to_string(a_m * (1.0 - e)) + " m is inside the Earth");
  }
  const JsonNode i_key = walker.at("i_deg");
  const double i_deg = i_key.as_number();
  if (i_deg < 0.0 || i_deg > 180.0) i_key.fail("must be in [0, 180] degrees");
  const double raan0_deg = walker.has("raan0_deg") ? walker.at("raan0_deg").as_number() : 0.0;
  const double argp_deg = walker.has("argp_deg") ? walker.at("argp_deg").as_number() : 0.0;
  bool j2 = false;
  if (auto flag = walker.find("j2")) {
    if (!flag->json().is_boolean()) flag->fail("must be true or false");
    j2 = flag->json().get<bool>();
  }

  const int per_plane = total / planes;
  const std::string probe =
      prefix + "-P" + padded(planes, digits(planes)) + "-S" + padded(per_plane, digits(per_plane));
  bool portable = !prefix.empty() && probe.size() <= 64;
  for (char c : prefix) portable = portable && is_portable(c);
  if (!portable) {
    throw InputError(walker.source(), "name",
                     "names the constellation's spacecraft ('" + probe +
                         "'): must give names of 1-64 letters, digits, '_', '-' or '.'");
  }

  Constellation out;
  for (int p = 0; p < planes; ++p) {
    for (int s = 0; s < per_plane; ++s) {
      ConstellationMember m;
      m.name = prefix + "-P" + padded(p + 1, digits(planes)) + "-S" + padded(s + 1, digits(per_plane));
      KeplerianElements el;
      el.a_m = a_m;
      el.e = e;
      el.i_rad = i_deg * kDegToRad;
      // Planes spread over 360 deg of RAAN; adjacent planes shifted in phase by F 360 / T.
      el.raan_rad = wrap_deg(raan0_deg + 360.0 * p / planes) * kDegToRad;
      el.argp_rad = argp_deg * kDegToRad;
      el.ta_rad = wrap_deg(360.0 * s / per_plane + 360.0 * static_cast<double>(phasing) * p / total) * kDegToRad;
      m.elements = el;
      m.j2 = j2;
      m.propagator = std::make_shared<KeplerianPropagator>(el, epoch, j2);
      out.members.push_back(std::move(m));
    }
  }
  const KeplerianElements& first = *out.members.front().elements;
  out.spacecraft_template["orbit"] = {{"type", "keplerian"},
                                      {"a_m", first.a_m},
                                      {"e", first.e},
                                      {"i_deg", i_deg},
                                      {"raan_deg", first.raan_rad * kRadToDeg},
                                      {"argp_deg", argp_deg},
                                      {"ta_deg", first.ta_rad * kRadToDeg},
                                      {"j2", j2}};
  return out;
}

// "tle_file": every element set whose title matches "names" (a glob, case-insensitive). A name
// that several sets share is taken once, with its latest epoch (as a pick by name is).
Constellation parse_tle_constellation(const JsonNode& node, const FileResolver& files, const Epoch& epoch,
                                      std::vector<std::string>& warnings) {
  const JsonNode file = node.at("tle_file");
  if (file.as_string().empty()) file.fail("must name a TLE file");
  const ResolvedFile resolved = resolve(file, files, "TLE");
  const std::string& display = resolved.display;
  std::vector<TleElements> sets;
  try {
    if (resolved.bytes) {
      TleParseOptions options;
      options.source = display;
      sets = parse_tle_text(*resolved.bytes, options);
    } else {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(resolved.path, ec)) file.fail("TLE file '" + display + "' not found");
      sets = load_tle_file(resolved.path);
    }
  } catch (const InputError& e) {
    file.fail(display + (e.location().empty() ? "" : ": " + e.location()) + ": " + e.message());
  }
  const JsonNode names = node.at("names");
  const std::string glob = names.as_string();
  if (glob.empty()) names.fail("must be a glob such as \"STARLINK-*\"");

  std::map<std::string, const TleElements*> latest;  // by title, in file order below
  std::vector<std::string> order;
  for (const TleElements& set : sets) {
    if (fnmatch(glob.c_str(), set.name.c_str(), FNM_CASEFOLD) != 0) continue;
    auto [it, added] = latest.emplace(set.name, &set);
    if (added) {
      order.push_back(set.name);
    } else if (set.epoch - it->second->epoch > 0.0) {
      it->second = &set;
    }
  }
  if (order.empty()) {
    std::string known;
    for (size_t i = 0; i < sets.size() && i < 10; ++i) known += (i ? ", '" : "'") + sets[i].name + "'";
    if (sets.size() > 10) known += ", ...";
    names.fail("matches no element set of '" + display + "' (it has " + (known.empty() ? "none" : known) + ")");
  }
  if (order.size() > static_cast<size_t>(Limits::kMaxConstellationSpacecraft)) {
    names.fail("matches " + std::to_string(order.size()) + " element sets, more than the limit of " +
               std::to_string(Limits::kMaxConstellationSpacecraft) + " spacecraft");
  }

  Constellation out;
  std::set<std::string> taken;
  size_t stale = 0;
  for (const std::string& title : order) {
    const TleElements& tle = *latest.at(title);
    ConstellationMember m;
    // Titles such as "ISS (ZARYA)" keep their portable characters; the rest become '_'.
    std::string base;
    for (char c : title) base.push_back(is_portable(c) ? c : '_');
    if (base.size() > 60) base.resize(60);
    if (base.empty() || base == "." || base == "..") base = std::to_string(tle.catalog_number);
    m.name = base;
    for (int k = 2; !taken.insert(m.name).second; ++k) m.name = base + "_" + std::to_string(k);
    m.propagator = std::make_shared<TlePropagator>(tle, node.source(), file.path());
    if (std::fabs(epoch - tle.epoch) / 86400.0 > 30.0) ++stale;
    out.members.push_back(std::move(m));
  }
  if (stale > 0) {
    warnings.push_back(file.path() + ": the run starts more than 30 days from the epoch of " + std::to_string(stale) +
                       " of its element sets; SGP4 errors grow by about a kilometre per day");
  }
  // A stand-in so the template reads as a complete spacecraft; every member brings its own orbit.
  out.spacecraft_template["orbit"] = {{"type", "keplerian"}, {"a_m", 7.0e6},    {"e", 0.0},     {"i_deg", 0.0},
                                      {"raan_deg", 0.0},     {"argp_deg", 0.0}, {"ta_deg", 0.0}};
  return out;
}

}  // namespace

Constellation parse_constellation(const JsonNode& node, const std::string& scenario_name, const FileResolver& files,
                                  const Epoch& epoch, std::vector<std::string>& warnings) {
  if (!node.json().is_object()) node.fail("must be an object with \"walker\" or \"tle_file\", and \"template\"");
  node.expect_object({"walker", "tle_file", "names", "template"});
  if (node.has("walker") == node.has("tle_file")) node.fail("needs exactly one of \"walker\" or \"tle_file\"");
  if (node.has("walker") && node.has("names")) node.at("names").fail("goes with \"tle_file\", not \"walker\"");
  const JsonNode tmpl = node.at("template");
  if (!tmpl.json().is_object()) tmpl.fail("must be an object with \"body\", \"panels\" and \"attitude\"");
  // The name and the orbit are each member's own.
  tmpl.expect_object({"body", "panels", "attitude", "srp", "power_system"});

  Constellation out = node.has("walker") ? parse_walker(node.at("walker"), scenario_name, epoch)
                                         : parse_tle_constellation(node, files, epoch, warnings);
  nlohmann::json orbit = std::move(out.spacecraft_template["orbit"]);
  out.spacecraft_template = tmpl.json();
  out.spacecraft_template["orbit"] = std::move(orbit);
  return out;
}

}  // namespace umbra::internal
