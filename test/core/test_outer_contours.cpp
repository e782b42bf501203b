// The circularity check's own outline tools against the OpenCV calls they replace, on random
// patches: closing (cv::morphologyEx), outer contours (cv::findContours RETR_EXTERNAL with
// CHAIN_APPROX_NONE) and their measures (pointPolygonTest, arcLength, contourArea, drawContours),
// and the whole check against the same check written on those calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "glassfuse/binary_closing.hpp"
#include "glassfuse/circularity.hpp"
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

// The closing handed over as padded bits (the circularity check's path) against the bits of the
// byte closing's padded copy, bit for bit: patch widths about the 64-bit words' ends (a box's
// 16-pixel group split across two words), radii 0 to 7, reuse at a smaller size after a larger one.
TEST(BinaryClosing, PaddedBitsEqualTheBitsOfTheClosing) {
  cv::RNG rng(20261225);
  BinaryClosing on_bits, on_bytes;
  RowBits expected;
  int compared = 0;
  for (const int width : {1, 2, 3, 9, 61, 62, 63, 64, 65, 85, 126, 127, 128, 129, 181}) {
    for (int trial = 0; trial < 12; ++trial) {
      const cv::Mat shapes = random_patch(rng, std::max(width, 40), trial % 3 == 0 ? 0.3 : 0.05);
      const cv::Mat patch = shapes(cv::Rect(0, 0, width, rng.uniform(1, shapes.rows + 1))).clone();
      const int radius = trial % 8;
      const RowBits& ours = on_bits.apply_padded(patch, radius);
      expected.set_padded(on_bytes.apply(patch, radius));
      ASSERT_EQ(ours.rows(), expected.rows());
      ASSERT_EQ(ours.cols(), expected.cols());
      for (int y = 0; y < expected.rows(); ++y) {
        for (int w = 0; w < expected.words_per_row(); ++w) {
          ASSERT_EQ(ours.row(y)[w], expected.row(y)[w]) << "width " << width << " rows " << patch.rows << " radius "
                                                         << radius << " row " << y << " word " << w;
        }
      }
      compared += cv::countNonZero(patch) > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 150);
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
      // The filled outline's runs (the circularity check's centroid loop): the same pixels, each
      // once, the rows in order and each row's runs in x order.
      cv::Mat painted(patch.size(), CV_8UC1, cv::Scalar(0));
      int last_y = -1, last_x1 = 0;
      bool in_order = true;
      ours.for_each_filled_run(i, [&](int y, int x0, int x1) {
        in_order = in_order && x0 < x1 && (y > last_y || (y == last_y && x0 >= last_x1));
        last_y = y;
        last_x1 = x1;
        for (int x = x0; x < x1; ++x) painted.at<uint8_t>(y, x) += 255;
      });
      ASSERT_TRUE(in_order) << "trial " << trial << ", contour " << i;
      ASSERT_EQ(cv::countNonZero(painted != drawn), 0) << "trial " << trial << ", contour " << i;
      ++contours_compared;
    }
  }
  EXPECT_GT(contours_compared, 1000);
}


