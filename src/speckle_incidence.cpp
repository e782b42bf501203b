#include "glassfuse/speckle_incidence.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace glassfuse {

BlobIncidence measure_incidence(const cv::Mat& metric, const SpeckleBlob& blob, double band_m,
                                const CameraIntrinsics& k, const IncidenceParams& params) {
  CV_Assert(metric.type() == CV_32FC1);
  BlobIncidence out;
  if (!blob.found) return out;
  const cv::Rect box = blob.bbox & cv::Rect(0, 0, metric.cols, metric.rows);
  const float band = static_cast<float>(band_m);
  // Moments of the returns' 3D points, centred on the blob's depth for numerical range.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int n = 0;
  for (int y = box.y; y < box.br().y; ++y) {
    const float* row = metric.ptr<float>(y);
    const double ray_y = (y - k.cy) / k.fy;
    for (int x = box.x; x < box.br().x; ++x) {
      const float z = row[x];
      if (!(z > 0.f) || !(std::abs(z - blob.depth_m) <= band)) continue;  // NaN is no return either
      const Eigen::Vector3d p(z * (x - k.cx) / k.fx, z * ray_y, z - blob.depth_m);
      sum += p;
      outer += p * p.transpose();
      ++n;
    }
  }
  out.returns = n;
  if (n < std::max(params.min_returns, 3)) return out;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d covariance = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return out;
  // Eigenvalues ascending: the normal is the least spread direction; the two others must span a
  // patch (returns along a line, e.g. one row of rim pixels, fix no plane).
  const Eigen::Vector3d spread = solver.eigenvalues();
  if (!(spread(1) > 4.0 * std::max(spread(0), 1e-12))) return out;
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);
  const Eigen::Vector3d ray =
      Eigen::Vector3d((blob.centroid.x - k.cx) / k.fx, (blob.centroid.y - k.cy) / k.fy, 1.0).normalized();
  const double cosine = std::min(1.0, std::abs(normal.dot(ray)));
  out.measured = true;
  out.angle_deg = static_cast<float>(std::acos(cosine) * 180.0 / M_PI);
  return out;
}

}  // namespace glassfuse
