// CCSDS AEM (504.0-B-1) KVN reader, writer and slerp attitude history. Section numbers below are
// that blue book's.
#include "umbra/flight/aem.hpp"

#include "internal/ccsds_kvn.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace umbra {

namespace {

using internal::KvnLine;
using internal::KvnSource;
using internal::MetaValue;

const internal::KvnMessageKind kAemKind{"AEM", "1.0", "1.0", "attitude"};
bool accepts_aem_version(const std::string& v) { return v == "1.0"; }

/// A data quaternion must have unit norm to this tolerance (it is then normalised): files carry 9+
/// significant digits, so a larger error is a wrong column or a corrupted line, not rounding.
constexpr double kUnitNormTolerance = 1e-6;

const char* const kMetadataKeys[] = {"OBJECT_NAME",         "OBJECT_ID",         "CENTER_NAME", "REF_FRAME_A",
                                     "REF_FRAME_B",         "ATTITUDE_DIR",      "TIME_SYSTEM", "START_TIME",
                                     "USEABLE_START_TIME",  "USEABLE_STOP_TIME", "STOP_TIME",   "ATTITUDE_TYPE",
                                     "QUATERNION_TYPE",     "EULER_ROT_SEQ",     "RATE_FRAME",  "INTERPOLATION_METHOD",
                                     "INTERPOLATION_DEGREE"};
const char* const kRequiredMetadata[] = {"OBJECT_NAME",   "OBJECT_ID",      "REF_FRAME_A", "REF_FRAME_B",
                                         "ATTITUDE_DIR",  "TIME_SYSTEM",    "START_TIME",  "STOP_TIME",
                                         "ATTITUDE_TYPE", "QUATERNION_TYPE"};
const char* const kDelimiters[] = {"META_START", "DATA_START"};
const internal::MetadataKeys kAemMetadata{kMetadataKeys, kRequiredMetadata, kDelimiters};
// Frames that are neither accepted inertial frames nor a spacecraft body: rotating or of-date
// frames (504.0-B-1 annex A lists them) would need an Earth model per step.
const char* const kOtherFrames[] = {"ITRF",     "ITRF93",  "ITRF97",  "ITRF2000", "ITRF2005", "ITRF2008", "ITRF2014",
                                    "ITRF2020", "ITRF-93", "ITRF-97", "TOD",      "MOD",      "TDR",      "TEME",
                                    "GRC",      "LVLH",    "RTN",     "RSW",      "QSW",      "TNW",      "NTW",
                                    "VVLH",     "ICRF3",   "MCI",     "GTOD"};

bool is_other_frame(const std::string& f) {
  return std::find_if(std::begin(kOtherFrames), std::end(kOtherFrames), [&](const char* k) { return f == k; }) !=
         std::end(kOtherFrames);
}

// Reads one metadata block (sec. 4.2.3, table 4-3) starting at lines[i] == META_START; leaves i on
// the first line after META_STOP, whose line number goes to stop_line.
// A keyword of two values: true for `yes`, false for `no`, refused otherwise.
bool either(const internal::MetadataBlock& meta, const char* key, const std::string& yes, const std::string& no,
            const KvnSource& src) {
  const MetaValue& v = meta.at(key);
  if (v.value == yes) return true;
  if (v.value == no) return false;
  src.fail(v.line.number, std::string(key) + " must be " + yes + " or " + no + ", not " + v.value);
}

AemSegment parse_metadata(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src, int& stop_line) {
  AemSegment seg;
  const internal::MetadataBlock meta = internal::read_metadata_block(lines, i, src, kAemKind, kAemMetadata);
  seg.meta_start_line = meta.start_line;
  seg.comments = meta.comments;
  stop_line = meta.stop_line;
  seg.object_name = meta.at("OBJECT_NAME").value;
  seg.object_id = meta.at("OBJECT_ID").value;
  if (meta.has("CENTER_NAME")) seg.center_name = meta.at("CENTER_NAME").value;

  const MetaValue& type = meta.at("ATTITUDE_TYPE");
  if (type.value != "QUATERNION") {
    src.fail(type.line.number, "ATTITUDE_TYPE " + type.value + " is not supported (only QUATERNION)");
  }
  seg.scalar_first = either(meta, "QUATERNION_TYPE", "FIRST", "LAST", src);
  seg.a2b = either(meta, "ATTITUDE_DIR", "A2B", "B2A", src);

  const MetaValue& fa = meta.at("REF_FRAME_A");
  const MetaValue& fb = meta.at("REF_FRAME_B");
  for (const MetaValue* f : {&fa, &fb}) {
    if (is_other_frame(f->value)) {
      src.fail(f->line.number, "frame " + f->value +
                                   " is not supported: one of REF_FRAME_A/B must be EME2000, GCRF or "
                                   "ICRF and the other the spacecraft body");
    }
  }
  const bool a_inertial = internal::is_inertial_frame(fa.value);
  const bool b_inertial = internal::is_inertial_frame(fb.value);
  if (a_inertial == b_inertial) {
    src.fail(fb.line.number,
             std::string(a_inertial ? "both frames are inertial" : "neither frame is inertial") +
                 ": one of REF_FRAME_A/B must be EME2000, GCRF or ICRF and the other the spacecraft body");
  }
  seg.ref_frame_a = fa.value;
  seg.ref_frame_b = fb.value;

  internal::assign_segment_times(seg, internal::read_segment_times(meta, src));
  if (meta.has("INTERPOLATION_METHOD")) seg.interpolation_method = meta.at("INTERPOLATION_METHOD").value;
  if (meta.has("INTERPOLATION_DEGREE")) {
    const MetaValue& d = meta.at("INTERPOLATION_DEGREE");
    const auto n = internal::parse_integer(d.value, 1, 99);
    if (!n) src.fail(d.line.number, "INTERPOLATION_DEGREE must be a positive integer");
    seg.interpolation_degree = *n;
  }
  return seg;
}

// Sec. 4.2.4: DATA_START, data lines (COMMENTs first), DATA_STOP.
void parse_data(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src, AemSegment& seg,
                int meta_stop_line) {
  if (i == lines.size()) src.fail(meta_stop_line, "expected DATA_START after META_STOP, found the end of the file");
  {
    const auto kw = internal::parse_keyword(lines[i].text);
    if (!kw || kw->key != "DATA_START") src.fail(lines[i].number, "expected DATA_START after META_STOP");
  }
  const int data_start = lines[i].number;
  int previous_line = 0;
  bool stopped = false;
  for (++i; i < lines.size(); ++i) {
    const KvnLine& line = lines[i];
    const auto kw = internal::parse_keyword(line.text);
    if (kw) {
      if (kw->key == "DATA_STOP") {
        stopped = true;
        ++i;
        break;
      }
      if (kw->key == "COMMENT") {
        seg.data_comments.push_back(kw->value);
        continue;
      }
      if (kw->key == "META_START") src.fail(data_start, "DATA_START without a matching DATA_STOP");
      src.fail(line.number, "unexpected keyword " + kw->key + " in the attitude data");
    }
    const auto fields = internal::split_fields(line.text);
    if (fields.size() != 5) {
      src.fail(line.number, "expected an epoch and 4 quaternion components (QUATERNION_TYPE = " +
                                std::string(seg.scalar_first ? "FIRST: QC Q1 Q2 Q3" : "LAST: Q1 Q2 Q3 QC") +
                                "), found " + std::to_string(fields.size()) + " fields");
    }
    AemQuaternion node;
    node.t = internal::parse_epoch_at(src, line, fields[0], seg.time_system);
    double v[4] = {};
    internal::parse_data_numbers(src, line, fields, v);
    node.q = seg.scalar_first ? Eigen::Quaterniond(v[0], v[1], v[2], v[3]) : Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
    const double norm = node.q.norm();
    if (std::fabs(norm - 1.0) > kUnitNormTolerance) {
      src.fail(line.number, "the quaternion is not a unit quaternion (norm " + std::to_string(norm) + ")");
    }
    node.q.normalize();
    internal::check_data_epoch(src, line, fields[0], node.t,
                               seg.quaternions.empty() ? nullptr : &seg.quaternions.back().t, previous_line,
                               seg.start_time, seg.stop_time);
    seg.quaternions.push_back(node);
    previous_line = line.number;
  }
  if (!stopped) src.fail(data_start, "DATA_START without a matching DATA_STOP");
  if (seg.quaternions.empty()) src.fail(data_start, "the segment has no attitude data lines");
}

std::string component(double x) { return internal::fixed(x, 12); }

}  // namespace

