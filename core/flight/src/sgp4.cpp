// SGP4 / SDP4 after Vallado, Crawford, Hujsak and Kelso, "Revisiting Spacetrack Report #3",
// AIAA 2006-6753 (2006), itself a revision of Hoots and Roehrich, "Spacetrack Report No. 3" (1980).
// Written from the equations of those reports; the variable names follow the paper's (and so the
// report's) so that each line can be checked against it. Section references below are to the
// 2006 paper ("2006") and to Spacetrack Report #3 ("STR#3", sections 6 SGP4, 10 SDP4, 12 DEEP).
//
// Units inside: Earth radii, minutes, radians (the paper's canonical units, XKE = sqrt(GM) in
// er^1.5/min); the output is scaled to km and km/s.

#include "umbra/flight/sgp4.hpp"

#include <erfa.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kX2o3 = 2.0 / 3.0;
constexpr double kRe = Wgs72::kRadius_km;
constexpr double kJ2 = Wgs72::kJ2;
constexpr double kJ4 = Wgs72::kJ4;
constexpr double kJ3oJ2 = Wgs72::kJ3 / Wgs72::kJ2;
// XKE = sqrt(GM / Re^3) in 1/min (STR#3 sec. 6: "ke"): 60 / sqrt(Re^3 / GM).
const double kXke = 60.0 / std::sqrt(kRe * kRe * kRe / Wgs72::kMu_km3s2);
// Canonical velocity unit: Re * XKE / 60 [km/s].
const double kVkmPerSec = kRe * kXke / 60.0;
// The "small divisor" guard for 1 + cos i near zero (2006, sgp4init: temp4 = 1.5e-12).
constexpr double kSmallDivisor = 1.5e-12;

// Greenwich mean sidereal time, IAU 1982 (2006 paper's gstime; Vallado, "Fundamentals", eq. 3-47),
// from a UT1 Julian date (SGP4 takes UTC for UT1).
double gstime(double jdut1) {
  const double tut1 = (jdut1 - 2451545.0) / 36525.0;
  double temp = -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 + (876600.0 * 3600.0 + 8640184.812866) * tut1 +
                67310.54841;                               // seconds of time
  temp = std::fmod(temp * (kPi / 180.0) / 240.0, kTwoPi);  // 240 s of time per degree
  return temp < 0.0 ? temp + kTwoPi : temp;
}

// The lunar-solar periodic coefficients and the values dscom shares with dsinit (2006, dscom;
// STR#3 sec. 12, DEEP initialisation). Kept in one struct so the two steps read as in the paper.
struct DsCom {
  double snodm, cnodm, sinim, cosim, sinomm, cosomm, day, e3, ee2, em, emsq, gam, rtemsq;
  double se2, se3, sgh2, sgh3, sgh4, sh2, sh3, si2, si3, sl2, sl3, sl4;
  double s1, s2, s3, s4, s5, s6, s7, ss1, ss2, ss3, ss4, ss5, ss6, ss7;
  double sz1, sz2, sz3, sz11, sz12, sz13, sz21, sz22, sz23, sz31, sz32, sz33;
  double xgh2, xgh3, xgh4, xh2, xh3, xi2, xi3, xl2, xl3, xl4, nm;
  double z1, z2, z3, z11, z12, z13, z21, z22, z23, z31, z32, z33, zmol, zmos;
};