// The circularity check as it was written on OpenCV's calls (before it had its own outline tools):
// the reference its fields must equal.
SpeckleBlob reference_measure(const cv::Mat& metric, cv::Point2f candidate, int r, int close_radius, double band_m) {
  SpeckleBlob blob;
  const int cx = cvRound(candidate.x), cy = cvRound(candidate.y);
  const cv::Rect patch = cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, metric.cols, metric.rows);
  if (patch.empty()) return blob;
  float reference = 0.f;
  int best = r * r + 1;
  for (int y = patch.y; y < patch.br().y; ++y) {
    for (int x = patch.x; x < patch.br().x; ++x) {
      const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (metric.at<float>(y, x) > 0.f && d2 < best) {
        best = d2;
        reference = metric.at<float>(y, x);
      }
    }
  }
  if (reference <= 0.f) return blob;
  cv::Mat binary(patch.size(), CV_8UC1);
  for (int y = 0; y < patch.height; ++y) {
    for (int x = 0; x < patch.width; ++x) {
      const float d = metric.at<float>(patch.y + y, patch.x + x);
      binary.at<uint8_t>(y, x) = (d > 0.f && std::abs(d - reference) <= static_cast<float>(band_m)) ? 255 : 0;
    }
  }
  cv::Mat outline = binary.clone();
  if (close_radius > 0) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * close_radius + 1, 2 * close_radius + 1});
    cv::morphologyEx(binary, outline, cv::MORPH_CLOSE, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(outline, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const cv::Point2f local(candidate.x - static_cast<float>(patch.x), candidate.y - static_cast<float>(patch.y));
  int chosen = -1;
  double chosen_distance = -1e18;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double distance = cv::pointPolygonTest(contours[i], local, true);
    if (distance > chosen_distance) {
      chosen_distance = distance;
      chosen = static_cast<int>(i);
    }
  }
  if (chosen < 0) return blob;
  const double perimeter = cv::arcLength(contours[static_cast<size_t>(chosen)], true);
  const double area = cv::contourArea(contours[static_cast<size_t>(chosen)]);
  if (perimeter <= 0 || area <= 0) return blob;
  cv::Mat filled(patch.size(), CV_8UC1, cv::Scalar(0));
  cv::drawContours(filled, contours, chosen, cv::Scalar(255), cv::FILLED);
  const cv::Rect box = cv::boundingRect(contours[static_cast<size_t>(chosen)]);
  double sum_x = 0, sum_y = 0, sum_depth = 0;
  int inside = 0, returns = 0;
  for (int y = box.y; y < box.br().y; ++y) {
    for (int x = box.x; x < box.br().x; ++x) {
      if (filled.at<uint8_t>(y, x) == 0) continue;
      ++inside;
      sum_x += x;
      sum_y += y;
      if (binary.at<uint8_t>(y, x) != 0) {
        sum_depth += metric.at<float>(patch.y + y, patch.x + x);
        ++returns;
      }
    }
  }
  if (returns == 0) return blob;
  blob.found = true;
  blob.bbox = box + patch.tl();
  blob.centroid = cv::Point2f(static_cast<float>(sum_x / inside) + static_cast<float>(patch.x),
                              static_cast<float>(sum_y / inside) + static_cast<float>(patch.y));
  blob.depth_m = static_cast<float>(sum_depth / returns);
  blob.area_px = static_cast<float>(area);
  blob.circularity = static_cast<float>(4.0 * M_PI * area / (perimeter * perimeter));
  return blob;
}

TEST(CircularityCheck, EqualsTheOpenCvReferenceOnRandomDepthPatches) {
  // Depth images of speckle-like blobs at one depth, clutter at others, dropouts; candidates on,
  // near and away from the blobs, near the image border, with and without the closing.
  cv::RNG rng(3);
  int found = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const cv::Size size(rng.uniform(20, 200), rng.uniform(20, 160));
    cv::Mat metric(size, CV_32FC1, cv::Scalar(0));
    for (int k = rng.uniform(1, 6); k > 0; --k) {
      const cv::Mat shape = random_patch(rng, rng.uniform(5, 80), 0.05);
      const cv::Point at(rng.uniform(-10, size.width), rng.uniform(-10, size.height));
      const cv::Rect where = cv::Rect(at, shape.size()) & cv::Rect({0, 0}, size);
      if (where.empty()) continue;
      const float depth = static_cast<float>(rng.uniform(0.5, 3.0));
      cv::Mat noise(where.size(), CV_32FC1);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.03);
      cv::Mat layer = noise + depth;
      layer.copyTo(metric(where), shape(where - at));
    }
    CircularityParams params;
    CircularityCheck ours(params);
    ours.set_measure_refused_blobs(true);  // the reference traces every outline
    for (int c = 0; c < 8; ++c) {
      const cv::Point2f candidate(rng.uniform(-5.f, size.width + 5.f), rng.uniform(-5.f, size.height + 5.f));
      const int radius = rng.uniform(4, 60), close = rng.uniform(0, 5);
      const SpeckleBlob a = ours.measure(metric, candidate, radius, close);
      const SpeckleBlob b = reference_measure(metric, candidate, radius, close, params.depth_band_m);
      ASSERT_EQ(a.found, b.found) << "trial " << trial << ", candidate " << c;
      if (!a.found) continue;
      ++found;
      EXPECT_EQ(a.bbox, b.bbox);
      EXPECT_EQ(a.centroid, b.centroid);
      EXPECT_EQ(a.depth_m, b.depth_m);
      EXPECT_EQ(a.area_px, b.area_px);
      EXPECT_NEAR(a.circularity, b.circularity, 1e-5f);  // OpenCV's perimeter takes float roots
    }
  }
  EXPECT_GT(found, 300);
}

