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
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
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
/// A whole number in [lo, hi] in the full text of `field` (parse_number's syntax), or nullopt.
std::optional<int> parse_integer(std::string_view field, int lo, int hi);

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
  const char* name;      ///< "OEM"
  const char* versions;  ///< accepted CCSDS_<name>_VERS values, e.g. "1.0 or 2.0"
  const char* latest;    ///< the version an empty or foreign file is told to start with
  const char* segment;   ///< what a segment holds, for messages: "ephemeris"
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
/// Moves a read header into a message (OemFile, AemFile: version, creation_date, originator,
/// comments).
template <class Message>
void take_kvn_header(Message& message, KvnHeader&& header) {
  message.version = std::move(header.version);
  message.creation_date = std::move(header.creation_date);
  message.originator = std::move(header.originator);
  message.comments = std::move(header.comments);
}
/// The header lines, in the order parse_kvn_header() reads them.
void write_kvn_header(std::ostream& os, const KvnMessageKind& kind, const KvnHeader& header);
/// Writes a whole message to `file` through the one atomic writer (write_file_atomically): whole or
/// not at all; an OutputError (a StorageError for a full disk) names the file when that fails.
void write_message_file(const std::filesystem::path& file, const std::string& text);

/// A metadata keyword's value and the line it stands on.
struct MetaValue {
  std::string value;
  KvnLine line;
};

/// One metadata block as read: each keyword once, with its line, and the COMMENT lines in order.
struct MetadataBlock {
  std::map<std::string, MetaValue> values;
  std::vector<std::string> comments;
  int start_line = 0;  ///< META_START
  int stop_line = 0;   ///< META_STOP

  bool has(const std::string& key) const { return values.count(key) != 0; }
  /// A keyword the block holds (a required one, or one has() found).
  const MetaValue& at(const std::string& key) const { return values.at(key); }
};

/// What a message's metadata blocks may hold (502.0-B-2 table 5-3, 504.0-B-1 table 4-3).
struct MetadataKeys {
  std::span<const char* const> allowed;
  std::span<const char* const> required;
  /// Block keywords that, met before META_STOP, mean it is missing (META_START at least).
  std::span<const char* const> delimiters;
};

/// Reads one metadata block starting at lines[i] == META_START (sec. 5.2.3 of 502.0-B-2, 4.2.3 of
/// 504.0-B-1): COMMENT lines and keywords of `keys.allowed`, each once and with a value, up to
/// META_STOP; then checks that `keys.required` are there. Leaves i on the first line after
/// META_STOP.
MetadataBlock read_metadata_block(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src,
                                  const KvnMessageKind& kind, const MetadataKeys& keys);

/// The time keywords both messages' metadata blocks have, read on the block's TIME_SYSTEM.
struct SegmentTimes {
  CcsdsTimeSystem time_system = CcsdsTimeSystem::utc;
  Epoch start;
  Epoch stop;
  std::optional<Epoch> useable_start;
  std::optional<Epoch> useable_stop;
};
/// TIME_SYSTEM, START_TIME and STOP_TIME (required) and USEABLE_START_TIME / USEABLE_STOP_TIME
/// (optional) of `meta`, checked: STOP_TIME not before START_TIME, each usable time within
/// START_TIME..STOP_TIME, and USEABLE_STOP_TIME not before USEABLE_START_TIME.
SegmentTimes read_segment_times(const MetadataBlock& meta, const KvnSource& src);
/// Copies `times` into a segment (OemSegment, AemSegment: time_system, start_time, stop_time,
/// useable_start_time, useable_stop_time).
template <class Segment>
void assign_segment_times(Segment& seg, const SegmentTimes& times) {
  seg.time_system = times.time_system;
  seg.start_time = times.start;
  seg.stop_time = times.stop;
  seg.useable_start_time = times.useable_start;
  seg.useable_stop_time = times.useable_stop;
}

/// Data epochs may sit this far outside START_TIME/STOP_TIME: writers round epochs to the
/// microsecond or coarser, so an exact comparison would reject their own files.
constexpr double kEpochSlack_s = 1e-6;

/// Fields 1.. of a data line (after its epoch) as numbers, into out[0..]; fails naming the first
/// field that is not one.
void parse_data_numbers(const KvnSource& src, const KvnLine& line, const std::vector<std::string_view>& fields,
                        double* out);
/// A data line's epoch `t` (written `text`) must follow the previous data line's, `previous` (null
/// for the first; on line `previous_line`), and lie within START_TIME..STOP_TIME (kEpochSlack_s).
void check_data_epoch(const KvnSource& src, const KvnLine& line, std::string_view text, const Epoch& t,
                      const Epoch* previous, int previous_line, const Epoch& start, const Epoch& stop);

/// How both messages' metadata blocks start: a blank line, META_START, the block's COMMENT lines,
/// OBJECT_NAME and OBJECT_ID.
void write_metadata_start(std::ostream& os, const std::vector<std::string>& comments, const std::string& object_name,
                          const std::string& object_id);
/// TIME_SYSTEM, START_TIME, USEABLE_START_TIME and USEABLE_STOP_TIME when set, and STOP_TIME, the
/// epochs to 1 us on `ts`, in the order read_segment_times() reads them.
void write_segment_times(std::ostream& os, CcsdsTimeSystem ts, const Epoch& start,
                         const std::optional<Epoch>& useable_start, const std::optional<Epoch>& useable_stop,
                         const Epoch& stop);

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

/// What both interpolators do with a message's segments before they interpolate: refuse a message
/// with no segment ("the OEM has no ephemeris segment") or a segment with no data, and make one
/// interpolation segment per file segment, with its usable span, its META_START line, its first
/// data epoch t0 and its data epochs as seconds from t0 (t_s); `fill(file_segment, segment)` adds
/// what is the interpolator's own. `whole` becomes the union of the usable spans. `nodes` is the
/// file segment's data (members with an Epoch `t`).
template <class Segment, class FileSegment, class Node, class Fill>
std::vector<Segment> interpolation_segments(const std::vector<FileSegment>& file_segments,
                                            std::vector<Node> FileSegment::*nodes, const std::string& source,
                                            const KvnMessageKind& kind, TimeSpan& whole, const Fill& fill) {
  if (file_segments.empty()) {
    throw InputError(source, "", std::string("the ") + kind.name + " has no " + kind.segment + " segment");
  }
  std::vector<Segment> segments;
  for (const FileSegment& in : file_segments) {
    const std::vector<Node>& data = in.*nodes;
    if (data.empty()) throw InputError(source, "line " + std::to_string(in.meta_start_line), "segment has no data");
    Segment seg;
    seg.span = in.usable_span();
    seg.t0 = data.front().t;
    seg.line = in.meta_start_line;
    for (const Node& n : data) seg.t_s.push_back(n.t - seg.t0);
    fill(in, seg);
    if (segments.empty() || seg.span.begin < whole.begin) whole.begin = seg.span.begin;
    if (segments.empty() || whole.end < seg.span.end) whole.end = seg.span.end;
    segments.push_back(std::move(seg));
  }
  return segments;
}

}  // namespace umbra::internal
