#include "umbra/flight/earth_surface.hpp"

#include "internal/ccsds_kvn.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/model/text_file.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace umbra {

namespace {

constexpr double kSecondsPerDay = 86400.0;

void check_unit_interval(double v, const char* what) {
  if (!(v >= 0.0 && v <= 1.0)) {
    std::ostringstream os;
    os << what << " must be in [0, 1], not " << v;
    throw std::invalid_argument(os.str());
  }
}

double legendre_p2(double x) { return 0.5 * (3.0 * x * x - 1.0); }

}  // namespace

double EarthPoint::latitude_rad() const { return std::asin(std::clamp(unit_itrf.z(), -1.0, 1.0)); }

double EarthPoint::longitude_rad() const { return std::atan2(unit_itrf.y(), unit_itrf.x()); }

EarthPoint EarthPoint::from_lat_lon(double latitude_rad, double longitude_rad) {
  const double c = std::cos(latitude_rad);
  return {Vec3(c * std::cos(longitude_rad), c * std::sin(longitude_rad), std::sin(latitude_rad))};
}

double AlbedoModel::albedo_at(const EarthPoint& point, const Epoch& t) const {
  double out = 0;
  albedo(t, std::span<const EarthPoint>(&point, 1), std::span<double>(&out, 1));
  return out;
}

double EmissionModel::exitance_at(const EarthPoint& point, const Epoch& t, double solar_flux_w_m2) const {
  double out = 0;
  exitance(t, solar_flux_w_m2, std::span<const EarthPoint>(&point, 1), std::span<double>(&out, 1));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Constant models.

ConstantAlbedo::ConstantAlbedo(double value) : value_(value) { check_unit_interval(value, "albedo"); }

void ConstantAlbedo::albedo(const Epoch&, std::span<const EarthPoint>, std::span<double> out) const {
  std::fill(out.begin(), out.end(), value_);
}

ConstantEmission::ConstantEmission(double olr_w_m2) : olr_w_m2_(olr_w_m2) {
  if (!(olr_w_m2 >= 0.0 && olr_w_m2 <= 1e4)) {
    std::ostringstream os;
    os << "outgoing longwave radiation must be in [0, 10000] W/m^2, not " << olr_w_m2;
    throw std::invalid_argument(os.str());
  }
}

void ConstantEmission::exitance(const Epoch&, double, std::span<const EarthPoint>, std::span<double> out) const {
  std::fill(out.begin(), out.end(), olr_w_m2_);
}

// ---------------------------------------------------------------------------------------------
// Knocke, Ries & Tapley (1988). The paper's eq. for the albedo and the emissivity, with the
// first-degree coefficient's seasonal cycle referred to t0 = 1981-12-22 (its data's December
// solstice). Orekit's KnockeRediffusedForceModel takes t - t0 in seconds over a Julian year of
// 365.25 d from 1981-12-22T00:00 UTC, as here.

Epoch knocke_reference_epoch() { return Epoch::from_utc(1981, 12, 22, 0, 0, 0.0); }

double knocke_phase_rad(const KnockeCoefficients& c, const Epoch& t) {
  static const Epoch t0 = knocke_reference_epoch();
  return 2.0 * std::numbers::pi * (t - t0) / (c.period_days * kSecondsPerDay);
}

double knocke_albedo(const KnockeCoefficients& c, double sin_latitude, double phase_rad) {
  const double a1 = c.c0 + c.c1 * std::cos(phase_rad) + c.c2 * std::sin(phase_rad);
  return std::clamp(c.a0 + a1 * sin_latitude + c.a2 * legendre_p2(sin_latitude), 0.0, 1.0);
}

double knocke_emissivity(const KnockeCoefficients& c, double sin_latitude, double phase_rad) {
  const double e1 = c.k0 + c.k1 * std::cos(phase_rad) + c.k2 * std::sin(phase_rad);
  return std::clamp(c.e0 + e1 * sin_latitude + c.e2 * legendre_p2(sin_latitude), 0.0, 1.0);
}

void KnockeAlbedo::albedo(const Epoch& t, std::span<const EarthPoint> points, std::span<double> out) const {
  // The seasonal first-degree coefficient once per batch; per point only polynomials in sin(lat).
  const double phase = knocke_phase_rad(c_, t);
  const double a1 = c_.c0 + c_.c1 * std::cos(phase) + c_.c2 * std::sin(phase);
  for (size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].sin_latitude();
    out[i] = std::clamp(c_.a0 + a1 * x + c_.a2 * legendre_p2(x), 0.0, 1.0);
  }
}

