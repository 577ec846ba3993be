#include "umbra/flight/thermal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "support/input_error.hpp"
#include "support/rng.hpp"

// The checks are against answers that do not use the code's exact solution:
//  - the equilibrium of a Sun-normal plate, a S = sigma (e_f + e_b) T^4;
//  - near equilibrium, the linearised decay T - T_eq ~ (T0 - T_eq) exp(-t / tau),
//    tau = C / (4 sigma (e_f + e_b) T_eq^3) (expand T^4 about T_eq);
//  - with no input, the closed form 1 / T^3 = 1 / T0^3 + 3 sigma (e_f + e_b) t / C;
//  - elsewhere, a classical fourth-order Runge-Kutta integration of the balance written here, with
//    steps small enough (0.05 s against time constants of minutes) that its error is below 1e-9 K.

namespace umbra {
namespace {

constexpr double kSigma = 5.670374419e-8;
constexpr double kS = 1361.0;

ThinPlateThermal panel() {
  ThinPlateThermal p;
  p.absorptance_front = 0.91;  // triple-junction cells with cover glass
  p.absorptance_back = 0.5;
  p.emissivity_front = 0.85;
  p.emissivity_back = 0.80;
  p.heat_capacity_j_m2_k = 1500.0;  // ~1.7 kg/m^2 of honeycomb, face sheets and cells
  p.initial_temperature_k = 293.15;
  return p;
}

PlateHeatInput sun_normal(double flux) {
  PlateHeatInput in;
  in.front.solar_w_m2 = flux;
  return in;
}

/// RK4 on C dT/dt = Q - eps sigma T^4 with its own Q.
double rk4(const ThinPlateThermal& p, double t0, const PlateHeatInput& in, double duration, double h = 0.05) {
  const double q =
      std::max(0.0, p.absorptance_front * in.front.solar_w_m2 + p.emissivity_front * in.front.infrared_w_m2 +
                        p.absorptance_back * in.back.solar_w_m2 + p.emissivity_back * in.back.infrared_w_m2 -
                        in.electrical_w_m2);
  const double eps = p.emissivity_front + p.emissivity_back;
  const auto f = [&](double t) { return (q - eps * kSigma * t * t * t * t) / p.heat_capacity_j_m2_k; };
  const int n = static_cast<int>(std::ceil(duration / h));
  const double dt = duration / n;
  double t = t0;
  for (int i = 0; i < n; ++i) {
    const double k1 = f(t), k2 = f(t + 0.5 * dt * k1), k3 = f(t + 0.5 * dt * k2), k4 = f(t + dt * k3);
    t += dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  }
  return t;
}

TEST(ThinPlate, SunNormalPlateReachesTheRadiativeEquilibrium) {
  const ThinPlateThermal p = panel();
  const PlateHeatInput in = sun_normal(kS);
  const double t_eq = std::pow(0.91 * kS / (kSigma * (0.85 + 0.80)), 0.25);  // 339.2 K
  EXPECT_NEAR(equilibrium_temperature_k(p, in), t_eq, 1e-9);
  // 60 s steps for an hour, 35 time constants (tau = 103 s at T_eq), from a cold start.
  double t = 150.0;
  for (int i = 0; i < 60; ++i) t = step_plate_temperature(p, t, in, 60.0);
  EXPECT_NEAR(t, t_eq, 0.5);
  EXPECT_NEAR(t, t_eq, 1e-6);  // exact integration: only rounding is left
}

TEST(ThinPlate, TransientFollowsTheLinearisedTimeConstant) {
  const ThinPlateThermal p = panel();
  const PlateHeatInput in = sun_normal(kS);
  const double t_eq = equilibrium_temperature_k(p, in);
  const double tau = p.heat_capacity_j_m2_k / (4.0 * kSigma * 1.65 * t_eq * t_eq * t_eq);
  EXPECT_NEAR(thermal_time_constant_s(p, t_eq), tau, 1e-9 * tau);
  for (double offset : {0.5, -0.5}) {
    for (double n_tau : {0.5, 1.0, 3.0}) {
      const double want = offset * std::exp(-n_tau);
      const double got = step_plate_temperature(p, t_eq + offset, in, n_tau * tau) - t_eq;
      // Linearisation error: the next term of T^4 about T_eq is 6 T_eq^2 dT^2, relative 1.5 dT / T_eq.
      EXPECT_NEAR(got, want, 2.0 * std::abs(offset) * std::abs(offset) / t_eq) << offset << " K, " << n_tau << " tau";
    }
  }
}

TEST(ThinPlate, NoInputCoolsAsTheInverseCubeLaw) {
  const ThinPlateThermal p = panel();
  const PlateHeatInput dark;
  for (double t0 : {20.0, 300.0, 2000.0}) {
    for (double dt : {1.0, 600.0, 86400.0, 3.15e7}) {
      const double want = 1.0 / std::cbrt(1.0 / (t0 * t0 * t0) + 3.0 * kSigma * 1.65 * dt / p.heat_capacity_j_m2_k);
      EXPECT_NEAR(step_plate_temperature(p, t0, dark, dt), want, 1e-12 * want) << t0 << " " << dt;
    }
  }
}

TEST(ThinPlate, ExactAgainstRungeKuttaWithEveryInput) {
  const ThinPlateThermal p = panel();
  PlateHeatInput in;
  in.front = {600.0, 150.0};  // Sun at an angle plus albedo; Earth IR
  in.back = {120.0, 200.0};   // albedo and IR on the nadir-facing back
  in.electrical_w_m2 = 0.28 * 600.0;
  for (double t0 : {100.0, 250.0, 330.0, 600.0}) {
    for (double dt : {10.0, 300.0, 2000.0}) {
      EXPECT_NEAR(step_plate_temperature(p, t0, in, dt), rk4(p, t0, in, dt), 1e-8) << t0 << " K, " << dt << " s";
    }
  }
  // Eclipse with only the Earth's IR on the back: cooling toward a low equilibrium.
  PlateHeatInput eclipse;
  eclipse.back.infrared_w_m2 = 210.0;
  EXPECT_NEAR(step_plate_temperature(p, 330.0, eclipse, 2100.0), rk4(p, 330.0, eclipse, 2100.0), 1e-8);
  // A tiny input far below the plate: the inverse-cube branch, against RK4.
  PlateHeatInput faint;
  faint.front.infrared_w_m2 = 1e-9;
  EXPECT_NEAR(step_plate_temperature(p, 300.0, faint, 5000.0), rk4(p, 300.0, faint, 5000.0), 1e-8);
}

TEST(ThinPlate, StepsComposeLikeTheExactFlow) {
  // Exact integration: one step of dt and n steps of dt / n agree to rounding, so the row spacing of
  // a run does not change the temperatures it prints at shared instants.
  const ThinPlateThermal p = panel();
  const PlateHeatInput in = sun_normal(900.0);
  for (double t0 : {120.0, 500.0}) {
    const double one = step_plate_temperature(p, t0, in, 3600.0);
    double many = t0;
    for (int i = 0; i < 360; ++i) many = step_plate_temperature(p, many, in, 10.0);
    EXPECT_NEAR(one, many, 1e-9) << t0;
  }
}

TEST(ThinPlate, AnyStepIsStableMonotoneAndFinite) {
  const ThinPlateThermal p = panel();
  test::Rng rng(27);
  double t = 293.15;
  for (int i = 0; i < 20000; ++i) {
    PlateHeatInput in;
    in.front.solar_w_m2 = rng.chance(0.4) ? 0.0 : rng.uniform(0.0, 1800.0);
    in.front.infrared_w_m2 = rng.uniform(0.0, 240.0);
    in.back.solar_w_m2 = rng.uniform(0.0, 400.0);
    in.back.infrared_w_m2 = rng.chance(0.1) ? 0.0 : rng.uniform(0.0, 240.0);
    in.electrical_w_m2 = rng.uniform(0.0, 400.0);
    const double dt = std::exp(rng.uniform(std::log(1e-3), std::log(1e8)));
    const double t_eq = equilibrium_temperature_k(p, in);
    const double next = step_plate_temperature(p, t, in, dt);
    ASSERT_TRUE(std::isfinite(next)) << i;
    ASSERT_GE(next, std::min(t, t_eq)) << i;  // between the start and the equilibrium: no overshoot
    ASSERT_LE(next, std::max(t, t_eq)) << i;
    if (dt > 100.0 * thermal_time_constant_s(p, std::max(t_eq, 1.0))) {
      ASSERT_NEAR(next, t_eq, 1e-6 * t_eq) << i;
    }
    t = next;
  }
  // Degenerate inputs stay finite.
  EXPECT_EQ(step_plate_temperature(p, 300.0, sun_normal(kS), 0.0), 300.0);
  EXPECT_EQ(step_plate_temperature(p, 300.0, sun_normal(kS), -5.0), 300.0);
  EXPECT_EQ(step_plate_temperature(p, 300.0, sun_normal(NAN), 60.0), step_plate_temperature(p, 300.0, {}, 60.0));
  EXPECT_DOUBLE_EQ(step_plate_temperature(p, NAN, sun_normal(kS), 60.0), equilibrium_temperature_k(p, sun_normal(kS)));
  EXPECT_TRUE(std::isfinite(step_plate_temperature(p, 1e-300, sun_normal(1e-300), 1e9)));
  EXPECT_TRUE(std::isfinite(step_plate_temperature(p, 1e6, sun_normal(1e-200), 1e-3)));
}

TEST(ThinPlate, ElectricalPowerCoolsThePlateAndIsCappedByWhatItAbsorbs) {
  const ThinPlateThermal p = panel();
  PlateHeatInput in = sun_normal(kS);
  in.electrical_w_m2 = 0.3 * kS;
  EXPECT_NEAR(equilibrium_temperature_k(p, in), std::pow((0.91 - 0.3) * kS / (kSigma * 1.65), 0.25), 1e-9);
  in.electrical_w_m2 = 2.0 * kS;  // more than absorbed: inconsistent, held at Q = 0
  EXPECT_EQ(absorbed_w_m2(p, in), 0.0);
  EXPECT_EQ(step_plate_temperature(p, 300.0, in, 60.0), step_plate_temperature(p, 300.0, {}, 60.0));
}

TEST(ThinPlate, CheckNamesTheBadField) {
  const auto refuses = [](const std::function<void(ThinPlateThermal&)>& spoil, const char* field) {
    ThinPlateThermal p = panel();
    spoil(p);
    EXPECT_TRUE(test::throws_invalid_argument_naming([&] { check(p); }, field));
  };
  EXPECT_NO_THROW(check(panel()));
  refuses([](ThinPlateThermal& p) { p.absorptance_front = 1.2; }, "absorptance_front");
  refuses([](ThinPlateThermal& p) { p.absorptance_back = -0.1; }, "absorptance_back");
  refuses([](ThinPlateThermal& p) { p.emissivity_front = NAN; }, "emissivity_front");
  refuses([](ThinPlateThermal& p) { p.emissivity_back = 2; }, "emissivity_back");
  refuses([](ThinPlateThermal& p) { p.emissivity_front = p.emissivity_back = 0; },
          "emissivity_front + emissivity_back");
  refuses([](ThinPlateThermal& p) { p.heat_capacity_j_m2_k = 0; }, "heat_capacity_j_m2_k");
  refuses([](ThinPlateThermal& p) { p.initial_temperature_k = -3; }, "initial_temperature_k");
  EXPECT_THROW(check(ThinPlateThermal{}), std::invalid_argument);  // nothing defaults
}

}  // namespace
}  // namespace umbra
