// CCSDS OEM (502.0-B-2) KVN reader, writer and interpolating propagator. Section numbers below
// are that blue book's.
#include "umbra/flight/oem.hpp"

#include "internal/ccsds_kvn.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace umbra {

namespace {

using internal::KvnLine;
using internal::KvnSource;
using internal::MetaValue;

const internal::KvnMessageKind kOemKind{"OEM", "1.0 or 2.0", "2.0", "ephemeris"};
bool accepts_oem_version(const std::string& v) { return v == "1.0" || v == "2.0"; }

/// INTERPOLATION_DEGREE above this would make a polynomial that oscillates between nodes (Runge)
/// and is far beyond anything exporters write (GMAT, STK and Orekit use 5..9).
constexpr int kMaxInterpolationDegree = 31;
constexpr double kKm = 1000.0;

const char* const kMetadataKeys[] = {"OBJECT_NAME",       "OBJECT_ID",   "CENTER_NAME",   "REF_FRAME",
                                     "REF_FRAME_EPOCH",   "TIME_SYSTEM", "START_TIME",    "USEABLE_START_TIME",
                                     "USEABLE_STOP_TIME", "STOP_TIME",   "INTERPOLATION", "INTERPOLATION_DEGREE"};
const char* const kRequiredMetadata[] = {"OBJECT_NAME", "OBJECT_ID",  "CENTER_NAME", "REF_FRAME",
                                         "TIME_SYSTEM", "START_TIME", "STOP_TIME"};
const char* const kDelimiters[] = {"META_START"};
const internal::MetadataKeys kOemMetadata{kMetadataKeys, kRequiredMetadata, kDelimiters};

// Reads one metadata block (sec. 5.2.3, table 5-3) starting at lines[i] == META_START; leaves i on
// the first line after META_STOP.
OemSegment parse_metadata(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src) {
  OemSegment seg;
  const internal::MetadataBlock meta = internal::read_metadata_block(lines, i, src, kOemKind, kOemMetadata);
  seg.meta_start_line = meta.start_line;
  seg.comments = meta.comments;
  seg.object_name = meta.at("OBJECT_NAME").value;
  seg.object_id = meta.at("OBJECT_ID").value;
  const MetaValue& center = meta.at("CENTER_NAME");
  // Umbra's orbits, eclipses and nadir pointing are geocentric; another centre would need its
  // ephemeris to move the states, which is out of scope.
  if (center.value != "EARTH")
    src.fail(center.line.number, "CENTER_NAME " + center.value + " is not supported (only EARTH)");
  seg.center_name = center.value;
  const MetaValue& frame = meta.at("REF_FRAME");
  if (!internal::is_inertial_frame(frame.value)) {
    src.fail(frame.line.number, "REF_FRAME " + frame.value + " is not supported (use EME2000, GCRF or ICRF)");
  }
  seg.ref_frame = frame.value;
  internal::assign_segment_times(seg, internal::read_segment_times(meta, src));
  if (meta.has("INTERPOLATION")) {
    const MetaValue& m = meta.at("INTERPOLATION");
    try {
      seg.interpolation = parse_oem_interpolation(m.value);
    } catch (const std::invalid_argument& e) {
      src.fail(m.line.number, e.what());
    }
    // Table 5-3: the degree "shall be included" with INTERPOLATION (LINEAR implies 1).
    if (!meta.has("INTERPOLATION_DEGREE") && *seg.interpolation != OemInterpolation::linear) {
      src.fail(m.line.number, "INTERPOLATION needs an INTERPOLATION_DEGREE");
    }
    if (*seg.interpolation == OemInterpolation::linear) seg.interpolation_degree = 1;
  }
  if (meta.has("INTERPOLATION_DEGREE")) {
    const MetaValue& d = meta.at("INTERPOLATION_DEGREE");
    const auto n = internal::parse_integer(d.value, 1, kMaxInterpolationDegree);
    if (!n)
      src.fail(d.line.number,
               "INTERPOLATION_DEGREE must be an integer in 1.." + std::to_string(kMaxInterpolationDegree));
    seg.interpolation_degree = *n;
  }
  return seg;
}

// Reads the data block (sec. 5.2.4) and any covariance blocks (sec. 5.2.5, skipped) up to the next
// META_START or the end; leaves i on that META_START.
void parse_data(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src, OemSegment& seg,
                int meta_stop_line) {
  int previous_line = 0;
  for (; i < lines.size(); ++i) {
    const KvnLine& line = lines[i];
    const auto kw = internal::parse_keyword(line.text);
    if (kw) {
      if (kw->key == "META_START") break;
      if (kw->key == "COMMENT") {
        seg.data_comments.push_back(kw->value);
        continue;
      }
      if (kw->key == "COVARIANCE_START") {
        const int start = line.number;
        for (++i; i < lines.size(); ++i) {
          const auto k2 = internal::parse_keyword(lines[i].text);
          if (k2 && k2->key == "COVARIANCE_STOP") break;
          if (k2 && k2->key == "META_START") src.fail(start, "COVARIANCE_START without a matching COVARIANCE_STOP");
        }
        if (i == lines.size()) src.fail(start, "COVARIANCE_START without a matching COVARIANCE_STOP");
        ++seg.covariance_blocks;
        continue;
      }
      if (kw->key == "COVARIANCE_STOP") src.fail(line.number, "COVARIANCE_STOP without COVARIANCE_START");
      src.fail(line.number, "unexpected keyword " + kw->key + " in the ephemeris data");
    }
    if (seg.covariance_blocks > 0) {
      src.fail(line.number, "ephemeris data line after a covariance block (5.2.5: covariance follows the data)");
    }
    const auto fields = internal::split_fields(line.text);
    if (fields.size() != 7 && fields.size() != 10) {
      src.fail(line.number,
               "expected an epoch and 6 numbers (x y z [km] vx vy vz [km/s]) or 9 with accelerations, found " +
                   std::to_string(fields.size()) + " fields");
    }
    OemState s;
    s.t = internal::parse_epoch_at(src, line, fields[0], seg.time_system);
    double v[9] = {};
    internal::parse_data_numbers(src, line, fields, v);
    s.r_m = Vec3(v[0], v[1], v[2]) * kKm;
    s.v_mps = Vec3(v[3], v[4], v[5]) * kKm;
    if (fields.size() == 10) s.a_mps2 = Vec3(v[6], v[7], v[8]) * kKm;
    // km -> m can overflow a finite number near the double's range; such a state is no orbit.
    if (!s.r_m.allFinite() || !s.v_mps.allFinite() || (s.a_mps2 && !s.a_mps2->allFinite())) {
      src.fail(line.number, "a number is too large to be a state in km and km/s");
    }
    internal::check_data_epoch(src, line, fields[0], s.t, seg.states.empty() ? nullptr : &seg.states.back().t,
                               previous_line, seg.start_time, seg.stop_time);
    seg.states.push_back(s);
    previous_line = line.number;
  }
  if (seg.states.empty()) src.fail(meta_stop_line, "the segment has no ephemeris data lines");
}

}  // namespace