void KnockeEmission::exitance(const Epoch& t, double solar_flux_w_m2, std::span<const EarthPoint> points,
                              std::span<double> out) const {
  const double phase = knocke_phase_rad(c_, t);
  const double e1 = c_.k0 + c_.k1 * std::cos(phase) + c_.k2 * std::sin(phase);
  const double quarter_flux = 0.25 * solar_flux_w_m2;
  for (size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].sin_latitude();
    out[i] = std::clamp(c_.e0 + e1 * x + c_.e2 * legendre_p2(x), 0.0, 1.0) * quarter_flux;
  }
}

// ---------------------------------------------------------------------------------------------
// The grid.

namespace {

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string_view f = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
    fields.push_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

struct GridRow {
  double lat_deg, lon_deg, albedo, emissivity;
  int line;
};

}  // namespace

EarthGrid EarthGrid::parse(std::string_view text, const std::string& file) {
  const internal::KvnSource source{file};
  const auto fail_grid = [&file](const std::string& message) { throw InputError(file, "", message); };
  constexpr const char* kHeader = "latitude_deg,longitude_deg,albedo[,emissivity]";
  int columns = 0;
  std::vector<GridRow> rows;
  for (const internal::KvnLine& line : internal::kvn_lines(text)) {
    if (line.text.front() == '#') continue;
    const std::vector<std::string_view> fields = split_commas(line.text);
    if (columns == 0) {
      const bool names = fields.size() >= 3 && fields[0] == "latitude_deg" && fields[1] == "longitude_deg" &&
                         fields[2] == "albedo" &&
                         (fields.size() == 3 || (fields.size() == 4 && fields[3] == "emissivity"));
      if (!names)
        source.fail(line.number,
                    std::string("the first line must be the header ") + kHeader + ", not '" + line.text + "'");
      columns = static_cast<int>(fields.size());
      continue;
    }
    if (static_cast<int>(fields.size()) != columns) {
      source.fail(line.number, "expected " + std::to_string(columns) +
                                   " comma-separated values, as the header has, found " +
                                   std::to_string(fields.size()));
    }
    static constexpr const char* kNames[] = {"latitude_deg", "longitude_deg", "albedo", "emissivity"};
    double v[4] = {0, 0, 0, 0};
    for (int c = 0; c < columns; ++c) {
      const std::string_view field = fields[static_cast<size_t>(c)];
      const std::optional<double> n = internal::parse_number(field);
      if (!n) source.fail(line.number, std::string(kNames[c]) + " '" + std::string(field) + "' is not a finite number");
      v[c] = *n;
    }
    if (!(v[0] >= -90.0 && v[0] <= 90.0))
      source.fail(line.number, "latitude_deg " + number_text(v[0]) + " is outside [-90, 90]");
    if (!(v[1] >= -180.0 && v[1] < 360.0))
      source.fail(line.number, "longitude_deg " + number_text(v[1]) + " is outside [-180, 360)");
    if (!(v[2] >= 0.0 && v[2] <= 1.0)) source.fail(line.number, "albedo " + number_text(v[2]) + " is outside [0, 1]");
    if (columns == 4 && !(v[3] >= 0.0 && v[3] <= 1.0))
      source.fail(line.number, "emissivity " + number_text(v[3]) + " is outside [0, 1]");
    if (static_cast<long long>(rows.size()) >= Limits::kMaxEarthGridNodes) {
      source.fail(line.number, "more than the limit of " + std::to_string(Limits::kMaxEarthGridNodes) + " grid nodes");
    }
    const double lon = v[1] < 0.0 ? v[1] + 360.0 : v[1];
    rows.push_back({v[0], lon, v[2], v[3], line.number});
  }
  if (columns == 0) fail_grid(std::string("no header line ") + kHeader);
  if (rows.empty()) fail_grid("the grid has no nodes");

  EarthGrid grid;
  for (const GridRow& r : rows) {
    grid.lat_deg_.push_back(r.lat_deg);
    grid.lon_deg_.push_back(r.lon_deg);
  }
  for (std::vector<double>* axis : {&grid.lat_deg_, &grid.lon_deg_}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  const long long nodes = static_cast<long long>(grid.lat_deg_.size()) * static_cast<long long>(grid.lon_deg_.size());
  // Scattered points (not a grid) would make a huge node table: refuse them before building it.
  if (nodes > Limits::kMaxEarthGridNodes) {
    fail_grid("the nodes are not a regular grid: " + std::to_string(grid.lat_deg_.size()) + " distinct latitudes x " +
              std::to_string(grid.lon_deg_.size()) + " distinct longitudes for " + std::to_string(rows.size()) +
              " rows");
  }
  // Most maps are uniform: then a node is found by a division instead of a search.
  const auto uniform_step = [](const std::vector<double>& axis) {
    if (axis.size() < 2) return 0.0;
    const double step = (axis.back() - axis.front()) / static_cast<double>(axis.size() - 1);
    for (size_t i = 1; i < axis.size(); ++i) {
      if (std::abs(axis[i] - axis[i - 1] - step) > 1e-9 * step) return 0.0;
    }
    return step;
  };
  grid.lat_step_ = uniform_step(grid.lat_deg_);
  grid.lon_step_ = uniform_step(grid.lon_deg_);
  const size_t n_lon = grid.lon_deg_.size();
  std::vector<int> first_line(static_cast<size_t>(nodes), 0);
  grid.albedo_.assign(static_cast<size_t>(nodes), 0.0);
  if (columns == 4) grid.emissivity_.assign(static_cast<size_t>(nodes), 0.0);
  for (const GridRow& r : rows) {
    const size_t i = static_cast<size_t>(std::lower_bound(grid.lat_deg_.begin(), grid.lat_deg_.end(), r.lat_deg) -
                                         grid.lat_deg_.begin());
    const size_t j = static_cast<size_t>(std::lower_bound(grid.lon_deg_.begin(), grid.lon_deg_.end(), r.lon_deg) -
                                         grid.lon_deg_.begin());
    const size_t k = i * n_lon + j;
    if (first_line[k] != 0) {
      source.fail(r.line, "the node at latitude " + number_text(r.lat_deg) + " deg, longitude " +
                              number_text(r.lon_deg) + " deg (modulo 360) is already given on line " +
                              std::to_string(first_line[k]));
    }
    first_line[k] = r.line;
    grid.albedo_[k] = r.albedo;
    if (columns == 4) grid.emissivity_[k] = r.emissivity;
  }
  for (size_t k = 0; k < first_line.size(); ++k) {
    if (first_line[k] == 0) {
      fail_grid("the grid is not complete: " + std::to_string(rows.size()) + " of " +
                std::to_string(grid.lat_deg_.size()) + " latitudes x " + std::to_string(n_lon) +
                " longitudes given; missing latitude " + number_text(grid.lat_deg_[k / n_lon]) + " deg, longitude " +
                number_text(grid.lon_deg_[k % n_lon]) + " deg");
    }
  }
  return grid;
}

EarthGrid EarthGrid::read(const std::string& file) { return parse(read_input_file(file, "Earth grid"), file); }

double EarthGrid::albedo(double latitude_deg, double longitude_deg) const {
  return interpolate(albedo_, latitude_deg, longitude_deg);
}

double EarthGrid::emissivity(double latitude_deg, double longitude_deg) const {
  UMBRA_CHECK(has_emissivity());
  return interpolate(emissivity_, latitude_deg, longitude_deg);
}

double EarthGrid::interpolate(const std::vector<double>& values, double latitude_deg, double longitude_deg) const {
  // Latitude: the bracketing rows, or the outermost row poleward of the grid.
  size_t i0 = 0, i1 = 0;
  double t = 0.0;
  const size_t n_lat = lat_deg_.size();
  if (n_lat > 1 && latitude_deg > lat_deg_.front()) {
    if (latitude_deg >= lat_deg_.back()) {
      i0 = i1 = n_lat - 1;
    } else {
      i1 = lat_step_ > 0.0 ? std::clamp(static_cast<size_t>((latitude_deg - lat_deg_.front()) / lat_step_) + 1,
                                        size_t{1}, n_lat - 1)
                           : static_cast<size_t>(std::upper_bound(lat_deg_.begin(), lat_deg_.end(), latitude_deg) -
                                                 lat_deg_.begin());
      i0 = i1 - 1;
      t = std::clamp((latitude_deg - lat_deg_[i0]) / (lat_deg_[i1] - lat_deg_[i0]), 0.0, 1.0);
    }
  }
  // Longitude: periodic, so the last meridian and the first (+ 360) bracket the seam.
  const size_t n_lon = lon_deg_.size();
  size_t j0 = 0, j1 = 0;
  double s = 0.0;
  if (n_lon > 1) {
    double lon = std::fmod(longitude_deg, 360.0);
    if (lon < 0.0) lon += 360.0;
    // The first meridian east of lon (n_lon past the last one).
    const size_t up =
        lon_step_ > 0.0
            ? (lon < lon_deg_.front() ? 0
                                      : std::min(static_cast<size_t>((lon - lon_deg_.front()) / lon_step_) + 1, n_lon))
            : static_cast<size_t>(std::upper_bound(lon_deg_.begin(), lon_deg_.end(), lon) - lon_deg_.begin());
    double lo = 0, hi = 0;
    if (up == 0) {  // west of the first meridian: between the last (- 360) and the first
      j0 = n_lon - 1, j1 = 0, lo = lon_deg_[j0] - 360.0, hi = lon_deg_[j1];
    } else if (up == n_lon) {  // east of the last meridian: between it and the first (+ 360)
      j0 = n_lon - 1, j1 = 0, lo = lon_deg_[j0], hi = lon_deg_[j1] + 360.0;
    } else {
      j0 = up - 1, j1 = up, lo = lon_deg_[j0], hi = lon_deg_[j1];
    }
    s = std::clamp((lon - lo) / (hi - lo), 0.0, 1.0);
  }
  const auto at = [&](size_t i, size_t j) { return values[i * n_lon + j]; };
  const double west = (1.0 - t) * at(i0, j0) + t * at(i1, j0);
  const double east = (1.0 - t) * at(i0, j1) + t * at(i1, j1);
  return (1.0 - s) * west + s * east;
}

GridAlbedo::GridAlbedo(std::shared_ptr<const EarthGrid> grid) : grid_(std::move(grid)) {
  if (!grid_) throw std::invalid_argument("GridAlbedo needs a grid");
}

void GridAlbedo::albedo(const Epoch&, std::span<const EarthPoint> points, std::span<double> out) const {
  for (size_t i = 0; i < points.size(); ++i) {
    out[i] = grid_->albedo(points[i].latitude_rad() * kRadToDeg, points[i].longitude_rad() * kRadToDeg);
  }
}

GridEmission::GridEmission(std::shared_ptr<const EarthGrid> grid) : grid_(std::move(grid)) {
  if (!grid_) throw std::invalid_argument("GridEmission needs a grid");
  if (!grid_->has_emissivity()) throw std::invalid_argument("the Earth grid has no emissivity column");
}

void GridEmission::exitance(const Epoch&, double solar_flux_w_m2, std::span<const EarthPoint> points,
                            std::span<double> out) const {
  for (size_t i = 0; i < points.size(); ++i) {
    out[i] = 0.25 * solar_flux_w_m2 *
             grid_->emissivity(points[i].latitude_rad() * kRadToDeg, points[i].longitude_rad() * kRadToDeg);
  }
}

std::ostream& operator<<(std::ostream& os, const EarthPoint& p) {
  return os << "EarthPoint{lat=" << p.latitude_rad() * kRadToDeg << " deg, lon=" << p.longitude_rad() * kRadToDeg
            << " deg}";
}

std::ostream& operator<<(std::ostream& os, const KnockeCoefficients& c) {
  return os << "Knocke{a0=" << c.a0 << ", c0=" << c.c0 << ", c1=" << c.c1 << ", c2=" << c.c2 << ", a2=" << c.a2
            << ", e0=" << c.e0 << ", k0=" << c.k0 << ", k1=" << c.k1 << ", k2=" << c.k2 << ", e2=" << c.e2
            << ", period=" << c.period_days << " d}";
}

}  // namespace umbra
