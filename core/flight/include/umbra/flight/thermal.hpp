#pragma once
// Panel temperature: a thin plate (one temperature through its thickness, no conduction to the
// body) in radiative balance with what reaches its two sides:
//
//   C dT/dt = a_f E_sol,f + e_f E_ir,f + a_b E_sol,b + e_b E_ir,b - P_el / A - (e_f + e_b) sigma T^4
//
// with E_sol the solar-spectrum irradiance (the Sun and the Earth's albedo, shadows included), E_ir
// the Earth's infrared, a the solar absorptances, e the infrared emissivities (which by Kirchhoff's
// law also absorb the Earth's ~255 K emission), C the heat capacity per area and P_el / A the
// electrical power the cells take out. The deep-space background (2.7 K) is left out.
//
// Over a step the inputs are held constant, and the equation is then integrated exactly (no time
// step error, stable and without overshoot for any step length): see step_plate_temperature. The
// temperature is the state a run carries from step to step: the temperature after step k is a
// function of the temperature after step k - 1 and step k's inputs alone, so a resumed run can
// continue from the last temperature it wrote.

#include "umbra/model/radiation_source.hpp"

#include <iosfwd>

namespace umbra {

/// The Stefan-Boltzmann constant [W/(m^2 K^4)]: CODATA 2018, exact since the 2019 SI
/// (2 pi^5 k^4 / (15 h^3 c^2) with k, h and c fixed).
inline constexpr double kStefanBoltzmann_W_m2_K4 = 5.670374419e-8;
/// 0 C [K].
inline constexpr double kZeroCelsius_K = 273.15;

/// A panel's thermal properties. Nothing has a default: an unset field fails check().
struct ThinPlateThermal {
  double absorptance_front = -1;     ///< solar absorptance of the front (cell) side, [0, 1]
  double absorptance_back = -1;      ///< solar absorptance of the back, [0, 1]
  double emissivity_front = -1;      ///< infrared emissivity of the front, [0, 1]
  double emissivity_back = -1;       ///< infrared emissivity of the back, [0, 1]
  double heat_capacity_j_m2_k = 0;   ///< heat capacity per area of the plate [J/(m^2 K)], > 0
  double initial_temperature_k = 0;  ///< at the run's first step [K], > 0
};

/// Throws std::invalid_argument naming the first bad field (its snake_case name): absorptances
/// and emissivities outside [0, 1], e_f + e_b = 0 (nothing could radiate the heat away), a heat
/// capacity or an initial temperature not positive and finite.
void check(const ThinPlateThermal& plate);

/// What reaches the plate over one step, held constant over it [W/m^2 of plate area].
struct PlateHeatInput {
  /// Front side: solar band = direct Sun + albedo; infrared band = the Earth's IR.
  BandIrradiance front;
  BandIrradiance back;         ///< the same on the back
  double electrical_w_m2 = 0;  ///< P_el / A: the electrical power the cells deliver, per plate area
};

/// The heat the plate absorbs per area less the electrical power, Q = a_f E_sol,f + e_f E_ir,f +
/// a_b E_sol,b + e_b E_ir,b - P_el / A [W/m^2], held at >= 0: the cells cannot deliver more power
/// than the plate absorbs (an electrical power above it means inconsistent inputs, e.g. an
/// absorptance below the cells' efficiency), so the excess is not taken out. Non-finite inputs
/// count as 0.
double absorbed_w_m2(const ThinPlateThermal& plate, const PlateHeatInput& in);

/// The temperature at which the plate radiates Q away: (Q / ((e_f + e_b) sigma))^(1/4) [K].
double equilibrium_temperature_k(const ThinPlateThermal& plate, const PlateHeatInput& in);

/// The linearised time constant at temperature T: C / (4 sigma (e_f + e_b) T^3) [s]. Near the
/// equilibrium T_eq, T - T_eq decays as exp(-t / tau(T_eq)).
double thermal_time_constant_s(const ThinPlateThermal& plate, double temperature_k);

/// The plate's temperature after `dt_s` seconds from `temperature_k` under the constant input:
/// the exact solution of the energy balance above (derivation in thermal.cpp). For any step length
/// the result lies between the start and the equilibrium temperature (monotone, no overshoot) and
/// is finite; two steps of dt/2 give one step of dt to rounding. dt_s <= 0 or not finite returns
/// the start temperature. `plate` must pass check(); a start temperature that is not positive and
/// finite gives the equilibrium temperature (0 K with Q = 0).
double step_plate_temperature(const ThinPlateThermal& plate, double temperature_k, const PlateHeatInput& in,
                              double dt_s);

std::ostream& operator<<(std::ostream& os, const ThinPlateThermal& plate);
std::ostream& operator<<(std::ostream& os, const PlateHeatInput& in);

}  // namespace umbra
