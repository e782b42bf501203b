#include "glassfuse/sim/speckle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace glassfuse::sim {

SpeckleShape speckle_shape(const SpeckleModel& model, double distance_m, double off_axis_rad, double reflectance) {
  SpeckleShape shape;
  if (!(distance_m > 0) || !(reflectance > 0)) return shape;
  // Peak intensity relative to a glass pane at 1 m on the optical axis: the reflected power falls
  // as 1/(2d)^2 and with the relative illumination off axis; a brighter surface is a brighter source.
  const double c = std::max(0.0, std::cos(off_axis_rad));
  const double relative = reflectance / model.glass_reflectance * std::pow(c, model.off_axis_exponent) /
                          (distance_m * distance_m);
  // A halo I(r) ~ 1/r^k crosses a fixed threshold at r ~ I^(1/k) = I^(exponent/2).
  shape.radius_px = model.radius_px_at_1m * std::pow(relative, model.exponent / 2.0);
  // Saturation: peak / full well, 1 at core_range_m on axis for glass. The core is where the halo
  // exceeds the full well; its radius grows from 0 with the reflected power.
  const double saturation = relative * model.core_range_m * model.core_range_m;
  if (saturation > 1.0) {
    shape.core_px = model.core_fraction * shape.radius_px * std::pow(1.0 - 1.0 / saturation, model.exponent / 2.0);
  }
  return shape;
}

Eigen::Vector3d mirror_point(const Eigen::Vector3d& camera, const Eigen::Vector3d& illuminator,
                             const Eigen::Vector3d& plane_point, const Eigen::Vector3d& normal) {
  const double sc = normal.dot(camera - plane_point), sl = normal.dot(illuminator - plane_point);
  const Eigen::Vector3d image = illuminator - 2.0 * sl * normal;  // the illuminator's mirror image
  const double denominator = sc + sl;
  if (std::abs(denominator) < 1e-12) return camera - sc * normal;
  return camera + (sc / denominator) * (image - camera);
}

SpotPixels draw_spot(const SpeckleModel& model, SpeckleShape shape, double u, double v, const cv::Mat& owner, int object,
                     const cv::Mat& surface_depth, cv::Mat& clean, std::mt19937_64& random) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double scale = std::max(0.5, 1.0 + model.radius_jitter * unit(random));
  shape.radius_px *= scale;
  shape.core_px *= scale;
  // The rim over angle: 1 + sum over harmonics 2..5 of a cos + b sin, sigma = rim_irregularity.
  std::array<double, 8> harmonics{};
  for (double& h : harmonics) h = 0.5 * model.rim_irregularity * unit(random);
  auto rim = [&](double angle) {
    double e = 0;
    for (int m = 2; m <= 5; ++m) {
      e += harmonics[static_cast<size_t>(2 * (m - 2))] * std::cos(m * angle) +
           harmonics[static_cast<size_t>(2 * (m - 2) + 1)] * std::sin(m * angle);
    }
    return std::max(0.5, 1.0 + e);
  };
  SpotPixels out;
  if (shape.radius_px <= 0) return out;
  const double k = 2.0 / std::max(1e-3, model.exponent);  // halo fall-off I ~ 1/r^k
  // Beyond ~1.4 R the halo is below 0.4 of the threshold: no pixel survives the SNR test.
  const double extent = shape.radius_px * (1.0 + 3.0 * model.rim_irregularity) * 1.4 + 1.0;
  const int v0 = std::max(0, static_cast<int>(std::floor(v - extent)));
  const int v1 = std::min(clean.rows - 1, static_cast<int>(std::ceil(v + extent)));
  const int u0 = std::max(0, static_cast<int>(std::floor(u - extent)));
  const int u1 = std::min(clean.cols - 1, static_cast<int>(std::ceil(u + extent)));
  if (v1 < v0 || u1 < u0) return out;
  // Amplitude noise: independent per pixel (shot noise), then averaged over the sensor driver's
  // amplitude filter before its validity test, which correlates the dropouts over a few pixels.
  cv::Mat noise(v1 - v0 + 1, u1 - u0 + 1, CV_64FC1);
  for (int y = 0; y < noise.rows; ++y) {
    for (int x = 0; x < noise.cols; ++x) noise.at<double>(y, x) = unit(random);
  }
  const int filter = std::max(1, static_cast<int>(std::lround(model.amplitude_filter_px)));
  if (filter > 1) cv::blur(noise, noise, cv::Size(filter, filter), cv::Point(-1, -1), cv::BORDER_REFLECT);
  for (int y = v0; y <= v1; ++y) {
    for (int x = u0; x <= u1; ++x) {
      if (owner.at<int>(y, x) != object) continue;
      const double dx = x - u, dy = y - v, r = std::hypot(dx, dy);
      const double shape_scale = rim(std::atan2(dy, dx));
      if (r <= shape.core_px * shape_scale) {
        clean.at<double>(y, x) = 0.0;  // saturated: the sensor flags it invalid
        ++out.saturated;
        continue;
      }
      // Halo amplitude over the validity threshold, measured with noise sigma sqrt(a) / edge_snr.
      const double a = r < 1e-9 ? 1e12 : std::pow(shape.radius_px * shape_scale / r, k);
      if (a + std::sqrt(a) / model.edge_snr * noise.at<double>(y - v0, x - u0) < 1.0) continue;
      clean.at<double>(y, x) = surface_depth.at<double>(y, x);
      ++out.valid;
    }
  }
  return out;
}

}  // namespace glassfuse::sim