// Solar and lunar perturbation coefficients (2006, dscom). The Sun's and the Moon's orbits are
// fixed ellipses (eccentricities zes, zel) with mean motions zns, znl [rad/min]; c1ss, c1l are the
// third-body strength factors. day counts from 1900 Jan 0.5 (epoch + 18261.5).
DsCom dscom(double epoch, double ep, double argpp, double tc, double inclp, double nodep, double np) {
  constexpr double zes = 0.01675, zel = 0.05490, c1ss = 2.9864797e-6, c1l = 4.7968065e-7;
  constexpr double zsinis = 0.39785416, zcosis = 0.91744867, zcosgs = 0.1945905, zsings = -0.98088458;
  DsCom d{};
  d.nm = np;
  d.em = ep;
  d.snodm = std::sin(nodep);
  d.cnodm = std::cos(nodep);
  d.sinomm = std::sin(argpp);
  d.cosomm = std::cos(argpp);
  d.sinim = std::sin(inclp);
  d.cosim = std::cos(inclp);
  d.emsq = d.em * d.em;
  const double betasq = 1.0 - d.emsq;
  d.rtemsq = std::sqrt(betasq);

  // The Moon's node and its orientation relative to the ecliptic (STR#3 sec. 12).
  d.day = epoch + 18261.5 + tc / 1440.0;
  const double xnodce = std::fmod(4.5236020 - 9.2422029e-4 * d.day, kTwoPi);
  const double stem = std::sin(xnodce), ctem = std::cos(xnodce);
  const double zcosil = 0.91375164 - 0.03568096 * ctem;
  const double zsinil = std::sqrt(1.0 - zcosil * zcosil);
  const double zsinhl = 0.089683511 * stem / zsinil;
  const double zcoshl = std::sqrt(1.0 - zsinhl * zsinhl);
  d.gam = 5.8351514 + 0.0019443680 * d.day;
  double zx = 0.39785416 * stem / zsinil;
  const double zy = zcoshl * ctem + 0.91744867 * zsinhl * stem;
  zx = std::atan2(zx, zy);
  zx = d.gam + zx - xnodce;
  const double zcosgl = std::cos(zx), zsingl = std::sin(zx);

  // Pass 1: the Sun; pass 2: the Moon. Same algebra with the body's orientation angles.
  double zcosg = zcosgs, zsing = zsings, zcosi = zcosis, zsini = zsinis;
  double zcosh = d.cnodm, zsinh = d.snodm, cc = c1ss;
  const double xnoi = 1.0 / d.nm;
  for (int pass = 1; pass <= 2; ++pass) {
    const double a1 = zcosg * zcosh + zsing * zcosi * zsinh;
    const double a3 = -zsing * zcosh + zcosg * zcosi * zsinh;
    const double a7 = -zcosg * zsinh + zsing * zcosi * zcosh;
    const double a8 = zsing * zsini;
    const double a9 = zsing * zsinh + zcosg * zcosi * zcosh;
    const double a10 = zcosg * zsini;
    const double a2 = d.cosim * a7 + d.sinim * a8;
    const double a4 = d.cosim * a9 + d.sinim * a10;
    const double a5 = -d.sinim * a7 + d.cosim * a8;
    const double a6 = -d.sinim * a9 + d.cosim * a10;

    const double x1 = a1 * d.cosomm + a2 * d.sinomm;
    const double x2 = a3 * d.cosomm + a4 * d.sinomm;
    const double x3 = -a1 * d.sinomm + a2 * d.cosomm;
    const double x4 = -a3 * d.sinomm + a4 * d.cosomm;
    const double x5 = a5 * d.sinomm;
    const double x6 = a6 * d.sinomm;
    const double x7 = a5 * d.cosomm;
    const double x8 = a6 * d.cosomm;

    d.z31 = 12.0 * x1 * x1 - 3.0 * x3 * x3;
    d.z32 = 24.0 * x1 * x2 - 6.0 * x3 * x4;
    d.z33 = 12.0 * x2 * x2 - 3.0 * x4 * x4;
    d.z1 = 3.0 * (a1 * a1 + a2 * a2) + d.z31 * d.emsq;
    d.z2 = 6.0 * (a1 * a3 + a2 * a4) + d.z32 * d.emsq;
    d.z3 = 3.0 * (a3 * a3 + a4 * a4) + d.z33 * d.emsq;
    d.z11 = -6.0 * a1 * a5 + d.emsq * (-24.0 * x1 * x7 - 6.0 * x3 * x5);
    d.z12 = -6.0 * (a1 * a6 + a3 * a5) + d.emsq * (-24.0 * (x2 * x7 + x1 * x8) - 6.0 * (x3 * x6 + x4 * x5));
    d.z13 = -6.0 * a3 * a6 + d.emsq * (-24.0 * x2 * x8 - 6.0 * x4 * x6);
    d.z21 = 6.0 * a2 * a5 + d.emsq * (24.0 * x1 * x5 - 6.0 * x3 * x7);
    d.z22 = 6.0 * (a4 * a5 + a2 * a6) + d.emsq * (24.0 * (x2 * x5 + x1 * x6) - 6.0 * (x4 * x7 + x3 * x8));
    d.z23 = 6.0 * a4 * a6 + d.emsq * (24.0 * x2 * x6 - 6.0 * x4 * x8);
    d.z1 = d.z1 + d.z1 + betasq * d.z31;
    d.z2 = d.z2 + d.z2 + betasq * d.z32;
    d.z3 = d.z3 + d.z3 + betasq * d.z33;
    d.s3 = cc * xnoi;
    d.s2 = -0.5 * d.s3 / d.rtemsq;
    d.s4 = d.s3 * d.rtemsq;
    d.s1 = -15.0 * d.em * d.s4;
    d.s5 = x1 * x3 + x2 * x4;
    d.s6 = x2 * x3 + x1 * x4;
    d.s7 = x2 * x4 - x1 * x3;

    if (pass == 1) {
      d.ss1 = d.s1;
      d.ss2 = d.s2;
      d.ss3 = d.s3;
      d.ss4 = d.s4;
      d.ss5 = d.s5;
      d.ss6 = d.s6;
      d.ss7 = d.s7;
      d.sz1 = d.z1;
      d.sz2 = d.z2;
      d.sz3 = d.z3;
      d.sz11 = d.z11;
      d.sz12 = d.z12;
      d.sz13 = d.z13;
      d.sz21 = d.z21;
      d.sz22 = d.z22;
      d.sz23 = d.z23;
      d.sz31 = d.z31;
      d.sz32 = d.z32;
      d.sz33 = d.z33;
      zcosg = zcosgl;
      zsing = zsingl;
      zcosi = zcosil;
      zsini = zsinil;
      zcosh = zcoshl * d.cnodm + zsinhl * d.snodm;
      zsinh = d.snodm * zcoshl - d.cnodm * zsinhl;
      cc = c1l;
    }
  }
  d.zmol = std::fmod(4.7199672 + 0.22997150 * d.day - d.gam, kTwoPi);
  d.zmos = std::fmod(6.2565837 + 0.017201977 * d.day, kTwoPi);

  // Solar periodic coefficients.
  d.se2 = 2.0 * d.ss1 * d.ss6;
  d.se3 = 2.0 * d.ss1 * d.ss7;
  d.si2 = 2.0 * d.ss2 * d.sz12;
  d.si3 = 2.0 * d.ss2 * (d.sz13 - d.sz11);
  d.sl2 = -2.0 * d.ss3 * d.sz2;
  d.sl3 = -2.0 * d.ss3 * (d.sz3 - d.sz1);
  d.sl4 = -2.0 * d.ss3 * (-21.0 - 9.0 * d.emsq) * zes;
  d.sgh2 = 2.0 * d.ss4 * d.sz32;
  d.sgh3 = 2.0 * d.ss4 * (d.sz33 - d.sz31);
  d.sgh4 = -18.0 * d.ss4 * zes;
  d.sh2 = -2.0 * d.ss2 * d.sz22;
  d.sh3 = -2.0 * d.ss2 * (d.sz23 - d.sz21);
  // Lunar periodic coefficients.
  d.ee2 = 2.0 * d.s1 * d.s6;
  d.e3 = 2.0 * d.s1 * d.s7;
  d.xi2 = 2.0 * d.s2 * d.z12;
  d.xi3 = 2.0 * d.s2 * (d.z13 - d.z11);
  d.xl2 = -2.0 * d.s3 * d.z2;
  d.xl3 = -2.0 * d.s3 * (d.z3 - d.z1);
  d.xl4 = -2.0 * d.s3 * (-21.0 - 9.0 * d.emsq) * zel;
  d.xgh2 = 2.0 * d.s4 * d.z32;
  d.xgh3 = 2.0 * d.s4 * (d.z33 - d.z31);
  d.xgh4 = -18.0 * d.s4 * zel;
  d.xh2 = -2.0 * d.s2 * d.z22;
  d.xh3 = -2.0 * d.s2 * (d.z23 - d.z21);
  return d;
}

}  // namespace

std::string describe(Sgp4Status status) {
  switch (status) {
    case Sgp4Status::ok: return "ok";
    case Sgp4Status::mean_eccentricity: return "mean eccentricity is outside [-0.001, 1) (error 1)";
    case Sgp4Status::mean_motion: return "mean motion is not positive (error 2)";
    case Sgp4Status::perturbed_eccentricity: return "perturbed eccentricity is outside [0, 1] (error 3)";
    case Sgp4Status::semi_latus_rectum: return "semi-latus rectum is negative (error 4)";
    case Sgp4Status::decayed: return "satellite has decayed: orbit radius below one Earth radius (error 6)";
  }
  return "unknown SGP4 status";
}

