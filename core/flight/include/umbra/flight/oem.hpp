#pragma once
// CCSDS Orbit Ephemeris Message (OEM), KVN form, version 2 (CCSDS 502.0-B-2, "Orbit Data
// Messages", section 5): reading, writing, and a Propagator that interpolates it.
//
// Accepted: CENTER_NAME EARTH; REF_FRAME EME2000, GCRF or ICRF (EME2000 is turned into GCRF by the
// IAU 2006 frame bias, ~23 mas; GCRF and ICRF share their axes); TIME_SYSTEM UTC, TAI, TT or GPS;
// INTERPOLATION LAGRANGE, HERMITE or LINEAR. Everything else is an InputError naming the file and
// `line N`.

#include "umbra/flight/ccsds.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/time.hpp"
#include "umbra/model/enum_names.hpp"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// One ephemeris data line (502.0-B-2 sec. 5.2.4), converted to SI, in the segment's REF_FRAME.
struct OemState {
  Epoch t;
  Vec3 r_m = Vec3::Zero();     ///< position [m] (the file holds km)
  Vec3 v_mps = Vec3::Zero();   ///< velocity [m/s] (the file holds km/s)
  std::optional<Vec3> a_mps2;  ///< optional acceleration [m/s^2] (km/s^2 in the file); not used to interpolate
};

enum class OemInterpolation { lagrange, hermite, linear };
/// The INTERPOLATION values.
inline constexpr auto kOemInterpolationNames = enum_names<OemInterpolation>({{OemInterpolation::lagrange, "LAGRANGE"},
                                                                             {OemInterpolation::hermite, "HERMITE"},
                                                                             {OemInterpolation::linear, "LINEAR"}});
/// The INTERPOLATION value: "LAGRANGE", "HERMITE", "LINEAR".
std::string_view to_string(OemInterpolation method);
/// "LAGRANGE" | "HERMITE" | "LINEAR"; throws std::invalid_argument otherwise.
OemInterpolation parse_oem_interpolation(std::string_view name);

/// One metadata block and the data lines after it (502.0-B-2 sec. 5.2.3-5.2.4).
struct OemSegment {
  std::vector<std::string> comments;  ///< COMMENT lines of the metadata block
  std::string object_name;
  std::string object_id;
  std::string center_name = "EARTH";
  std::string ref_frame = "GCRF";  ///< EME2000, GCRF or ICRF
  CcsdsTimeSystem time_system = CcsdsTimeSystem::utc;
  Epoch start_time;
  Epoch stop_time;
  std::optional<Epoch> useable_start_time;
  std::optional<Epoch> useable_stop_time;
  /// INTERPOLATION; absent in the file reads as Lagrange of degree 7 (what the writer states when
  /// nothing else is asked: 60 s LEO ephemerides interpolate below 1 mm, see oem_test).
  std::optional<OemInterpolation> interpolation;
  int interpolation_degree = 7;
  std::vector<std::string> data_comments;  ///< COMMENT lines at the start of the data block
  std::vector<OemState> states;            ///< strictly increasing epochs
  int covariance_blocks = 0;               ///< COVARIANCE_START/STOP blocks read and skipped
  int meta_start_line = 0;                 ///< where the segment starts in the file (0 if built in code)

  /// [USEABLE_START_TIME (or START_TIME), USEABLE_STOP_TIME (or STOP_TIME)] clipped to the first
  /// and last data epoch: the span that can be interpolated without extrapolating.
  TimeSpan usable_span() const;
};

/// A whole OEM (502.0-B-2 sec. 5.2.2 header plus segments).
struct OemFile {
  std::string version = "2.0";
  std::vector<std::string> comments;  ///< header COMMENT lines
  std::string creation_date;          ///< kept as text (always UTC by 502.0-B-2 sec. 5.2.2)
  std::string originator = "UMBRA";
  std::vector<OemSegment> segments;
};

/// Parses OEM KVN text. `source` names the file in errors ("file: line N: message").
OemFile parse_oem(std::string_view text, const std::string& source);
/// Reads and parses an OEM file. Throws InputError naming the file.
OemFile read_oem(const std::filesystem::path& file);

/// The KVN text of `oem`: positions to 1 um, velocities to 1 nm/s, epochs to 1 us on each
/// segment's TIME_SYSTEM, so parse_oem(write_oem(x)) reproduces x to those resolutions and
/// write_oem(parse_oem(write_oem(x))) is the same text.
std::string write_oem(const OemFile& oem);
/// Writes write_oem(oem) to a file, atomically. Throws OutputError naming the file if it cannot be written.
void write_oem_file(const std::filesystem::path& file, const OemFile& oem);

/// The state of an OEM ephemeris at any instant of its usable span, interpolated.
///
/// Segment choice: the first segment (file order) whose usable span contains t, so at a shared
/// boundary epoch (a manoeuvre) the earlier segment's state is used. Inside a segment: a window of
/// nodes as centred on t as the segment allows. LAGRANGE of degree n uses n + 1 nodes for the
/// position and, with the same basis, for the velocity; HERMITE of degree n uses (n + 1) / 2 nodes
/// (rounded up) with their positions and velocities, so the polynomial has the stated degree, and
/// the velocity is its derivative; LINEAR is Lagrange of degree 1. A segment with fewer nodes than
/// the window uses all of them.
class OemPropagator final : public Propagator {
 public:
  /// Checks that the file has a segment with data. `source` names the file in errors.
  OemPropagator(const OemFile& oem, std::string source);
  /// read_oem(file) and the constructor.
  static OemPropagator from_file(const std::filesystem::path& file);

  /// GCRF state. Outside every segment's usable span (before, after, or in a gap between
  /// segments): InputError naming the file and `line N` of the nearest segment's META_START. The
  /// scenario checks its run against valid_span() first; a gap can only be found here.
  StateVector state_gcrf(const Epoch& t) const override;
  /// From the earliest usable start to the latest usable stop of all segments.
  std::optional<TimeSpan> valid_span() const override;

  const OemFile& oem() const { return oem_; }
  const std::string& source() const { return source_; }

 private:
  struct Segment {
    TimeSpan span;
    Epoch t0;  ///< epoch of the first node; node times are seconds from it
    std::vector<double> t_s;
    std::vector<Vec3> r_m;    ///< GCRF
    std::vector<Vec3> v_mps;  ///< GCRF
    OemInterpolation method = OemInterpolation::lagrange;
    int window = 8;  ///< nodes used per evaluation
    int line = 0;
  };
  StateVector interpolate(const Segment& seg, const Epoch& t) const;

  OemFile oem_;
  std::string source_;
  std::vector<Segment> segments_;
  TimeSpan span_;
};

std::ostream& operator<<(std::ostream& os, OemInterpolation m);
std::ostream& operator<<(std::ostream& os, const OemState& s);

}  // namespace umbra
