// CCSDS AEM (504.0-B-1) reader, writer, quaternion conventions and slerp.
#include "umbra/flight/aem.hpp"
#include "umbra/model/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/input_error.hpp"

namespace umbra {
namespace {

// A function, not a namespace-scope constant: Epoch parsing uses core's own static tables,
// which are not initialised yet while this file's statics are (no initialisation order across files).
Epoch t0() { return Epoch::from_iso8601("2026-03-20T00:00:00Z"); }

Eigen::Quaterniond about(const Vec3& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDegToRad, axis.normalized()));
}

AemFile file_with(const AemSegment& seg) {
  AemFile f;
  f.creation_date = "2026-03-01T00:00:00";
  f.originator = "TEST";
  f.segments.push_back(seg);
  return f;
}

AemSegment spin_segment(double rate_deg_s, double span_s, double step_s) {
  AemSegment seg;
  seg.object_name = "SAT";
  seg.object_id = "2026-001A";
  seg.start_time = t0();
  seg.stop_time = t0() + span_s;
  for (double t = 0; t <= span_s + 1e-9; t += step_s) {
    // A2B, A = GCRF: the rotation carrying GCRF into the body (a spin about +Z).
    seg.quaternions.push_back({t0() + t, about(Vec3(0.2, -0.3, 1.0), rate_deg_s * t)});
  }
  return seg;
}

TEST(Aem, RoundTripOfAGeneratedFile) {
  AemSegment a = spin_segment(0.5, 300.0, 10.0);
  a.comments = {"meta"};
  a.data_comments = {"data"};
  a.interpolation_method = "LINEAR";
  a.interpolation_degree = 1;
  a.center_name = "EARTH";
  AemSegment b = spin_segment(-0.2, 100.0, 20.0);
  b.start_time = b.start_time + 0.0;
  b.scalar_first = false;
  b.a2b = false;
  b.ref_frame_a = "SC_BODY_1";
  b.ref_frame_b = "EME2000";
  b.time_system = CcsdsTimeSystem::gps;
  AemFile f = file_with(a);
  f.segments.push_back(b);
  f.comments = {"header"};
  const std::string text = write_aem(f);
  const AemFile g = parse_aem(text, "rt.aem");
  EXPECT_TRUE(test::same_text(write_aem(g), text));
  ASSERT_EQ(g.segments.size(), 2u);
  EXPECT_EQ(g.comments, f.comments);
  for (size_t k = 0; k < 2; ++k) {
    const AemSegment& x = f.segments[k];
    const AemSegment& y = g.segments[k];
    EXPECT_EQ(y.ref_frame_a, x.ref_frame_a);
    EXPECT_EQ(y.ref_frame_b, x.ref_frame_b);
    EXPECT_EQ(y.a2b, x.a2b);
    EXPECT_EQ(y.scalar_first, x.scalar_first);
    EXPECT_EQ(y.time_system, x.time_system);
    EXPECT_EQ(y.start_time, x.start_time);
    EXPECT_EQ(y.interpolation_method, x.interpolation_method);
    EXPECT_EQ(y.center_name, x.center_name);
    ASSERT_EQ(y.quaternions.size(), x.quaternions.size());
    for (size_t i = 0; i < x.quaternions.size(); ++i) {
      EXPECT_NEAR(y.quaternions[i].t - x.quaternions[i].t, 0.0, 1e-6);
      EXPECT_LT((y.quaternions[i].q.coeffs() - x.quaternions[i].q.coeffs()).norm(), 1e-11);
    }
  }
}

