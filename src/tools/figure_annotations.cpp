#include "glassfuse/tools/figure_annotations.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace glassfuse::tools {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBackground(40, 40, 40), kText(255, 255, 255);

}  // namespace

cv::Mat colourise_depth(const cv::Mat& depth_mm, double max_m) {
  cv::Mat scaled, colour;
  depth_mm.convertTo(scaled, CV_8UC1, 255.0 / (max_m * 1000.0));
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), depth_mm == 0);
  return colour;
}

cv::Mat column_titles(const std::vector<std::string>& titles, int column_width, int height) {
  cv::Mat band(height, column_width * static_cast<int>(titles.size()), CV_8UC3, kBackground);
  for (size_t c = 0; c < titles.size(); ++c) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(titles[c], kFont, 0.8, 2, &baseline);
    const int x = static_cast<int>(c) * column_width + std::max(4, (column_width - size.width) / 2);
    cv::putText(band, titles[c], {x, (height + size.height) / 2}, kFont, 0.8, kText, 2);
  }
  return band;
}

cv::Mat legend_band(const std::vector<LegendEntry>& entries, int width) {
  constexpr int kLine = 36, kSwatch = 22, kGap = 30;
  // Lay out first, to know how many lines the band needs.
  std::vector<cv::Point> at;
  int x = 10, line = 0;
  for (const auto& e : entries) {
    int baseline = 0;
    const int w = kSwatch + 8 + cv::getTextSize(e.label, kFont, 0.7, 2, &baseline).width;
    if (x + w > width - 10 && x > 10) {
      x = 10;
      ++line;
    }
    at.push_back({x, line});
    x += w + kGap;
  }
  cv::Mat band((line + 1) * kLine + 8, width, CV_8UC3, kBackground);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int top = 8 + at[i].y * kLine;
    const cv::Rect swatch(at[i].x, top, kSwatch, kSwatch);
    if (entries[i].outline) {
      cv::rectangle(band, swatch, cv::Scalar(0, 0, 0), cv::FILLED);
      cv::rectangle(band, swatch, entries[i].colour, 3);
    } else {
      cv::rectangle(band, swatch, entries[i].colour, cv::FILLED);
    }
    cv::putText(band, entries[i].label, {at[i].x + kSwatch + 8, top + kSwatch - 3}, kFont, 0.7, kText, 2);
  }
  return band;
}

cv::Mat depth_colour_bar(int width, double max_m, int height) {
  cv::Mat band(height, std::max(width, kColourBarLeft + kColourBarWidth + 200), CV_8UC3, kBackground);
  cv::putText(band, "depth", {10, kColourBarTop + kColourBarHeight - 3}, kFont, 0.7, kText, 2);
  cv::Mat ramp(1, kColourBarWidth, CV_8UC1);
  for (int i = 0; i < kColourBarWidth; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(255 * i / (kColourBarWidth - 1));
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
  cv::resize(colours, colours, {kColourBarWidth, kColourBarHeight}, 0, 0, cv::INTER_NEAREST);
  colours.copyTo(band(cv::Rect(kColourBarLeft, kColourBarTop, kColourBarWidth, kColourBarHeight)));
  for (int m = 0; m <= static_cast<int>(max_m); ++m) {
    const int x = kColourBarLeft + static_cast<int>((kColourBarWidth - 1) * m / max_m);
    cv::line(band, {x, kColourBarTop + kColourBarHeight}, {x, kColourBarTop + kColourBarHeight + 6}, kText, 2);
    char label[16];
    std::snprintf(label, sizeof label, m == static_cast<int>(max_m) ? "%d m" : "%d", m);
    cv::putText(band, label, {x - 6, height - 6}, kFont, 0.6, kText, 2);
  }
  // No return is black in the panels; say so beside the bar.
  const int x = kColourBarLeft + kColourBarWidth + 30;
  cv::rectangle(band, cv::Rect(x, kColourBarTop, kColourBarHeight, kColourBarHeight), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::rectangle(band, cv::Rect(x, kColourBarTop, kColourBarHeight, kColourBarHeight), cv::Scalar(128, 128, 128), 1);
  cv::putText(band, "no return", {x + kColourBarHeight + 8, kColourBarTop + kColourBarHeight - 3}, kFont, 0.7, kText, 2);
  return band(cv::Rect(0, 0, std::max(width, 1), height)).clone();
}

void centred_text(cv::Mat& panel, const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 2, &baseline);
  cv::putText(panel, text, {(panel.cols - size.width) / 2, (panel.rows + size.height) / 2}, kFont, scale, kText, 2);
}

}  // namespace glassfuse::tools
