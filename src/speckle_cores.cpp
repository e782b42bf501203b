#include "glassfuse/speckle_cores.hpp"

#include <algorithm>
#include <cmath>

#include "glassfuse/mat_buffer.hpp"

namespace glassfuse {

const char* amplitude_status_name(AmplitudeStatus status) {
  switch (status) {
    case AmplitudeStatus::kAbsent: return "absent";
    case AmplitudeStatus::kUsed: return "used";
    case AmplitudeStatus::kWrongSize: return "wrong_size";
    case AmplitudeStatus::kWrongType: return "wrong_type";
    case AmplitudeStatus::kDisabled: return "disabled";
  }
  return "unknown";
}

AmplitudeStatus assess_amplitude(const cv::Mat& amplitude, cv::Size depth_size, bool enabled) {
  if (amplitude.empty()) return AmplitudeStatus::kAbsent;
  if (!enabled) return AmplitudeStatus::kDisabled;
  if (amplitude.type() != CV_16UC1) return AmplitudeStatus::kWrongType;
  if (amplitude.size() != depth_size) return AmplitudeStatus::kWrongSize;
  return AmplitudeStatus::kUsed;
}

int SpeckleCores::find(const cv::Mat& valid, const cv::Mat& metric, const cv::Mat& amplitude, const cv::Rect& roi,
                       std::optional<double> sonar_range_m, double max_radius_px, cv::Mat& detection_valid,
                       cv::Mat& core) {
  valid.copyTo(detection_valid);
  core.create(valid.size(), CV_8UC1);
  set_zero(core);  // setTo allocates a buffer on each call
  blobs_.clear();
  if (!params_.enabled || roi.empty()) return 0;
  // With an amplitude image the sensor says which pixels saturated; without one the geometry must.
  // `written`: a box inside the ROI that holds every core pixel written, so that what follows
  // reads only that box (outside it the core is 0 and the map is `valid`).
  cv::Rect written;
  const int cores = !amplitude.empty() ? from_amplitude(metric, amplitude, roi, core, written)
                    : sonar_range_m     ? enclosed_holes(valid, metric, roi, *sonar_range_m, max_radius_px, core, written)
                                        : 0;
  if (cores > 0) {
    // By hand, not setTo with a mask: that allocates a buffer on every call (the pipeline allocates nothing per frame).
    const int x0 = written.x, x1 = written.br().x;  // locals, and __restrict: a byte store may alias anything
    for (int y = written.y; y < written.br().y; ++y) {
      const uint8_t* __restrict c = core.ptr<uint8_t>(y);
      uint8_t* __restrict v = detection_valid.ptr<uint8_t>(y);
      for (int x = x0; x < x1; ++x) v[x] = c[x] != 0 ? uint8_t{1} : v[x];
    }
    collect_blobs(core, roi, written);
  }
  return cores;
}

bool CoreBlob::round() const {
  const int longer = std::max(box.width, box.height), shorter = std::min(box.width, box.height);
  if (longer > 1.5 * shorter + 1) return false;
  return area >= 0.6 * M_PI * (longer / 2.0) * (longer / 2.0);
}

// `box` (inside `roi`) holds every core pixel: only it is labelled (the labels, and their raster
// order, do not depend on it). The sums are taken in ROI coordinates as before, so the centroids
// have the same bits.
void SpeckleCores::collect_blobs(const cv::Mat& core, const cv::Rect& roi, const cv::Rect& box) {
  core_labels_.label(core(box), true, RunLabels::Connectivity::kEight);
  const int dx = box.x - roi.x, dy = box.y - roi.y;
  const size_t n = static_cast<size_t>(core_labels_.count()) + 1;
  area_.assign(n, 0);
  sum_x_.assign(n, 0.0);
  sum_y_.assign(n, 0.0);
  boxes_.assign(n, cv::Rect());
  for (RunLabels::Run run : core_labels_.runs()) {
    run.x0 += dx;
    run.x1 += dx;
    run.y += dy;
    const size_t l = static_cast<size_t>(run.label);
    const int length = run.x1 - run.x0;
    const cv::Rect span(run.x0 + roi.x, run.y + roi.y, length, 1);
    boxes_[l] = boxes_[l].empty() ? span : (boxes_[l] | span);
    area_[l] += length;
    sum_x_[l] += length * (run.x0 + run.x1 - 1) / 2.0;
    sum_y_[l] += static_cast<double>(length) * run.y;
  }
  for (size_t l = 1; l < n; ++l) {
    if (area_[l] < params_.min_pixels) continue;
    blobs_.push_back({cv::Point2f(static_cast<float>(sum_x_[l] / area_[l] + roi.x), static_cast<float>(sum_y_[l] / area_[l] + roi.y)),
                      area_[l], boxes_[l]});
  }
  std::sort(blobs_.begin(), blobs_.end(), [](const CoreBlob& a, const CoreBlob& b) { return a.area > b.area; });
}

int SpeckleCores::from_amplitude(const cv::Mat& metric, const cv::Mat& amplitude, const cv::Rect& roi, cv::Mat& core,
                                 cv::Rect& written) {
  const uint16_t level = saturation_level(params_);
  int count = 0, y_first = roi.br().y, y_last = roi.y - 1;  // the rows with a core pixel
  for (int y = roi.y; y < roi.br().y; ++y) {
    const int before = count;
    const uint16_t* a = amplitude.ptr<uint16_t>(y);
    const float* m = metric.ptr<float>(y);
    uint8_t* c = core.ptr<uint8_t>(y);
    for (int x = roi.x; x < roi.br().x; ++x) {
      const bool saturated = (a[x] >= level) & (m[x] <= 0.f);
      c[x] = saturated;
      count += saturated;
    }
    if (count > before) {
      y_first = std::min(y_first, y);
      y_last = y;
    }
  }
  written = count > 0 ? cv::Rect(roi.x, y_first, roi.width, y_last - y_first + 1) : cv::Rect();
  return count;
}

int SpeckleCores::enclosed_holes(const cv::Mat& valid, const cv::Mat& metric, const cv::Rect& roi, double sonar_range_m,
                                 double max_radius_px, cv::Mat& core, cv::Rect& written) {
  const cv::Mat window = valid(roi);
  // From the window's bits: the same runs and labels as the byte scan (RunLabels), fewer steps.
  holes_bits_.set(window);
  holes_.label(holes_bits_, false, RunLabels::Connectivity::kFour);
  const int n = holes_.count();
  if (n == 0) return 0;
  area_.assign(static_cast<size_t>(n) + 1, 0);
  open_.assign(static_cast<size_t>(n) + 1, 0);
  accepted_.assign(static_cast<size_t>(n) + 1, 0);
  rim_samples_.clear();
  const double radius = max_radius_px > 0 ? std::min(max_radius_px, params_.max_radius_px) : params_.max_radius_px;
  const double max_area = M_PI * radius * radius;
  for (const RunLabels::Run& run : holes_.runs()) {
    const size_t l = static_cast<size_t>(run.label);
    area_[l] += run.x1 - run.x0;
    // A hole that reaches the ROI's side may go on outside it: it is not known to be enclosed.
    if (run.x0 == 0 || run.x1 == roi.width || run.y == 0 || run.y == roi.height - 1) open_[l] = 1;
    if (open_[l] || area_[l] > max_area) continue;
    const float* row = metric.ptr<float>(roi.y + run.y) + roi.x;
    if (run.x0 > 0 && row[run.x0 - 1] > 0.f) rim_samples_.push_back({run.label, row[run.x0 - 1]});
    if (run.x1 < roi.width && row[run.x1] > 0.f) rim_samples_.push_back({run.label, row[run.x1]});
  }
  // Each hole's rim: the median depth of the returns beside its runs, against the sonar's range.
  std::sort(rim_samples_.begin(), rim_samples_.end());
  for (size_t i = 0; i < rim_samples_.size();) {
    size_t j = i;
    while (j < rim_samples_.size() && rim_samples_[j].first == rim_samples_[i].first) ++j;
    const size_t l = static_cast<size_t>(rim_samples_[i].first);
    const float median = rim_samples_[i + (j - i) / 2].second;
    accepted_[l] = !open_[l] && area_[l] <= max_area && std::abs(median - sonar_range_m) <= params_.rim_agreement_m;
    i = j;
  }
  int count = 0, x_first = roi.width, x_end = 0, y_first = roi.height, y_last = -1;
  for (const RunLabels::Run& run : holes_.runs()) {
    if (!accepted_[static_cast<size_t>(run.label)]) continue;
    uint8_t* c = core.ptr<uint8_t>(roi.y + run.y) + roi.x;
    std::fill(c + run.x0, c + run.x1, uint8_t{1});
    count += run.x1 - run.x0;
    x_first = std::min(x_first, run.x0);
    x_end = std::max(x_end, run.x1);
    y_first = std::min(y_first, run.y);
    y_last = std::max(y_last, run.y);
  }
  written = count > 0 ? cv::Rect(roi.x + x_first, roi.y + y_first, x_end - x_first, y_last - y_first + 1) : cv::Rect();
  return count;
}

}  // namespace glassfuse
