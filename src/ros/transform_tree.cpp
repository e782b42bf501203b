#include "glassfuse/ros/transform_tree.hpp"

#include <algorithm>
#include <cstdlib>

#include "glassfuse/io/echoed.hpp"

namespace glassfuse::ros {

namespace {

CameraPose tf_compose(const CameraPose& a, const CameraPose& b) {  // a then b: x_a = a * (b * x)
  CameraPose out;
  out.position = a.position + a.orientation * b.position;
  out.orientation = (a.orientation * b.orientation).normalized();
  return out;
}

CameraPose tf_inverse(const CameraPose& p) {
  CameraPose out;
  out.orientation = p.orientation.conjugate();
  out.position = -(out.orientation * p.position);
  return out;
}

std::string tf_quoted(const std::string& frame) { return "'" + io::echoed(frame) + "'"; }

}  // namespace

void TransformTree::add(const FrameTransform& t, bool is_static) {
  CameraPose p;
  p.stamp_ns = t.stamp_ns;
  p.position = t.translation;
  p.orientation = t.rotation;
  if (!valid_pose(p) || t.parent.empty() || t.child.empty() || t.parent == t.child) {
    ++refused_;
    return;
  }
  p.orientation.normalize();
  parents_[t.child].insert(t.parent);
  Edge& e = edges_[{t.parent, t.child}];
  if (is_static) {
    e.fixed = p;
    return;
  }
  if (++samples_ > kMaxSamples) {
    throw TransformError("more than " + std::to_string(kMaxSamples) + " transforms: a bag this long is imported in parts (--start/--end)");
  }
  if (!e.samples.empty() && p.stamp_ns < e.samples.back().stamp_ns) e.sorted = false;
  e.samples.push_back(p);
}

const TransformTree::Edge* TransformTree::edge(const std::string& parent, const std::string& child) const {
  const auto it = edges_.find({parent, child});
  if (it == edges_.end()) return nullptr;
  if (!it->second.sorted) {
    auto& samples = const_cast<std::vector<CameraPose>&>(it->second.samples);
    std::stable_sort(samples.begin(), samples.end(), [](const CameraPose& a, const CameraPose& b) { return a.stamp_ns < b.stamp_ns; });
    it->second.sorted = true;
  }
  return &it->second;
}

std::set<std::string> TransformTree::frames() const {
  std::set<std::string> out;
  for (const auto& [link, e] : edges_) {
    out.insert(link.first);
    out.insert(link.second);
  }
  return out;
}

std::string TransformTree::known_frames() const {
  std::string out;
  for (const auto& f : frames()) out += (out.empty() ? "" : ", ") + tf_quoted(f);
  return out.empty() ? "none (no transform in the bag)" : out;
}

std::string TransformTree::root_of(const std::string& frame) const {
  std::string f = frame;
  for (size_t hops = 0; hops <= parents_.size(); ++hops) {
    const auto it = parents_.find(f);
    if (it == parents_.end()) return f;
    if (it->second.size() != 1) {
      throw TransformError("frame " + tf_quoted(f) + " has " + std::to_string(it->second.size()) +
                           " parents in this bag (" + tf_quoted(*it->second.begin()) + ", " + tf_quoted(*it->second.rbegin()) +
                           "): tf's tree gives each frame one");
    }
    f = *it->second.begin();
  }
  throw TransformError("the transforms above frame " + tf_quoted(frame) + " form a loop");
}

std::vector<TransformTree::Link> TransformTree::chain(const std::string& world, const std::string& frame) const {
  const std::set<std::string> known = frames();
  for (const std::string* f : {&frame, &world}) {
    if (!f->empty() && known.count(*f) == 0) {
      throw TransformError("frame " + tf_quoted(*f) + " is in no transform of the bag; its frames are: " + known_frames());
    }
  }
  // The frames above each end, nearest first; the first one they share is the common ancestor.
  const auto upward = [&](const std::string& start) {
    std::vector<std::string> path{start};
    root_of(start);  // throws for two parents or a loop on the way
    for (auto it = parents_.find(start); it != parents_.end(); it = parents_.find(path.back())) path.push_back(*it->second.begin());
    return path;
  };
  const std::vector<std::string> from_frame = upward(frame);
  const std::vector<std::string> from_world = world.empty() ? std::vector<std::string>{from_frame.back()} : upward(world);
  size_t i = 0, j = 0;
  bool met = false;
  for (i = 0; i < from_world.size() && !met; ++i) {
    const auto at = std::find(from_frame.begin(), from_frame.end(), from_world[i]);
    if (at != from_frame.end()) {
      j = static_cast<size_t>(at - from_frame.begin());
      met = true;
    }
  }
  if (!met) {
    throw TransformError("frames " + tf_quoted(world) + " (under " + tf_quoted(from_world.back()) + ") and " + tf_quoted(frame) +
                         " (under " + tf_quoted(from_frame.back()) + ") are not connected by the bag's transforms");
  }
  --i;  // from_world[i] == from_frame[j], the common ancestor
  std::vector<Link> out;
  for (size_t k = 0; k < i; ++k) out.push_back({from_world[k + 1], from_world[k], true});  // world up to the ancestor
  for (size_t k = j; k > 0; --k) out.push_back({from_frame[k], from_frame[k - 1], false});  // then down to the frame
  return out;
}

std::optional<CameraPose> TransformTree::value(const Edge& e, int64_t stamp_ns, int64_t tolerance_ns) const {
  if (e.samples.empty()) return e.fixed;
  const auto& s = e.samples;
  const auto after = std::lower_bound(s.begin(), s.end(), stamp_ns, [](const CameraPose& q, int64_t t) { return q.stamp_ns < t; });
  if (after != s.end() && after->stamp_ns == stamp_ns) return *after;
  if (after == s.begin() || after == s.end()) {
    const CameraPose& end = after == s.end() ? s.back() : s.front();
    if (std::llabs(end.stamp_ns - stamp_ns) > tolerance_ns) return std::nullopt;
    return end;
  }
  const CameraPose& a = *(after - 1);
  const CameraPose& b = *after;
  const double f = static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  CameraPose out;
  out.position = a.position + f * (b.position - a.position);
  out.orientation = a.orientation.slerp(f, b.orientation);
  return out;
}

std::optional<CameraPose> TransformTree::pose_at(const std::vector<Link>& chain, int64_t stamp_ns, int64_t tolerance_ns) const {
  CameraPose total;  // identity
  for (const Link& link : chain) {
    const Edge* e = edge(link.parent, link.child);
    if (e == nullptr) return std::nullopt;
    const std::optional<CameraPose> v = value(*e, stamp_ns, tolerance_ns);
    if (!v) return std::nullopt;
    total = tf_compose(total, link.up ? tf_inverse(*v) : *v);
  }
  total.stamp_ns = stamp_ns;
  return total;
}

std::vector<int64_t> TransformTree::stamps(const std::vector<Link>& chain) const {
  std::vector<int64_t> out;
  for (const Link& link : chain) {
    const Edge* e = edge(link.parent, link.child);
    if (e == nullptr) continue;
    for (const CameraPose& p : e->samples) out.push_back(p.stamp_ns);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace glassfuse::ros