// One attitude written four ways (A2B / B2A, inertial frame as A or as B) and in both component
// orders must read back as the same q_body_gcrf; and that q_body_gcrf must be the passive one:
// a body turned +90 deg about GCRF +Z has its +X axis along GCRF +Y, so v_gcrf = +Y reads
// v_body = +X.
TEST(AemAttitude, AllDirectionsAndOrdersGiveTheSameAttitude) {
  const Eigen::Quaterniond frame_rotation = about(Vec3::UnitZ(), 90.0);  // carries GCRF into the body
  struct Variant {
    bool a2b;
    bool inertial_is_a;
    Eigen::Quaterniond q;  ///< what the file holds
  };
  const std::vector<Variant> variants = {
      {true, true, frame_rotation},               // GCRF -> body
      {false, false, frame_rotation},             // B2A with B = GCRF: also GCRF -> body
      {true, false, frame_rotation.conjugate()},  // body -> GCRF
      {false, true, frame_rotation.conjugate()},  // B2A with A = GCRF: body -> GCRF
  };
  for (const Variant& v : variants) {
    for (bool scalar_first : {true, false}) {
      AemSegment seg;
      seg.object_name = seg.object_id = "X";
      seg.a2b = v.a2b;
      seg.ref_frame_a = v.inertial_is_a ? "GCRF" : "SC_BODY_1";
      seg.ref_frame_b = v.inertial_is_a ? "SC_BODY_1" : "GCRF";
      seg.scalar_first = scalar_first;
      seg.start_time = t0();
      seg.stop_time = t0() + 10.0;
      seg.quaternions = {{t0(), v.q}, {t0() + 10.0, v.q}};
      const AemFile f = parse_aem(write_aem(file_with(seg)), "v.aem");
      const AemAttitude att(f, "v.aem");
      const Eigen::Quaterniond q = att.q_body_gcrf(t0() + 5.0);
      const Vec3 v_body = q * Vec3::UnitY();
      EXPECT_LT((v_body - Vec3::UnitX()).norm(), 1e-12) << "a2b=" << v.a2b << " inertial_is_a=" << v.inertial_is_a
                                                        << " first=" << scalar_first << ": " << v_body.transpose();
    }
  }
}

TEST(AemAttitude, SlerpFollowsAConstantRateSpinAndHandlesSignFlips) {
  AemSegment seg = spin_segment(1.5, 120.0, 30.0);
  // Flip the sign of every other node: the same attitudes, so the same result.
  for (size_t i = 1; i < seg.quaternions.size(); i += 2) seg.quaternions[i].q.coeffs() *= -1.0;
  const AemAttitude att(file_with(seg), "spin.aem");
  for (double t = 0; t <= 120.0; t += 3.7) {
    // Slerp is exact for a rotation about a fixed axis at a constant rate.
    const Eigen::Quaterniond want = about(Vec3(0.2, -0.3, 1.0), 1.5 * t).conjugate();
    EXPECT_LT(att.q_body_gcrf(t0() + t).angularDistance(want), 1e-12) << t;
  }
  EXPECT_EQ(att.valid_span().end, t0() + 120.0);
  EXPECT_THROW(att.q_body_gcrf(t0() + 121.0), InputError);
}

TEST(AemAttitude, EME2000AppliesTheFrameBias) {
  AemSegment seg = spin_segment(0.0, 10.0, 10.0);
  const AemAttitude gcrf(file_with(seg), "g.aem");
  seg.ref_frame_a = "EME2000";
  const AemAttitude eme(file_with(seg), "e.aem");
  const double mas = gcrf.q_body_gcrf(t0()).angularDistance(eme.q_body_gcrf(t0())) * kRadToDeg * 3600e3;
  EXPECT_NEAR(mas, 23.15, 0.1);  // the frame bias rotation angle (see oem_test)
}

constexpr const char* kGoodAem = R"(CCSDS_AEM_VERS = 1.0
CREATION_DATE = 2026-03-01T00:00:00
ORIGINATOR = TEST
META_START
OBJECT_NAME = SAT
OBJECT_ID = 2026-001A
REF_FRAME_A = EME2000
REF_FRAME_B = SC_BODY_1
ATTITUDE_DIR = A2B
TIME_SYSTEM = UTC
START_TIME = 2026-03-20T00:00:00
STOP_TIME = 2026-03-20T00:00:20
ATTITUDE_TYPE = QUATERNION
QUATERNION_TYPE = LAST
META_STOP
DATA_START
2026-03-20T00:00:00 0.0 0.0 0.0 1.0
2026-03-20T00:00:10 0.0 0.0 0.7071067811865476 0.7071067811865476
2026-03-20T00:00:20 0.0 0.0 1.0 0.0
DATA_STOP
)";