std::ostream& operator<<(std::ostream& os, Sgp4Status status) { return os << describe(status); }

// Initialisation (2006, initl and sgp4init; STR#3 sec. 6 and 10).
Sgp4::Sgp4(const TleElements& tle, Sgp4Mode mode) : mode_(mode) {
  constexpr double kXpdotp = 1440.0 / kTwoPi;  // rev/day per rad/min
  bstar_ = tle.bstar_per_er;
  ecco_ = tle.eccentricity;
  argpo_ = tle.arg_perigee_deg * kDegToRad;
  inclo_ = tle.inclination_deg * kDegToRad;
  mo_ = tle.mean_anomaly_deg * kDegToRad;
  nodeo_ = tle.raan_deg * kDegToRad;
  const double no_kozai = tle.mean_motion_rev_day / kXpdotp;
  const double epoch = tle.epoch_days_since_1950;

  // initl: recover the Brouwer mean motion and semi-major axis from the Kozai mean motion of the
  // TLE (STR#3 sec. 6, the a1, delta1, a0, delta0 sequence).
  const double eccsq = ecco_ * ecco_;
  const double omeosq = 1.0 - eccsq;
  const double rteosq = std::sqrt(omeosq);
  const double cosio = std::cos(inclo_);
  const double cosio2 = cosio * cosio;
  const double ak = std::pow(kXke / no_kozai, kX2o3);
  const double d1 = 0.75 * kJ2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
  double del = d1 / (ak * ak);
  const double adel = ak * (1.0 - del * del - del * (1.0 / 3.0 + 134.0 * del * del / 81.0));
  del = d1 / (adel * adel);
  no_unkozai_ = no_kozai / (1.0 + del);
  const double ao = std::pow(kXke / no_unkozai_, kX2o3);
  const double sinio = std::sin(inclo_);
  const double po = ao * omeosq;
  const double con42 = 1.0 - 5.0 * cosio2;
  con41_ = -con42 - cosio2 - cosio2;
  const double posq = po * po;
  const double rp = ao * (1.0 - ecco_);
  if (mode_ == Sgp4Mode::afspc) {
    // The operational code's sidereal time from 1970 (2006, initl, opsmode 'a').
    const double ts70 = epoch - 7305.0;
    const double ds70 = std::floor(ts70 + 1.0e-8);
    const double tfrac = ts70 - ds70;
    constexpr double c1 = 1.72027916940703639e-2, thgr70 = 1.7321343856509374, fk5r = 5.07551419432269442e-15;
    const double c1p2p = c1 + kTwoPi;
    gsto_ = std::fmod(thgr70 + c1 * ds70 + c1p2p * tfrac + ts70 * ts70 * fk5r, kTwoPi);
    if (gsto_ < 0.0) gsto_ += kTwoPi;
  } else {
    gsto_ = gstime(epoch + 2433281.5);
  }

  // sgp4init: drag and secular coefficients. The atmosphere's density parameter s (ss) and
  // (q0 - s)^4 (qzms2t) are the STR#3 values for a 78 km / 120 km fit, lowered for low perigees.
  const double ss = 78.0 / kRe + 1.0;
  const double qzms2t = std::pow((120.0 - 78.0) / kRe, 4);
  isimp_ = rp < (220.0 / kRe + 1.0);
  double sfour = ss, qzms24 = qzms2t;
  const double perige = (rp - 1.0) * kRe;
  if (perige < 156.0) {
    sfour = perige - 78.0;
    if (perige < 98.0) sfour = 20.0;
    qzms24 = std::pow((120.0 - sfour) / kRe, 4);
    sfour = sfour / kRe + 1.0;
  }
  const double pinvsq = 1.0 / posq;
  const double tsi = 1.0 / (ao - sfour);
  eta_ = ao * ecco_ * tsi;
  const double etasq = eta_ * eta_;
  const double eeta = ecco_ * eta_;
  const double psisq = std::fabs(1.0 - etasq);
  const double coef = qzms24 * std::pow(tsi, 4);
  const double coef1 = coef / std::pow(psisq, 3.5);
  const double cc2 = coef1 * no_unkozai_ *
                     (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq)) +
                      0.375 * kJ2 * tsi / psisq * con41_ * (8.0 + 3.0 * etasq * (8.0 + etasq)));
  cc1_ = bstar_ * cc2;
  double cc3 = 0.0;
  if (ecco_ > 1.0e-4) cc3 = -2.0 * coef * tsi * kJ3oJ2 * no_unkozai_ * sinio / ecco_;
  x1mth2_ = 1.0 - cosio2;
  cc4_ = 2.0 * no_unkozai_ * coef1 * ao * omeosq *
         (eta_ * (2.0 + 0.5 * etasq) + ecco_ * (0.5 + 2.0 * etasq) -
          kJ2 * tsi / (ao * psisq) *
              (-3.0 * con41_ * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta)) +
               0.75 * x1mth2_ * (2.0 * etasq - eeta * (1.0 + etasq)) * std::cos(2.0 * argpo_)));
  cc5_ = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);
  const double cosio4 = cosio2 * cosio2;
  const double temp1 = 1.5 * kJ2 * pinvsq * no_unkozai_;
  const double temp2 = 0.5 * temp1 * kJ2 * pinvsq;
  const double temp3 = -0.46875 * kJ4 * pinvsq * pinvsq * no_unkozai_;
  // Secular rates of M, argument of perigee and node from J2 (to second order) and J4.
  mdot_ =
      no_unkozai_ + 0.5 * temp1 * rteosq * con41_ + 0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
  argpdot_ = -0.5 * temp1 * con42 + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4) +
             temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4);
  const double xhdot1 = -temp1 * cosio;
  nodedot_ = xhdot1 + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) * cosio;
  omgcof_ = bstar_ * cc3 * std::cos(argpo_);
  xmcof_ = 0.0;
  if (ecco_ > 1.0e-4) xmcof_ = -kX2o3 * coef * bstar_ / eeta;
  nodecf_ = 3.5 * omeosq * xhdot1 * cc1_;
  t2cof_ = 1.5 * cc1_;
  // 1 + cos i -> 0 for i -> 180 deg: the paper divides by a small constant instead of by zero.
  const double den = std::fabs(cosio + 1.0) > kSmallDivisor ? 1.0 + cosio : kSmallDivisor;
  xlcof_ = -0.25 * kJ3oJ2 * sinio * (3.0 + 5.0 * cosio) / den;
  aycof_ = -0.5 * kJ3oJ2 * sinio;
  delmo_ = std::pow(1.0 + eta_ * std::cos(mo_), 3);
  sinmao_ = std::sin(mo_);
  x7thm1_ = 7.0 * cosio2 - 1.0;

  // Deep space: a period of 225 minutes or more (STR#3 sec. 10; 2006, sgp4init).
  if (kTwoPi / no_unkozai_ >= 225.0) {
    deep_space_ = true;
    isimp_ = true;
    init_deep_space(epoch, ecco_, inclo_, nodeo_, argpo_, mo_);
  }

  if (!isimp_) {
    const double cc1sq = cc1_ * cc1_;
    d2_ = 4.0 * ao * tsi * cc1sq;
    const double temp = d2_ * tsi * cc1_ / 3.0;
    d3_ = (17.0 * ao + sfour) * temp;
    d4_ = 0.5 * temp * ao * tsi * (221.0 * ao + 31.0 * sfour) * cc1_;
    t3cof_ = d2_ + 2.0 * cc1sq;
    t4cof_ = 0.25 * (3.0 * d3_ + cc1_ * (12.0 * d2_ + 10.0 * cc1sq));
    t5cof_ = 0.2 * (3.0 * d4_ + 12.0 * cc1_ * d3_ + 6.0 * d2_ * d2_ + 15.0 * cc1sq * (2.0 * d2_ + cc1sq));
  }
  epoch_status_ = propagate(0.0).status;
}

