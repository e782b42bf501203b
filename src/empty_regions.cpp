#include "glassfuse/empty_regions.hpp"

#include <algorithm>

namespace glassfuse {

int EmptyRegionSegmenter::find(int label) const {
  while (parent_[static_cast<size_t>(label)] != label) label = parent_[static_cast<size_t>(label)];
  return label;
}

void EmptyRegionSegmenter::segment(const cv::Mat& valid) {
  CV_Assert(valid.type() == CV_8UC1);
  // Empty = no return; 4-connectivity so that a pane does not leak through a diagonal gap. Our own
  // labelling (glassfuse/run_labels.hpp): no allocation per frame, and the boxes come per run.
  runs_.label(valid, false, RunLabels::Connectivity::kFour);
  size_ = valid.size();
  const int count = runs_.count() + 1;
  stats_.assign(static_cast<size_t>(count), ComponentStats{});
  for (const RunLabels::Run& run : runs_.runs()) {
    ComponentStats& c = stats_[static_cast<size_t>(run.label)];
    c.area += run.x1 - run.x0;
    c.x0 = std::min(c.x0, run.x0);
    c.x1 = std::max(c.x1, run.x1 - 1);
    c.y0 = std::min(c.y0, run.y);
    c.y1 = std::max(c.y1, run.y);
  }

  // Non-maximum suppression on the components' boxes: boxes whose IoU reaches nms_overlap describe
  // one region (e.g. a pane cut by a thin mullion or a noisy column) and are merged. IoU, not
  // overlap of the smaller box: the empty space around a framed pane contains the pane's box, yet
  // is a different region.
  parent_.resize(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) parent_[static_cast<size_t>(i)] = i;
  auto box = [&](int i) {
    const ComponentStats& c = stats_[static_cast<size_t>(i)];
    return cv::Rect(c.x0, c.y0, c.x1 - c.x0 + 1, c.y1 - c.y0 + 1);
  };
  auto large = [&](int i) { return stats_[static_cast<size_t>(i)].area >= params_.min_area_px; };
  // Only compact components are fragments of one pane: a component filling little of its box wraps
  // around something (the open space around a framed pane, an L of floor and wall) and is its own.
  auto compact = [&](int i) {
    return stats_[static_cast<size_t>(i)].area >= params_.nms_min_fill * static_cast<double>(box(i).area());
  };
  for (int i = 1; i < count; ++i) {
    if (!large(i) || !compact(i)) continue;
    const cv::Rect a = box(i);
    for (int j = i + 1; j < count; ++j) {
      if (!large(j) || !compact(j)) continue;
      const cv::Rect b = box(j);
      // Nested boxes are one region surrounding another (the open space around a framed pane
      // that fills most of the view): something solid separates them, so they never merge.
      const cv::Rect both = a & b;
      if (both == a || both == b) continue;
      const double overlap = both.area();
      if (overlap >= params_.nms_overlap * (a.area() + b.area() - overlap)) {
        parent_[static_cast<size_t>(find(j))] = find(i);
      }
    }
  }
  group_.assign(static_cast<size_t>(count), -1);
  group_box_.clear();
  for (int i = 1; i < count; ++i) {
    if (!large(i)) continue;
    const int root = find(i);
    if (group_[static_cast<size_t>(root)] < 0) {
      group_[static_cast<size_t>(root)] = static_cast<int>(group_box_.size());
      group_box_.push_back(box(i));
    }
    const int g = group_[static_cast<size_t>(root)];
    group_[static_cast<size_t>(i)] = g;
    group_box_[static_cast<size_t>(g)] |= box(i);
  }
}

int EmptyRegionSegmenter::region_around(const cv::Rect& speckle_bbox) const {
  // Vote over the ring of pixels just outside the speckle: the pane surrounds its speckle.
  const cv::Rect image(0, 0, size_.width, size_.height);
  const int g = params_.probe_gap_px;
  const cv::Rect probe(speckle_bbox.x - g, speckle_bbox.y - g, speckle_bbox.width + 2 * g, speckle_bbox.height + 2 * g);
  int votes[8] = {0};
  int regions[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  auto vote = [&](int x, int y) {
    if (!image.contains(cv::Point(x, y))) return;
    const int label = runs_.label_at(x, y);
    const int region = label > 0 ? group_[static_cast<size_t>(label)] : -1;
    if (region < 0) return;
    for (int k = 0; k < 8; ++k) {
      if (regions[k] == region || regions[k] < 0) {
        regions[k] = region;
        ++votes[k];
        return;
      }
    }
  };
  for (int x = probe.x; x < probe.br().x; ++x) {
    vote(x, probe.y);
    vote(x, probe.br().y - 1);
  }
  for (int y = probe.y + 1; y < probe.br().y - 1; ++y) {
    vote(probe.x, y);
    vote(probe.br().x - 1, y);
  }
  int best = -1, best_votes = 0;
  for (int k = 0; k < 8; ++k) {
    if (regions[k] >= 0 && votes[k] > best_votes) {
      best_votes = votes[k];
      best = regions[k];
    }
  }
  return best;
}

}  // namespace glassfuse