TEST(CircularityCheck, ABlobRefusedBeforeItsOutlineIsTracedIsRefusedByTheFullMeasureToo) {
  // Random depth as above, but with bars and bands across the patches (a pane's frame, a pole) as
  // well as speckle-like blobs, candidates on them, in their holes and beside them: where the quick
  // check refuses a blob as running out of its patch, the full measure does too, and every other
  // blob is measured the same to the bit.
  cv::RNG rng(11);
  CircularityCheck quick, full;
  full.set_measure_refused_blobs(true);
  int refused_quickly = 0, refused_in_full = 0, measured = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const cv::Size size(rng.uniform(40, 220), rng.uniform(40, 180));
    cv::Mat metric(size, CV_32FC1, cv::Scalar(0));
    for (int k = rng.uniform(1, 6); k > 0; --k) {
      const float depth = static_cast<float>(rng.uniform(0.5, 3.0));
      cv::Mat shape;
      if (rng.uniform(0, 2) == 0) {
        shape = random_patch(rng, rng.uniform(5, 80), 0.05);
      } else {  // a bar, with dropouts, maybe with a bite out of it
        const bool across = rng.uniform(0, 2) == 0;
        const int length = rng.uniform(20, 240), width = rng.uniform(1, 30);
        shape = cv::Mat(across ? width : length, across ? length : width, CV_8UC1, cv::Scalar(255));
        if (rng.uniform(0, 2) == 0) cv::circle(shape, {rng.uniform(0, shape.cols), rng.uniform(0, shape.rows)}, rng.uniform(1, 12), cv::Scalar(0), cv::FILLED);
        cv::Mat flips(shape.size(), CV_32FC1);
        rng.fill(flips, cv::RNG::UNIFORM, 0.0, 1.0);
        // Sparse dropouts, or dense ones that break the bar's raw returns apart and that only the
        // closing joins (the refusal after it).
        shape.setTo(cv::Scalar(0), flips < (rng.uniform(0, 2) == 0 ? 0.03 : 0.3));
      }
      const cv::Point at(rng.uniform(-20, size.width), rng.uniform(-20, size.height));
      const cv::Rect where = cv::Rect(at, shape.size()) & cv::Rect({0, 0}, size);
      if (where.empty()) continue;
      cv::Mat noise(where.size(), CV_32FC1);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.03);
      cv::Mat layer = noise + depth;
      layer.copyTo(metric(where), shape(where - at));
    }
    for (int c = 0; c < 12; ++c) {
      // Anywhere in and about the patch; a third of them snapped to pixel centres or to the edge
      // between two rows (an outline through the point, a point on the four pixels' square).
      cv::Point2f candidate(rng.uniform(-5.f, size.width + 5.f), rng.uniform(-5.f, size.height + 5.f));
      if (rng.uniform(0, 3) == 0) candidate = cv::Point2f(std::round(candidate.x), std::round(candidate.y) + 0.5f * rng.uniform(0, 2));
      const int radius = rng.uniform(4, 60), close = rng.uniform(0, 5);
      const SpeckleBlob a = quick.measure(metric, candidate, radius, close);
      const SpeckleBlob b = full.measure(metric, candidate, radius, close);
      ASSERT_TRUE(b.outline_measured);
      ASSERT_EQ(a.found, b.found) << "trial " << trial << ", candidate " << c;
      ASSERT_EQ(a.runs_out_of_patch, b.runs_out_of_patch) << "trial " << trial << ", candidate " << c;
      if (!a.found) continue;
      refused_in_full += b.runs_out_of_patch ? 1 : 0;
      if (!a.outline_measured) {
        ++refused_quickly;
        EXPECT_TRUE(b.bbox.contains(a.bbox.tl()) && b.bbox.contains(a.bbox.br() - cv::Point(1, 1)));
        continue;
      }
      ++measured;
      EXPECT_EQ(a.bbox, b.bbox);
      EXPECT_EQ(a.centroid, b.centroid);
      EXPECT_EQ(a.depth_m, b.depth_m);
      EXPECT_EQ(a.area_px, b.area_px);
      EXPECT_EQ(a.circularity, b.circularity);
    }
  }
  // Both quick paths and the full one are exercised (the random candidates mostly miss the
  // returns; the kernels' rarely do).
  EXPECT_GT(refused_quickly, 50);
  EXPECT_GT(quick.quick_refusals().before_closing, 20u);
  EXPECT_GT(quick.quick_refusals().after_closing, 20u) << "the refusal after the closing is never taken";
  EXPECT_GT(measured, 300);
  RecordProperty("refused_quickly", refused_quickly);
  RecordProperty("refused_in_full", refused_in_full);
}