TimeSpan AemSegment::usable_span() const {
  const bool data = !quaternions.empty();
  return internal::usable_span(start_time, stop_time, useable_start_time, useable_stop_time,
                               data ? &quaternions.front().t : nullptr, data ? &quaternions.back().t : nullptr);
}

Eigen::Quaterniond AemSegment::to_q_body_gcrf(const Eigen::Quaterniond& q_file) const {
  // The quaternion's "from" frame is A for A2B, B for B2A; q_to_from = conj(q_file) (aem.hpp).
  const std::string& from = a2b ? ref_frame_a : ref_frame_b;
  const bool from_inertial = internal::is_inertial_frame(from);
  const std::string& inertial = from_inertial ? from : (a2b ? ref_frame_b : ref_frame_a);
  const Eigen::Quaterniond q_body_inertial = from_inertial ? q_file.conjugate() : q_file;
  // v_body = q_body_inertial * v_inertial, v_inertial = to_gcrf^T v_gcrf.
  const Eigen::Quaterniond q_inertial_gcrf(Mat3(internal::frame_to_gcrf(inertial).transpose()));
  return (q_body_inertial * q_inertial_gcrf).normalized();
}

AemFile parse_aem(std::string_view text, const std::string& source) {
  const KvnSource src{source};
  const std::vector<KvnLine> lines = internal::kvn_lines(text);
  size_t i = 0;
  AemFile aem;
  internal::take_kvn_header(aem, internal::parse_kvn_header(lines, src, kAemKind, accepts_aem_version, i));
  while (i < lines.size()) {
    const auto kw = internal::parse_keyword(lines[i].text);
    if (!kw || kw->key != "META_START") src.fail(lines[i].number, "expected META_START after DATA_STOP");
    int stop_line = 0;
    AemSegment seg = parse_metadata(lines, i, src, stop_line);
    parse_data(lines, i, src, seg, stop_line);
    aem.segments.push_back(std::move(seg));
  }
  return aem;
}

