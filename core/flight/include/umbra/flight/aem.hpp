#pragma once
// CCSDS Attitude Ephemeris Message (AEM), KVN form (CCSDS 504.0-B-1, "Attitude Data Messages",
// section 4): reading, writing, and an AttitudeHistory that interpolates it with slerp.
//
// Accepted: ATTITUDE_TYPE QUATERNION; QUATERNION_TYPE FIRST (QC Q1 Q2 Q3) or LAST (Q1 Q2 Q3 QC);
// ATTITUDE_DIR A2B or B2A; one of REF_FRAME_A / REF_FRAME_B inertial (EME2000, GCRF, ICRF) and the
// other a spacecraft body frame (any other name, e.g. SC_BODY_1, whose axes are taken to be Umbra's
// body axes); TIME_SYSTEM UTC, TAI, TT or GPS.
//
// Quaternion convention. 504.0-B-1's quaternion for ATTITUDE_DIR A2B is the rotation that carries
// frame A into frame B, q = (e sin(phi/2), cos(phi/2)); the components of one vector in the two
// frames then relate by v_B = R(q)^T v_A, with R(q) the usual (Hamilton) rotation matrix of q,
// i.e. q's conjugate rotates A components into B components. This is Orekit's reading too. So,
// with Umbra's q_body_gcrf (v_body = q_body_gcrf * v_gcrf, attitude.hpp):
//   inertial -> body (A2B with A inertial, or B2A with B inertial): q_body_gcrf = conj(q_file)
//   body -> inertial (A2B with A the body, or B2A with B the body):  q_body_gcrf = q_file
// then times the EME2000 -> GCRF frame bias when the inertial frame is EME2000.

#include "umbra/flight/attitude.hpp"
#include "umbra/flight/ccsds.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/flight/time.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// One quaternion data line (504.0-B-1 sec. 4.2.4), the file's numbers as they are: w = QC.
struct AemQuaternion {
  Epoch t;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< unit, as written (direction per ATTITUDE_DIR)
};

/// One metadata block and the data block after it (504.0-B-1 sec. 4.2.3-4.2.4).
struct AemSegment {
  std::vector<std::string> comments;
  std::string object_name;
  std::string object_id;
  std::optional<std::string> center_name;
  std::string ref_frame_a = "GCRF";
  std::string ref_frame_b = "SC_BODY_1";
  bool a2b = true;  ///< ATTITUDE_DIR: A2B (true) or B2A
  CcsdsTimeSystem time_system = CcsdsTimeSystem::utc;
  Epoch start_time;
  Epoch stop_time;
  std::optional<Epoch> useable_start_time;
  std::optional<Epoch> useable_stop_time;
  bool scalar_first = true;  ///< QUATERNION_TYPE FIRST (true) or LAST
  /// INTERPOLATION_METHOD / _DEGREE as written; Umbra interpolates with slerp whatever they say.
  std::optional<std::string> interpolation_method;
  std::optional<int> interpolation_degree;
  std::vector<std::string> data_comments;
  std::vector<AemQuaternion> quaternions;  ///< strictly increasing epochs
  int meta_start_line = 0;

  /// Usable span clipped to the first and last data epoch (as OemSegment::usable_span).
  TimeSpan usable_span() const;
  /// q_body_gcrf of a data quaternion of this segment, by the convention in the file comment.
  Eigen::Quaterniond to_q_body_gcrf(const Eigen::Quaterniond& q_file) const;
};

struct AemFile {
  std::string version = "1.0";
  std::vector<std::string> comments;
  std::string creation_date;
  std::string originator = "UMBRA";
  std::vector<AemSegment> segments;
};

/// Parses AEM KVN text; errors are InputErrors naming `source` and `line N`.
AemFile parse_aem(std::string_view text, const std::string& source);
AemFile read_aem(const std::filesystem::path& file);
/// KVN text: epochs to 1 us, quaternion components to 1e-12, so parse/write round trips.
std::string write_aem(const AemFile& aem);
void write_aem_file(const std::filesystem::path& file, const AemFile& aem);

/// q_body_gcrf at any time of an AEM's usable span: slerp between the two data quaternions around
/// t (after turning each into q_body_gcrf), along the shorter arc: q and -q are the same attitude,
/// so a node whose sign flips relative to the previous one is negated first. Segment choice and
/// errors as OemPropagator (first segment containing t; outside or in a gap: InputError, `line N`).
class AemAttitude final : public AttitudeHistory {
 public:
  AemAttitude(const AemFile& aem, std::string source);
  static AemAttitude from_file(const std::filesystem::path& file);

  Eigen::Quaterniond q_body_gcrf(const Epoch& t) const override;
  TimeSpan valid_span() const override { return span_; }
  const AemFile& aem() const { return aem_; }

 private:
  struct Segment {
    TimeSpan span;
    Epoch t0;
    std::vector<double> t_s;
    std::vector<Eigen::Quaterniond> q;  ///< q_body_gcrf, signs made continuous
    int line = 0;
  };
  AemFile aem_;
  std::string source_;
  std::vector<Segment> segments_;
  TimeSpan span_;
};

}  // namespace umbra
