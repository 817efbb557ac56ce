// Place recognition on synthetic views of a textured wall facing a level camera: a sideways step
// of the robot shifts the image by fx * step / depth pixels, so two crops of one large texture are
// two views whose relative pose is known exactly.
#include "loop/place_recognizer.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace testbed::loop {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr double kFx = 577.0;   // 58 degrees over 640 px, as the Xtion
constexpr double kDepth = 2.0;  // m, the wall
constexpr double kHeightM = 0.45;

// Random shapes in random colors (cv::RNG seeded here: the texture is the test's fixture).
cv::Mat Texture(int width, std::uint64_t seed) {
  cv::Mat t(kHeight, width, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::RNG rng(seed);
  for (int i = 0; i < width; ++i) {
    const cv::Point c(rng.uniform(0, width), rng.uniform(0, kHeight));
    const cv::Scalar color(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    const int r = rng.uniform(4, 30);
    if (i % 2) {
      cv::circle(t, c, r, color, cv::FILLED);
    } else {
      cv::rectangle(t, c, c + cv::Point(r, r / 2 + 3), color, cv::FILLED);
    }
  }
  return t;
}

RgbdFrame View(const cv::Mat& texture, int left, std::int64_t stamp) {
  RgbdFrame f;
  f.stamp_ns = stamp;
  f.rgb = texture(cv::Rect(left, 0, kWidth, kHeight)).clone();
  f.depth = cv::Mat(kHeight, kWidth, CV_32FC1, cv::Scalar(kDepth));
  return f;
}

// Level camera at kHeightM: base x = optical z, base y = -optical x, base z = -optical y + h.
CameraExtrinsics LevelCamera() {
  CameraExtrinsics e;
  e.rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  e.translation = {0.0, 0.0, kHeightM};
  return e;
}

PlaceRecognizer Recognizer() {
  return PlaceRecognizer(PlaceRecognitionOptions{}, {kFx, kFx, kWidth / 2.0, kHeight / 2.0},
                         LevelCamera());
}

TEST(ExtractKeyframe, EveryFeatureHasItsPointOnTheWall) {
  const cv::Mat tex = Texture(kWidth, 1);
  const Keyframe kf =
      ExtractKeyframe(View(tex, 0, 1), {kFx, kFx, 320, 240}, LevelCamera(), KeyframeOptions{});
  ASSERT_GT(kf.descriptors.rows, 100);
  ASSERT_EQ(kf.points.size(), static_cast<std::size_t>(kf.descriptors.rows));
  for (const Eigen::Vector3d& p : kf.points) {
    EXPECT_NEAR(p.x(), kDepth, 1e-6);
    // The image spans +-cy / fy * depth = +-0.83 m about the camera's height.
    EXPECT_NEAR(p.z(), kHeightM, 0.84);
  }
}

TEST(PlaceRecognizer, ASidewaysStepIsRecoveredFromTheImages) {
  // The robot steps 0.2 m to its left: the wall moves fx * 0.2 / 2 = 57.7 px to the right in the
  // image, i.e. the second view is the crop 58 px further left (0.201 m).
  const cv::Mat tex = Texture(2 * kWidth, 2);
  const int shift = 58;
  const double step = shift * kDepth / kFx;
  PlaceRecognizer places = Recognizer();
  const PlaceQuery first = places.AddKeyframe(View(tex, 200, 1), 0.0);
  EXPECT_FALSE(first.found);
  EXPECT_EQ(first.compared, 0);
  const PlaceQuery again = places.AddKeyframe(View(tex, 200 - shift, 2), 20.0);
  EXPECT_EQ(again.compared, 1);
  ASSERT_TRUE(again.found);
  EXPECT_EQ(again.match.keyframe, 0);
  EXPECT_EQ(again.match.keyframe_stamp_ns, 1);
  EXPECT_EQ(again.match.query_stamp_ns, 2);
  EXPECT_GE(again.match.inliers, PlaceRecognitionOptions{}.min_inliers);
  // Pixel-exact keypoints on an exact plane: the pose to about the pixel's footprint (3.5 mm).
  EXPECT_NEAR(again.match.relative.x, 0.0, 0.01);
  EXPECT_NEAR(again.match.relative.y, step, 0.01);
  EXPECT_NEAR(again.match.relative.theta, 0.0, 0.01);
  // The covariance holds at least the floors.
  EXPECT_GE(again.match.covariance(0, 0), 0.05 * 0.05);
  EXPECT_GE(again.match.covariance(2, 2), 0.026 * 0.026);
}

TEST(PlaceRecognizer, KeyframesJustPassedAreNotCompared) {
  const cv::Mat tex = Texture(kWidth, 3);
  PlaceRecognizer places = Recognizer();
  places.AddKeyframe(View(tex, 0, 1), 0.0);
  const PlaceQuery q = places.AddKeyframe(View(tex, 0, 2), 1.0);  // under min_travel_m behind
  EXPECT_EQ(q.compared, 0);
  EXPECT_FALSE(q.found);
  EXPECT_EQ(places.keyframes().size(), 2u);
}

TEST(PlaceRecognizer, AnotherWallIsNoLoop) {
  PlaceRecognizer places = Recognizer();
  places.AddKeyframe(View(Texture(kWidth, 4), 0, 1), 0.0);
  const PlaceQuery q = places.AddKeyframe(View(Texture(kWidth, 5), 0, 2), 20.0);
  EXPECT_EQ(q.compared, 1);
  EXPECT_FALSE(q.found);
}

// Two places that look alike on purpose (the same poster on two walls, as the scenes' door signs):
// appearance and geometry both agree, so verification passes. Only the filter, which knows the
// places lie apart, can reject it (slam/rbpf_loop_test.cpp, ALoopToARepeatedPlace...).
TEST(PlaceRecognizer, ARepeatedPlaceIsVerifiedLikeATrueOne) {
  const cv::Mat poster = Texture(kWidth, 7);
  PlaceRecognizer places = Recognizer();
  places.AddKeyframe(View(poster, 0, 1), 0.0);                        // the poster at one door
  const PlaceQuery q = places.AddKeyframe(View(poster, 0, 2), 12.0);  // its copy 12 m on
  ASSERT_TRUE(q.found);
  EXPECT_NEAR(q.match.relative.x, 0.0, 0.01);  // "the same place"
  EXPECT_NEAR(q.match.relative.y, 0.0, 0.01);
}

TEST(PlaceRecognizer, AFrameWithoutDepthHasNoFeatures) {
  PlaceRecognizer places = Recognizer();
  RgbdFrame f = View(Texture(kWidth, 6), 0, 1);
  f.depth.setTo(0.0f);
  const PlaceQuery q = places.AddKeyframe(f, 0.0);
  EXPECT_EQ(q.features, 0);
  EXPECT_FALSE(q.found);
}

}  // namespace
}  // namespace testbed::loop
