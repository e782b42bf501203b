#include "glassfuse/tools/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "glassfuse/io/frame_truth.hpp"
#include "glassfuse/median.hpp"
#include "glassfuse/tools/figure_annotations.hpp"

namespace glassfuse::tools {

namespace fs = std::filesystem;

FrameScore score_frame(const cv::Mat& predicted, const cv::Mat& truth) {
  CV_Assert(predicted.size() == truth.size() && predicted.type() == CV_8UC1 && truth.type() == CV_8UC1);
  FrameScore s;
  for (int y = 0; y < predicted.rows; ++y) {
    const uint8_t* p = predicted.ptr<uint8_t>(y);
    const uint8_t* t = truth.ptr<uint8_t>(y);
    for (int x = 0; x < predicted.cols; ++x) {
      const bool pv = p[x] != 0, tv = t[x] != 0;
      s.tp += pv && tv;
      s.fp += pv && !tv;
      s.fn += !pv && tv;
    }
  }
  s.gt_glass = s.tp + s.fn > 0;
  s.predicted_glass = s.tp + s.fp > 0;
  return s;
}

void ScoreAccumulator::add(const FrameScore& f) {
  tp_ += f.tp;
  fp_ += f.fp;
  fn_ += f.fn;
  ++frames_;
  if (f.gt_glass || f.predicted_glass) {
    iou_sum_ += static_cast<double>(f.tp) / static_cast<double>(f.tp + f.fp + f.fn);
    ++iou_frames_;
  }
  if (!f.gt_glass) {
    ++no_glass_;
    fp_frames_ += f.predicted_glass;
  }
}

void ScoreAccumulator::add_depth_errors(const cv::Mat& fused_mm, const cv::Mat& predicted, const cv::Mat& truth,
                                        const cv::Mat& gt_depth_mm) {
  if (gt_depth_mm.empty()) return;
  for (int y = 0; y < fused_mm.rows; ++y) {
    for (int x = 0; x < fused_mm.cols; ++x) {
      if (predicted.at<uint8_t>(y, x) == 0 || truth.at<uint8_t>(y, x) == 0) continue;
      const int fused = fused_mm.at<uint16_t>(y, x), gt = gt_depth_mm.at<uint16_t>(y, x);
      if (fused > 0 && gt > 0) depth_errors_.push_back(static_cast<float>(std::abs(fused - gt)) * 0.001f);
    }
  }
}

Scores ScoreAccumulator::scores() const {
  Scores s;
  s.precision = tp_ + fp_ > 0 ? static_cast<double>(tp_) / static_cast<double>(tp_ + fp_) : 0.0;
  s.recall = tp_ + fn_ > 0 ? static_cast<double>(tp_) / static_cast<double>(tp_ + fn_) : 0.0;
  s.miou = iou_frames_ > 0 ? iou_sum_ / iou_frames_ : 0.0;
  s.frames = frames_;
  s.iou_frames = iou_frames_;
  s.no_glass_frames = no_glass_;
  s.false_positive_frames = fp_frames_;
  s.depth_pixels = static_cast<int64_t>(depth_errors_.size());
  if (!depth_errors_.empty()) {
    std::vector<float> e = depth_errors_;
    s.depth_median_error_m = median_in_place(e);
  }
  return s;
}

cv::Mat read_png(const std::string& path, int type) {
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty() || image.type() != type) throw io::DatasetError(path + ": missing or wrong type");
  return image;
}

std::map<int64_t, io::ResultFrame> result_by_index(const std::string& dir) {
  std::map<int64_t, io::ResultFrame> out;
  for (const auto& r : io::read_result(dir)) {
    const auto [at, inserted] = out.emplace(r.dataset_index(), r);
    if (!inserted) {
      throw io::DatasetError(dir + "/frames.csv: frame " + std::to_string(r.dataset_index()) + " appears twice (rows " +
                             std::to_string(at->second.index) + " and " + std::to_string(r.index) + ", runs " +
                             std::to_string(at->second.run) + " and " + std::to_string(r.run) +
                             "): the recording holds more than one run; score one run's rows");
    }
  }
  return out;
}

