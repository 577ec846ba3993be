// CCSDS OEM (502.0-B-2) KVN reader, writer and interpolating propagator. Section numbers below
// are that blue book's.
#include "umbra/flight/oem.hpp"

#include "internal/ccsds_kvn.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

namespace umbra {

namespace {

using internal::KvnLine;
using internal::KvnSource;

const internal::KvnMessageKind kOemKind{"OEM", "1.0 or 2.0", "2.0", "ephemeris"};
bool accepts_oem_version(const std::string& v) { return v == "1.0" || v == "2.0"; }

/// Data epochs may sit this far outside START_TIME/STOP_TIME: writers round epochs to the
/// microsecond or coarser, so an exact comparison would reject their own files.
constexpr double kEpochSlack_s = 1e-6;
/// INTERPOLATION_DEGREE above this would make a polynomial that oscillates between nodes (Runge)
/// and is far beyond anything exporters write (GMAT, STK and Orekit use 5..9).
constexpr int kMaxInterpolationDegree = 31;
constexpr double kKm = 1000.0;

const char* const kMetadataKeys[] = {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "REF_FRAME_EPOCH",
                                     "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME",
                                     "STOP_TIME", "INTERPOLATION", "INTERPOLATION_DEGREE"};
const char* const kRequiredMetadata[] = {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME",
                                         "TIME_SYSTEM", "START_TIME", "STOP_TIME"};

std::string interpolation_name(OemInterpolation m) {
  switch (m) {
    case OemInterpolation::lagrange: return "LAGRANGE";
    case OemInterpolation::hermite: return "HERMITE";
    case OemInterpolation::linear: return "LINEAR";
  }
  return "?";
}

struct MetaValue {
  std::string value;
  KvnLine line;
};

// Reads one metadata block (sec. 5.2.3, table 5-3) starting at lines[i] == META_START; leaves i on
// the first line after META_STOP.
OemSegment parse_metadata(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src) {
  OemSegment seg;
  const KvnLine& start = lines[i];
  seg.meta_start_line = start.number;
  std::map<std::string, MetaValue> meta;
  ++i;
  int stop_line = 0;
  for (; i < lines.size(); ++i) {
    const KvnLine& line = lines[i];
    const auto kw = internal::parse_keyword(line.text);
    if (!kw) {
      const bool data_like = line.text[0] >= '0' && line.text[0] <= '9';
      src.fail(line.number, "expected a metadata keyword line (KEY = value), found \"" + line.text + "\"" +
                                (data_like ? " (META_STOP missing?)" : ""));
    }
    if (kw->key == "META_STOP") {
      stop_line = line.number;
      ++i;
      break;
    }
    if (kw->key == "COMMENT") {
      seg.comments.push_back(kw->value);
      continue;
    }
    if (kw->key == "META_START") src.fail(line.number, "META_START inside a metadata block (META_STOP missing?)");
    if (std::find_if(std::begin(kMetadataKeys), std::end(kMetadataKeys),
                     [&](const char* k) { return kw->key == k; }) == std::end(kMetadataKeys)) {
      src.fail(line.number, "unknown OEM metadata keyword " + kw->key);
    }
    if (kw->value.empty()) src.fail(line.number, kw->key + " has no value");
    if (!meta.emplace(kw->key, MetaValue{kw->value, line}).second) {
      src.fail(line.number, kw->key + " is given twice (first on line " + std::to_string(meta[kw->key].line.number) + ")");
    }
  }
  if (stop_line == 0) src.fail(start.number, "META_START without a matching META_STOP");
  for (const char* key : kRequiredMetadata) {
    if (!meta.count(key)) src.fail(stop_line, std::string("the metadata block lacks the required ") + key);
  }

  seg.object_name = meta["OBJECT_NAME"].value;
  seg.object_id = meta["OBJECT_ID"].value;
  const MetaValue& center = meta["CENTER_NAME"];
  // Umbra's orbits, eclipses and nadir pointing are geocentric; another centre would need its
  // ephemeris to move the states, which is out of scope.
  if (center.value != "EARTH") src.fail(center.line.number, "CENTER_NAME " + center.value + " is not supported (only EARTH)");
  seg.center_name = center.value;
  const MetaValue& frame = meta["REF_FRAME"];
  if (!internal::is_inertial_frame(frame.value)) {
    src.fail(frame.line.number, "REF_FRAME " + frame.value + " is not supported (use EME2000, GCRF or ICRF)");
  }
  seg.ref_frame = frame.value;
  const MetaValue& ts = meta["TIME_SYSTEM"];
  seg.time_system = internal::parse_time_system(src, ts.line, ts.value);
  const auto epoch = [&](const char* key) {
    const MetaValue& mv = meta[key];
    return internal::parse_epoch_at(src, mv.line, mv.value, seg.time_system);
  };
  seg.start_time = epoch("START_TIME");
  seg.stop_time = epoch("STOP_TIME");
  if (seg.stop_time < seg.start_time) src.fail(meta["STOP_TIME"].line.number, "STOP_TIME is before START_TIME");
  if (meta.count("USEABLE_START_TIME")) {
    seg.useable_start_time = epoch("USEABLE_START_TIME");
    if (*seg.useable_start_time < seg.start_time || *seg.useable_start_time > seg.stop_time) {
      src.fail(meta["USEABLE_START_TIME"].line.number, "USEABLE_START_TIME is outside START_TIME..STOP_TIME");
    }
  }
  if (meta.count("USEABLE_STOP_TIME")) {
    seg.useable_stop_time = epoch("USEABLE_STOP_TIME");
    if (*seg.useable_stop_time < seg.start_time || *seg.useable_stop_time > seg.stop_time) {
      src.fail(meta["USEABLE_STOP_TIME"].line.number, "USEABLE_STOP_TIME is outside START_TIME..STOP_TIME");
    }
    if (seg.useable_start_time && *seg.useable_stop_time < *seg.useable_start_time) {
      src.fail(meta["USEABLE_STOP_TIME"].line.number, "USEABLE_STOP_TIME is before USEABLE_START_TIME");
    }
  }
  if (meta.count("INTERPOLATION")) {
    const MetaValue& m = meta["INTERPOLATION"];
    if (m.value == "LAGRANGE") seg.interpolation = OemInterpolation::lagrange;
    else if (m.value == "HERMITE") seg.interpolation = OemInterpolation::hermite;
    else if (m.value == "LINEAR") seg.interpolation = OemInterpolation::linear;
    else src.fail(m.line.number, "INTERPOLATION " + m.value + " is not supported (use LAGRANGE, HERMITE or LINEAR)");
    // Table 5-3: the degree "shall be included" with INTERPOLATION (LINEAR implies 1).
    if (!meta.count("INTERPOLATION_DEGREE") && *seg.interpolation != OemInterpolation::linear) {
      src.fail(m.line.number, "INTERPOLATION needs an INTERPOLATION_DEGREE");
    }
    if (*seg.interpolation == OemInterpolation::linear) seg.interpolation_degree = 1;
  }
  if (meta.count("INTERPOLATION_DEGREE")) {
    const MetaValue& d = meta["INTERPOLATION_DEGREE"];
    const auto n = internal::parse_number(d.value);
    if (!n || *n != std::floor(*n) || *n < 1 || *n > kMaxInterpolationDegree) {
      src.fail(d.line.number, "INTERPOLATION_DEGREE must be an integer in 1.." + std::to_string(kMaxInterpolationDegree));
    }
    seg.interpolation_degree = static_cast<int>(*n);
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
      src.fail(line.number, "expected an epoch and 6 numbers (x y z [km] vx vy vz [km/s]) or 9 with accelerations, found " +
                                std::to_string(fields.size()) + " fields");
    }
    OemState s;
    s.t = internal::parse_epoch_at(src, line, fields[0], seg.time_system);
    double v[9] = {};
    for (size_t k = 1; k < fields.size(); ++k) {
      const auto n = internal::parse_number(fields[k]);
      if (!n) src.fail(line.number, "field " + std::to_string(k + 1) + " (\"" + std::string(fields[k]) + "\") is not a number");
      v[k - 1] = *n;
    }
    s.r_m = Vec3(v[0], v[1], v[2]) * kKm;
    s.v_mps = Vec3(v[3], v[4], v[5]) * kKm;
    if (fields.size() == 10) s.a_mps2 = Vec3(v[6], v[7], v[8]) * kKm;
    // km -> m can overflow a finite number near the double's range; such a state is no orbit.
    if (!s.r_m.allFinite() || !s.v_mps.allFinite() || (s.a_mps2 && !s.a_mps2->allFinite())) {
      src.fail(line.number, "a number is too large to be a state in km and km/s");
    }
    if (!seg.states.empty() && !(seg.states.back().t < s.t)) {
      src.fail(line.number, "epoch " + std::string(fields[0]) + " is not after the previous data line's (line " +
                                std::to_string(previous_line) + ")");
    }
    if (s.t - seg.start_time < -kEpochSlack_s || s.t - seg.stop_time > kEpochSlack_s) {
      src.fail(line.number, "epoch " + std::string(fields[0]) + " is outside the segment's START_TIME..STOP_TIME");
    }
    seg.states.push_back(s);
    previous_line = line.number;
  }
  if (seg.states.empty()) src.fail(meta_stop_line, "the segment has no ephemeris data lines");
}

}  // namespace