// Deep-space initialisation: dscom (coefficients), then dsinit (secular rates, resonances).
// The paper's dpper call at this point (init = 'y') changes no element, so it is not repeated.
void Sgp4::init_deep_space(double epoch, double& ecco, double& inclo, double& nodeo, double& argpo, double& mo) {
  const DsCom d = dscom(epoch, ecco, argpo, 0.0, inclo, nodeo, no_unkozai_);
  e3_ = d.e3;
  ee2_ = d.ee2;
  se2_ = d.se2;
  se3_ = d.se3;
  sgh2_ = d.sgh2;
  sgh3_ = d.sgh3;
  sgh4_ = d.sgh4;
  sh2_ = d.sh2;
  sh3_ = d.sh3;
  si2_ = d.si2;
  si3_ = d.si3;
  sl2_ = d.sl2;
  sl3_ = d.sl3;
  sl4_ = d.sl4;
  xgh2_ = d.xgh2;
  xgh3_ = d.xgh3;
  xgh4_ = d.xgh4;
  xh2_ = d.xh2;
  xh3_ = d.xh3;
  xi2_ = d.xi2;
  xi3_ = d.xi3;
  xl2_ = d.xl2;
  xl3_ = d.xl3;
  xl4_ = d.xl4;
  zmol_ = d.zmol;
  zmos_ = d.zmos;

  // dsinit (2006; STR#3 sec. 12): resonance class from the mean motion [rad/min]:
  //  24 h (synchronous) for 0.0034906585 < n < 0.0052359877 (periods of ~20 to ~30 h);
  //  12 h for 8.26e-3 <= n <= 9.24e-3 with e >= 0.5 (Molniya-like).
  constexpr double q22 = 1.7891679e-6, q31 = 2.1460748e-6, q33 = 2.2123015e-7;
  constexpr double root22 = 1.7891679e-6, root44 = 7.3636953e-9, root54 = 2.1765803e-9;
  constexpr double rptim = 4.37526908801129966e-3;  // Earth rotation rate [rad/min]
  constexpr double root32 = 3.7393792e-7, root52 = 1.1428639e-7;
  constexpr double znl = 1.5835218e-4, zns = 1.19459e-5;
  const double nm = d.nm;
  double em = d.em;
  const double cosim = d.cosim, sinim = d.sinim;
  double emsq = d.emsq;
  const double inclm = inclo;
  const double eccsq = ecco * ecco;

  irez_ = Sgp4Resonance::none;
  if (nm < 0.0052359877 && nm > 0.0034906585) irez_ = Sgp4Resonance::synchronous_24h;
  if (nm >= 8.26e-3 && nm <= 9.24e-3 && em >= 0.5) irez_ = Sgp4Resonance::half_day_12h;

  // Solar secular rates.
  const double ses = d.ss1 * zns * d.ss5;
  const double sis = d.ss2 * zns * (d.sz11 + d.sz13);
  const double sls = -zns * d.ss3 * (d.sz1 + d.sz3 - 14.0 - 6.0 * emsq);
  const double sghs = d.ss4 * zns * (d.sz31 + d.sz33 - 6.0);
  double shs = -zns * d.ss2 * (d.sz21 + d.sz23);
  // Near-equatorial orbits (i < 3 deg or > 177 deg): no node rate from the third bodies.
  if (inclm < 5.2359877e-2 || inclm > kPi - 5.2359877e-2) shs = 0.0;
  if (sinim != 0.0) shs = shs / sinim;
  const double sgs = sghs - cosim * shs;
  // Lunar secular rates, added.
  dedt_ = ses + d.s1 * znl * d.s5;
  didt_ = sis + d.s2 * znl * (d.z11 + d.z13);
  dmdt_ = sls - znl * d.s3 * (d.z1 + d.z3 - 14.0 - 6.0 * emsq);
  const double sghl = d.s4 * znl * (d.z31 + d.z33 - 6.0);
  double shll = -znl * d.s2 * (d.z21 + d.z23);
  if (inclm < 5.2359877e-2 || inclm > kPi - 5.2359877e-2) shll = 0.0;
  domdt_ = sgs + sghl;
  dnodt_ = shs;
  if (sinim != 0.0) {
    domdt_ = domdt_ - cosim / sinim * shll;
    dnodt_ = dnodt_ + shll / sinim;
  }

  const double theta = std::fmod(gsto_, kTwoPi);  // tc = 0 at initialisation
  if (irez_ == Sgp4Resonance::none) return;
  const double aonv = std::pow(nm / kXke, kX2o3);

  if (irez_ == Sgp4Resonance::half_day_12h) {
    // 12 h resonance: the tesseral terms (2,2), (3,2), (4,4), (5,2), (5,4) with the eccentricity
    // functions G as polynomial fits in e (STR#3 sec. 12; 2006 dsinit). Evaluated with the epoch
    // eccentricity, as the paper does.
    const double cosisq = cosim * cosim;
    const double emo = em, emsqo = emsq;
    em = ecco;
    emsq = eccsq;
    const double eoc = em * emsq;
    const double g201 = -0.306 - (em - 0.64) * 0.440;
    double g211, g310, g322, g410, g422, g520, g521, g532, g533;
    if (em <= 0.65) {
      g211 = 3.616 - 13.2470 * em + 16.2900 * emsq;
      g310 = -19.302 + 117.3900 * em - 228.4190 * emsq + 156.5910 * eoc;
      g322 = -18.9068 + 109.7927 * em - 214.6334 * emsq + 146.5816 * eoc;
      g410 = -41.122 + 242.6940 * em - 471.0940 * emsq + 313.9530 * eoc;
      g422 = -146.407 + 841.8800 * em - 1629.014 * emsq + 1083.4350 * eoc;
      g520 = -532.114 + 3017.977 * em - 5740.032 * emsq + 3708.2760 * eoc;
    } else {
      g211 = -72.099 + 331.819 * em - 508.738 * emsq + 266.724 * eoc;
      g310 = -346.844 + 1582.851 * em - 2415.925 * emsq + 1246.113 * eoc;
      g322 = -342.585 + 1554.908 * em - 2366.899 * emsq + 1215.972 * eoc;
      g410 = -1052.797 + 4758.686 * em - 7193.992 * emsq + 3651.957 * eoc;
      g422 = -3581.690 + 16178.110 * em - 24462.770 * emsq + 12422.520 * eoc;
      if (em > 0.715) {
        g520 = -5149.66 + 29936.92 * em - 54087.36 * emsq + 31324.56 * eoc;
      } else {
        g520 = 1464.74 - 4664.75 * em + 3763.64 * emsq;
      }
    }
    if (em < 0.7) {
      g533 = -919.22770 + 4988.6100 * em - 9064.7700 * emsq + 5542.21 * eoc;
      g521 = -822.71072 + 4568.6173 * em - 8491.4146 * emsq + 5337.524 * eoc;
      g532 = -853.66600 + 4690.2500 * em - 8624.7700 * emsq + 5341.4 * eoc;
    } else {
      g533 = -37995.780 + 161616.52 * em - 229838.20 * emsq + 109377.94 * eoc;
      g521 = -51752.104 + 218913.95 * em - 309468.16 * emsq + 146349.42 * eoc;
      g532 = -40023.880 + 170470.89 * em - 242699.48 * emsq + 115605.82 * eoc;
    }
    // Inclination functions F.
    const double sini2 = sinim * sinim;
    const double f220 = 0.75 * (1.0 + 2.0 * cosim + cosisq);
    const double f221 = 1.5 * sini2;
    const double f321 = 1.875 * sinim * (1.0 - 2.0 * cosim - 3.0 * cosisq);
    const double f322 = -1.875 * sinim * (1.0 + 2.0 * cosim - 3.0 * cosisq);
    const double f441 = 35.0 * sini2 * f220;
    const double f442 = 39.3750 * sini2 * sini2;
    const double f522 = 9.84375 * sinim *
                        (sini2 * (1.0 - 2.0 * cosim - 5.0 * cosisq) + 0.33333333 * (-2.0 + 4.0 * cosim + 6.0 * cosisq));
    const double f523 = sinim * (4.92187512 * sini2 * (-2.0 - 4.0 * cosim + 10.0 * cosisq) +
                                 6.56250012 * (1.0 + 2.0 * cosim - 3.0 * cosisq));
    const double f542 = 29.53125 * sinim * (2.0 - 8.0 * cosim + cosisq * (-12.0 + 8.0 * cosim + 10.0 * cosisq));
    const double f543 = 29.53125 * sinim * (-2.0 - 8.0 * cosim + cosisq * (12.0 + 8.0 * cosim - 10.0 * cosisq));
    const double xno2 = nm * nm;
    const double ainv2 = aonv * aonv;
    double t1 = 3.0 * xno2 * ainv2;
    double t = t1 * root22;
    d2201_ = t * f220 * g201;
    d2211_ = t * f221 * g211;
    t1 = t1 * aonv;
    t = t1 * root32;
    d3210_ = t * f321 * g310;
    d3222_ = t * f322 * g322;
    t1 = t1 * aonv;
    t = 2.0 * t1 * root44;
    d4410_ = t * f441 * g410;
    d4422_ = t * f442 * g422;
    t1 = t1 * aonv;
    t = t1 * root52;
    d5220_ = t * f522 * g520;
    d5232_ = t * f523 * g532;
    t = 2.0 * t1 * root54;
    d5421_ = t * f542 * g521;
    d5433_ = t * f543 * g533;
    xlamo_ = std::fmod(mo + nodeo + nodeo - theta - theta, kTwoPi);
    xfact_ = mdot_ + dmdt_ + 2.0 * (nodedot_ + dnodt_ - rptim) - no_unkozai_;
    em = emo;
    emsq = emsqo;
  }
  if (irez_ == Sgp4Resonance::synchronous_24h) {
    // 24 h resonance: the (2,2), (3,1), (3,3) terms (STR#3 sec. 12).
    const double g200 = 1.0 + emsq * (-2.5 + 0.8125 * emsq);
    const double g310 = 1.0 + 2.0 * emsq;
    const double g300 = 1.0 + emsq * (-6.0 + 6.60937 * emsq);
    const double f220 = 0.75 * (1.0 + cosim) * (1.0 + cosim);
    const double f311 = 0.9375 * sinim * sinim * (1.0 + 3.0 * cosim) - 0.75 * (1.0 + cosim);
    double f330 = 1.0 + cosim;
    f330 = 1.875 * f330 * f330 * f330;
    del1_ = 3.0 * nm * nm * aonv * aonv;
    del2_ = 2.0 * del1_ * f220 * g200 * q22;
    del3_ = 3.0 * del1_ * f330 * g300 * q33 * aonv;
    del1_ = del1_ * f311 * g310 * q31 * aonv;
    xlamo_ = std::fmod(mo + nodeo + argpo - theta, kTwoPi);
    const double xpidot = argpdot_ + nodedot_;
    xfact_ = mdot_ + xpidot - rptim + dmdt_ + domdt_ + dnodt_ - no_unkozai_;
  }
}

