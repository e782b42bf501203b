#pragma once
// What makes a figure readable without the source: column titles, a legend of every colour drawn,
// and a colour bar in metres for colourised depth. Bands of a given width, to stack above or below
// the panels (cv::vconcat); BGR, CV_8UC3.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace glassfuse::tools {

// The depth colouring every figure uses: TURBO from 0 to max_m, black where there is no return.
constexpr double kFigureDepthMaxM = 4.0;
cv::Mat colourise_depth(const cv::Mat& depth_mm, double max_m = kFigureDepthMaxM);

// One title centred over each of titles.size() columns of `column_width` pixels.
cv::Mat column_titles(const std::vector<std::string>& titles, int column_width, int height = 40);

struct LegendEntry {
  cv::Scalar colour;
  std::string label;
  bool outline = false;  // drawn as a ring (an outline in the figure) rather than a filled swatch
};
// Swatches with their labels, left to right, wrapping onto new lines as `width` runs out.
cv::Mat legend_band(const std::vector<LegendEntry>& entries, int width);

// A horizontal bar of the depth colours 0..max_m with a tick and label per metre, and a black swatch
// "no return". The bar starts kColourBarLeft px from the left, is kColourBarWidth wide, rows
// [kColourBarTop, kColourBarTop + kColourBarHeight) of the band (tests read its pixels).
constexpr int kColourBarLeft = 120, kColourBarWidth = 400, kColourBarTop = 10, kColourBarHeight = 20;
cv::Mat depth_colour_bar(int width, double max_m = kFigureDepthMaxM, int height = 60);

// Text centred in `panel` (e.g. "no ground truth" on an empty truth panel).
void centred_text(cv::Mat& panel, const std::string& text, double scale = 1.0);

}  // namespace glassfuse::tools
