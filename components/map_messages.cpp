#include "glassfuse/components/map_messages.hpp"

#include <cmath>

#include "glassfuse/components/message_conversion.hpp"

namespace glassfuse::map_messages {

PoseCheck read_pose(const msg::PoseStamped& message) {
  PoseCheck check;
  const auto& p = message.pose().position();
  const auto& q = message.pose().orientation();
  CameraPose pose;
  pose.stamp_ns = msg_conversion::to_nanoseconds(message.header().stamp());
  pose.position = {p.x(), p.y(), p.z()};
  pose.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {
    check.reason = "pose_not_finite";
    return check;
  }
  if (!valid_pose(pose)) {
    check.reason = "quaternion_not_unit";
    return check;
  }
  pose.orientation.normalize();
  check.pose = pose;
  return check;
}

void fill_pose(const CameraPose& pose, const std::string& frame_id, uint64_t seq, msg::PoseStamped& out) {
  out.header().stamp(msg_conversion::to_time(pose.stamp_ns));
  out.header().frame_id(frame_id);
  out.header().seq(seq);
  out.pose().position().x(pose.position.x());
  out.pose().position().y(pose.position.y());
  out.pose().position().z(pose.position.z());
  out.pose().orientation().x(pose.orientation.x());
  out.pose().orientation().y(pose.orientation.y());
  out.pose().orientation().z(pose.orientation.z());
  out.pose().orientation().w(pose.orientation.w());
}

void fill_glass_map(const PaneMap& map, int64_t stamp_ns, uint64_t seq, msg::GlassMap& out) {
  out.header().stamp(msg_conversion::to_time(stamp_ns));
  out.header().frame_id("world");
  out.header().seq(seq);
  out.revision(map.revision());
  out.panes().clear();
  for (const MapPane& pane : map.panes()) {
    msg::MapPane m;
    m.id(pane.id);
    m.normal({pane.normal.x(), pane.normal.y(), pane.normal.z()});
    m.offset(pane.offset);
    for (const auto& x : pane.outline_world()) {
      msg::Point point;
      point.x(x.x());
      point.y(x.y());
      point.z(x.z());
      m.polygon().push_back(point);
    }
    m.observations(pane.observations);
    m.first_seen(msg_conversion::to_time(pane.first_seen_ns));
    m.last_seen(msg_conversion::to_time(pane.last_seen_ns));
    m.confidence(static_cast<float>(pane.confidence(map.parameters())));
    m.confirmed(pane.confirmed);
    out.panes().push_back(m);
  }
}

}  // namespace glassfuse::map_messages