// Deep-space secular effects and the resonance integration (2006, dspace; STR#3 sec. 12): the
// lunar-solar secular rates, then for resonant orbits the mean longitude and mean motion integrated
// from the epoch with a fixed 720-minute Euler-Maclaurin step (second-order Taylor), and a final
// partial step to t.
void Sgp4::deep_space_secular(double t, Secular& s) const {
  constexpr double fasx2 = 0.13130908, fasx4 = 2.8843198, fasx6 = 0.37448087;
  constexpr double g22 = 5.7686396, g32 = 0.95240898, g44 = 1.8014998, g52 = 1.0508330, g54 = 4.4108898;
  constexpr double rptim = 4.37526908801129966e-3;
  constexpr double stepp = 720.0, stepn = -720.0, step2 = 259200.0;  // step2 = stepp^2 / 2

  const double theta = std::fmod(gsto_ + t * rptim, kTwoPi);
  s.em += dedt_ * t;
  s.inclm += didt_ * t;
  s.argpm += domdt_ * t;
  s.nodem += dnodt_ * t;
  s.mm += dmdt_ * t;
  if (irez_ == Sgp4Resonance::none) return;

  // Stateless: always integrate from the epoch (see the class comment).
  double atime = 0.0, xni = no_unkozai_, xli = xlamo_;
  const double delt = t > 0.0 ? stepp : stepn;
  double ft = 0.0, xndt = 0.0, xldot = 0.0, xnddt = 0.0;
  for (;;) {
    if (irez_ != Sgp4Resonance::half_day_12h) {
      xndt =
          del1_ * std::sin(xli - fasx2) + del2_ * std::sin(2.0 * (xli - fasx4)) + del3_ * std::sin(3.0 * (xli - fasx6));
      xldot = xni + xfact_;
      xnddt = del1_ * std::cos(xli - fasx2) + 2.0 * del2_ * std::cos(2.0 * (xli - fasx4)) +
              3.0 * del3_ * std::cos(3.0 * (xli - fasx6));
      xnddt = xnddt * xldot;
    } else {
      const double xomi = argpo_ + argpdot_ * atime;
      const double x2omi = xomi + xomi;
      const double x2li = xli + xli;
      xndt = d2201_ * std::sin(x2omi + xli - g22) + d2211_ * std::sin(xli - g22) + d3210_ * std::sin(xomi + xli - g32) +
             d3222_ * std::sin(-xomi + xli - g32) + d4410_ * std::sin(x2omi + x2li - g44) +
             d4422_ * std::sin(x2li - g44) + d5220_ * std::sin(xomi + xli - g52) +
             d5232_ * std::sin(-xomi + xli - g52) + d5421_ * std::sin(xomi + x2li - g54) +
             d5433_ * std::sin(-xomi + x2li - g54);
      xldot = xni + xfact_;
      xnddt = d2201_ * std::cos(x2omi + xli - g22) + d2211_ * std::cos(xli - g22) +
              d3210_ * std::cos(xomi + xli - g32) + d3222_ * std::cos(-xomi + xli - g32) +
              d5220_ * std::cos(xomi + xli - g52) + d5232_ * std::cos(-xomi + xli - g52) +
              2.0 * (d4410_ * std::cos(x2omi + x2li - g44) + d4422_ * std::cos(x2li - g44) +
                     d5421_ * std::cos(xomi + x2li - g54) + d5433_ * std::cos(-xomi + x2li - g54));
      xnddt = xnddt * xldot;
    }
    if (std::fabs(t - atime) >= stepp) {
      xli = xli + xldot * delt + xndt * step2;
      xni = xni + xndt * delt + xnddt * step2;
      atime = atime + delt;
    } else {
      ft = t - atime;
      break;
    }
  }
  s.nm = xni + xndt * ft + xnddt * ft * ft * 0.5;
  const double xl = xli + xldot * ft + xndt * ft * ft * 0.5;
  if (irez_ != Sgp4Resonance::synchronous_24h) {
    s.mm = xl - 2.0 * s.nodem + 2.0 * theta;
  } else {
    s.mm = xl - s.nodem - s.argpm + theta;
  }
}

