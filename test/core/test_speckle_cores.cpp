// Saturated cores and halos (issue 25): a speckle whose middle saturated, found with and without
// the amplitude image; a hole that is not a pane's core; a halo that joins the pane's frame.
#include <gtest/gtest.h>

#include <random>
#include <tuple>
#include <opencv2/imgproc.hpp>

#include "core/frame_sequence.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_cores.hpp"
#include "glassfuse/speckle_scales.hpp"

namespace glassfuse::test {
namespace {

const cv::Point2f kCentre(322.f, 238.f);

// A pane seen at `d` metres that fills the image (open space behind it, filtered out by the sonar),
// with a speckle of radius R (the default law's at d) whose inner `core_share` of the radius
// saturated: no depth there.
cv::Mat cored_speckle(double d, double core_share) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  const double radius = expected_speckle_radius_px(SpeckleParams{}, d);
  draw_speckle(depth, kCentre, static_cast<float>(radius), static_cast<float>(d), static_cast<float>(core_share * radius));
  return depth;
}

// The amplitude image a driver would publish beside it: full scale in the core, a falling halo.
cv::Mat amplitude_of(const cv::Mat& depth, double core_radius) {
  cv::Mat amplitude(depth.size(), CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const double r = std::hypot(x - kCentre.x, y - kCentre.y);
      if (core_radius > 0 && r <= core_radius) amplitude.at<uint16_t>(y, x) = 65535;
      else if (depth.at<float>(y, x) > 0.f) amplitude.at<uint16_t>(y, x) = 20000;
    }
  }
  return amplitude;
}

const PipelineResult& fly(Pipeline& pipeline, const cv::Mat& depth, const cv::Mat& amplitude, double sonar_m, int frames = 3) {
  for (int i = 0; i + 1 < frames; ++i) {
    DepthFrameView f = frame_of(depth, i * kFramePeriodNs);
    f.amplitude = amplitude;
    pipeline.process(f, sonar_at(sonar_m, i * kFramePeriodNs));
  }
  const int64_t last = (frames - 1) * kFramePeriodNs;
  DepthFrameView f = frame_of(depth, last);
  f.amplitude = amplitude;
  return pipeline.process(f, sonar_at(sonar_m, last));
}

bool confirmed_near(const PipelineResult& r, cv::Point2f where, float within = 6.f) {
  for (const auto& d : r.detections) {
    if (d.source == DetectionSource::kSpeckle && std::hypot(d.pixel.x - where.x, d.pixel.y - where.y) <= within) return true;
  }
  return false;
}

TEST(SpeckleCores, NinetyPercentCoredSpeckleAtHalfAMetreIsConfirmedFromDepthAlone) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kAbsent);
  EXPECT_GT(r.core_pixels, 0);
  EXPECT_TRUE(confirmed_near(r, kCentre));
  ASSERT_FALSE(r.detections.empty());
  EXPECT_NEAR(r.detections.front().depth_m, 0.5, 0.01);
}

TEST(SpeckleCores, WithoutTheCoreStageTheNinetyPercentCoredSpeckleIsMissed) {
  // The control: the detector's kernels see a thin ring, not a disk.
  PipelineParameters params;
  params.cores.enabled = false;
  Pipeline pipeline(params);
  const PipelineResult& r = fly(pipeline, cored_speckle(0.5, 0.9), cv::Mat(), 0.5);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, NinetyPercentCoredSpeckleIsConfirmedFromTheAmplitudeImage) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  const double radius = expected_speckle_radius_px(SpeckleParams{}, 0.5);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, amplitude_of(depth, 0.9 * radius), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kUsed);
  EXPECT_GT(r.core_pixels, 0);
  EXPECT_TRUE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, AmplitudeShowingNoSaturationLeavesTheHoleAHole) {
  // Saturation tells a core from a hole: with an amplitude image that says the middle returned
  // nothing (no saturation), it is not put back, whatever the geometry.
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, amplitude_of(depth, 0.0), 0.5);
  EXPECT_EQ(r.amplitude, AmplitudeStatus::kUsed);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, RingAroundAHoleNotAtTheSonarRangeIsNoCore) {
  // A pipe's end or a lamp's shade 0.5 m away while the sonar hears a pane at 1.2 m.
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), 1.2);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_FALSE(confirmed_near(r, kCentre));
}