namespace {


// The figure's colours besides depth (BGR); the legend names each.
const cv::Scalar kTruthColour(255, 200, 0), kMapFillColour(255, 0, 255);
// Three panels at least this wide together, before the figure is halved.
constexpr int kMinFigureWidth = 960;

}  // namespace

namespace {

struct ScoredFrame {
  size_t position = 0;  // in dataset.frames()
  FrameScore score;
  cv::Mat predicted, truth, fused, gt_depth;  // fused and gt_depth may be empty
};

// Scores every frame with ground truth against its result; a frame without a result is refused or
// scored as "nothing predicted". Returns the count of such frames.
int for_each_scored_frame(const io::Dataset& dataset, const std::string& result_dir, MissingResults missing,
                          const std::function<void(const ScoredFrame&)>& visit) {
  const auto results = result_by_index(result_dir);
  int missing_frames = 0;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto& frame = dataset.frames()[i];
    if (frame.gt_mask.empty()) continue;
    const auto found = results.find(frame.index);
    if (found == results.end() && missing == MissingResults::kRefuse) {
      throw io::DatasetError(result_dir + "/frames.csv: no result for frame " + std::to_string(frame.index));
    }
    ScoredFrame f;
    f.position = i;
    f.truth = dataset.load_gt_mask(i);
    if (found == results.end()) {
      f.predicted = cv::Mat::zeros(f.truth.size(), CV_8UC1);
      ++missing_frames;
    } else {
      f.predicted = read_png((fs::path(result_dir) / found->second.mask).string(), CV_8UC1);
      if (f.predicted.size() != f.truth.size()) throw io::DatasetError(result_dir + ": mask size differs from the dataset's");
      f.gt_depth = dataset.load_gt_depth_mm(i);
      if (!f.gt_depth.empty()) f.fused = read_png((fs::path(result_dir) / found->second.fused).string(), CV_16UC1);
    }
    f.score = score_frame(f.predicted, f.truth);
    visit(f);
  }
  return missing_frames;
}

}  // namespace

Scores evaluate(const io::Dataset& dataset, const std::string& result_dir, MissingResults missing) {
  ScoreAccumulator acc;
  const int missing_frames = for_each_scored_frame(dataset, result_dir, missing, [&](const ScoredFrame& f) {
    acc.add(f.score);
    if (!f.fused.empty()) acc.add_depth_errors(f.fused, f.predicted, f.truth, f.gt_depth);
  });
  Scores scores = acc.scores();
  scores.missing_frames = missing_frames;
  return scores;
}

BinAxis parse_bin_axis(const std::string& name) {
  if (name == "distance") return BinAxis::kDistance;
  if (name == "yaw") return BinAxis::kYaw;
  if (name == "pitch") return BinAxis::kPitch;
  throw std::invalid_argument("bins must be distance, yaw or pitch, not '" + name + "'");
}

const char* bin_axis_name(BinAxis axis) {
  switch (axis) {
    case BinAxis::kDistance: return "distance";
    case BinAxis::kYaw: return "yaw";
    case BinAxis::kPitch: return "pitch";
  }
  return "?";
}

const char* bin_axis_unit(BinAxis axis) { return axis == BinAxis::kDistance ? "m" : "deg"; }