// Lunar-solar long-period periodics (2006, dpper; STR#3 sec. 12 DPPER), with the Lyddane
// modification below 0.2 rad inclination that avoids the 1/sin i singularity.
void Sgp4::lunar_solar_periodics(double t, double& ep, double& inclp, double& nodep, double& argpp, double& mp) const {
  constexpr double zns = 1.19459e-5, zes = 0.01675, znl = 1.5835218e-4, zel = 0.05490;
  // Sun.
  double zm = zmos_ + zns * t;
  double zf = zm + 2.0 * zes * std::sin(zm);
  double sinzf = std::sin(zf);
  double f2 = 0.5 * sinzf * sinzf - 0.25;
  double f3 = -0.5 * sinzf * std::cos(zf);
  const double ses = se2_ * f2 + se3_ * f3;
  const double sis = si2_ * f2 + si3_ * f3;
  const double sls = sl2_ * f2 + sl3_ * f3 + sl4_ * sinzf;
  const double sghs = sgh2_ * f2 + sgh3_ * f3 + sgh4_ * sinzf;
  const double shs = sh2_ * f2 + sh3_ * f3;
  // Moon.
  zm = zmol_ + znl * t;
  zf = zm + 2.0 * zel * std::sin(zm);
  sinzf = std::sin(zf);
  f2 = 0.5 * sinzf * sinzf - 0.25;
  f3 = -0.5 * sinzf * std::cos(zf);
  const double sel = ee2_ * f2 + e3_ * f3;
  const double sil = xi2_ * f2 + xi3_ * f3;
  const double sll = xl2_ * f2 + xl3_ * f3 + xl4_ * sinzf;
  const double sghl = xgh2_ * f2 + xgh3_ * f3 + xgh4_ * sinzf;
  const double shll = xh2_ * f2 + xh3_ * f3;
  // The paper subtracts the values at epoch (peo, pinco, ...), which its initialisation sets to 0.
  const double pe = ses + sel;
  const double pinc = sis + sil;
  const double pl = sls + sll;
  double pgh = sghs + sghl;
  double ph = shs + shll;

  inclp += pinc;
  ep += pe;
  const double sinip = std::sin(inclp), cosip = std::cos(inclp);
  if (inclp >= 0.2) {
    ph /= sinip;
    pgh -= cosip * ph;
    argpp += pgh;
    nodep += ph;
    mp += pl;
  } else {
    // Lyddane: apply the periodics to the non-singular (sin i sin node, sin i cos node) pair and
    // to the mean longitude, then recover the node and the argument of perigee.
    const double sinop = std::sin(nodep), cosop = std::cos(nodep);
    double alfdp = sinip * sinop;
    double betdp = sinip * cosop;
    const double dalf = ph * cosop + pinc * cosip * sinop;
    const double dbet = -ph * sinop + pinc * cosip * cosop;
    alfdp += dalf;
    betdp += dbet;
    nodep = std::fmod(nodep, kTwoPi);
    if (nodep < 0.0 && mode_ == Sgp4Mode::afspc) nodep += kTwoPi;
    double xls = mp + argpp + cosip * nodep;
    const double dls = pl + pgh - pinc * nodep * sinip;
    xls += dls;
    const double xnoh = nodep;
    nodep = std::atan2(alfdp, betdp);
    if (nodep < 0.0 && mode_ == Sgp4Mode::afspc) nodep += kTwoPi;
    // Keep the node on the same branch as before (the 2006 fix for the quadrant jump).
    if (std::fabs(xnoh - nodep) > kPi) {
      if (nodep < xnoh) {
        nodep += kTwoPi;
      } else {
        nodep -= kTwoPi;
      }
    }
    mp += pl;
    argpp = xls - mp - cosip * nodep;
  }
}

