#!/usr/bin/python3
"""Test-only: a glassfuse dataset folder (docs/dataset.md) -> a ROS 1 bag, written by Debian's
python3-rosbag, independent of glassfuse's C++ (our ROS 1 reader is checked against what ROS 1's own
library writes, not against our own idea of the format).

It writes what a ROS 1 driver pair records:
  DEPTH_TOPIC        sensor_msgs/Image, 32FC1 in metres, NaN where the dataset has 0 (no return)
  CAMERA_INFO_TOPIC  sensor_msgs/CameraInfo per frame, K (and P) from dataset.yaml, no distortion
  RANGE_TOPIC        sensor_msgs/Range per sonar.csv row, ULTRASOUND, min/max/field_of_view from
                     dataset.yaml; a reading at or beyond max_range (the dataset's "no echo") is
                     written as +inf, as REP 117 says a driver reports "nothing in range"
  POSE_TOPIC         geometry_msgs/PoseStamped per poses.csv row (if the dataset has poses.csv)
Header stamps are the dataset's stamp_ns; each message is written at its stamp as bag time, all
topics merged in stamp order (CameraInfo just before its image), as a recorder would have seen them.

Run it with Debian's /usr/bin/python3 (its dist-packages hold python3-rosbag; a pyenv or venv
python3 on PATH does not see them). scripts/install-deps installs the packages.
"""
import argparse
import csv
import math
import os
import sys

INSTALL_HINT = ("needs Debian's python3-rosbag, python3-roslz4, python3-sensor-msgs, python3-geometry-msgs, "
                "python3-numpy and python3-opencv under /usr/bin/python3: run scripts/install-deps")
EXIT_MISSING_PACKAGES = 3
EXIT_BAD_DATASET = 2


def fail(message, code=EXIT_BAD_DATASET):
    print("write_bag.py: " + message, file=sys.stderr)
    sys.exit(code)


try:
    import cv2
    import genpy
    import numpy as np
    import rosbag
    import yaml
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import CameraInfo, Image, Range
except ImportError as e:
    fail("%s (%s)" % (INSTALL_HINT, e), EXIT_MISSING_PACKAGES)


def ros_time(stamp_ns, where):
    if stamp_ns < 0 or stamp_ns >= (1 << 32) * 10**9:
        fail("%s: stamp_ns %d does not fit a ROS 1 time (unsigned 32-bit seconds)" % (where, stamp_ns))
    secs, nsecs = divmod(stamp_ns, 10**9)
    return genpy.Time(secs, nsecs)


def read_csv(path, columns):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0][:len(columns)] != columns:
        fail("%s:1: header must start with %s" % (path, ",".join(columns)))
    return [(line, row) for line, row in enumerate(rows[1:], start=2) if row]


def read_dataset_yaml(dataset):
    path = os.path.join(dataset, "dataset.yaml")
    try:
        with open(path) as f:
            meta = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail("%s: %s" % (path, e))
    if not isinstance(meta, dict) or meta.get("format") != "glassfuse-dataset" or meta.get("version") != 1:
        fail("%s: not a glassfuse-dataset, version 1" % path)
    try:
        camera, sonar = meta["camera"], meta["sonar"]
        for key in ("width", "height", "fx", "fy", "cx", "cy"):
            float(camera[key])
        for key in ("min_range", "max_range", "field_of_view"):
            float(sonar[key])
        float(meta["depth_scale"])
    except (KeyError, TypeError, ValueError) as e:
        fail("%s: missing or non-numeric key %s" % (path, e))
    return meta


