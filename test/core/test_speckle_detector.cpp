#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "glassfuse/speckle_detector.hpp"
#include "synthetic.hpp"

namespace glassfuse::test {
namespace {

void expect_equal_to_filter2d(const cv::Mat& valid, const SpeckleParams& params, const cv::Rect& roi) {
  SpeckleDetector detector(params);
  detector.compute_responses(valid, roi);
  cv::Mat as_float, disk_ref, ring_ref;
  valid.convertTo(as_float, CV_32F);
  cv::filter2D(as_float, disk_ref, CV_32F, bright_disk_kernel(params.r_bright), cv::Point(-1, -1), 0,
               cv::BORDER_CONSTANT);
  cv::filter2D(as_float, ring_ref, CV_32F, dark_ring_kernel(params.r_in, params.r_out), cv::Point(-1, -1), 0,
               cv::BORDER_CONSTANT);
  EXPECT_LE(cv::norm(detector.disk_response(), disk_ref(roi), cv::NORM_INF), 1e-5);
  EXPECT_LE(cv::norm(detector.ring_response(), ring_ref(roi), cv::NORM_INF), 1e-5);
}

TEST(SpeckleDetector, KernelsAreThePapersNormalisedDiskAndRing) {
  const cv::Mat disk = bright_disk_kernel(21), ring = dark_ring_kernel(11, 21);
  EXPECT_EQ(disk.rows, 43);
  EXPECT_NEAR(cv::sum(disk)[0], 1.0, 1e-6);
  EXPECT_NEAR(cv::sum(ring)[0], 1.0, 1e-6);
  EXPECT_GT(disk.at<float>(21, 21), 0.f);
  EXPECT_EQ(ring.at<float>(21, 21), 0.f);           // centre: inside r_in
  EXPECT_EQ(ring.at<float>(21, 21 + 11), 0.f);      // on r_in: excluded (r_in < r)
  EXPECT_GT(ring.at<float>(21, 21 + 12), 0.f);
  EXPECT_GT(ring.at<float>(21, 21 + 21), 0.f);      // on r_out: included
  EXPECT_EQ(disk.at<float>(0, 0), 0.f);
}

TEST(SpeckleDetector, FastResponsesEqualFilter2DOnRandomImage) {
  std::mt19937 random(5);
  cv::Mat valid(480, 640, CV_8UC1);
  for (int y = 0; y < valid.rows; ++y)
    for (int x = 0; x < valid.cols; ++x) valid.at<uint8_t>(y, x) = (random() % 3 == 0) ? 1 : 0;
  expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(120, 90, 400, 300));
  // ROI touching the image border: the kernel reads zeros outside, as BORDER_CONSTANT 0.
  expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(0, 0, 640, 480));
  SpeckleParams other;
  other.r_bright = 15;
  other.r_in = 6;
  other.r_out = 18;
  expect_equal_to_filter2d(valid, other, cv::Rect(7, 300, 200, 180));
}

// Images narrower and lower than the kernels, ROIs of one column at the left border: the padded
// rows start before the image and may hold no pixel of it (the depth_frame fuzzer's inputs).
TEST(SpeckleDetector, FastResponsesEqualFilter2DOnImagesSmallerThanTheKernels) {
  std::mt19937 random(11);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(5, 3), cv::Size(30, 20), cv::Size(50, 44), cv::Size(90, 7)}) {
    cv::Mat valid(size, CV_8UC1);
    for (int y = 0; y < valid.rows; ++y)
      for (int x = 0; x < valid.cols; ++x) valid.at<uint8_t>(y, x) = (random() % 2 == 0) ? 1 : 0;
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(0, 0, size.width, size.height));
    expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(0, 0, 1, size.height));
    expect_equal_to_filter2d(valid, SpeckleParams{}, cv::Rect(size.width - 1, 0, 1, 1));
    SpeckleDetector detector(SpeckleParams{});
    EXPECT_TRUE(detector.detect(cv::Mat::zeros(size, CV_8UC1), cv::Rect(0, 0, size.width, size.height)).empty());
  }
  // A coarse scale of a one-pixel-wide frame has rows but no column: its row pointers are null.
  SpeckleDetector detector(SpeckleParams{});
  EXPECT_TRUE(detector.detect(cv::Mat(5, 0, CV_8UC1), cv::Rect(0, 0, 1, 5)).empty());
}