BinnedScores evaluate_binned(const io::Dataset& dataset, const std::string& result_dir, BinAxis axis, double width,
                             MissingResults missing) {
  if (!(width > 0)) throw std::invalid_argument("bin width must be > 0");
  const auto truth_rows = io::read_frame_truth(dataset.dir());
  if (truth_rows.empty()) throw io::DatasetError(dataset.dir() + "/truth.csv: missing; binning needs the simulator's truth");
  std::map<int, sim::FrameTruth> truth_by_index;
  for (const auto& t : truth_rows) truth_by_index[t.index] = t;
  struct Bin {
    ScoreAccumulator acc;
    int speckle_frames = 0;
    int64_t filled = 0, outside = 0;
    double worst = 0;
    std::vector<int> frames;
  };
  std::map<long, Bin> bins;
  for_each_scored_frame(dataset, result_dir, missing, [&](const ScoredFrame& f) {
    const int index = dataset.frames()[f.position].index;
    const auto found = truth_by_index.find(index);
    if (found == truth_by_index.end() || found->second.pane_object < 0) return;
    const sim::FrameTruth& t = found->second;
    const double value = axis == BinAxis::kDistance ? t.distance_m
                         : axis == BinAxis::kYaw    ? std::abs(t.yaw_deg)
                                                    : std::abs(t.pitch_deg);
    if (!std::isfinite(value)) return;
    Bin& bin = bins[static_cast<long>(std::floor(value / width))];
    bin.acc.add(f.score);
    if (!f.fused.empty()) bin.acc.add_depth_errors(f.fused, f.predicted, f.truth, f.gt_depth);
    bin.speckle_frames += t.speckle;
    const int64_t filled = f.score.tp + f.score.fp;
    bin.filled += filled;
    bin.outside += f.score.fp;
    if (filled > 0) bin.worst = std::max(bin.worst, static_cast<double>(f.score.fp) / static_cast<double>(filled));
    bin.frames.push_back(index);
  });
  BinnedScores out;
  out.axis = axis;
  out.width = width;
  if (bins.empty()) return out;
  for (long k = bins.begin()->first; k <= bins.rbegin()->first; ++k) {
    BinScores b;
    b.low = static_cast<double>(k) * width;
    b.high = b.low + width;
    const auto found = bins.find(k);
    if (found != bins.end()) {
      const Bin& bin = found->second;
      b.scores = bin.acc.scores();
      b.speckle_frames = bin.speckle_frames;
      b.outside = bin.filled > 0 ? static_cast<double>(bin.outside) / static_cast<double>(bin.filled) : 0.0;
      b.worst_outside = bin.worst;
      b.frames = bin.frames;
    }
    out.bins.push_back(b);
  }
  return out;
}

int differing_masks(const std::string& a, const std::string& b) {
  const auto in_b = result_by_index(b);
  int differing = 0;
  for (const auto& r : io::read_result(a)) {
    const auto found = in_b.find(r.dataset_index());
    if (found == in_b.end()) {
      ++differing;
      continue;
    }
    const cv::Mat ma = read_png((fs::path(a) / r.mask).string(), CV_8UC1);
    const cv::Mat mb = read_png((fs::path(b) / found->second.mask).string(), CV_8UC1);
    if (ma.size() != mb.size() || cv::countNonZero(ma != mb) > 0) ++differing;
  }
  return differing;
}

void write_figure(const io::Dataset& dataset, const std::string& result_dir, const std::string& png_path, int rows) {
  const auto results = result_by_index(result_dir);
  // Frames worth showing: glass in the truth or the prediction, spread over the flight.
  std::vector<int> interesting, all;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto found = results.find(dataset.frames()[i].index);
    if (found == results.end()) continue;
    all.push_back(dataset.frames()[i].index);
    const bool predicted = found->second.detections > 0;
    const bool truth = !dataset.frames()[i].gt_mask.empty() && cv::countNonZero(dataset.load_gt_mask(i)) > 0;
    if (predicted || truth) interesting.push_back(dataset.frames()[i].index);
  }
  write_figure_of(dataset, result_dir, png_path, interesting.empty() ? all : interesting, "", rows);
}

