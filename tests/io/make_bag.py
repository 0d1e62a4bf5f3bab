#!/usr/bin/python3
"""Writes a ROS 1 bag of an ECD-layout sequence directory with the ROS tooling itself (Debian's
python3-rosbag, messages from genpy), as the ECD's bags are laid out: dvs_msgs/EventArray on
/dvs/events, sensor_msgs/Imu on /dvs/imu, sensor_msgs/CameraInfo on /dvs/camera_info and
geometry_msgs/PoseStamped on /optitrack/davis. dvs_msgs is not packaged: its classes are generated
here by genpy from the published message definition. Times are copied from the text digit for
digit (seconds and nanoseconds as integers), so the bag holds exactly the text's nanoseconds.

The test options write the bad bags es must refuse: --no-events, --events-as-string."""
import argparse
import os

import genpy
import genpy.dynamic
import rosbag
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import CameraInfo, Imu
from std_msgs.msg import String

# dvs_msgs/EventArray as rpg_dvs_ros publishes it, with its dependencies (genpy's "MSG:" form).
EVENT_ARRAY_DEFINITION = """std_msgs/Header header
uint32 height
uint32 width
dvs_msgs/Event[] events
================================================================================
MSG: std_msgs/Header
uint32 seq
time stamp
string frame_id
================================================================================
MSG: dvs_msgs/Event
uint16 x
uint16 y
time ts
bool polarity
"""
DVS = genpy.dynamic.generate_dynamic("dvs_msgs/EventArray", EVENT_ARRAY_DEFINITION)
EventArray = DVS["dvs_msgs/EventArray"]
Event = DVS["dvs_msgs/Event"]


def stamp(text):
    """'S.F' seconds as a genpy.Time with the same integer nanoseconds."""
    whole, _, fraction = text.partition(".")
    return genpy.Time(int(whole), int((fraction + "000000000")[:9]))


def record_time(t):
    """ROS bags cannot index a message recorded at time 0: such messages get 1 ns (the stamps stay)."""
    return max(t, genpy.Time(0, 1))


def data_lines(path):
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                yield line.replace(",", " ").split()


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("sequence")
    parser.add_argument("bag")
    parser.add_argument("--compression", choices=["none", "bz2", "lz4"], default="none")
    parser.add_argument("--events-per-message", type=int, default=2000)
    parser.add_argument("--width", type=int, default=240)
    parser.add_argument("--height", type=int, default=180)
    parser.add_argument("--no-events", action="store_true", help="leave out /dvs/events")
    parser.add_argument("--events-as-string", action="store_true", help="a std_msgs/String on /dvs/events")
    args = parser.parse_args()
    seq = args.sequence
    first = next(data_lines(os.path.join(seq, "imu.txt")))[0]

    with rosbag.Bag(args.bag, "w", compression=args.compression) as bag:
        if os.path.exists(os.path.join(seq, "calib.txt")):
            fx, fy, cx, cy, k1, k2, p1, p2, k3 = [float(v) for v in next(data_lines(os.path.join(seq, "calib.txt")))]
            info = CameraInfo()
            info.header.stamp = stamp(first)
            info.width, info.height = args.width, args.height
            info.distortion_model = "plumb_bob"
            info.D = [k1, k2, p1, p2, k3]
            info.K = [fx, 0, cx, 0, fy, cy, 0, 0, 1]
            info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
            info.P = [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0]
            bag.write("/dvs/camera_info", info, record_time(info.header.stamp))
        for seq_no, f in enumerate(data_lines(os.path.join(seq, "imu.txt"))):
            m = Imu()
            m.header.seq = seq_no
            m.header.stamp = stamp(f[0])
            m.orientation_covariance[0] = -1
            m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = map(float, f[1:4])
            m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = map(float, f[4:7])
            bag.write("/dvs/imu", m, record_time(m.header.stamp))
        for seq_no, f in enumerate(data_lines(os.path.join(seq, "groundtruth.txt"))):
            m = PoseStamped()
            m.header.seq = seq_no
            m.header.stamp = stamp(f[0])
            m.pose.position.x, m.pose.position.y, m.pose.position.z = map(float, f[1:4])
            q = m.pose.orientation
            q.x, q.y, q.z, q.w = map(float, f[4:8])
            bag.write("/optitrack/davis", m, record_time(m.header.stamp))
        if args.events_as_string:
            bag.write("/dvs/events", String(data="not events"), record_time(stamp(first)))
        elif not args.no_events:
            batch = []

            def flush(seq_no):
                m = EventArray()
                m.header.seq = seq_no
                m.header.stamp = batch[-1].ts
                m.width, m.height = args.width, args.height
                m.events = list(batch)
                bag.write("/dvs/events", m, record_time(m.header.stamp))
                batch.clear()

            seq_no = 0
            for f in data_lines(os.path.join(seq, "events.txt")):
                batch.append(Event(x=int(f[1]), y=int(f[2]), ts=stamp(f[0]), polarity=f[3] == "1"))
                if len(batch) == args.events_per_message:
                    flush(seq_no)
                    seq_no += 1
            if batch:
                flush(seq_no)


if __name__ == "__main__":
    main()