class Writer:
    def __init__(self, args):
        self.args = args
        self.dataset = args.dataset
        self.meta = read_dataset_yaml(self.dataset)
        self.camera = self.meta["camera"]
        self.sonar = self.meta["sonar"]
        self.messages = []  # (stamp_ns, order, topic, message); order keeps CameraInfo before its image

    def depth_metres(self, relative, where):
        path = os.path.join(self.dataset, relative)
        mm = cv2.imread(path, cv2.IMREAD_UNCHANGED)
        if mm is None:
            fail("%s: cannot read %s" % (where, path))
        if mm.dtype != np.uint16 or mm.ndim != 2:
            fail("%s: %s is not a 16-bit single-channel PNG" % (where, path))
        if mm.shape != (int(self.camera["height"]), int(self.camera["width"])):
            fail("%s: %s is %dx%d, dataset.yaml says %dx%d" % (where, path, mm.shape[1], mm.shape[0],
                                                             self.camera["width"], self.camera["height"]))
        # In double, then to float32: float32(mm / 1000) * 1000 rounds back to mm for every 16-bit value.
        metres = (mm.astype(np.float64) * float(self.meta["depth_scale"])).astype("<f4")
        metres[mm == 0] = np.nan
        return metres

    def add_frames(self):
        camera = self.camera
        fx, fy, cx, cy = (float(camera[k]) for k in ("fx", "fy", "cx", "cy"))
        frames_csv = os.path.join(self.dataset, "frames.csv")
        for line, row in read_csv(frames_csv, ["index", "stamp_ns", "depth"]):
            where = "%s:%d" % (frames_csv, line)
            stamp_ns = int(row[1])
            stamp = ros_time(stamp_ns, where)
            metres = self.depth_metres(row[2], where)

            info = CameraInfo()
            info.header.stamp = stamp
            info.header.frame_id = self.args.frame_id
            info.width, info.height = int(camera["width"]), int(camera["height"])
            info.distortion_model = "plumb_bob"
            info.D = [0.0] * 5  # the dataset's depth is already undistorted
            info.K = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
            info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
            info.P = [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
            self.messages.append((stamp_ns, 0, self.args.camera_info_topic, info))

            image = Image()
            image.header.stamp = stamp
            image.header.frame_id = self.args.frame_id
            image.height, image.width = metres.shape
            image.encoding = "32FC1"
            image.is_bigendian = 0  # "<f4" above: little-endian whatever this machine is
            image.step = 4 * image.width
            image.data = metres.tobytes()
            self.messages.append((stamp_ns, 1, self.args.depth_topic, image))

    def add_sonar(self):
        sonar_csv = os.path.join(self.dataset, "sonar.csv")
        max_range = float(self.sonar["max_range"])
        for line, row in read_csv(sonar_csv, ["stamp_ns", "range_m"]):
            stamp_ns = int(row[0])
            r = Range()
            r.header.stamp = ros_time(stamp_ns, "%s:%d" % (sonar_csv, line))
            r.header.frame_id = self.args.sonar_frame_id
            r.radiation_type = Range.ULTRASOUND
            r.field_of_view = float(self.sonar["field_of_view"])
            r.min_range = float(self.sonar["min_range"])
            r.max_range = max_range
            value = float(row[1])
            r.range = math.inf if value >= max_range else value
            self.messages.append((stamp_ns, 2, self.args.range_topic, r))

    def add_poses(self):
        poses_csv = os.path.join(self.dataset, "poses.csv")
        if not os.path.exists(poses_csv):
            return
        for line, row in read_csv(poses_csv, ["stamp_ns", "x", "y", "z", "qx", "qy", "qz", "qw"]):
            stamp_ns = int(row[0])
            p = PoseStamped()
            p.header.stamp = ros_time(stamp_ns, "%s:%d" % (poses_csv, line))
            p.header.frame_id = self.args.world_frame_id
            p.pose.position.x, p.pose.position.y, p.pose.position.z = (float(v) for v in row[1:4])
            q = p.pose.orientation
            q.x, q.y, q.z, q.w = (float(v) for v in row[4:8])
            self.messages.append((stamp_ns, 3, self.args.pose_topic, p))

    def write(self):
        self.add_frames()
        self.add_sonar()
        self.add_poses()
        self.messages.sort(key=lambda m: (m[0], m[1]))
        counts = {}
        with rosbag.Bag(self.args.out, "w", compression=self.args.compression) as bag:
            for stamp_ns, _, topic, message in self.messages:
                bag.write(topic, message, t=message.header.stamp)
                counts[topic] = counts.get(topic, 0) + 1
        for topic in sorted(counts):
            print("%s %d" % (topic, counts[topic]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="a glassfuse dataset folder")
    parser.add_argument("out", help="the .bag file to write (replaced if it exists)")
    parser.add_argument("--compression", choices=["none", "bz2", "lz4"], default="none", help="chunk compression")
    parser.add_argument("--depth-topic", default="/tof/depth/image_raw")
    parser.add_argument("--camera-info-topic", default="/tof/depth/camera_info")
    parser.add_argument("--range-topic", default="/sonar/range")
    parser.add_argument("--pose-topic", default="/tof/pose")
    parser.add_argument("--frame-id", default="tof", help="header.frame_id of the image and CameraInfo")
    parser.add_argument("--sonar-frame-id", default="sonar")
    parser.add_argument("--world-frame-id", default="world", help="header.frame_id of the poses")
    args = parser.parse_args()
    if not os.path.isdir(args.dataset):
        fail("%s: no such dataset folder" % args.dataset)
    Writer(args).write()


if __name__ == "__main__":
    main()