TEST(CircularityCheck, ABlobWithASaturatedCoreIsAlwaysMeasuredInFull) {
  // A bar running out of its patch with a saturated core under the candidate, and one whose core
  // lies beside it: a cored blob's depth and outline come from its returns and its core, so it is
  // never refused quickly (Pipeline::judge_cored reads its measures).
  cv::Mat metric(120, 160, CV_32FC1, cv::Scalar(0.f));
  metric(cv::Rect(0, 50, 160, 20)).setTo(2.0f);
  cv::Mat core(metric.size(), CV_8UC1, cv::Scalar(0));
  core(cv::Rect(76, 56, 8, 8)).setTo(1);
  metric.setTo(0.f, core);
  CircularityCheck check;
  const SpeckleBlob cored = check.measure(metric, {80.f, 60.f}, 40, 2, core);
  ASSERT_TRUE(cored.found);
  EXPECT_TRUE(cored.outline_measured);
  EXPECT_TRUE(cored.runs_out_of_patch);
  EXPECT_GT(cored.area_px, 0.f);
  const SpeckleBlob beside = check.measure(metric, {40.f, 60.f}, 40, 2, core);
  ASSERT_TRUE(beside.found);
  EXPECT_TRUE(beside.outline_measured);
  EXPECT_EQ(check.quick_refusals().before_closing + check.quick_refusals().after_closing, 0u);
  // The control: the same bar without a core is refused quickly.
  const SpeckleBlob plain = check.measure(metric, {40.f, 60.f}, 40, 2);
  EXPECT_TRUE(plain.runs_out_of_patch);
  EXPECT_FALSE(plain.outline_measured);
}

TEST(CircularityCheck, EquallyNearBlobsAreChosenAsOpenCvChoosesThem) {
  // Two round-enough 3x3 blobs 6 px either side of the candidate: a tie in signed distance, which
  // findContours' order decides (it lists the last traced contour first).
  cv::Mat metric(21, 21, CV_32FC1, cv::Scalar(0));
  metric(cv::Rect(2, 9, 3, 3)).setTo(2.0f);
  metric(cv::Rect(16, 9, 3, 3)).setTo(2.0f);
  CircularityParams params;
  CircularityCheck ours(params);
  const SpeckleBlob a = ours.measure(metric, {10.f, 10.f}, 10, 0);
  const SpeckleBlob b = reference_measure(metric, {10.f, 10.f}, 10, 0, params.depth_band_m);
  ASSERT_TRUE(b.found);
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.bbox, b.bbox);
  EXPECT_EQ(a.centroid, b.centroid);
}

}  // namespace
}  // namespace glassfuse