AemFile read_aem(const std::filesystem::path& file) {
  return parse_aem(internal::read_message_file(file, "AEM"), file.string());
}

std::string write_aem(const AemFile& aem) {
  UMBRA_CHECK(!aem.creation_date.empty() && !aem.originator.empty());
  std::ostringstream os;
  internal::write_kvn_header(os, kAemKind, {aem.version, aem.creation_date, aem.originator, aem.comments});
  for (const AemSegment& seg : aem.segments) {
    const auto epoch = [&](const Epoch& t) { return format_ccsds_epoch(t, seg.time_system, 6); };
    internal::write_metadata_start(os, seg.comments, seg.object_name, seg.object_id);
    if (seg.center_name) os << "CENTER_NAME = " << *seg.center_name << "\n";
    os << "REF_FRAME_A = " << seg.ref_frame_a << "\n";
    os << "REF_FRAME_B = " << seg.ref_frame_b << "\n";
    os << "ATTITUDE_DIR = " << (seg.a2b ? "A2B" : "B2A") << "\n";
    internal::write_segment_times(os, seg.time_system, seg.start_time, seg.useable_start_time, seg.useable_stop_time,
                                  seg.stop_time);
    os << "ATTITUDE_TYPE = QUATERNION\n";
    os << "QUATERNION_TYPE = " << (seg.scalar_first ? "FIRST" : "LAST") << "\n";
    if (seg.interpolation_method) os << "INTERPOLATION_METHOD = " << *seg.interpolation_method << "\n";
    if (seg.interpolation_degree) os << "INTERPOLATION_DEGREE = " << *seg.interpolation_degree << "\n";
    os << "META_STOP\n\nDATA_START\n";
    for (const auto& c : seg.data_comments) os << "COMMENT " << c << "\n";
    for (const AemQuaternion& n : seg.quaternions) {
      const Eigen::Quaterniond& q = n.q;
      os << epoch(n.t) << ' ';
      if (seg.scalar_first) {
        os << component(q.w()) << ' ' << component(q.x()) << ' ' << component(q.y()) << ' ' << component(q.z());
      } else {
        os << component(q.x()) << ' ' << component(q.y()) << ' ' << component(q.z()) << ' ' << component(q.w());
      }
      os << "\n";
    }
    os << "DATA_STOP\n";
  }
  return os.str();
}

void write_aem_file(const std::filesystem::path& file, const AemFile& aem) {
  internal::write_message_file(file, write_aem(aem));
}

AemAttitude::AemAttitude(const AemFile& aem, std::string source) : aem_(aem), source_(std::move(source)) {
  segments_ = internal::interpolation_segments<Segment>(aem_.segments, &AemSegment::quaternions, source_, kAemKind,
                                                        span_, [](const AemSegment& in, Segment& seg) {
                                                          for (const AemQuaternion& n : in.quaternions) {
                                                            Eigen::Quaterniond q = in.to_q_body_gcrf(n.q);
                                                            // Continuous signs: each node on the same hemisphere as the
                                                            // previous one, so every slerp below takes the shorter arc.
                                                            if (!seg.q.empty() && seg.q.back().dot(q) < 0.0)
                                                              q.coeffs() = -q.coeffs();
                                                            seg.q.push_back(q);
                                                          }
                                                        });
}

AemAttitude AemAttitude::from_file(const std::filesystem::path& file) {
  return AemAttitude(read_aem(file), file.string());
}

Eigen::Quaterniond AemAttitude::q_body_gcrf(const Epoch& t) const {
  for (const Segment& seg : segments_) {
    if (!seg.span.contains(t)) continue;
    const int n = static_cast<int>(seg.t_s.size());
    if (n == 1) return seg.q[0];
    const double x = t - seg.t0;
    const int k = std::clamp(
        static_cast<int>(std::upper_bound(seg.t_s.begin(), seg.t_s.end(), x) - seg.t_s.begin()) - 1, 0, n - 2);
    const double f = std::clamp((x - seg.t_s[k]) / (seg.t_s[k + 1] - seg.t_s[k]), 0.0, 1.0);
    return seg.q[k].slerp(f, seg.q[k + 1]).normalized();
  }
  internal::throw_no_segment_at(source_, segments_, span_, t, "attitude");
}

}  // namespace umbra
