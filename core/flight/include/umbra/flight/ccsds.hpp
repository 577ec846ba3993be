#pragma once
// Types shared by the CCSDS Navigation Data Messages Umbra reads and writes: the Orbit Ephemeris
// Message (oem.hpp, CCSDS 502.0-B-2) and the Attitude Ephemeris Message (aem.hpp, CCSDS 504.0-B-1),
// both in their KVN (keyword = value) text form.

#include "umbra/flight/time.hpp"
#include "umbra/model/enum_names.hpp"

#include <iosfwd>
#include <string>
#include <string_view>

namespace umbra {

/// TIME_SYSTEM of a CCSDS message segment (502.0-B-2 annex A, "time systems"). GPS time runs at
/// TAI's rate with GPS = TAI - 19 s exactly (its 1980-01-06 origin); TT = TAI + 32.184 s.
enum class CcsdsTimeSystem { utc, tai, tt, gps };
/// The TIME_SYSTEM values.
inline constexpr auto kCcsdsTimeSystemNames = enum_names<CcsdsTimeSystem>({{CcsdsTimeSystem::utc, "UTC"},
                                                                           {CcsdsTimeSystem::tai, "TAI"},
                                                                           {CcsdsTimeSystem::tt, "TT"},
                                                                           {CcsdsTimeSystem::gps, "GPS"}});

/// "UTC", "TAI", "TT", "GPS".
std::string_view to_string(CcsdsTimeSystem ts);
/// The TIME_SYSTEM value: "UTC" | "TAI" | "TT" | "GPS"; throws std::invalid_argument otherwise.
CcsdsTimeSystem parse_ccsds_time_system(std::string_view name);
std::ostream& operator<<(std::ostream& os, CcsdsTimeSystem ts);

/// Parses a CCSDS epoch as the ODMs/ADMs write them, the CCSDS ASCII time codes (301.0-B-4 sec.
/// 3.5): A, YYYY-MM-DDThh:mm:ss[.d...][Z], or B (day of year), YYYY-DDDThh:mm:ss[.d...][Z], read on
/// the given time scale. Throws std::invalid_argument.
Epoch parse_ccsds_epoch(std::string_view text, CcsdsTimeSystem ts);

/// Formats an epoch on the given time scale as YYYY-MM-DDThh:mm:ss.ffffff (`decimals` digits of
/// the second, 0..9), without the optional trailing 'Z' that some readers reject.
std::string format_ccsds_epoch(const Epoch& t, CcsdsTimeSystem ts, int decimals = 6);

}  // namespace umbra
