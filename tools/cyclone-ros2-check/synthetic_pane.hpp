#pragma once
// The scene the check's "camera driver" films, written here from scratch (not glassfuse's simulator):
// a wall at 2 m with an empty glass pane in it (the ToF camera sees through glass: no returns), the
// specular speckle on the pane at the pane's depth with a saturated (empty) core, and a sonar that
// hears the pane at 2 m. A 640x480 camera with the PMD Flexx2's 56 x 44 deg field of view.
#include <cmath>
#include <cstdint>
#include <vector>

namespace cyclone_check {

struct Pane {
  int x = 200, y = 140, width = 240, height = 200;  // pixels; the region the node should fill
  bool contains(int u, int v) const { return u >= x && u < x + width && v >= y && v < y + height; }
};

struct Scene {
  static constexpr uint32_t kWidth = 640, kHeight = 480;
  uint16_t wall_mm = 2000;
  uint16_t pane_mm = 2000;
  Pane pane;
  float speckle_u = 330.f, speckle_v = 230.f, speckle_radius = 16.f, speckle_core = 5.f;
  float sonar_m = 2.0f;

  static double fx() { return 320.0 / std::tan(28.0 * M_PI / 180.0); }
  static double fy() { return 240.0 / std::tan(22.0 * M_PI / 180.0); }
  static double cx() { return 319.5; }
  static double cy() { return 239.5; }

  // 16UC1, millimetres, little-endian, row-major: step = 2 * width.
  std::vector<uint8_t> depth_16uc1() const {
    std::vector<uint8_t> bytes(static_cast<size_t>(kWidth) * kHeight * 2);
    for (uint32_t v = 0; v < kHeight; ++v) {
      for (uint32_t u = 0; u < kWidth; ++u) {
        uint16_t mm = pane.contains(static_cast<int>(u), static_cast<int>(v)) ? 0 : wall_mm;
        const float du = static_cast<float>(u) - speckle_u, dv = static_cast<float>(v) - speckle_v;
        const float d2 = du * du + dv * dv;
        if (d2 <= speckle_radius * speckle_radius) mm = d2 <= speckle_core * speckle_core ? 0 : pane_mm;
        const size_t i = (static_cast<size_t>(v) * kWidth + u) * 2;
        bytes[i] = static_cast<uint8_t>(mm & 0xFF);
        bytes[i + 1] = static_cast<uint8_t>(mm >> 8);
      }
    }
    return bytes;
  }
};

}  // namespace cyclone_check
