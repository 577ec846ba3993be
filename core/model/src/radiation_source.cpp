#include "umbra/model/radiation_source.hpp"

#include <ostream>

namespace umbra {

DirectionalSource DirectionalSource::parallel(const Vec3& direction, const BandIrradiance& irradiance) {
  DirectionalSource source;
  source.directions.push_back({direction, irradiance});
  return source;
}

BandIrradiance DirectionalSource::total_weight() const {
  BandIrradiance sum;
  for (const SourceDirection& d : directions) sum += d.weight;
  return sum;
}

BandIrradiance DirectionalSource::irradiance_on(const Vec3& normal) const {
  BandIrradiance sum;
  for (const SourceDirection& d : directions) {
    const double c = normal.dot(d.direction);
    if (c > 0) sum += c * d.weight;
  }
  return sum;
}

DirectionalSource DirectionalSource::rotated(const Mat3& rotation) const {
  DirectionalSource out;
  rotate_into(rotation, out);
  return out;
}

void DirectionalSource::rotate_into(const Mat3& rotation, DirectionalSource& out) const {
  out.directions.resize(directions.size());
  for (size_t i = 0; i < directions.size(); ++i) {
    out.directions[i].direction = rotation * directions[i].direction;
    out.directions[i].weight = directions[i].weight;
  }
}

std::ostream& operator<<(std::ostream& os, const BandIrradiance& e) {
  return os << "BandIrradiance{solar=" << e.solar_w_m2 << " W/m^2, infrared=" << e.infrared_w_m2 << " W/m^2}";
}

std::ostream& operator<<(std::ostream& os, const DirectionalSource& source) {
  const BandIrradiance total = source.total_weight();
  os << "DirectionalSource{" << source.directions.size() << " directions, total " << total << "}";
  return os;
}

}  // namespace umbra
