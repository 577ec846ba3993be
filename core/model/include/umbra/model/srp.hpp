#pragma once
// Solar radiation pressure from the exact lit areas: each receiver is a flat plate with its lit
// area at its lit centroid (Montenbruck & Gill, Satellite Orbits, sec. 3.4: one reflection, diffuse
// reflection Lambertian; no multiple reflections between surfaces, no thermal re-emission).

#include "umbra/model/geometry.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"

#include <optional>
#include <vector>

namespace umbra {

/// Speed of light [m/s] (exact, SI).
inline constexpr double kSpeedOfLight_m_s = 299792458.0;

struct SrpForce {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
};

/// A flat lit area A with unit normal n on its receiving side and the unit Sun direction s,
/// cos = n . s > 0, under radiation pressure P = flux / c [Pa]:
///   F = -P A cos [ (1 - rs) s + (2 rs cos + 2 rd / 3) n ],
/// applied at `centroid`, torque (centroid - center_of_mass) x F. Zero when cos <= 0 or A <= 0.
SrpForce flat_plate_srp(double lit_area_m2, const Vec3& normal, const Vec3& sun, const Vec3& centroid,
                        const OpticalProperties& optical, double pressure_pa, const Vec3& center_of_mass);

/// One step's SRP of a spacecraft: per receiver (none for a receiver without optical properties)
/// and the total over them, in the body frame, from an Illumination solved with SolveOptions::faces
/// (lit areas already carry the Earth's penumbra). `pressure_pa` is flux / c at the spacecraft.
struct SpacecraftSrp {
  std::vector<std::optional<SrpForce>> receivers;
  SrpForce total;
};
void spacecraft_srp(const std::vector<Receiver>& receivers, const Illumination& illumination, const Vec3& sun_body,
                    double pressure_pa, const Vec3& center_of_mass, SpacecraftSrp& out);

/// Absorbed power per unit of a receiver's area [W/m^2]: (1 - rs - rd) flux cos(incidence) times
/// its lit fraction (0 when the Sun is behind it).
double absorbed_flux_w_m2(const FaceIllumination& face, const OpticalProperties& optical, double flux_w_m2);

}  // namespace umbra
