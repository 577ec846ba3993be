#include "umbra/model/srp.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>

namespace umbra {

std::string_view to_string(Reemission reemission) {
  switch (reemission) {
    case Reemission::none: return "none";
    case Reemission::instant: return "instant";
  }
  return "?";
}

std::optional<Reemission> parse_reemission(std::string_view name) {
  for (Reemission r : {Reemission::none, Reemission::instant}) {
    if (name == to_string(r)) return r;
  }
  return std::nullopt;
}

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
  spacecraft_srp(receivers, illumination, sun_body, pressure_pa, center_of_mass, SrpAdditions{}, out);
}

namespace {

Vec3 unit_sun(const Vec3& sun_body) {
  const double norm = sun_body.norm();
  return norm > 0.0 && std::isfinite(norm) ? Vec3(sun_body / norm) : Vec3::Zero();
}

void add(SrpForce& to, const SrpForce& f) {
  to.force_N += f.force_N;
  to.torque_Nm += f.torque_Nm;
}

}  // namespace

void spacecraft_srp(const std::vector<Receiver>& receivers, const Illumination& illumination, const Vec3& sun_body,
                    double pressure_pa, const Vec3& center_of_mass, const SrpAdditions& additions,
                    SpacecraftSrp& out) {
  UMBRA_CHECK(illumination.faces.size() == receivers.size());
  const ReflectedSrp* reflected = additions.reflections;
  const ThermalEmission* emission = additions.emission;
  if (reflected) UMBRA_CHECK_OP(reflected->receivers.size(), ==, receivers.size());
  if (emission) {
    UMBRA_CHECK_OP(emission->power_w.size(), ==, receivers.size());
    UMBRA_CHECK_OP(emission->centroid_m.size(), ==, receivers.size());
  }
  out.receivers.resize(receivers.size());
  out.total = SrpForce{};
  out.reemission = SrpForce{};
  out.energy = SrpEnergy{};
  const Vec3 sun = unit_sun(sun_body);
  const double flux = pressure_pa * kSpeedOfLight_m_s;
  double reflected_w = 0.0;  // what the first reflections send off, when nothing traces it
  for (size_t r = 0; r < receivers.size(); ++r) {
    if (!receivers[r].optical) {
      out.receivers[r].reset();
      continue;
    }
    const OpticalProperties& optical = *receivers[r].optical;
    const FaceIllumination& face = illumination.faces[r];
    SrpForce f = flat_plate_srp(face.lit_area_m2, face.normal_body, sun, face.lit_centroid_m, optical, pressure_pa,
                                center_of_mass);
    const double cos = face.normal_body.dot(sun);
    if (cos > 0.0 && face.lit_area_m2 > 0.0) {
      const double incident = flux * cos * face.lit_area_m2;
      out.energy.incident_w += incident;
      out.energy.absorbed_w += optical.absorbed() * incident;
      reflected_w += (optical.specular + optical.diffuse) * incident;
    }
    if (reflected) add(f, reflected->receivers[r].force);
    if (emission && emission->power_w[r] > 0.0) {
      SrpForce e;
      e.force_N = lambertian_emission_force(emission->power_w[r], face.normal_body);
      e.torque_Nm = (emission->centroid_m[r] - center_of_mass).cross(e.force_N);
      add(f, e);
      add(out.reemission, e);
      out.energy.reemitted_w += emission->power_w[r];
    }
    out.receivers[r] = f;
    out.total.force_N += f.force_N;
    out.total.torque_Nm += f.torque_Nm;
  }
  if (reflected) {
    add(out.total, reflected->elsewhere);
    out.energy.absorbed_w += reflected->absorbed_w;
    out.energy.escaped_w += reflected->escaped_w;
  } else {
    out.energy.escaped_w += reflected_w;
  }
}

Vec3 incident_light_force(double power_w, const Vec3& travel, const Vec3& normal, const OpticalProperties& optical) {
  const double cos = -travel.dot(normal);
  if (!(cos > 0.0) || !(power_w > 0.0)) return Vec3::Zero();
  const double rs = optical.specular;
  const double rd = optical.diffuse;
  return (power_w / kSpeedOfLight_m_s) * ((1.0 - rs) * travel - (2.0 * rs * cos + 2.0 * rd / 3.0) * normal);
}

Vec3 lambertian_emission_force(double power_w, const Vec3& normal) {
  if (!(power_w > 0.0)) return Vec3::Zero();
  return (-2.0 / 3.0) * (power_w / kSpeedOfLight_m_s) * normal;
}

double emission_fraction(const std::vector<Receiver>& receivers, size_t r) {
  const Receiver& own = receivers[r];
  if (own.opposite < 0) return 1.0;
  const Receiver& other = receivers[static_cast<size_t>(own.opposite)];
  const std::optional<double> e_own = own.optical ? own.optical->emissivity : std::nullopt;
  const std::optional<double> e_other = other.optical ? other.optical->emissivity : std::nullopt;
  if (!e_own || !e_other || !(*e_own + *e_other > 0.0)) return 0.5;
  return *e_own / (*e_own + *e_other);
}

void instant_reemission(const std::vector<Receiver>& receivers, const Illumination& illumination,
                        const Vec3& sun_body, double flux_w_m2, const ReflectedSrp* reflections,
                        ThermalEmission& out) {
  UMBRA_CHECK(illumination.faces.size() == receivers.size());
  if (reflections) UMBRA_CHECK_OP(reflections->receivers.size(), ==, receivers.size());
  const size_t n = receivers.size();
  out.power_w.assign(n, 0.0);
  out.centroid_m.assign(n, Vec3::Zero());
  std::vector<Vec3> moment(n, Vec3::Zero());
  const Vec3 sun = unit_sun(sun_body);
  for (size_t r = 0; r < n; ++r) {
    if (!receivers[r].optical) continue;
    const FaceIllumination& face = illumination.faces[r];
    double absorbed = 0.0;
    Vec3 at = Vec3::Zero();
    const double cos = face.normal_body.dot(sun);
    if (cos > 0.0 && face.lit_area_m2 > 0.0) {
      absorbed = receivers[r].optical->absorbed() * flux_w_m2 * cos * face.lit_area_m2;
      at = absorbed * face.lit_centroid_m;
    }
    if (reflections) {
      absorbed += reflections->receivers[r].absorbed_w;
      at += reflections->receivers[r].absorbed_moment_wm;
    }
    if (!(absorbed > 0.0)) continue;
    const Vec3 centroid = at / absorbed;
    const double own = absorbed * emission_fraction(receivers, r);
    out.power_w[r] += own;
    moment[r] += own * centroid;
    const int opposite = receivers[r].opposite;
    if (opposite >= 0 && absorbed - own > 0.0) {
      out.power_w[static_cast<size_t>(opposite)] += absorbed - own;
      moment[static_cast<size_t>(opposite)] += (absorbed - own) * centroid;
    }
  }
  for (size_t r = 0; r < n; ++r) {
    out.centroid_m[r] = out.power_w[r] > 0.0 ? Vec3(moment[r] / out.power_w[r]) : illumination.faces[r].lit_centroid_m;
  }
}

double absorbed_flux_w_m2(const FaceIllumination& face, const OpticalProperties& optical, double flux_w_m2) {
  const double cos = std::cos(face.incidence_rad);
  if (!(cos > 0.0)) return 0.0;
  return optical.absorbed() * flux_w_m2 * cos * face.lit_fraction;
}

}  // namespace umbra
