#include "umbra/model/earth_radiation_pressure.hpp"

#include "umbra/model/error.hpp"

#include <cmath>

namespace umbra {

void earth_radiation_pressure(const std::vector<Receiver>& receivers, const std::vector<Panel>& posed_panels,
                              const Illumination& illumination, const DirectionalSource& earth_body,
                              const Vec3& center_of_mass, EarthRadiationPressure& out) {
  UMBRA_CHECK_OP(illumination.faces.size(), ==, receivers.size());
  out.receivers.assign(receivers.size(), std::nullopt);
  out.total = SrpForce{};
  Vec3 normal;
  std::vector<Triangle3> triangles;
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& receiver = receivers[r];
    if (!receiver.optical) continue;
    SrpForce f;
    const BandIrradiance& shadowed = illumination.faces[r].earth;
    if (!earth_body.empty() && shadowed.total_w_m2() > 0.0 && receiver.area_m2 > 0.0) {
      receiver_geometry(receiver, posed_panels, normal, triangles);
      // Per band: the unshadowed irradiance E_0 and force (in units of A / c) of every direction in front.
      BandIrradiance unshadowed;
      Vec3 solar = Vec3::Zero();
      Vec3 infrared = Vec3::Zero();
      for (const SourceDirection& s : earth_body.directions) {
        const double norm = s.direction.norm();
        if (!(norm > 0.0) || !std::isfinite(norm)) continue;
        const Vec3 d = s.direction / norm;
        const double cos = normal.dot(d);
        if (!(cos > 0.0)) continue;
        unshadowed += cos * s.weight;
        // F_i / (w_i A / c): incident_light_force of the power c cos_i, travelling along -d_i.
        const Vec3 unit = incident_light_force(kSpeedOfLight_m_s * cos, -d, normal, *receiver.optical);
        solar += s.weight.solar_w_m2 * unit;
        infrared += s.weight.infrared_w_m2 * unit;
      }
      const double scale = receiver.area_m2 / kSpeedOfLight_m_s;
      if (unshadowed.solar_w_m2 > 0.0) f.force_N += scale * (shadowed.solar_w_m2 / unshadowed.solar_w_m2) * solar;
      if (unshadowed.infrared_w_m2 > 0.0)
        f.force_N += scale * (shadowed.infrared_w_m2 / unshadowed.infrared_w_m2) * infrared;
      f.torque_Nm = (triangles_centroid(triangles) - center_of_mass).cross(f.force_N);
    }
    out.total.force_N += f.force_N;
    out.total.torque_Nm += f.torque_Nm;
    out.receivers[r] = f;
  }
}

}  // namespace umbra