TEST(SpeckleCores, WithoutASonarRangeDepthAloneFillsNoHole) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), kNoEchoM);
  EXPECT_EQ(r.core_pixels, 0);
}

TEST(SpeckleCores, AmplitudeOfTheWrongSizeOrTypeIsRefusedAndTheFrameIsProcessedFromDepth) {
  const cv::Mat depth = cored_speckle(0.5, 0.9);
  Pipeline pipeline;
  const PipelineResult& small = fly(pipeline, depth, cv::Mat(240, 320, CV_16UC1, cv::Scalar(65535)), 0.5);
  EXPECT_EQ(small.amplitude, AmplitudeStatus::kWrongSize);
  EXPECT_TRUE(confirmed_near(small, kCentre));  // from depth alone: the hole at the sonar's range
  pipeline.reset();
  const PipelineResult& typed = fly(pipeline, depth, cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.f)), 0.5);
  EXPECT_EQ(typed.amplitude, AmplitudeStatus::kWrongType);
  EXPECT_TRUE(confirmed_near(typed, kCentre));
}

TEST(SpeckleCores, SpeckleWhoseHaloTouchesThePaneFrameIsConfirmed) {
  // A halo 3x the law's radius at 0.8 m, its inner half saturated, reaching a frame 8 px past its
  // rim: returns at the pane's depth join the frame, and the frame runs on out of any patch.
  const double d = 0.8;
  const double law = expected_speckle_radius_px(SpeckleParams{}, d);
  const double halo = 3.0 * law;
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  draw_speckle(depth, kCentre, static_cast<float>(halo), static_cast<float>(d), static_cast<float>(0.5 * halo));
  const int frame_x = static_cast<int>(kCentre.x + halo) + 8;
  depth(cv::Rect(frame_x, 0, 30, 480)).setTo(static_cast<float>(d));
  // The halo's outer ring spills onto the frame: returns in the gap between them.
  depth(cv::Rect(static_cast<int>(kCentre.x + halo) - 2, static_cast<int>(kCentre.y) - 20, 12, 40)).setTo(static_cast<float>(d));
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), d);
  EXPECT_TRUE(confirmed_near(r, kCentre));
  PipelineParameters without;
  without.cores.enabled = false;
  Pipeline control(without);
  EXPECT_FALSE(confirmed_near(fly(control, depth, cv::Mat(), d), kCentre));
}

TEST(SpeckleCores, HoleLargerThanTheSpeckleIsNoCore) {
  // An open window's frame at the sonar's range: the hole it encloses is far larger than any
  // speckle at that range, so it is no core and nothing is confirmed in it.
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.f));
  const float d = 1.5f;
  depth(cv::Rect(170, 90, 300, 300)).setTo(d);
  depth(cv::Rect(190, 110, 260, 260)).setTo(0.f);
  Pipeline pipeline;
  const PipelineResult& r = fly(pipeline, depth, cv::Mat(), d);
  EXPECT_EQ(r.core_pixels, 0);
  EXPECT_TRUE(r.detections.empty());
}

