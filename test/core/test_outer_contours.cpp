// The circularity check's own outline tools against the OpenCV calls they replace, on random
// patches: closing (cv::morphologyEx), outer contours (cv::findContours RETR_EXTERNAL with
// CHAIN_APPROX_NONE) and their measures (pointPolygonTest, arcLength, contourArea, drawContours).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "glassfuse/binary_closing.hpp"
#include "glassfuse/outer_contours.hpp"

namespace glassfuse {
namespace {

// Speckle-like shapes: rings with notches, disks with holes, noise of a given density, blobs
// touching the patch border, and blobs nested in other blobs' holes.
cv::Mat random_patch(cv::RNG& rng, int size, double noise) {
  cv::Mat patch(size, size, CV_8UC1, cv::Scalar(0));
  for (int k = rng.uniform(1, 5); k > 0; --k) {
    const cv::Point centre(rng.uniform(-5, size + 5), rng.uniform(-5, size + 5));
    const int radius = rng.uniform(1, size / 2 + 1);
    cv::circle(patch, centre, radius, cv::Scalar(255), rng.uniform(0, 2) == 0 ? cv::FILLED : rng.uniform(1, 6));
    if (radius > 4) cv::circle(patch, centre, radius / 3, cv::Scalar(0), cv::FILLED);  // a saturated core
    if (radius > 8) cv::circle(patch, centre, radius / 6, cv::Scalar(255), cv::FILLED);  // a blob in the hole
  }
  cv::Mat flips(patch.size(), CV_32FC1);
  rng.fill(flips, cv::RNG::UNIFORM, 0.0, 1.0);
  patch.setTo(cv::Scalar(0), flips < noise / 2);
  patch.setTo(cv::Scalar(255), flips > 1.0 - noise / 2);
  return patch;
}

TEST(BinaryClosing, EqualsMorphologyExWithAnEllipse) {
  cv::RNG rng(11);
  BinaryClosing closing;
  for (int trial = 0; trial < 200; ++trial) {
    const cv::Mat patch = random_patch(rng, rng.uniform(3, 90), trial % 3 == 0 ? 0.3 : 0.05);
    const int radius = rng.uniform(0, 7);
    cv::Mat reference;
    const cv::Mat& ours = closing.apply(patch, radius);
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * radius + 1, 2 * radius + 1});
    cv::morphologyEx(patch, reference, cv::MORPH_CLOSE, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
    ASSERT_EQ(cv::countNonZero(ours != reference), 0) << "trial " << trial << ", radius " << radius;
  }
}

bool same_points(std::vector<cv::Point> a, std::vector<cv::Point> b) {
  auto order = [](const cv::Point& p, const cv::Point& q) { return p.y != q.y ? p.y < q.y : p.x < q.x; };
  std::sort(a.begin(), a.end(), order);
  std::sort(b.begin(), b.end(), order);
  return a == b;
}

TEST(OuterContours, EqualFindContoursAndItsMeasures) {
  cv::RNG rng(5);
  OuterContours ours;
  int contours_compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const cv::Mat patch = random_patch(rng, rng.uniform(1, 100), trial % 4 == 0 ? 0.5 : 0.03);
    ours.find(patch);
    std::vector<std::vector<cv::Point>> reference;
    cv::findContours(patch.clone(), reference, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    ASSERT_EQ(ours.count(), static_cast<int>(reference.size())) << "trial " << trial;
    for (int i = 0; i < ours.count(); ++i) {
      const std::vector<cv::Point> points(ours.begin(i), ours.end(i));
      // The same contour, point for point (OpenCV orders its contours differently).
      int match = -1;
      for (size_t j = 0; j < reference.size() && match < 0; ++j) {
        if (reference[j].size() == points.size() && same_points(reference[j], points)) match = static_cast<int>(j);
      }
      ASSERT_GE(match, 0) << "trial " << trial << ", contour " << i;
      const std::vector<cv::Point>& theirs = reference[static_cast<size_t>(match)];
      // OpenCV takes the square roots in float: the measures agree to float precision.
      const double perimeter = cv::arcLength(theirs, true);
      EXPECT_NEAR(ours.perimeter(i), perimeter, 1e-6 * std::max(1.0, perimeter));
      EXPECT_NEAR(ours.area(i), cv::contourArea(theirs), 1e-9);
      EXPECT_EQ(ours.bounding_box(i), cv::boundingRect(theirs));
      for (int k = 0; k < 5; ++k) {
        const cv::Point2f probe(rng.uniform(-3.f, patch.cols + 3.f), rng.uniform(-3.f, patch.rows + 3.f));
        const double distance = cv::pointPolygonTest(theirs, probe, true);
        EXPECT_NEAR(ours.signed_distance(i, probe), distance, 1e-6 * std::max(1.0, std::abs(distance)));
      }
      cv::Mat drawn(patch.size(), CV_8UC1, cv::Scalar(0));
      const cv::Mat& filled = ours.fill(i);
      cv::drawContours(drawn, reference, match, cv::Scalar(255), cv::FILLED);
      ASSERT_EQ(cv::countNonZero(filled != drawn), 0) << "trial " << trial << ", contour " << i;
      ++contours_compared;
    }
  }
  EXPECT_GT(contours_compared, 1000);
}

}  // namespace
}  // namespace glassfuse