TimeSpan OemSegment::usable_span() const {
  return internal::usable_span(start_time, stop_time, useable_start_time, useable_stop_time,
                               states.empty() ? nullptr : &states.front().t, states.empty() ? nullptr : &states.back().t);
}

OemFile parse_oem(std::string_view text, const std::string& source) {
  const KvnSource src{source};
  const std::vector<KvnLine> lines = internal::kvn_lines(text);
  size_t i = 0;
  internal::KvnHeader header = internal::parse_kvn_header(lines, src, kOemKind, accepts_oem_version, i);
  OemFile oem;
  oem.version = std::move(header.version);
  oem.creation_date = std::move(header.creation_date);
  oem.originator = std::move(header.originator);
  oem.comments = std::move(header.comments);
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
    os << "\nMETA_START\n";
    for (const auto& c : seg.comments) os << "COMMENT " << c << "\n";
    os << "OBJECT_NAME = " << seg.object_name << "\n";
    os << "OBJECT_ID = " << seg.object_id << "\n";
    os << "CENTER_NAME = " << seg.center_name << "\n";
    os << "REF_FRAME = " << seg.ref_frame << "\n";
    os << "TIME_SYSTEM = " << to_string(seg.time_system) << "\n";
    os << "START_TIME = " << epoch(seg.start_time) << "\n";
    if (seg.useable_start_time) os << "USEABLE_START_TIME = " << epoch(*seg.useable_start_time) << "\n";
    if (seg.useable_stop_time) os << "USEABLE_STOP_TIME = " << epoch(*seg.useable_stop_time) << "\n";
    os << "STOP_TIME = " << epoch(seg.stop_time) << "\n";
    if (seg.interpolation) {
      os << "INTERPOLATION = " << interpolation_name(*seg.interpolation) << "\n";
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
  internal::write_message_file(file, write_oem(oem), kOemKind);
}

OemPropagator::OemPropagator(const OemFile& oem, std::string source) : oem_(oem), source_(std::move(source)) {
  if (oem_.segments.empty()) throw InputError(source_, "", "the OEM has no ephemeris segment");
  for (const OemSegment& in : oem_.segments) {
    if (in.states.empty()) throw InputError(source_, "line " + std::to_string(in.meta_start_line), "segment has no data");
    Segment seg;
    seg.span = in.usable_span();
    seg.t0 = in.states.front().t;
    seg.line = in.meta_start_line;
    const Mat3 to_gcrf = internal::frame_to_gcrf(in.ref_frame);
    for (const OemState& s : in.states) {
      seg.t_s.push_back(s.t - seg.t0);
      seg.r_m.push_back(to_gcrf * s.r_m);
      seg.v_mps.push_back(to_gcrf * s.v_mps);
    }
    seg.method = in.interpolation.value_or(OemInterpolation::lagrange);
    const int degree = seg.method == OemInterpolation::linear ? 1 : in.interpolation_degree;
    seg.window = seg.method == OemInterpolation::hermite ? std::max(2, (degree + 2) / 2) : degree + 1;
    seg.window = std::min<int>(seg.window, static_cast<int>(seg.t_s.size()));
    if (segments_.empty() || seg.span.begin < span_.begin) span_.begin = seg.span.begin;
    if (segments_.empty() || span_.end < seg.span.end) span_.end = seg.span.end;
    segments_.push_back(std::move(seg));
  }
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

std::ostream& operator<<(std::ostream& os, OemInterpolation m) { return os << interpolation_name(m); }

std::ostream& operator<<(std::ostream& os, const OemState& s) {
  os << "OemState{t=" << s.t << ", r_m=(" << s.r_m.transpose() << "), v_mps=(" << s.v_mps.transpose() << ")";
  if (s.a_mps2) os << ", a_mps2=(" << s.a_mps2->transpose() << ")";
  return os << "}";
}

}  // namespace umbra
