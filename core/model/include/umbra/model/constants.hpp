#pragma once
// Physical constants that the model itself needs (the solar disk's size); the flight target's
// headers re-export them next to the models that use them.

namespace umbra {

/// The astronomical unit [m], IAU 2012 Resolution B2 (exact by definition).
constexpr double kAstronomicalUnit_m = 149597870700.0;
/// The Sun's radius [m]: IAU 2015 Resolution B3 nominal solar radius.
constexpr double kSunRadius_m = 6.957e8;
/// Speed of light in vacuum [m/s], exact by the SI definition of the metre.
constexpr double kSpeedOfLight_mps = 299792458.0;

}  // namespace umbra
