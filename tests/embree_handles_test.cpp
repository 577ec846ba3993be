// Tests of the raytrace module's private Embree wrappers: RAII ownership and the error path (an
// error Embree reports through its C callback comes out of check() as an InternalError).

#include "internal/embree_handles.hpp"

#include "umbra/model/error.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace umbra::raytrace_internal {
namespace {

static_assert(!std::is_copy_constructible_v<SceneHandle> && !std::is_copy_assignable_v<SceneHandle>);
static_assert(std::is_nothrow_move_constructible_v<SceneHandle> && std::is_nothrow_move_assignable_v<SceneHandle>);
static_assert(!std::is_copy_constructible_v<GeometryHandle> && !std::is_copy_constructible_v<DeviceHandle>);

TEST(EmbreeDevice, SharedIsOneDevice) {
  EXPECT_EQ(EmbreeDevice::shared().get(), EmbreeDevice::shared().get());
  EXPECT_NE(EmbreeDevice::shared()->get(), nullptr);
}

TEST(EmbreeHandle, MoveTransfersOwnership) {
  EmbreeDevice device;
  SceneHandle a(rtcNewScene(device.get()));
  ASSERT_TRUE(a);
  const RTCScene raw = a.get();
  SceneHandle b(std::move(a));
  EXPECT_FALSE(a);  // NOLINT(bugprone-use-after-move): the moved-from state is what is tested
  EXPECT_EQ(b.get(), raw);
  SceneHandle c;
  c = std::move(b);
  EXPECT_EQ(c.get(), raw);
  c.reset();
  EXPECT_FALSE(c);
  device.check("scene handles");  // no error: every release was of a live reference
}

TEST(EmbreeDevice, CheckPassesWithoutErrors) {
  EmbreeDevice device;
  SceneHandle scene(rtcNewScene(device.get()));
  rtcCommitScene(scene.get());
  EXPECT_NO_THROW(device.check("rtcCommitScene"));
}

TEST(EmbreeDevice, RecordedErrorBecomesInternalError) {
  EmbreeDevice device;
  SceneHandle scene(rtcNewScene(device.get()));
  // A geometry attached without rtcCommitGeometry makes rtcCommitScene fail (invalid operation);
  // Embree reports it through the callback, it does not throw.
  GeometryHandle geometry(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  rtcAttachGeometry(scene.get(), geometry.get());
  rtcCommitScene(scene.get());
  try {
    device.check("rtcCommitScene");
    FAIL() << "expected InternalError";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rtcCommitScene"), std::string::npos) << what;
    EXPECT_NE(what.find("RTC_ERROR_INVALID_OPERATION"), std::string::npos) << what;
  }
  // The record was cleared by the check that reported it.
  EXPECT_NO_THROW(device.check("after"));
}

TEST(EmbreeDevice, SeveralErrorsAreCounted) {
  EmbreeDevice device;
  GeometryHandle geometry(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  for (int i = 0; i < 3; ++i) {
    // A vertex buffer of unsigned ints is not a valid vertex format.
    EXPECT_EQ(rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_UINT, 4, 4), nullptr);
  }
  try {
    device.check("rtcSetNewGeometryBuffer");
    FAIL() << "expected InternalError";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("(and 2 more)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace umbra::raytrace_internal