TimeSpan OemSegment::usable_span() const {
  return internal::usable_span(start_time, stop_time, useable_start_time, useable_stop_time,
                               states.empty() ? nullptr : &states.front().t,
                               states.empty() ? nullptr : &states.back().t);
}

OemFile parse_oem(std::string_view text, const std::string& source) {
  const KvnSource src{source};
  const std::vector<KvnLine> lines = internal::kvn_lines(text);
  size_t i = 0;
  OemFile oem;
  internal::take_kvn_header(oem, internal::parse_kvn_header(lines, src, kOemKind, accepts_oem_version, i));
  while (i < lines.size()) {
    OemSegment seg = parse_metadata(lines, i, src);
    parse_data(lines, i, src, seg, i > 0 ? lines[i - 1].number : 0);
    oem.segments.push_back(std::move(seg));
  }
  return oem;
}

OemFile read_oem(const std::filesystem::path& file) {
  return parse_oem(internal::read_message_file(file, "OEM"), file.string());
}

std::string write_oem(const OemFile& oem) {
  UMBRA_CHECK(!oem.creation_date.empty() && !oem.originator.empty());
  std::ostringstream os;
  internal::write_kvn_header(os, kOemKind, {oem.version, oem.creation_date, oem.originator, oem.comments});
  for (const OemSegment& seg : oem.segments) {
    const auto epoch = [&](const Epoch& t) { return format_ccsds_epoch(t, seg.time_system, 6); };
    internal::write_metadata_start(os, seg.comments, seg.object_name, seg.object_id);
    os << "CENTER_NAME = " << seg.center_name << "\n";
    os << "REF_FRAME = " << seg.ref_frame << "\n";
    internal::write_segment_times(os, seg.time_system, seg.start_time, seg.useable_start_time, seg.useable_stop_time,
                                  seg.stop_time);
    if (seg.interpolation) {
      os << "INTERPOLATION = " << to_string(*seg.interpolation) << "\n";
      os << "INTERPOLATION_DEGREE = " << seg.interpolation_degree << "\n";
    }
    os << "META_STOP\n\n";
    for (const auto& c : seg.data_comments) os << "COMMENT " << c << "\n";
    for (const OemState& s : seg.states) {
      os << epoch(s.t);
      for (int k = 0; k < 3; ++k) os << ' ' << internal::fixed(s.r_m[k] / kKm, 9);
      for (int k = 0; k < 3; ++k) os << ' ' << internal::fixed(s.v_mps[k] / kKm, 12);
      if (s.a_mps2) {
        for (int k = 0; k < 3; ++k) os << ' ' << internal::fixed((*s.a_mps2)[k] / kKm, 15);
      }
      os << "\n";
    }
  }
  return os.str();
}

void write_oem_file(const std::filesystem::path& file, const OemFile& oem) {
  internal::write_message_file(file, write_oem(oem));
}