// find() reads back only the box that holds the cores it wrote: its blobs (each core's area, box
// and centroid, to the bit), the detection map and the core image must be what a plain pass over
// the whole ROI gives. Many cores of every size, some at the box's edges, both ways of finding
// them, ROIs off the image's origin.
TEST(SpeckleCores, BlobsAndMapsEqualAPlainPassOverTheRoi) {
  std::mt19937 random(5);
  for (int trial = 0; trial < 6; ++trial) {
    const bool with_amplitude = trial % 2 == 0;
    cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(1.0f));  // a wall at the sonar's range
    cv::Mat amplitude(depth.size(), CV_16UC1, cv::Scalar(1000));
    for (int i = 0; i < 40; ++i) {
      const cv::Point c(static_cast<int>(20 + random() % 280), static_cast<int>(20 + random() % 200));
      const int radius = static_cast<int>(1 + random() % 6);
      cv::circle(depth, c, radius, cv::Scalar(0.f), cv::FILLED);
      if (random() % 4 != 0) cv::circle(amplitude, c, radius, cv::Scalar(65535), cv::FILLED);
    }
    cv::Mat valid;
    cv::compare(depth, 0.f, valid, cv::CMP_GT);
    valid /= 255;
    const cv::Rect roi(7 * trial + 3, 5 * trial + 2, 250, 180);
    SpeckleCores cores;
    cv::Mat detection_valid, core;
    const int found = cores.find(valid, depth, with_amplitude ? amplitude : cv::Mat(), roi, 1.0, 0.0, detection_valid, core);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_GT(found, 100) << what;
    // The maps: the cores inside the ROI, the returns elsewhere.
    cv::Mat expected_valid = valid.clone();
    int core_pixels = 0;
    for (int y = 0; y < valid.rows; ++y) {
      for (int x = 0; x < valid.cols; ++x) {
        if (core.at<uint8_t>(y, x) == 0) continue;
        ASSERT_TRUE(roi.contains({x, y})) << what;
        expected_valid.at<uint8_t>(y, x) = 1;
        ++core_pixels;
      }
    }
    EXPECT_EQ(core_pixels, found) << what;
    EXPECT_EQ(cv::norm(detection_valid, expected_valid, cv::NORM_INF), 0.0) << what;
    // The blobs: 8-connected cores of the ROI, their sums pixel by pixel in ROI coordinates.
    cv::Mat labels;
    const int n = cv::connectedComponents(core(roi), labels, 8, CV_32S);
    std::vector<double> sx(static_cast<size_t>(n), 0.0), sy(static_cast<size_t>(n), 0.0);
    std::vector<int> area(static_cast<size_t>(n), 0);
    std::vector<cv::Rect> box(static_cast<size_t>(n));
    for (int y = 0; y < roi.height; ++y) {
      for (int x = 0; x < roi.width; ++x) {
        const size_t l = static_cast<size_t>(labels.at<int>(y, x));
        if (l == 0) continue;
        sx[l] += x;
        sy[l] += y;
        ++area[l];
        const cv::Rect pixel(x + roi.x, y + roi.y, 1, 1);
        box[l] = box[l].empty() ? pixel : (box[l] | pixel);
      }
    }
    std::vector<CoreBlob> expected;
    for (size_t l = 1; l < static_cast<size_t>(n); ++l) {
      if (area[l] < CoreParams{}.min_pixels) continue;
      expected.push_back({cv::Point2f(static_cast<float>(sx[l] / area[l] + roi.x), static_cast<float>(sy[l] / area[l] + roi.y)),
                          area[l], box[l]});
    }
    std::vector<CoreBlob> got = cores.blobs();
    ASSERT_GT(expected.size(), 10u) << what;
    ASSERT_EQ(got.size(), expected.size()) << what;
    auto order = [](const CoreBlob& a, const CoreBlob& b) {
      return std::tie(a.area, a.centroid.x, a.centroid.y) < std::tie(b.area, b.centroid.x, b.centroid.y);
    };
    std::sort(got.begin(), got.end(), order);
    std::sort(expected.begin(), expected.end(), order);
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].area, expected[i].area) << what << " blob " << i;
      EXPECT_EQ(got[i].box, expected[i].box) << what << " blob " << i;
      EXPECT_EQ(got[i].centroid, expected[i].centroid) << what << " blob " << i;
    }
  }
}

}  // namespace
}  // namespace glassfuse::test