TEST(SpeckleDetector, FastResponsesEqualFilter2DOnSyntheticSpeckle) {
  cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
  draw_speckle(depth, {330.f, 250.f}, 16.f, 2.0f, 5.f);
  expect_equal_to_filter2d(valid_of(depth), SpeckleParams{}, cv::Rect(120, 90, 400, 300));
}

TEST(SpeckleDetector, FindsASyntheticSpeckleWithinOnePixel) {
  for (const float core : {0.f, 5.f}) {
    cv::Mat depth = framed_pane(cv::Rect(100, 60, 440, 360));
    const cv::Point2f centre(347.f, 221.f);
    draw_speckle(depth, centre, 17.f, 1.8f, core);
    SpeckleDetector detector;
    const auto& candidates = detector.detect(valid_of(depth), cv::Rect(120, 90, 400, 300));
    ASSERT_FALSE(candidates.empty()) << "core " << core;
    EXPECT_LE(cv::norm(candidates.front().pixel - centre), 1.0) << "core " << core;
    EXPECT_GE(candidates.front().disk_score, 0.3f);
    EXPECT_LE(candidates.front().disk_score, 0.9f);
  }
}

TEST(SpeckleDetector, AFullWallGivesNoCandidate) {
  // Response 1.0 everywhere: above score_max, so no peak.
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.5f));
  SpeckleDetector detector;
  EXPECT_TRUE(detector.detect(valid_of(depth), cv::Rect(120, 90, 400, 300)).empty());
}

// The detector's pairing written out plainly from what it promises, on its own response maps:
// peaks are the maxima of their (2 peak_radius + 1)^2 window with a score in [score_min,
// score_max], strongest first (ties in row-major order), each kept one claiming the disk of
// peak_radius around it; a disk peak pairs with the nearest ring peak strictly within r_out (ties
// to the stronger); its centre is the centroid of its plateau (4-connected pixels within r_B of it
// at its score); a centre within 2 px (L1) of a kept one is dropped.
struct ReferencePeak {
  float score;
  int x, y;
};