// Propagation (2006, sgp4; STR#3 sec. 6 and 10).
TemeState Sgp4::propagate(double t) const {
  TemeState out;
  // Secular gravity and atmospheric drag.
  const double xmdf = mo_ + mdot_ * t;
  const double argpdf = argpo_ + argpdot_ * t;
  const double nodedf = nodeo_ + nodedot_ * t;
  double argpm = argpdf;
  double mm = xmdf;
  const double t2 = t * t;
  double nodem = nodedf + nodecf_ * t2;
  double tempa = 1.0 - cc1_ * t;
  double tempe = bstar_ * cc4_ * t;
  double templ = t2cof_ * t2;
  if (!isimp_) {
    const double delomg = omgcof_ * t;
    const double delmtemp = 1.0 + eta_ * std::cos(xmdf);
    const double delm = xmcof_ * (delmtemp * delmtemp * delmtemp - delmo_);
    const double temp = delomg + delm;
    mm = xmdf + temp;
    argpm = argpdf - temp;
    const double t3 = t2 * t;
    const double t4 = t3 * t;
    tempa = tempa - d2_ * t2 - d3_ * t3 - d4_ * t4;
    tempe = tempe + bstar_ * cc5_ * (std::sin(mm) - sinmao_);
    templ = templ + t3cof_ * t3 + t4 * (t4cof_ + t * t5cof_);
  }
  double nm = no_unkozai_;
  double em = ecco_;
  double inclm = inclo_;
  if (deep_space_) {
    Secular s{em, argpm, inclm, mm, nodem, nm};
    deep_space_secular(t, s);
    em = s.em;
    argpm = s.argpm;
    inclm = s.inclm;
    mm = s.mm;
    nodem = s.nodem;
    nm = s.nm;
  }
  if (nm <= 0.0) {
    out.status = Sgp4Status::mean_motion;
    return out;
  }
  const double am = std::pow(kXke / nm, kX2o3) * tempa * tempa;
  nm = kXke / std::pow(am, 1.5);
  em = em - tempe;
  if (!(em < 1.0 && em >= -0.001) || !std::isfinite(am)) {
    out.status = Sgp4Status::mean_eccentricity;
    return out;
  }
  if (em < 1.0e-6) em = 1.0e-6;
  mm = mm + no_unkozai_ * templ;
  double xlm = mm + argpm + nodem;
  nodem = std::fmod(nodem, kTwoPi);
  argpm = std::fmod(argpm, kTwoPi);
  xlm = std::fmod(xlm, kTwoPi);
  mm = std::fmod(xlm - argpm - nodem, kTwoPi);

  // Lunar-solar periodics (deep space).
  double ep = em, xincp = inclm, argpp = argpm, nodep = nodem, mp = mm;
  double sinip = std::sin(inclm), cosip = std::cos(inclm);
  double aycof = aycof_, xlcof = xlcof_, con41 = con41_, x1mth2 = x1mth2_, x7thm1 = x7thm1_;
  if (deep_space_) {
    lunar_solar_periodics(t, ep, xincp, nodep, argpp, mp);
    if (xincp < 0.0) {
      xincp = -xincp;
      nodep = nodep + kPi;
      argpp = argpp - kPi;
    }
    if (ep < 0.0 || ep > 1.0) {
      out.status = Sgp4Status::perturbed_eccentricity;
      return out;
    }
    // Long-period coefficients with the perturbed inclination.
    sinip = std::sin(xincp);
    cosip = std::cos(xincp);
    aycof = -0.5 * kJ3oJ2 * sinip;
    const double den = std::fabs(cosip + 1.0) > kSmallDivisor ? 1.0 + cosip : kSmallDivisor;
    xlcof = -0.25 * kJ3oJ2 * sinip * (3.0 + 5.0 * cosip) / den;
  }

  // Long-period periodics (J3), in the (e cos w, e sin w) form.
  const double axnl = ep * std::cos(argpp);
  double temp = 1.0 / (am * (1.0 - ep * ep));
  const double aynl = ep * std::sin(argpp) + temp * aycof;
  const double xl = mp + argpp + nodep + temp * xlcof * axnl;

  // Kepler's equation in the equinoctial form U = E + w (STR#3 sec. 6), Newton with the step
  // clipped to 0.95 rad, at most 10 iterations, as the paper does.
  const double u = std::fmod(xl - nodep, kTwoPi);
  double eo1 = u;
  double tem5 = 9999.9;
  double sineo1 = 0.0, coseo1 = 0.0;
  for (int ktr = 1; std::fabs(tem5) >= 1.0e-12 && ktr <= 10; ++ktr) {
    sineo1 = std::sin(eo1);
    coseo1 = std::cos(eo1);
    tem5 = 1.0 - coseo1 * axnl - sineo1 * aynl;
    tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / tem5;
    if (std::fabs(tem5) >= 0.95) tem5 = tem5 > 0.0 ? 0.95 : -0.95;
    eo1 = eo1 + tem5;
  }

  // Short-period periodics (J2).
  const double ecose = axnl * coseo1 + aynl * sineo1;
  const double esine = axnl * sineo1 - aynl * coseo1;
  const double el2 = axnl * axnl + aynl * aynl;
  const double pl = am * (1.0 - el2);
  if (pl < 0.0) {
    out.status = Sgp4Status::semi_latus_rectum;
    return out;
  }
  const double rl = am * (1.0 - ecose);
  const double rdotl = std::sqrt(am) * esine / rl;
  const double rvdotl = std::sqrt(pl) / rl;
  const double betal = std::sqrt(1.0 - el2);
  temp = esine / (1.0 + betal);
  const double sinu = am / rl * (sineo1 - aynl - axnl * temp);
  const double cosu = am / rl * (coseo1 - axnl + aynl * temp);
  double su = std::atan2(sinu, cosu);
  const double sin2u = (cosu + cosu) * sinu;
  const double cos2u = 1.0 - 2.0 * sinu * sinu;
  temp = 1.0 / pl;
  const double temp1 = 0.5 * kJ2 * temp;
  const double temp2 = temp1 * temp;
  if (deep_space_) {
    const double cosisq = cosip * cosip;
    con41 = 3.0 * cosisq - 1.0;
    x1mth2 = 1.0 - cosisq;
    x7thm1 = 7.0 * cosisq - 1.0;
  }
  const double mrt = rl * (1.0 - 1.5 * temp2 * betal * con41) + 0.5 * temp1 * x1mth2 * cos2u;
  su = su - 0.25 * temp2 * x7thm1 * sin2u;
  const double xnode = nodep + 1.5 * temp2 * cosip * sin2u;
  const double xinc = xincp + 1.5 * temp2 * cosip * sinip * cos2u;
  const double mvt = rdotl - nm * temp1 * x1mth2 * sin2u / kXke;
  const double rvdot = rvdotl + nm * temp1 * (x1mth2 * cos2u + 1.5 * con41) / kXke;

  // Orientation: unit vectors along r (u) and along the in-plane normal to r (v).
  const double sinsu = std::sin(su), cossu = std::cos(su);
  const double snod = std::sin(xnode), cnod = std::cos(xnode);
  const double sini = std::sin(xinc), cosi = std::cos(xinc);
  const double xmx = -snod * cosi;
  const double xmy = cnod * cosi;
  const Vec3 uvec(xmx * sinsu + cnod * cossu, xmy * sinsu + snod * cossu, sini * sinsu);
  const Vec3 vvec(xmx * cossu - cnod * sinsu, xmy * cossu - snod * sinsu, sini * cossu);
  out.r_km = (mrt * kRe) * uvec;
  out.v_kmps = kVkmPerSec * (mvt * uvec + rvdot * vvec);
  if (mrt < 1.0) out.status = Sgp4Status::decayed;
  if (!out.r_km.allFinite() || !out.v_kmps.allFinite()) {
    // Not reached for any element set the checks above let through; kept so no NaN escapes.
    out.status = Sgp4Status::semi_latus_rectum;
    out.r_km.setZero();
    out.v_kmps.setZero();
  }
  return out;
}

