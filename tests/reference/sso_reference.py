#!/usr/bin/python3
"""Reference right ascensions of the mean Sun for tests/sun_test.cpp (MeanSun.MatchesAstropy).

Run with Debian's Python and astropy (apt-get install -y python3-astropy python3-numpy):

    /usr/bin/python3 tests/reference/sso_reference.py

and paste the printed rows into kAstropyMeanSun in tests/sun_test.cpp. A sun-synchronous orbit's
local time of the ascending node is counted on the mean Sun: 12 h + (RAAN - RA_mean_sun) / 15 deg/h.
The mean Sun is on the mean equator of date at right ascension GMST - 15 deg/h (UT1 - 12 h) (UT1 is
mean solar time at Greenwich); here GMST is astropy's IAU 2006 mean sidereal time, UT1 is taken as
UTC (as Umbra does: no Earth-orientation data is downloaded), and astropy's own frame machinery
(PrecessedGeocentric, the mean equator and equinox of date, to GCRS) gives the GCRS right
ascension. The apparent Sun (astropy get_sun, GCRS) is printed too: the two differ by the equation
of time, which is why the mean Sun is the one a node's local time is kept on.
"""
import warnings

from astropy.utils import iers
from astropy.time import Time
from astropy.coordinates import GCRS, PrecessedGeocentric, SkyCoord, get_sun
import astropy.units as u
import astropy

iers.conf.auto_download = False
warnings.simplefilter("ignore")  # stale leap-second file / IERS warnings: UT1 = UTC on purpose

EPOCHS_UTC = [
    "2026-03-20T00:00:00",
    "2026-06-21T12:00:00",
    "2024-12-01T06:30:00",
    "2030-09-23T18:45:00",
    "2001-01-01T00:00:00",
]

print(f"// astropy {astropy.__version__}: {{ISO UTC, mean Sun RA GCRS [deg], apparent Sun RA GCRS [deg]}}")
for iso in EPOCHS_UTC:
    t = Time(iso, scale="utc")
    ut1 = Time(t.utc.jd1, t.utc.jd2, format="jd", scale="ut1")
    ut1.delta_ut1_utc = 0.0  # UT1 = UTC
    gmst = ut1.sidereal_time("mean", longitude=0 * u.deg, model="IAU2006").to_value(u.deg)
    day_fraction = (t.utc.jd1 - 0.5) % 1.0 + t.utc.jd2
    day_fraction %= 1.0
    ra_of_date = (gmst - (360.0 * day_fraction - 180.0)) % 360.0
    of_date = SkyCoord(ra=ra_of_date * u.deg, dec=0 * u.deg, frame=PrecessedGeocentric(equinox=t, obstime=t))
    ra_gcrs = of_date.transform_to(GCRS(obstime=t)).ra.to_value(u.deg)
    ra_apparent = get_sun(t).ra.to_value(u.deg)
    print(f'    {{"{iso}Z", {ra_gcrs:.9f}, {ra_apparent:.9f}}},')
