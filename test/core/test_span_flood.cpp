// The scanline flood against cv::connectedComponents: on random patches, boxes and seeds, it says
// that the seed's 8-connected component inside the box reaches a named side exactly when the
// labelling does, and when it does not, it has seen that whole component.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "glassfuse/span_flood.hpp"

namespace glassfuse {
namespace {

TEST(SpanFlood, ReachesASideExactlyWhenTheSeedsComponentDoes) {
  cv::RNG rng(2026);
  SpanFlood flood;
  int reached = 0, enclosed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const cv::Size size(rng.uniform(3, 120), rng.uniform(3, 120));
    cv::Mat binary(size, CV_8UC1, cv::Scalar(0));
    for (int k = rng.uniform(1, 8); k > 0; --k) {
      const cv::Point a(rng.uniform(-10, size.width + 10), rng.uniform(-10, size.height + 10));
      if (rng.uniform(0, 2) == 0) {
        cv::circle(binary, a, rng.uniform(1, 40), cv::Scalar(255), rng.uniform(0, 2) == 0 ? cv::FILLED : rng.uniform(1, 4));
      } else {
        const cv::Point b(rng.uniform(-10, size.width + 10), rng.uniform(-10, size.height + 10));
        cv::line(binary, a, b, cv::Scalar(255), rng.uniform(1, 12));  // a bar, maybe diagonal
      }
    }
    cv::Mat flips(size, CV_32FC1);
    rng.fill(flips, cv::RNG::UNIFORM, 0.0, 1.0);
    binary.setTo(cv::Scalar(0), flips < (trial % 4 == 0 ? 0.3 : 0.03));  // dropouts: thin links, diagonal steps
    const int inset = rng.uniform(0, 6);
    const cv::Rect allowed = cv::Rect(inset, inset, size.width - 2 * inset, size.height - 2 * inset) & cv::Rect({0, 0}, size);
    if (allowed.empty()) continue;
    cv::Mat labels;
    cv::connectedComponents(binary(allowed), labels, 8, CV_32S);
    for (int s = 0; s < 6; ++s) {
      const cv::Point seed(rng.uniform(allowed.x, allowed.br().x), rng.uniform(allowed.y, allowed.br().y));
      if (binary.at<uint8_t>(seed) == 0) continue;
      const SpanFlood::Sides sides{rng.uniform(0, 2) == 0, rng.uniform(0, 2) == 0, rng.uniform(0, 2) == 0,
                                   rng.uniform(0, 2) == 0};
      const int label = labels.at<int>(seed - allowed.tl());
      cv::Mat component = labels == label;
      cv::Rect box = cv::boundingRect(component);
      const bool expected = (sides.left && box.x == 0) || (sides.top && box.y == 0) ||
                            (sides.right && box.br().x == allowed.width) || (sides.bottom && box.br().y == allowed.height);
      cv::Rect seen;
      ASSERT_EQ(flood.reaches(binary, allowed, seed, sides, seen), expected) << "trial " << trial << ", seed " << s;
      box += allowed.tl();
      EXPECT_EQ(seen & box, seen) << "it saw only the seed's component";
      if (expected) {
        ++reached;
      } else {
        ++enclosed;
        EXPECT_EQ(seen, box) << "trial " << trial << ": not reaching a side, it saw the whole component";
      }
    }
  }
  EXPECT_GT(reached, 200);
  EXPECT_GT(enclosed, 100);
}

}  // namespace
}  // namespace glassfuse