/// kGoodAem with its first `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) { return test::edited(kGoodAem, from, to); }

TEST(Aem, ReadsAHandWrittenFile) {
  const AemFile f = parse_aem(kGoodAem, "good.aem");
  ASSERT_EQ(f.segments.size(), 1u);
  EXPECT_FALSE(f.segments[0].scalar_first);
  EXPECT_EQ(f.segments[0].quaternions[1].q.w(), 0.7071067811865476);
  const AemAttitude att(f, "good.aem");
  // 0 -> 90 -> 180 deg about Z: at 5 s, 45 deg.
  EXPECT_NEAR(att.q_body_gcrf(t0() + 5.0).angularDistance(att.q_body_gcrf(t0())) * kRadToDeg, 45.0, 1e-9);
}

TEST(Aem, EveryMalformedInputNamesItsLine) {
  const std::vector<test::BadText> cases = {
      {"empty", "", 1, "empty file"},
      {"not an AEM", "CCSDS_OEM_VERS = 2.0\n", 1, "first line must be CCSDS_AEM_VERS"},
      {"version", edited("= 1.0", "= 2.0"), 1, "not supported"},
      {"unknown key", edited("OBJECT_ID", "SPIN = 1\nOBJECT_ID"), 6, "unknown AEM metadata keyword SPIN"},
      {"missing key", edited("QUATERNION_TYPE = LAST\n", ""), 14, "lacks the required QUATERNION_TYPE"},
      {"attitude type", edited("TYPE = QUATERNION\n", "TYPE = EULER_ANGLE\n"), 13,
       "ATTITUDE_TYPE EULER_ANGLE is not supported"},
      {"quaternion type", edited("= LAST", "= MIDDLE"), 14, "FIRST or LAST"},
      {"direction", edited("= A2B", "= B2B"), 9, "A2B or B2A"},
      {"frame", edited("REF_FRAME_A = EME2000", "REF_FRAME_A = ITRF2000"), 7, "ITRF2000 is not supported"},
      {"two bodies", edited("REF_FRAME_A = EME2000", "REF_FRAME_A = SC_BODY_2"), 8, "neither frame is inertial"},
      {"time system", edited("= UTC", "= UT1"), 10, "TIME_SYSTEM UT1 is not supported"},
      {"bad epoch", edited("START_TIME = 2026-03-20T00:00:00", "START_TIME = 2026-13-20T00:00:00"), 11, "month"},
      {"no DATA_START", edited("DATA_START\n", ""), 16, "expected DATA_START"},
      {"no DATA_STOP", edited("DATA_STOP\n", ""), 16, "DATA_START without a matching DATA_STOP"},
      {"fields", edited(" 0.0 0.0 0.0 1.0", " 0.0 0.0 1.0"), 17, "found 4 fields"},
      {"number", edited("0.0 0.0 1.0 0.0", "0.0 0.0 1.0 O.0"), 19, "field 5 (\"O.0\") is not a number"},
      {"norm", edited("0.0 0.0 1.0 0.0", "0.0 0.0 1.1 0.0"), 19, "not a unit quaternion"},
      {"order", edited("00:00:20 0.0", "00:00:05 0.0"), 19, "not after the previous data line's (line 18)"},
      {"outside", edited("00:00:20 0.0", "00:00:30 0.0"), 19, "outside the segment's START_TIME..STOP_TIME"},
      {"keyword in data", edited("DATA_STOP", "FOO = 1\nDATA_STOP"), 20, "unexpected keyword FOO"},
      {"junk after data", std::string(kGoodAem) + "hello\n", 21, "expected META_START"},
  };
  test::expect_each_refused(cases, "bad.aem", parse_aem);
}

}  // namespace
}  // namespace umbra