// ---- TEME -> GCRF ---------------------------------------------------------------------------
//
// TEME (SGP4's output frame) has the true equator of date and, on it, the "uniform equinox": the
// x axis is where the mean equinox's hour angle (GMST) is measured from, so it sits at right
// ascension Eq = GAST - GMST (the equation of the equinoxes) east of the true equinox, measured
// along the true equator (Vallado et al. 2006, sec. "TEME"; Vallado, "Fundamentals", sec. 3.7):
//   r_tod  = R3(-Eq) r_teme                       (R3 a frame rotation about z)
//   r_gcrf = NPB^T r_tod                          (NPB: GCRS -> true equator and equinox of date)
// Approximation used: Eq from eraEe06a (IAU 2006/2000A equation of the equinoxes, including the
// complementary terms) and NPB from eraPnm06a (IAU 2006 precession, IAU 2000A nutation, frame
// bias), both at TT; no polar motion or dUT1 (none enters TEME -> GCRF). SGP4's own TEME is tied
// to the older IAU-82 GMST and the 1980 nutation; the difference from this IAU 2006/2000A chain is
// a few tens of milliarcseconds (frame bias 23 mas, nutation-model differences ~ 1 mas), under
// 1 m at GEO distance, far below SGP4's own km-level accuracy. Velocity is rotated by the same
// matrix; the frame's own rotation rate (precession-nutation, ~1e-11 rad/s) is neglected, an error
// below 1e-7 m/s in LEO.
Mat3 teme_to_gcrf(const Epoch& t) {
  const JulianDate tt = t.tt();
  const double eq = eraEe06a(tt.jd1, tt.jd2);
  double npb[3][3];
  eraPnm06a(tt.jd1, tt.jd2, npb);
  Mat3 npb_m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) npb_m(i, j) = npb[i][j];
  }
  // R3(-Eq) as a frame rotation is the active rotation by +Eq about z.
  const Mat3 teme_to_tod = Eigen::AngleAxisd(eq, Vec3::UnitZ()).toRotationMatrix();
  return npb_m.transpose() * teme_to_tod;
}

TlePropagator::TlePropagator(TleElements tle, std::string file, std::string location, Sgp4Mode mode)
    : tle_(std::move(tle)), sgp4_(tle_, mode), file_(std::move(file)), location_(std::move(location)) {
  if (sgp4_.epoch_status() != Sgp4Status::ok) {
    std::ostringstream os;
    os << "SGP4 cannot start from the element set of catalogue number " << tle_.catalog_number
       << (tle_.name.empty() ? "" : " ('" + tle_.name + "')") << " at its epoch " << tle_.epoch << ": "
       << describe(sgp4_.epoch_status());
    throw Sgp4Error(sgp4_.epoch_status(), file_, location_, os.str());
  }
}

double TlePropagator::minutes_since_epoch(const Epoch& t) const {
  // UTC elapsed time: the SI interval less the leap seconds inserted in between.
  const double leap = t.tai_minus_utc_s() - tle_.epoch.tai_minus_utc_s();
  return ((t - tle_.epoch) - leap) / 60.0;
}

TemeState TlePropagator::state_teme(const Epoch& t) const { return sgp4_.propagate(minutes_since_epoch(t)); }

StateVector TlePropagator::state_gcrf(const Epoch& t) const {
  const TemeState s = state_teme(t);
  if (!s.ok()) {
    std::ostringstream os;
    os << "SGP4 fails for catalogue number " << tle_.catalog_number
       << (tle_.name.empty() ? "" : " ('" + tle_.name + "')") << " at " << t << " (" << minutes_since_epoch(t) / 1440.0
       << " days from the TLE epoch): " << describe(s.status);
    throw Sgp4Error(s.status, file_, location_, os.str());
  }
  const Mat3 m = teme_to_gcrf(t);
  return {m * (s.r_km * 1000.0), m * (s.v_kmps * 1000.0)};
}

}  // namespace umbra
