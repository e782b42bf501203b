#pragma once
// Stage 2b: a speckle's saturated core. Close to a pane the specular return exceeds the full well at
// its centre and the sensor flags those pixels invalid: the speckle is a ring of returns at the
// pane's depth around a hole (docs/pipeline.md, "Saturated cores"). The detector's kernels look for
// a disk of returns, so before they run the core is put back into the validity map they read:
// - with an amplitude image, the invalid pixels whose amplitude is at or above `saturated_at` (the
//   sensor says they are saturated, which also tells a core from a hole that returned nothing);
// - without one, the holes in the returns that the returns enclose entirely, no larger than the
//   largest speckle, whose rim lies at the sonar's range (a pipe's end or a lamp's shade nearer or
//   farther than the sonar's echo is not a pane's speckle). Without a sonar range no hole is filled.
#include <cstdint>
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/run_labels.hpp"

namespace glassfuse {

struct CoreParams {
  bool enabled = true;
  bool use_amplitude = true;      // read the amplitude image when the frame has one
  int saturated_at = 65535;       // amplitude counts at which a pixel is saturated (the driver's full scale)
  double max_radius_px = 90.0;    // a hole larger than a disk of this radius is not a core
  double rim_agreement_m = 0.25;  // depth only: the rim's median within this of the sonar range
  int min_pixels = 3;             // a core of fewer pixels is no candidate of its own
  // Depth only: a hole is a candidate of its own only if it is round (CoreBlob::round) and its
  // radius is at least this share of the law's R at the sonar range (the dropouts in a halo's rim
  // and in a frame are holes too, a few pixels each).
  double min_hole_share = 0.15;
  // A cored speckle is measured as the disk about its core (cored_speckle.hpp): rings out to where
  // less than min_ring_fill of their pixels are returns or core, and that disk may be up to
  // halo_factor times the radius law's R (the halo of a bright return; issue 25: up to 4 R).
  double min_ring_fill = 0.75;
  double halo_factor = 4.5;
  // With an amplitude image, a speckle must look specular: saturated pixels in it, or its
  // brightest pixel (the peak of the PSF) at least this many times the median amplitude of its returns. The lens's
  // PSF falls by orders of magnitude across a specular spot's halo; a diffuse object's returns are
  // about as bright as each other (an item on a shelf, a pole's top). 0 = not judged.
  double specular_contrast = 4.0;
};

// The amplitude at which a pixel counts as saturated (cores.saturated_at, kept in [1, 65535]).
inline uint16_t saturation_level(const CoreParams& params) {
  return static_cast<uint16_t>(params.saturated_at < 1 ? 1 : params.saturated_at > 65535 ? 65535 : params.saturated_at);
}

// One connected core: a speckle candidate of its own, whatever the halo around it looks like.
struct CoreBlob {
  cv::Point2f centroid;
  int area = 0;
  cv::Rect box;  // image coordinates
  // Round as a saturated core is (the PSF's core is a disk): it fills at least 60 % of the disk
  // its box's longer side spans, and that side is at most 1.5 times the shorter (plus a pixel).
  // A cluster of dropouts in a frame or a wall is not.
  bool round() const;
};

// Where the amplitude image came from this frame.
enum class AmplitudeStatus : uint8_t { kAbsent, kUsed, kWrongSize, kWrongType, kDisabled };
const char* amplitude_status_name(AmplitudeStatus status);

// Whether `amplitude` can serve a frame of `depth_size`.
AmplitudeStatus assess_amplitude(const cv::Mat& amplitude, cv::Size depth_size, bool enabled);

class SpeckleCores {
 public:
  explicit SpeckleCores(const CoreParams& params = {}) : params_(params) {}

  // The cores of the last find(), at least min_pixels each, largest first.
  const std::vector<CoreBlob>& blobs() const { return blobs_; }

  // `valid` (CV_8UC1 0/1, the returns) is copied into `detection_valid` with the cores set to 1 and
  // `core` (CV_8UC1) marks them; both are written inside `roi` only (outside: `valid` and 0).
  // `metric` is the filtered depth in metres (0 = none). `amplitude` is CV_16UC1 of the same size
  // or empty. Returns the number of core pixels.
  // `max_radius_px` > 0 bounds a hole's radius below the parameter (the pipeline passes the
  // size check's upper bound at the sonar's range: a core lies inside its speckle).
  int find(const cv::Mat& valid, const cv::Mat& metric, const cv::Mat& amplitude, const cv::Rect& roi,
           std::optional<double> sonar_range_m, double max_radius_px, cv::Mat& detection_valid, cv::Mat& core);

 private:
  // Both return the core pixels written and a box inside `roi` that holds them all (`written`).
  int from_amplitude(const cv::Mat& metric, const cv::Mat& amplitude, const cv::Rect& roi, cv::Mat& core,
                     cv::Rect& written);
  int enclosed_holes(const cv::Mat& valid, const cv::Mat& metric, const cv::Rect& roi, double sonar_range_m,
                     double max_radius_px, cv::Mat& core, cv::Rect& written);

  void collect_blobs(const cv::Mat& core, const cv::Rect& roi, const cv::Rect& box);

  CoreParams params_;
  RowBits holes_bits_;  // the ROI's returns as bits, for the holes' labelling
  RunLabels holes_, core_labels_;
  std::vector<CoreBlob> blobs_;
  std::vector<double> sum_x_, sum_y_;
  std::vector<cv::Rect> boxes_;
  std::vector<int> area_;
  std::vector<uint8_t> open_;      // per hole: touches the ROI's side
  std::vector<uint8_t> accepted_;  // per hole: a core
  std::vector<std::pair<int, float>> rim_samples_;  // (hole, depth of a return beside one of its runs)
};

}  // namespace glassfuse