std::vector<ReferencePeak> reference_peaks(const cv::Mat& response, const SpeckleParams& p) {
  const int k = p.peak_radius;
  cv::Mat window_max;
  cv::dilate(response, window_max, cv::getStructuringElement(cv::MORPH_RECT, {2 * k + 1, 2 * k + 1}));
  std::vector<ReferencePeak> peaks;
  for (int y = 0; y < response.rows; ++y) {
    for (int x = 0; x < response.cols; ++x) {
      const float r = response.at<float>(y, x);
      if (r >= p.score_min && r <= p.score_max && r >= window_max.at<float>(y, x)) peaks.push_back({r, x, y});
    }
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
  std::vector<ReferencePeak> kept;
  for (const auto& peak : peaks) {
    bool claimed = false;
    for (const auto& other : kept) {
      claimed = claimed || (peak.x - other.x) * (peak.x - other.x) + (peak.y - other.y) * (peak.y - other.y) <= k * k;
    }
    if (!claimed) kept.push_back(peak);
  }
  return kept;
}

cv::Point2f reference_plateau_centre(const cv::Mat& disk, const ReferencePeak& peak, int r_bright) {
  cv::Mat seen(disk.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> todo{{peak.x, peak.y}};
  seen.at<uint8_t>(peak.y, peak.x) = 1;
  double sx = 0, sy = 0;
  int n = 0;
  while (!todo.empty()) {
    const cv::Point q = todo.back();
    todo.pop_back();
    sx += q.x;
    sy += q.y;
    ++n;
    for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point t = q + d;
      if (t.x < 0 || t.y < 0 || t.x >= disk.cols || t.y >= disk.rows || seen.at<uint8_t>(t) != 0) continue;
      if ((t.x - peak.x) * (t.x - peak.x) + (t.y - peak.y) * (t.y - peak.y) > r_bright * r_bright) continue;
      if (disk.at<float>(t) < peak.score - 1e-6f) continue;
      seen.at<uint8_t>(t) = 1;
      todo.push_back(t);
    }
  }
  return {static_cast<float>(sx / n), static_cast<float>(sy / n)};
}

// The pairs the reference finds on exact response maps (ROI coordinates), in image pixels.
std::vector<SpeckleCandidate> reference_pairs(const cv::Mat& disk_map, const cv::Mat& ring_map, const SpeckleParams& p,
                                              const cv::Rect& roi) {
  const std::vector<ReferencePeak> disks = reference_peaks(disk_map, p);
  const std::vector<ReferencePeak> rings = reference_peaks(ring_map, p);
  std::vector<SpeckleCandidate> expected;
  for (const auto& disk : disks) {
    if (expected.size() >= SpeckleDetector::kMaxPairs) break;
    int best = p.r_out * p.r_out;
    const ReferencePeak* nearest = nullptr;
    for (const auto& ring : rings) {  // strongest first: a tie keeps the first
      const int d2 = (ring.x - disk.x) * (ring.x - disk.x) + (ring.y - disk.y) * (ring.y - disk.y);
      if (d2 < best) {
        best = d2;
        nearest = &ring;
      }
    }
    if (nearest == nullptr) continue;
    const cv::Point2f centre = reference_plateau_centre(disk_map, disk, p.r_bright) +
                               cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    bool duplicate = false;
    for (const auto& c : expected) duplicate = duplicate || std::abs(c.pixel.x - centre.x) + std::abs(c.pixel.y - centre.y) <= 2.f;
    if (duplicate) continue;
    expected.push_back({centre, disk.score, nearest->score,
                        cv::Point2f(static_cast<float>(nearest->x + roi.x), static_cast<float>(nearest->y + roi.y)),
                        p.r_bright});
  }
  return expected;
}

void expect_same_pairs(const std::vector<SpeckleCandidate>& found, const std::vector<SpeckleCandidate>& expected,
                       const std::string& what) {
  ASSERT_EQ(found.size(), expected.size()) << what;
  for (size_t i = 0; i < found.size(); ++i) {
    EXPECT_NEAR(found[i].pixel.x, expected[i].pixel.x, 1e-3) << what << " pair " << i;
    EXPECT_NEAR(found[i].pixel.y, expected[i].pixel.y, 1e-3) << what << " pair " << i;
    EXPECT_EQ(found[i].disk_score, expected[i].disk_score) << what << " pair " << i;
    EXPECT_EQ(found[i].ring_score, expected[i].ring_score) << what << " pair " << i;
    EXPECT_EQ(found[i].ring_pixel, expected[i].ring_pixel) << what << " pair " << i;
  }
}

// Blobs of every size, bars (ridges of equal score: long plateaus), and noise: hundreds of peaks.
void draw_clutter(cv::Mat& valid, std::mt19937& random, int blobs, int bars, int dots, uint8_t value) {
  // One draw per statement: the order in which a call's arguments are evaluated differs between
  // compilers (GCC and clang drew different images from the same seed).
  const auto draw = [&](int n) { return static_cast<int>(random() % static_cast<unsigned>(n)); };
  for (int i = 0; i < blobs; ++i) {
    const int x = draw(valid.cols);
    const int y = draw(valid.rows);
    const int radius = 2 + draw(10);
    cv::circle(valid, {x, y}, radius, cv::Scalar(value), cv::FILLED);
  }
  for (int i = 0; i < bars; ++i) {
    const int x = draw(valid.cols);
    const int y = draw(valid.rows);
    const int dx = draw(120) - 60;
    const int dy = draw(120) - 60;
    const int thickness = 1 + draw(4);
    cv::line(valid, {x, y}, {x + dx, y + dy}, cv::Scalar(value), thickness);
  }
  for (int i = 0; i < dots; ++i) {
    const int y = draw(valid.rows);
    const int x = draw(valid.cols);
    valid.at<uint8_t>(y, x) = value;
  }
}

SpeckleParams small_kernels() {
  SpeckleParams p;
  p.r_bright = 8;
  p.r_in = 4;
  p.r_out = 8;  // as the bank's kernels: the outer disk is the bright one
  p.peak_radius = 2;
  return p;
}

TEST(SpeckleDetector, PairsEqualAPlainReferenceOnImagesWithManyPeaks) {
  std::mt19937 random(11);
  for (int trial = 0; trial < 6; ++trial) {
    cv::Mat valid(240, 320, CV_8UC1, cv::Scalar(0));
    draw_clutter(valid, random, 150, 8, 400, 1);
    const SpeckleParams p = trial % 2 == 1 ? small_kernels() : SpeckleParams{};
    const cv::Rect roi(10 * trial, 5 * trial, 280, 200);
    SpeckleDetector detector(p), exact(p);
    const std::vector<SpeckleCandidate> found = detector.detect(valid, roi);
    exact.compute_responses(valid, roi);
    const std::vector<SpeckleCandidate> expected = reference_pairs(exact.disk_response(), exact.ring_response(), p, roi);
    ASSERT_GT(expected.size(), 20u) << "trial " << trial << ": the image should give many pairs";
    expect_same_pairs(found, expected, "trial " + std::to_string(trial));
  }
}

// The plateau centres exactly (same bits) as the plain per-pixel fill gives them: the disk's rows
// as bits for a disk up to 64 px wide, by spans beyond (r_B 32 and 40). Bars give long plateaus that
// the disk clips, and wind through several rows; rows at the ROI's sides clip the disk too.
TEST(SpeckleDetector, PlateauCentresEqualThePerPixelFillExactly) {
  std::mt19937 random(47);
  size_t pairs = 0;
  for (const int r : {6, 8, 21, 31, 32, 40}) {
    cv::Mat valid(240, 320, CV_8UC1, cv::Scalar(0));
    draw_clutter(valid, random, 60, 30, 200, 1);
    SpeckleParams p;
    p.r_bright = r;
    p.r_out = r;
    p.r_in = r / 2;
    p.peak_radius = 2;
    const cv::Rect roi(r % 2 == 0 ? 0 : 17, 9, 300, 231);
    SpeckleDetector detector(p), exact(p);
    const std::vector<SpeckleCandidate> found = detector.detect(valid, roi);
    exact.compute_responses(valid, roi);
    const std::vector<SpeckleCandidate> expected = reference_pairs(exact.disk_response(), exact.ring_response(), p, roi);
    ASSERT_EQ(found.size(), expected.size()) << "r_B " << r;
    ASSERT_GE(expected.size(), 3u) << "r_B " << r << ": the image should give several pairs";
    for (size_t i = 0; i < found.size(); ++i) {
      EXPECT_EQ(found[i].pixel, expected[i].pixel) << "r_B " << r << " pair " << i;
    }
    pairs += expected.size();
  }
  EXPECT_GT(pairs, 150u);
}

// detect() scores only where the score window can be reached: the stand-ins it leaves on solid
// wall and empty space must not change a pair. Walls and empty space cut by clutter whose edges
// give peaks right beside them, patches filled near score_min and score_max, ROIs over the image's
// border, and pyramid cells (weight 4, counts 0..4).
TEST(SpeckleDetector, PrunedScoringGivesThePairsOfTheExactMaps) {
  std::mt19937 random(23);
  size_t all_pairs = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int weight = trial >= 6 ? 4 : 1;
    cv::Mat valid(240, 320, CV_8UC1, cv::Scalar(0));
    draw_clutter(valid, random, 150, 8, 400, static_cast<uint8_t>(weight));
    auto some_rect = [&](int w, int h) {
      return cv::Rect(static_cast<int>(random() % 320) - w / 2, static_cast<int>(random() % 240) - h / 2,
                      static_cast<int>(w / 2 + random() % w), static_cast<int>(h / 2 + random() % h)) &
             cv::Rect(0, 0, 320, 240);
    };
    for (int i = 0; i < 3; ++i) valid(some_rect(120, 100)).setTo(weight);  // solid walls
    for (int i = 0; i < 2; ++i) valid(some_rect(100, 80)).setTo(0);        // empty space
    for (int i = 0; i < 4; ++i) {  // patches at about score_min's and score_max's density
      const cv::Rect patch = some_rect(50, 50);
      const unsigned percent = i % 2 == 0 ? 30 : 90;
      for (int y = patch.y; y < patch.y + patch.height; ++y)
        for (int x = patch.x; x < patch.x + patch.width; ++x)
          valid.at<uint8_t>(y, x) = random() % 100 < percent ? static_cast<uint8_t>(weight) : 0;
    }
    draw_clutter(valid, random, 40, 4, 100, 0);  // holes in the walls
    if (weight > 1) {  // partly filled cells
      for (int i = 0; i < 3000; ++i) {
        uint8_t& cell = valid.at<uint8_t>(static_cast<int>(random() % 240), static_cast<int>(random() % 320));
        cell = static_cast<uint8_t>(random() % (weight + 1));
      }
    }
    const SpeckleParams p = trial % 2 == 1 ? small_kernels() : SpeckleParams{};
    const cv::Rect roi = trial % 3 == 2 ? cv::Rect(0, 0, 320, 240) : cv::Rect(15 * trial, 4 * trial, 250, 190);
    SpeckleDetector detector(p, weight), exact(p, weight);
    const std::vector<SpeckleCandidate> found = detector.detect(valid, roi);
    exact.compute_responses(valid, roi);
    const std::string what = "trial " + std::to_string(trial);
    // The stand-ins: where the maps differ, the exact response is outside the window on their side.
    const float lo = static_cast<float>(p.score_min), hi = static_cast<float>(p.score_max);
    int stood_in = 0;
    for (const bool disk : {true, false}) {
      const cv::Mat& pruned_map = disk ? detector.disk_response() : detector.ring_response();
      const cv::Mat& exact_map = disk ? exact.disk_response() : exact.ring_response();
      ASSERT_EQ(pruned_map.size(), exact_map.size()) << what;
      for (int y = 0; y < exact_map.rows; ++y) {
        for (int x = 0; x < exact_map.cols; ++x) {
          const float v = pruned_map.at<float>(y, x), e = exact_map.at<float>(y, x);
          if (v == e) continue;
          ++stood_in;
          if (v == SpeckleDetector::kBelowWindow) {
            EXPECT_LT(e, lo - 1e-5f) << what << " at " << x << "," << y;
          } else {
            EXPECT_EQ(v, SpeckleDetector::kAboveWindow) << what << " at " << x << "," << y;
            EXPECT_GT(e, hi + 1e-5f) << what << " at " << x << "," << y;
          }
        }
      }
    }
    const std::vector<SpeckleCandidate> expected = reference_pairs(exact.disk_response(), exact.ring_response(), p, roi);
    // Measured: 2464-27630 of the two maps' 95000-153600 pixels stood in, 2-96 pairs per trial.
    EXPECT_GT(stood_in, 2000) << what << ": the walls and the empty space should be skipped";
    ASSERT_GE(expected.size(), 2u) << what;
    all_pairs += expected.size();
    expect_same_pairs(found, expected, what);
  }
  EXPECT_GT(all_pairs, 150u) << "the images should give many pairs";
}

// A map whose cells exceed the detector's cell weight breaks the bound on a kernel's empty cells:
// then every pixel is scored, and the pairs are still those of the exact maps.
TEST(SpeckleDetector, CellsAboveTheirWeightAreScoredExactly) {
  std::mt19937 random(31);
  cv::Mat valid(240, 320, CV_8UC1, cv::Scalar(0));
  valid(cv::Rect(0, 0, 160, 240)).setTo(1);
  draw_clutter(valid, random, 80, 6, 300, 2);
  const SpeckleParams p = small_kernels();
  const cv::Rect roi(20, 20, 280, 200);
  SpeckleDetector detector(p), exact(p);
  const std::vector<SpeckleCandidate> found = detector.detect(valid, roi);
  exact.compute_responses(valid, roi);
  EXPECT_EQ(cv::norm(detector.disk_response(), exact.disk_response(), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(detector.ring_response(), exact.ring_response(), cv::NORM_INF), 0.0);
  expect_same_pairs(found, reference_pairs(exact.disk_response(), exact.ring_response(), p, roi), "cells of 2");
}

}  // namespace
}  // namespace glassfuse::test
