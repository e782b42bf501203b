// The run-based labelling of empty regions against cv::connectedComponents (4-connectivity): the
// same partition of the empty pixels, the same numbering, and the same boxes after the NMS; the
// labelling from an image's bits against the labelling from its bytes.
#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>

#include "glassfuse/empty_regions.hpp"
#include "glassfuse/run_labels.hpp"

namespace glassfuse {
namespace {

// Occupied (1) pixels with density `p`, plus solid bars and a few rectangles of empty space, so that
// components range from single pixels to large, nested and diagonal-touching shapes.
cv::Mat random_validity(cv::RNG& rng, cv::Size size, double p) {
  cv::Mat noise(size, CV_32FC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat valid = noise < p;  // 255 where occupied
  for (int k = 0; k < 6; ++k) {
    const cv::Point a(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Point b(rng.uniform(0, size.width), rng.uniform(0, size.height));
    cv::rectangle(valid, a, b, cv::Scalar(rng.uniform(0, 2) * 255), k % 2 == 0 ? cv::FILLED : 2);
  }
  cv::line(valid, {0, 0}, {size.width - 1, size.height - 1}, cv::Scalar(255), 1);  // a diagonal wall
  valid /= 255;
  return valid;
}

TEST(EmptyRegions, LabelsEqualConnectedComponentsOnRandomMaps) {
  cv::RNG rng(20261214);
  int compared = 0;
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(7, 5), cv::Size(33, 17), cv::Size(1, 9), cv::Size(9, 1)}) {
    for (const double p : {0.0, 0.05, 0.3, 0.5, 0.7, 1.0}) {
      const cv::Mat valid = random_validity(rng, size, p);
      EmptyRegionSegmenter segmenter;
      segmenter.segment(valid);
      cv::Mat labels, reference;
      segmenter.runs().write(labels, valid.size());
      cv::connectedComponents(valid == 0, reference, 4, CV_32S);
      // Equal partitions (a one-to-one map between labels), and equal numbering.
      std::map<int, int> ours_to_theirs, theirs_to_ours;
      for (int y = 0; y < valid.rows; ++y) {
        for (int x = 0; x < valid.cols; ++x) {
          const int ours = labels.at<int>(y, x), theirs = reference.at<int>(y, x);
          ASSERT_EQ(segmenter.runs().label_at(x, y), ours);
          ASSERT_EQ(ours == 0, theirs == 0) << "at " << x << "," << y;
          ASSERT_EQ(ours_to_theirs.emplace(ours, theirs).first->second, theirs) << "at " << x << "," << y;
          ASSERT_EQ(theirs_to_ours.emplace(theirs, ours).first->second, ours) << "at " << x << "," << y;
        }
      }
      for (const auto& [ours, theirs] : ours_to_theirs) EXPECT_EQ(ours, theirs);
      compared += static_cast<int>(ours_to_theirs.size());
    }
  }
  EXPECT_GT(compared, 1000);  // the maps really had many components
}

// The labelling from an image's bits (OuterContours labels each patch so) gives the runs and labels
// of the byte scan: each kind, each connectivity, widths about the 64-bit words' ends, any non-zero
// byte counted as set, rows of a view into a larger image; the bits reused at a smaller size.
TEST(RunLabels, BitsGiveTheByteScansRunsAndLabels) {
  cv::RNG rng(20261224);
  RowBits bits;
  int runs = 0;
  for (const int width : {200, 1, 7, 8, 9, 63, 64, 65, 87, 127, 128, 129, 181}) {
    for (const double p : {0.0, 0.1, 0.5, 0.9, 1.0}) {
      cv::Mat large = random_validity(rng, {width + 3, 41}, p);
      large.setTo(cv::Scalar(rng.uniform(2, 256)), large != 0);  // any non-zero value is set
      const cv::Mat mask = large(cv::Rect(2, 1, width, 39));
      bits.set(mask);
      for (const bool nonzero : {true, false}) {
        for (const auto connectivity : {RunLabels::Connectivity::kFour, RunLabels::Connectivity::kEight}) {
          RunLabels from_bytes, from_bits;
          from_bytes.label(mask, nonzero, connectivity);
          from_bits.label(bits, nonzero, connectivity);
          ASSERT_EQ(from_bits.runs().size(), from_bytes.runs().size()) << "width " << width << " p " << p;
          ASSERT_EQ(from_bits.count(), from_bytes.count());
          for (size_t i = 0; i < from_bytes.runs().size(); ++i) {
            const RunLabels::Run &a = from_bits.runs()[i], &b = from_bytes.runs()[i];
            ASSERT_EQ(a.y, b.y);
            ASSERT_EQ(a.x0, b.x0) << "width " << width << " run " << i;
            ASSERT_EQ(a.x1, b.x1) << "width " << width << " run " << i;
            ASSERT_EQ(a.label, b.label);
          }
          for (int y = 0; y <= mask.rows; ++y) ASSERT_EQ(from_bits.row_begin(y), from_bytes.row_begin(y));
          runs += static_cast<int>(from_bytes.runs().size());
        }
      }
    }
  }
  EXPECT_GT(runs, 10000);
}

// set_padded (OuterContours' patches) gives the bits of the copy inside a one-pixel empty border:
// widths about the words' ends (a 16-pixel group split across two words), views, reuse at a
// smaller size after a larger one.
TEST(RowBits, PaddedBitsEqualTheBitsOfThePaddedCopy) {
  cv::RNG rng(20261225);
  RowBits padded, reference;
  int checked = 0;
  for (const int width : {200, 1, 7, 15, 16, 17, 47, 48, 49, 61, 62, 63, 64, 65, 87, 111, 126, 127, 128, 129, 181}) {
    for (const double p : {0.1, 0.5, 1.0}) {
      cv::Mat large = random_validity(rng, {width + 3, 41}, p);
      large.setTo(cv::Scalar(rng.uniform(2, 256)), large != 0);
      const cv::Mat mask = large(cv::Rect(2, 1, width, 39));
      cv::Mat copy(mask.rows + 2, mask.cols + 2, CV_8UC1, cv::Scalar(0));
      mask.copyTo(copy(cv::Rect(1, 1, mask.cols, mask.rows)));
      padded.set_padded(mask);
      reference.set(copy);
      ASSERT_EQ(padded.rows(), reference.rows());
      ASSERT_EQ(padded.cols(), reference.cols());
      ASSERT_EQ(padded.words_per_row(), reference.words_per_row());
      for (int y = 0; y < reference.rows(); ++y) {
        for (int w = 0; w < reference.words_per_row(); ++w) {
          ASSERT_EQ(padded.row(y)[w], reference.row(y)[w]) << "width " << width << " row " << y << " word " << w;
        }
        for (int x = 0; x < reference.cols(); ++x) ASSERT_EQ(padded.test(x, y), copy.at<uint8_t>(y, x) != 0);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(EmptyRegions, ReusedSegmenterForgetsThePreviousFrame) {
  cv::RNG rng(7);
  EmptyRegionSegmenter reused;
  reused.segment(random_validity(rng, {640, 480}, 0.05));
  const cv::Mat second = random_validity(rng, {640, 480}, 0.6);
  reused.segment(second);
  EmptyRegionSegmenter fresh;
  fresh.segment(second);
  cv::Mat reused_labels, fresh_labels;
  reused.runs().write(reused_labels, second.size());
  fresh.runs().write(fresh_labels, second.size());
  EXPECT_EQ(cv::norm(reused_labels, fresh_labels, cv::NORM_INF), 0.0);
  ASSERT_EQ(reused.region_count(), fresh.region_count());
  for (int i = 0; i < fresh.region_count(); ++i) EXPECT_EQ(reused.region_box(i), fresh.region_box(i));
}

TEST(EmptyRegions, NonBinaryReturnsCountAsOccupied) {
  // Any non-zero pixel is a return, as cv::compare(valid, 0) read it: 255 and 7 as well as 1.
  cv::Mat valid(40, 40, CV_8UC1, cv::Scalar(0));
  valid.col(20).setTo(255);
  valid.at<uint8_t>(5, 20) = 7;
  EmptyRegionSegmenter segmenter;
  segmenter.segment(valid);
  ASSERT_EQ(segmenter.region_count(), 2);
  EXPECT_EQ(segmenter.region_box(0), cv::Rect(0, 0, 20, 40));
  EXPECT_EQ(segmenter.region_box(1), cv::Rect(21, 0, 19, 40));
}

}  // namespace
}  // namespace glassfuse