OemPropagator::OemPropagator(const OemFile& oem, std::string source) : oem_(oem), source_(std::move(source)) {
  segments_ = internal::interpolation_segments<Segment>(
      oem_.segments, &OemSegment::states, source_, kOemKind, span_, [](const OemSegment& in, Segment& seg) {
        const Mat3 to_gcrf = internal::frame_to_gcrf(in.ref_frame);
        for (const OemState& s : in.states) {
          seg.r_m.push_back(to_gcrf * s.r_m);
          seg.v_mps.push_back(to_gcrf * s.v_mps);
        }
        seg.method = in.interpolation.value_or(OemInterpolation::lagrange);
        const int degree = seg.method == OemInterpolation::linear ? 1 : in.interpolation_degree;
        seg.window = seg.method == OemInterpolation::hermite ? std::max(2, (degree + 2) / 2) : degree + 1;
        seg.window = std::min<int>(seg.window, static_cast<int>(seg.t_s.size()));
      });
}

OemPropagator OemPropagator::from_file(const std::filesystem::path& file) {
  return OemPropagator(read_oem(file), file.string());
}

std::optional<TimeSpan> OemPropagator::valid_span() const { return span_; }

StateVector OemPropagator::state_gcrf(const Epoch& t) const {
  for (const Segment& seg : segments_) {
    if (seg.span.contains(t)) return interpolate(seg, t);
  }
  // Name the segment nearest to t, so the message points at the data that ends (or starts) there.
  internal::throw_no_segment_at(source_, segments_, span_, t, "ephemeris");
}

// Lagrange: p(x) = sum_i y_i prod_{j != i} (x - x_j) / (x_i - x_j), the same basis for position
// and velocity. Hermite: Newton's divided differences on doubled nodes z = (t0, t0, t1, t1, ...),
// where the first difference at a doubled node is the derivative (the velocity); evaluated with
// its derivative by Horner's scheme (Burden & Faires, "Numerical Analysis", sec. 3.4).
StateVector OemPropagator::interpolate(const Segment& seg, const Epoch& t) const {
  const int n = static_cast<int>(seg.t_s.size());
  const double x = t - seg.t0;
  if (n == 1) return {seg.r_m[0], seg.v_mps[0]};
  const int k = static_cast<int>(std::upper_bound(seg.t_s.begin(), seg.t_s.end(), x) - seg.t_s.begin()) - 1;
  const int m = seg.window;
  const int first = std::clamp(k - (m - 1) / 2, 0, n - m);
  StateVector out;
  if (seg.method != OemInterpolation::hermite) {
    for (int i = first; i < first + m; ++i) {
      double w = 1.0;
      for (int j = first; j < first + m; ++j) {
        if (j != i) w *= (x - seg.t_s[j]) / (seg.t_s[i] - seg.t_s[j]);
      }
      out.r_m += w * seg.r_m[i];
      out.v_mps += w * seg.v_mps[i];
    }
    return out;
  }
  const int q = 2 * m;
  double z[2 * (kMaxInterpolationDegree + 1)];
  Vec3 c[2 * (kMaxInterpolationDegree + 1)];
  for (Vec3& ci : c) ci.setZero();  // keeps GCC's -Wmaybe-uninitialized quiet about the scratch
  for (int i = 0; i < q; ++i) {
    z[i] = seg.t_s[first + i / 2];
    c[i] = seg.r_m[first + i / 2];
  }
  for (int i = q - 1; i >= 1; --i) {
    c[i] = (i % 2 == 1) ? seg.v_mps[first + i / 2] : Vec3((c[i] - c[i - 1]) / (z[i] - z[i - 1]));
  }
  for (int level = 2; level < q; ++level) {
    for (int i = q - 1; i >= level; --i) c[i] = (c[i] - c[i - 1]) / (z[i] - z[i - level]);
  }
  Vec3 p = c[q - 1];
  Vec3 dp = Vec3::Zero();
  for (int i = q - 2; i >= 0; --i) {
    dp = dp * (x - z[i]) + p;
    p = p * (x - z[i]) + c[i];
  }
  return {p, dp};
}

std::string_view to_string(OemInterpolation method) { return kOemInterpolationNames.name(method); }

OemInterpolation parse_oem_interpolation(std::string_view name) {
  if (const auto method = kOemInterpolationNames.parse(name)) return *method;
  throw std::invalid_argument("INTERPOLATION " + std::string(name) + " is not supported (use " +
                              kOemInterpolationNames.joined(", ", " or ") + ")");
}

std::ostream& operator<<(std::ostream& os, OemInterpolation m) { return os << to_string(m); }

std::ostream& operator<<(std::ostream& os, const OemState& s) {
  os << "OemState{t=" << s.t << ", r_m=(" << s.r_m.transpose() << "), v_mps=(" << s.v_mps.transpose() << ")";
  if (s.a_mps2) os << ", a_mps2=(" << s.a_mps2->transpose() << ")";
  return os << "}";
}

}  // namespace umbra
