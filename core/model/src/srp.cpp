#include "umbra/model/srp.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>

namespace umbra {

SrpForce flat_plate_srp(double lit_area_m2, const Vec3& normal, const Vec3& sun, const Vec3& centroid,
                        const OpticalProperties& optical, double pressure_pa, const Vec3& center_of_mass) {
  SrpForce out;
  const double cos = normal.dot(sun);
  if (!(cos > 0.0) || !(lit_area_m2 > 0.0)) return out;
  const double rs = optical.specular;
  const double rd = optical.diffuse;
  out.force_N = -pressure_pa * lit_area_m2 * cos * ((1.0 - rs) * sun + (2.0 * rs * cos + 2.0 * rd / 3.0) * normal);
  out.torque_Nm = (centroid - center_of_mass).cross(out.force_N);
  return out;
}

void spacecraft_srp(const std::vector<Receiver>& receivers, const Illumination& illumination, const Vec3& sun_body,
                    double pressure_pa, const Vec3& center_of_mass, SpacecraftSrp& out) {
  UMBRA_CHECK(illumination.faces.size() == receivers.size());
  out.receivers.resize(receivers.size());
  out.total = SrpForce{};
  const double norm = sun_body.norm();
  const Vec3 sun = norm > 0.0 && std::isfinite(norm) ? Vec3(sun_body / norm) : Vec3::Zero();
  for (size_t r = 0; r < receivers.size(); ++r) {
    if (!receivers[r].optical) {
      out.receivers[r].reset();
      continue;
    }
    const FaceIllumination& face = illumination.faces[r];
    const SrpForce f = flat_plate_srp(face.lit_area_m2, face.normal_body, sun, face.lit_centroid_m,
                                      *receivers[r].optical, pressure_pa, center_of_mass);
    out.receivers[r] = f;
    out.total.force_N += f.force_N;
    out.total.torque_Nm += f.torque_Nm;
  }
}

double absorbed_flux_w_m2(const FaceIllumination& face, const OpticalProperties& optical, double flux_w_m2) {
  const double cos = std::cos(face.incidence_rad);
  if (!(cos > 0.0)) return 0.0;
  return optical.absorbed() * flux_w_m2 * cos * face.lit_fraction;
}

}  // namespace umbra
