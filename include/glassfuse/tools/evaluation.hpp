#pragma once
// Scores a result folder against a dataset's ground truth, and draws the paper-style figures.
#include <cstdint>
#include <map>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/io/dataset.hpp"

namespace glassfuse::tools {

struct FrameScore {
  int64_t tp = 0, fp = 0, fn = 0;
  bool gt_glass = false, predicted_glass = false;
};

FrameScore score_frame(const cv::Mat& predicted_mask, const cv::Mat& gt_mask);

struct Scores {
  double precision = 0;   // pooled over pixels, 0..1
  double recall = 0;
  double miou = 0;        // mean per-frame IoU over frames with glass in the truth or the prediction
  int frames = 0;
  int iou_frames = 0;
  int no_glass_frames = 0;       // frames without glass in the ground truth
  int false_positive_frames = 0; // ...of which some glass was predicted
  double depth_median_error_m = 0;  // |fused - true glass depth| over correctly masked pixels
  int64_t depth_pixels = 0;
  int missing_frames = 0;  // dataset frames without a result (scored as "nothing predicted")
};

class ScoreAccumulator {
 public:
  void add(const FrameScore& frame);
  void add_depth_errors(const cv::Mat& fused_mm, const cv::Mat& predicted_mask, const cv::Mat& gt_mask,
                        const cv::Mat& gt_depth_mm);
  Scores scores() const;

 private:
  int64_t tp_ = 0, fp_ = 0, fn_ = 0;
  double iou_sum_ = 0;
  int frames_ = 0, iou_frames_ = 0, no_glass_ = 0, fp_frames_ = 0;
  std::vector<float> depth_errors_;
};

enum class MissingResults {
  kRefuse,        // offline results must cover every frame
  kCountAsEmpty,  // a recording of the node may lack frames it dropped: the drone saw no glass there
};

// Frame by frame by index.
Scores evaluate(const io::Dataset& dataset, const std::string& result_dir,
                MissingResults missing = MissingResults::kRefuse);

// Scores per bin of the simulator's per-frame truth (DIR/truth.csv, docs/dataset.md): the
// perpendicular distance to the pane in view, or the absolute yaw or pitch of its normal in the
// camera frame. Frames without a pane in view are in no bin.
enum class BinAxis { kDistance, kYaw, kPitch };
BinAxis parse_bin_axis(const std::string& name);  // "distance", "yaw", "pitch"; throws otherwise
const char* bin_axis_name(BinAxis axis);
const char* bin_axis_unit(BinAxis axis);

struct BinScores {
  double low = 0, high = 0;   // [low, high), metres or degrees
  Scores scores;
  int speckle_frames = 0;     // frames of the bin whose speckle the simulator drew
  double outside = 0;         // filled pixels that are not glass / filled pixels, pooled (0..1)
  double worst_outside = 0;   // ...in the bin's worst frame
  std::vector<int> frames;    // dataset frame indices in the bin
};

struct BinnedScores {
  BinAxis axis = BinAxis::kDistance;
  double width = 0.5;
  std::vector<BinScores> bins;  // consecutive, from the lowest value present to the highest
};

// Throws a DatasetError when the dataset has no truth.csv.
BinnedScores evaluate_binned(const io::Dataset& dataset, const std::string& result_dir, BinAxis axis, double width,
                             MissingResults missing = MissingResults::kRefuse);

// Frames of result folder `a` whose mask differs from `b`'s (or that `b` lacks): the node's
// recording against an offline run of the same dataset.
int differing_masks(const std::string& a, const std::string& b);

// A result folder's PNG (fused/ or mask/), of the given OpenCV type; throws io::DatasetError.
cv::Mat read_png(const std::string& path, int type);
// A result's rows by the dataset frame they score (io::ResultFrame::dataset_index). Two rows for one
// frame (a recording of two runs) are refused: which one to score is the user's choice.
std::map<int64_t, io::ResultFrame> result_by_index(const std::string& dir);

// A strip of `rows` frames: raw depth | ours (fused, glass outlined) | ground truth, colourised.
void write_figure(const io::Dataset& dataset, const std::string& result_dir, const std::string& png_path, int rows = 4);
// The same strip for up to `rows` of the given dataset frame indices (spread over them), with `title` on top.
void write_figure_of(const io::Dataset& dataset, const std::string& result_dir, const std::string& png_path,
                     const std::vector<int>& frame_indices, const std::string& title, int rows = 4);

}  // namespace glassfuse::tools
