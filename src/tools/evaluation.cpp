#include "glassfuse/tools/evaluation.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
    std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
    s.depth_median_error_m = e[e.size() / 2];
  }
  return s;
}

namespace {

cv::Mat read_png(const std::string& path, int type) {
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty() || image.type() != type) throw io::DatasetError(path + ": missing or wrong type");
  return image;
}

std::map<int, io::ResultFrame> result_by_index(const std::string& dir) {
  std::map<int, io::ResultFrame> out;
  for (const auto& r : io::read_result(dir)) out[r.index] = r;
  return out;
}

cv::Mat colourise(const cv::Mat& depth_mm, double max_m = 4.0) {
  cv::Mat scaled, colour;
  depth_mm.convertTo(scaled, CV_8UC1, 255.0 / (max_m * 1000.0));
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), depth_mm == 0);
  return colour;
}

}  // namespace

Scores evaluate(const io::Dataset& dataset, const std::string& result_dir, MissingResults missing) {
  const auto results = result_by_index(result_dir);
  ScoreAccumulator acc;
  int missing_frames = 0;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto& frame = dataset.frames()[i];
    if (frame.gt_mask.empty()) continue;
    const auto found = results.find(frame.index);
    if (found == results.end() && missing == MissingResults::kRefuse) {
      throw io::DatasetError(result_dir + "/frames.csv: no result for frame " + std::to_string(frame.index));
    }
    const cv::Mat truth = dataset.load_gt_mask(i);
    if (found == results.end()) {
      acc.add(score_frame(cv::Mat::zeros(truth.size(), CV_8UC1), truth));
      ++missing_frames;
      continue;
    }
    const cv::Mat predicted = read_png((fs::path(result_dir) / found->second.mask).string(), CV_8UC1);
    if (predicted.size() != truth.size()) throw io::DatasetError(result_dir + ": mask size differs from the dataset's");
    acc.add(score_frame(predicted, truth));
    const cv::Mat gt_depth = dataset.load_gt_depth_mm(i);
    if (!gt_depth.empty()) {
      acc.add_depth_errors(read_png((fs::path(result_dir) / found->second.fused).string(), CV_16UC1), predicted, truth,
                           gt_depth);
    }
  }
  Scores scores = acc.scores();
  scores.missing_frames = missing_frames;
  return scores;
}

int differing_masks(const std::string& a, const std::string& b) {
  const auto in_b = result_by_index(b);
  int differing = 0;
  for (const auto& r : io::read_result(a)) {
    const auto found = in_b.find(r.index);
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
  std::vector<size_t> interesting;
  for (size_t i = 0; i < dataset.frames().size(); ++i) {
    const auto found = results.find(dataset.frames()[i].index);
    if (found == results.end()) continue;
    const bool predicted = found->second.detections > 0;
    const bool truth = !dataset.frames()[i].gt_mask.empty() && cv::countNonZero(dataset.load_gt_mask(i)) > 0;
    if (predicted || truth) interesting.push_back(i);
  }
  if (interesting.empty()) {
    for (size_t i = 0; i < dataset.frames().size(); ++i) interesting.push_back(i);
  }
  std::vector<cv::Mat> strip;
  const int shown = std::min<int>(rows, static_cast<int>(interesting.size()));
  for (int r = 0; r < shown; ++r) {
    const size_t i = interesting[interesting.size() * static_cast<size_t>(2 * r + 1) / static_cast<size_t>(2 * shown)];
    const auto& result = results.at(dataset.frames()[i].index);
    cv::Mat raw = dataset.load_depth(i);
    if (raw.type() != CV_16UC1) raw.convertTo(raw, CV_16UC1, 1000.0);
    const cv::Mat fused = read_png((fs::path(result_dir) / result.fused).string(), CV_16UC1);
    const cv::Mat mask = read_png((fs::path(result_dir) / result.mask).string(), CV_8UC1);
    cv::Mat ours = colourise(fused);
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(mask, outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(ours, outline, -1, cv::Scalar(255, 255, 255), 2);
    cv::Mat truth(raw.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    if (!dataset.frames()[i].gt_mask.empty()) truth.setTo(cv::Scalar(255, 200, 0), dataset.load_gt_mask(i));
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>{colourise(raw), ours, truth}, row);
    cv::putText(row, "frame " + std::to_string(dataset.frames()[i].index), {10, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(255, 255, 255), 2);
    strip.push_back(row);
  }
  cv::Mat figure;
  cv::vconcat(strip, figure);
  cv::resize(figure, figure, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  fs::create_directories(fs::path(png_path).parent_path());
  if (!cv::imwrite(png_path, figure)) throw io::DatasetError(png_path + ": cannot write");
}

}  // namespace glassfuse::tools
