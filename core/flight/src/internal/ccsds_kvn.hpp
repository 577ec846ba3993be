#pragma once
// The KVN (keyword = value notation) layer shared by the OEM and AEM readers: numbered lines,
// keyword lines, numbers, and the one frame change both need (EME2000 -> GCRF). Every error is an
// InputError naming the file and `line N`, the form the issue asks for.

#include "umbra/flight/ccsds.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::internal {

/// One non-blank line of a KVN file, trimmed, with its 1-based line number.
struct KvnLine {
  int number = 0;
  std::string text;
};

/// The non-blank lines of `text` (CR LF and LF endings; surrounding blanks trimmed).
std::vector<KvnLine> kvn_lines(std::string_view text);

/// Reads a whole message file (size-limited like scenario meshes). Throws InputError naming it.
std::string read_message_file(const std::filesystem::path& file, const char* kind);

/// "KEY = value": the keyword and value, trimmed. Not a keyword line (no '=' after a keyword of
/// [A-Z0-9_]): nullopt. A COMMENT line is reported as keyword "COMMENT" with the rest as value.
struct Keyword {
  std::string key;
  std::string value;
};
std::optional<Keyword> parse_keyword(const std::string& line);

/// Whitespace-separated fields of a data line.
std::vector<std::string_view> split_fields(std::string_view line);

/// A finite number in the full text of `field`, or nullopt.
std::optional<double> parse_number(std::string_view field);

/// The error thrower for one file: fail(line, message) -> InputError(file, "line N", message).
struct KvnSource {
  std::string name;
  [[noreturn]] void fail(int line, const std::string& message) const;
};

CcsdsTimeSystem parse_time_system(const KvnSource& src, const KvnLine& line, const std::string& value);
Epoch parse_epoch_at(const KvnSource& src, const KvnLine& line, std::string_view text, CcsdsTimeSystem ts);

/// Whether `frame` names one of the inertial frames accepted for "GCRF": EME2000, GCRF, ICRF.
bool is_inertial_frame(const std::string& frame);

/// The rotation taking components in `frame` (one of is_inertial_frame) to GCRF components.
/// GCRF and ICRF share their axes (the GCRS is the geocentric counterpart of the BCRS, whose axes
/// are the ICRS'), so they map by the identity. EME2000 (the mean equator and equinox of J2000.0,
/// the FK5-era dynamical frame) differs from the GCRF by the constant frame bias, about 23 mas
/// (0.8 m at a 7000 km radius, 5 m at GEO): applied, from ERFA's IAU 2006 eraBp06
/// (v_J2000 = rb v_GCRS, so v_GCRS = rb^T v_J2000).
Mat3 frame_to_gcrf(const std::string& frame);

/// printf-style %.*f of a double (locale-independent enough for the C locale the engine runs in).
std::string fixed(double value, int decimals);

/// What an OEM and an AEM have in common before their first segment (502.0-B-2 sec. 5.2.2,
/// 504.0-B-1 sec. 4.2.2): the version line first, then COMMENT, CREATION_DATE and ORIGINATOR.
struct KvnMessageKind {
  const char* name;        ///< "OEM"
  const char* versions;    ///< accepted CCSDS_<name>_VERS values, e.g. "1.0 or 2.0"
  const char* latest;      ///< the version an empty or foreign file is told to start with
  const char* segment;     ///< what a segment holds, for messages: "ephemeris"
};
struct KvnHeader {
  std::string version;
  std::string creation_date;
  std::string originator;
  std::vector<std::string> comments;
};
/// Reads the header of `lines` (every error names its line) and returns it with `next` at the
/// first META_START. `accepts(version)` says which version values are supported.
KvnHeader parse_kvn_header(const std::vector<KvnLine>& lines, const KvnSource& src, const KvnMessageKind& kind,
                           bool (*accepts)(const std::string& version), size_t& next);
/// The header lines, in the order parse_kvn_header() reads them.
void write_kvn_header(std::ostream& os, const KvnMessageKind& kind, const KvnHeader& header);
/// Writes a whole message to `file`; throws InputError naming it when that fails.
void write_message_file(const std::filesystem::path& file, const std::string& text, const KvnMessageKind& kind);

/// START_TIME..STOP_TIME narrowed to USEABLE_START/STOP_TIME when given, and to the data's first
/// and last epochs when there is data (sec. 5.2.3: data outside the usable span is for the
/// interpolator only).
TimeSpan usable_span(const Epoch& start, const Epoch& stop, const std::optional<Epoch>& useable_start,
                     const std::optional<Epoch>& useable_stop, const Epoch* first_data, const Epoch* last_data);

/// The error for an instant no segment covers: names the segment whose usable span ends or starts
/// nearest to t (its META_START line), and says whether t falls in a gap or outside the whole span.
/// Segments are anything with `span` (TimeSpan) and `line` (int) members.
template <class Segment>
[[noreturn]] void throw_no_segment_at(const std::string& source, const std::vector<Segment>& segments,
                                      const TimeSpan& whole, const Epoch& t, const char* what) {
  const Segment* nearest = &segments.front();
  double best = 1e300;
  for (const Segment& seg : segments) {
    const double d = std::min(std::fabs(t - seg.span.begin), std::fabs(t - seg.span.end));
    if (d < best) {
      best = d;
      nearest = &seg;
    }
  }
  const bool inside = whole.contains(t);
  throw InputError(source, "line " + std::to_string(nearest->line),
                   std::string("no ") + what + " at " + t.iso8601_utc(3) +
                       (inside ? std::string(": the time falls in a gap between segments")
                               : ": the time is outside the usable span " + whole.begin.iso8601_utc(3) + " to " +
                                     whole.end.iso8601_utc(3)));
}

}  // namespace umbra::internal
