#pragma once
// tf's tree, offline: every transform a bag holds (/tf, /tf_static, odometry), kept per link (a child
// frame and its parent), then looked up as tf2's lookupTransform does: the chain from a world frame
// to a target frame through their common ancestor, each link taken at the stamp asked for.
// - a static link (/tf_static) holds at any stamp (its newest value);
// - a dynamic link is interpolated between the two samples around the stamp (linear translation,
//   slerp rotation), whatever their gap, as tf2 does; before its first or after its last sample the
//   end sample is taken if it lies within `tolerance`, otherwise the link has no value there (tf2
//   would throw ExtrapolationException) and no pose is given for that stamp.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/ros/transform_messages.hpp"

namespace glassfuse::ros {

// Unknown frames, frames not connected, a frame with two parents, too many samples.
class TransformError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TransformTree {
 public:
  // At most this many dynamic samples over all links (64 bytes each: 128 MB); past it add() throws.
  static constexpr size_t kMaxSamples = size_t{2} << 20;

  // A sample that is not finite or whose quaternion is more than 1 % off unit length is not kept
  // (counted in refused()); a link whose child already has another parent is kept too, and refused
  // by chain() only if the chain passes through that child.
  void add(const FrameTransform& transform, bool is_static);

  struct Link {
    std::string parent, child;
    bool up = false;  // true: walked child -> parent (the link is inverted)
  };
  // The links from `world` to `frame`, world side first. `world` empty: the root above `frame`.
  // Throws TransformError naming the known frames when either is unknown, or when they are not
  // connected or a frame on the way has two parents.
  std::vector<Link> chain(const std::string& world, const std::string& frame) const;

  // The pose of the chain's last frame in its first at `stamp_ns`, nullopt where a dynamic link has
  // no value (see above).
  std::optional<CameraPose> pose_at(const std::vector<Link>& chain, int64_t stamp_ns, int64_t tolerance_ns) const;

  // The stamps of the chain's dynamic samples, ascending, each once: where the chain changes.
  std::vector<int64_t> stamps(const std::vector<Link>& chain) const;
  bool dynamic(const std::vector<Link>& chain) const { return !stamps(chain).empty(); }

  std::string root_of(const std::string& frame) const;
  std::set<std::string> frames() const;
  uint64_t refused() const { return refused_; }
  size_t samples() const { return samples_; }

 private:
  struct Edge {
    std::optional<CameraPose> fixed;  // /tf_static: its newest value
    std::vector<CameraPose> samples;  // /tf and odometry: sorted on first lookup
    mutable bool sorted = true;
  };
  const Edge* edge(const std::string& parent, const std::string& child) const;
  std::optional<CameraPose> value(const Edge& e, int64_t stamp_ns, int64_t tolerance_ns) const;
  std::string known_frames() const;

  std::map<std::pair<std::string, std::string>, Edge> edges_;  // (parent, child)
  std::map<std::string, std::set<std::string>> parents_;       // child -> its parents in the bag
  size_t samples_ = 0;
  uint64_t refused_ = 0;
};

}  // namespace glassfuse::ros