void write_figure_of(const io::Dataset& dataset, const std::string& result_dir, const std::string& png_path,
                     const std::vector<int>& frame_indices, const std::string& title, int rows) {
  const auto results = result_by_index(result_dir);
  std::map<int, size_t> position;
  for (size_t i = 0; i < dataset.frames().size(); ++i) position[dataset.frames()[i].index] = i;
  std::vector<int> shown_frames;
  for (const int index : frame_indices) {
    if (results.count(index) && position.count(index)) shown_frames.push_back(index);
  }
  if (shown_frames.empty()) throw io::DatasetError(png_path + ": none of the frames to draw has a result");
  std::vector<cv::Mat> strip;
  bool any_map_fill = false;
  const int shown = std::min<int>(rows, static_cast<int>(shown_frames.size()));
  for (int r = 0; r < shown; ++r) {
    const int index = shown_frames[shown_frames.size() * static_cast<size_t>(2 * r + 1) / static_cast<size_t>(2 * shown)];
    const size_t i = position.at(index);
    const auto& result = results.at(index);
    cv::Mat raw = dataset.load_depth(i);
    if (raw.type() != CV_16UC1) raw.convertTo(raw, CV_16UC1, 1000.0);
    const cv::Mat fused = read_png((fs::path(result_dir) / result.fused).string(), CV_16UC1);
    const cv::Mat mask = read_png((fs::path(result_dir) / result.mask).string(), CV_8UC1);
    cv::Mat ours = colourise_depth(fused);
    auto outline = [&](const cv::Mat& glass, const cv::Scalar& colour) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(glass, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(ours, contours, -1, colour, 2);
    };
    if (result.source.empty()) {
      outline(mask, cv::Scalar(255, 255, 255));
    } else {
      // Speckle-filled glass outlined white, map-filled glass magenta.
      const cv::Mat source = read_png((fs::path(result_dir) / result.source).string(), CV_8UC1);
      outline(source == 1, cv::Scalar(255, 255, 255));
      outline(source == 2, kMapFillColour);
    }
    cv::Mat truth(raw.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    if (!dataset.frames()[i].gt_mask.empty()) {
      truth.setTo(kTruthColour, dataset.load_gt_mask(i));
    } else {
      centred_text(truth, "no ground truth", 1.2);  // not "no glass": nobody labelled this frame
    }
    any_map_fill = any_map_fill || !result.source.empty();
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>{colourise_depth(raw), ours, truth}, row);
    // A small camera's panels are enlarged (whole pixels) so that titles, legend and colour bar fit.
    if (row.cols < kMinFigureWidth) {
      const int factor = (kMinFigureWidth + row.cols - 1) / row.cols;
      cv::resize(row, row, cv::Size(), factor, factor, cv::INTER_NEAREST);
    }
    cv::putText(row, "frame " + std::to_string(index), {10, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2);
    strip.push_back(row);
  }
  cv::Mat figure;
  const int column = strip.front().cols / 3;
  strip.insert(strip.begin(), column_titles({"depth in (ToF)", "fused depth, glass found", "ground truth"}, column));
  // A legend of every colour drawn, and what the depth colours mean in metres.
  std::vector<LegendEntry> legend{{cv::Scalar(255, 255, 255), "glass found (speckle)", true}};
  if (any_map_fill) legend.push_back({kMapFillColour, "glass filled from the pane map", true});
  legend.push_back({kTruthColour, "ground-truth glass"});
  strip.push_back(legend_band(legend, strip.front().cols));
  strip.push_back(depth_colour_bar(strip.front().cols));
  cv::vconcat(strip, figure);
  if (!title.empty()) {
    cv::Mat banner(40, figure.cols, figure.type(), cv::Scalar(40, 40, 40));
    cv::putText(banner, title, {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.9, cv::Scalar(255, 255, 255), 2);
    cv::vconcat(banner, figure, figure);
  }
  cv::resize(figure, figure, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  // "fig.png" has no folder part: create_directories("") throws ("cannot create directories: Invalid argument").
  if (fs::path(png_path).has_parent_path()) fs::create_directories(fs::path(png_path).parent_path());
  if (!cv::imwrite(png_path, figure)) throw io::DatasetError(png_path + ": cannot write");
}

}  // namespace glassfuse::tools
