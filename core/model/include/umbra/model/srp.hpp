#pragma once
// Solar radiation pressure from the exact lit areas: each receiver is a flat plate with its lit
// area at its lit centroid (Montenbruck & Gill, Satellite Orbits, sec. 3.4, diffuse reflection
// Lambertian). Two additions, both optional per step: the light the surfaces reflect onto each
// other (bounces 2..N, traced by umbra::raytrace's ReflectionTracer into a ReflectedSrp), and the
// recoil of thermal emission (ThermalEmission: instant re-emission of the absorbed power, or later
// a temperature's eps sigma T^4 per side).

#include "umbra/model/geometry.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace umbra {

/// Speed of light [m/s] (exact, SI).
inline constexpr double kSpeedOfLight_m_s = 299792458.0;

struct SrpForce {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
};

/// "none" | "instant" (the scenario's srp.reemission); nullopt for anything else.
std::string_view to_string(Reemission reemission);
std::optional<Reemission> parse_reemission(std::string_view name);

/// A flat lit area A with unit normal n on its receiving side and the unit Sun direction s,
/// cos = n . s > 0, under radiation pressure P = flux / c [Pa]:
///   F = -P A cos [ (1 - rs) s + (2 rs cos + 2 rd / 3) n ],
/// applied at `centroid`, torque (centroid - center_of_mass) x F. Zero when cos <= 0 or A <= 0.
SrpForce flat_plate_srp(double lit_area_m2, const Vec3& normal, const Vec3& sun, const Vec3& centroid,
                        const OpticalProperties& optical, double pressure_pa, const Vec3& center_of_mass);

/// The force on a surface of light of power `power_w` [W] that arrives travelling along the unit
/// direction d on its receiving side (unit normal n, cos = -d . n > 0): the absorbed part pushes
/// along d, the specular part leaves along the mirror direction d + 2 cos n, the diffuse part
/// leaves Lambertian, whose mean direction cosine is 2/3:
///   F = (W / c) [ (1 - rs) d - (2 rs cos + 2 rd / 3) n ].
/// flat_plate_srp is the case d = -s, W = P c A cos. Zero when cos <= 0 or W <= 0.
Vec3 incident_light_force(double power_w, const Vec3& travel, const Vec3& normal, const OpticalProperties& optical);

/// The recoil of `power_w` [W] radiated by a Lambertian emitter out of the side whose outward unit
/// normal is n: the emitted momentum's mean direction cosine is 2/3 (the integral of cos^2 over
/// the hemisphere against that of cos), so F = -(2/3) (W / c) n.
Vec3 lambertian_emission_force(double power_w, const Vec3& normal);

/// Light that the spacecraft's surfaces reflect onto each other, bounces 2..N of one step, as the
/// reflection tracer (umbra::raytrace, reflection_tracer.hpp) found it. The first reflection
/// itself and its recoil are the flat-plate force of the receiver it leaves; this is what that
/// light does where it lands: per receiver (receivers() order) the force and torque (about the
/// centre of mass) of the light it receives, the recoil of its reflecting that light included,
/// and the power it absorbs of it with that power's first moment (for re-emission).
struct ReflectedSrp {
  struct Received {
    SrpForce force;
    double absorbed_w = 0.0;
    Vec3 absorbed_moment_wm = Vec3::Zero();  ///< sum of absorbed power x where [W m], body frame
  };
  std::vector<Received> receivers;
  /// The same on surfaces that are no receiver (a part of more than kMaxFaceGroupsPerPart facet
  /// orientations, the back of an open one-sided mesh, where light is absorbed): in the total only.
  SrpForce elsewhere;
  double reflected_w = 0.0;  ///< the first reflection's power, which the trace starts from [W]
  double absorbed_w = 0.0;   ///< of it, absorbed on the way, by any surface [W]
  double escaped_w = 0.0;    ///< of it, gone: rays that left, and what the N-th bounce reflects [W]
  long long rays = 0;        ///< rays traced (bounces 2..N)
  long long source_rays = 0; ///< Sun rays that found which of the sources' points are lit
};

/// Thermal emission of one step, per receiver (receivers() order): the power radiated out of its
/// receiving side [W] and where it leaves from (body frame) [m]. A plate's two sides are two
/// receivers (a panel's front and back, a two-sided part's face and its :back), so a temperature
/// model fills it with eps_side sigma T^4 A per side; instant_reemission fills it from the step's
/// absorbed power.
struct ThermalEmission {
  std::vector<double> power_w;
  std::vector<Vec3> centroid_m;
};

/// Of the power a receiver absorbs, the fraction its surface re-emits out of the receiver's own
/// side: with an opposite side (Receiver::opposite), eps_own / (eps_own + eps_opposite), 1/2 when
/// neither side states an emissivity (a two-sided part's one set of properties); 1 for a face of a
/// closed part, whose inside does not see space.
double emission_fraction(const std::vector<Receiver>& receivers, size_t r);

/// Instant re-emission (tudat's instantaneous reradiation, extended to two sides): each receiver's
/// absorbed power, (1 - rs - rd) flux cos A_lit at its lit centroid plus what it absorbs of the
/// reflected light (at that power's centroid), leaves at once out of its own side and its opposite
/// side by emission_fraction, from the absorbing centroid. `flux_w_m2` is the flux at the
/// spacecraft; `reflections` may be null.
void instant_reemission(const std::vector<Receiver>& receivers, const Illumination& illumination,
                        const Vec3& sun_body, double flux_w_m2, const ReflectedSrp* reflections,
                        ThermalEmission& out);

/// Where the step's light goes [W]: incident = sum of flux cos A_lit over the receivers with optical
/// properties = absorbed (by every surface, first bounce and later) + escaped (reflected light that
/// left). reemitted: what thermal emission radiates.
struct SrpEnergy {
  double incident_w = 0.0;
  double absorbed_w = 0.0;
  double escaped_w = 0.0;
  double reemitted_w = 0.0;
};

/// One step's SRP of a spacecraft: per receiver (none for a receiver without optical properties)
/// and the total over them, in the body frame, from an Illumination solved with SolveOptions::faces
/// (lit areas already carry the Earth's penumbra). `pressure_pa` is flux / c at the spacecraft.
/// A receiver's force is everything that acts on it: its direct light, the reflected light it
/// receives, its thermal emission; `reemission` is the part of the total that emission makes.
struct SpacecraftSrp {
  std::vector<std::optional<SrpForce>> receivers;
  SrpForce total;
  SrpForce reemission;
  SrpEnergy energy;
};
void spacecraft_srp(const std::vector<Receiver>& receivers, const Illumination& illumination, const Vec3& sun_body,
                    double pressure_pa, const Vec3& center_of_mass, SpacecraftSrp& out);

/// What a step adds to the direct light; either may be null.
struct SrpAdditions {
  const ReflectedSrp* reflections = nullptr;  ///< one entry per receiver
  const ThermalEmission* emission = nullptr;  ///< one entry per receiver
};
/// The same with the additions; with none it is the call above, to the bit.
void spacecraft_srp(const std::vector<Receiver>& receivers, const Illumination& illumination, const Vec3& sun_body,
                    double pressure_pa, const Vec3& center_of_mass, const SrpAdditions& additions,
                    SpacecraftSrp& out);

/// Absorbed power per unit of a receiver's area [W/m^2]: (1 - rs - rd) flux cos(incidence) times
/// its lit fraction (0 when the Sun is behind it).
double absorbed_flux_w_m2(const FaceIllumination& face, const OpticalProperties& optical, double flux_w_m2);

}  // namespace umbra
