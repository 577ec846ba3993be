#pragma once
// Earth radiation pressure (issue 27, item 6): the push of the Earth's albedo and infrared
// (BodyFrameState::earth) on every receiver with optical properties, summed like the SRP (srp.hpp)
// from the solver's per-receiver Earth irradiance (FaceIllumination::earth, the spacecraft's own
// shadows included).
//
// One direction d_i of the source (unit, toward the Earth: its light travels along -d_i) of weight
// w_i per band on a plate of area A, unit normal n on its receiving side, cos_i = n . d_i > 0,
// delivers the power W_i = w_i cos_i A, whose force is incident_light_force(W_i, -d_i, n, optics):
//
//   F_i = (w_i cos_i A / c) [ -(1 - rs) d_i - (2 rs cos_i + 2 rd / 3) n ].
//
// Both bands use the receiver's one set of optical properties, as Knocke, Ries & Tapley (1988) do.
// The solvers give per band E = sum_i w_i cos_i f_i (f_i the side's lit fraction along d_i), not
// the f_i themselves, so the force of a band is the unshadowed sum times E / E_0, E_0 = sum_i w_i
// cos_i: exact when no direction is shadowed (every f_i = 1) or all alike (a receiver hidden whole
// gets 0). A partial shadow that hides some directions only keeps the band's absorbed power exact
// (E A) but spreads it over the unshadowed mix of directions, so the force's direction (and the
// reflected part's share) may be off by up to the angular spread of the directions it hides.
// The force acts at the receiver's area centroid (the Earth's light covers most of a receiver
// alike); the torque is about the centre of mass.

#include "umbra/model/geometry.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/radiation_source.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/srp.hpp"

#include <optional>
#include <vector>

namespace umbra {

/// One step's Earth radiation pressure: per receiver (none without optical properties) and the
/// total, body frame, torques about the centre of mass.
struct EarthRadiationPressure {
  std::vector<std::optional<SrpForce>> receivers;
  SrpForce total;
};

/// The Earth radiation pressure of one step. `illumination` is solved with SolveOptions::faces
/// against `receivers` for a state whose BodyFrameState::earth is `earth_body`; `posed_panels` are
/// the panels at the step's pose (for the panel sides' centroids). Zero everywhere for an empty source.
void earth_radiation_pressure(const std::vector<Receiver>& receivers, const std::vector<Panel>& posed_panels,
                              const Illumination& illumination, const DirectionalSource& earth_body,
                              const Vec3& center_of_mass, EarthRadiationPressure& out);

}  // namespace umbra
