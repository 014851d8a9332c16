#!/usr/bin/python3
"""Reads a visim bag with Debian's python3-rosbag and checks it against the run's other files.

    rosbag_check.py --bag=B --summary=summary.json [--euroc=mav0] [--compression=lz4]
                    [--png_dir=D]

--summary   the run's summary.json: the rosbag-info-style summary from the reader (topics,
            types, counts, start, end, duration) must equal outputs.rosbag.
--euroc     the run's EuRoC folder: every IMU and ground-truth stamp and value, every camera
            frame stamp and every feature observation must be in the bag, exactly.
--png_dir   <png_dir>/cam<i>/<stamp>.png for every Image message: the pixels must be equal.
Exits 1 with the first difference found; prints a summary when everything matches.
"""

import argparse
import csv
import json
import math
import os
import sys

import numpy as np
import rosbag


class Mismatch(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise Mismatch(message)


def read_csv(path):
    """EuRoC CSV: '#' header, integer stamp then doubles (Python's float() is exact)."""
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return [int(r[0]) for r in rows], [[float(v) for v in r[1:]] for r in rows]


def read_frame_list(path):
    """EuRoC cam<i>/data.csv: '#timestamp [ns],filename' rows; the stamps."""
    with open(path) as f:
        return [int(r[0]) for r in csv.reader(f) if r and not r[0].startswith("#")]


def read_sensor_yaml(path):
    """The flat keys of a visim sensor.yaml (OpenCV's %YAML:1.0 header, which PyYAML refuses)."""
    values = {}
    with open(path) as f:
        for line in f:
            if ":" in line and not line.startswith(("%", "#", " ")):
                key, value = line.split(":", 1)
                values[key.strip()] = value.strip()
    return values


def numbers(text):
    return [float(v) for v in text.strip("[]").split(",") if v.strip()]


def nsec(stamp):
    return stamp.secs * 1000000000 + stamp.nsecs


def messages_by_topic(bag):
    """Every message per topic with its record time; header stamp must equal record time."""
    out = {}
    for topic, msg, t in bag.read_messages():
        expect(nsec(msg.header.stamp) == nsec(t),
               "%s: header stamp %d != record time %d" % (topic, nsec(msg.header.stamp), nsec(t)))
        out.setdefault(topic, []).append(msg)
    return out


def check_summary(bag, summary, compression):
    info = bag.get_type_and_topic_info()
    topics = {name: {"type": t.msg_type, "messages": t.message_count}
              for name, t in info.topics.items()}
    expect(topics == summary["topics"],
           "topics differ:\n reader  %s\n summary %s" % (topics, summary["topics"]))
    expect(bag.get_message_count() == summary["messages"], "message count differs")
    # rosbag info prints start/end as float seconds; the exact ends come from the records.
    first = min(nsec(t) for _, _, t in bag.read_messages())
    last = max(nsec(t) for _, _, t in bag.read_messages())
    expect(first == summary["start_ns"] and last == summary["end_ns"],
           "start/end %d/%d != summary %d/%d" % (first, last, summary["start_ns"],
                                                 summary["end_ns"]))
    expect(last - first == summary["duration_ns"], "duration differs")
    expect(abs(bag.get_end_time() - bag.get_start_time() - summary["duration_ns"] * 1e-9) < 1e-6,
           "rosbag duration differs")
    if compression:
        expect(bag.get_compression_info().compression == compression,
               "compression %s, expected %s" % (bag.get_compression_info().compression,
                                                compression))
    return topics


def check_imu(msgs, mav0):
    stamps, rows = read_csv(os.path.join(mav0, "imu0/data.csv"))
    expect(len(msgs) == len(stamps), "imu: %d messages, %d CSV rows" % (len(msgs), len(stamps)))
    yaml = read_sensor_yaml(os.path.join(mav0, "imu0/sensor.yaml"))
    rate = float(yaml["rate_hz"])
    gyro = float(yaml["gyroscope_noise_density"])
    accel = float(yaml["accelerometer_noise_density"])
    for m, t, r in zip(msgs, stamps, rows):
        expect(nsec(m.header.stamp) == t, "imu stamp %d != %d" % (nsec(m.header.stamp), t))
        got = [m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z,
               m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z]
        expect(got == r, "imu at %d: %r != CSV %r" % (t, got, r))
    m = msgs[0]
    expect(m.orientation_covariance[0] == -1.0, "orientation_covariance[0] must be -1")
    for i in range(9):
        diagonal = i in (0, 4, 8)
        expect(m.angular_velocity_covariance[i] == (gyro * gyro * rate if diagonal else 0.0),
               "angular_velocity_covariance[%d]" % i)
        expect(m.linear_acceleration_covariance[i] == (accel * accel * rate if diagonal else 0.0),
               "linear_acceleration_covariance[%d]" % i)


def rotation(qw, qx, qy, qz):
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])


def check_groundtruth(poses, odometry, mav0):
    stamps, rows = read_csv(os.path.join(mav0, "state_groundtruth_estimate0/data.csv"))
    expect(len(poses) == len(stamps) and len(odometry) == len(stamps),
           "ground truth: %d poses, %d odometry, %d CSV rows" % (len(poses), len(odometry),
                                                                  len(stamps)))
    for p, o, t, r in zip(poses, odometry, stamps, rows):
        expect(nsec(p.header.stamp) == t and nsec(o.header.stamp) == t, "ground truth stamp")
        pose = [p.pose.position.x, p.pose.position.y, p.pose.position.z, p.pose.orientation.w,
                p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z]
        expect(pose == r[0:7], "pose at %d: %r != CSV %r" % (t, pose, r[0:7]))
        odometry_pose = [o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z,
                         o.pose.pose.orientation.w, o.pose.pose.orientation.x,
                         o.pose.pose.orientation.y, o.pose.pose.orientation.z]
        expect(odometry_pose == pose, "odometry pose differs from the pose at %d" % t)
        # Twist in the child (IMU) frame: R_GI^T v_G, within a few ulp of the CSV's v_G.
        v_i = rotation(*r[3:7]).T.dot(np.array(r[7:10]))
        got = np.array([o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z])
        expect(np.max(np.abs(got - v_i)) <= 1e-12 * max(1.0, np.max(np.abs(v_i))),
               "odometry velocity at %d: %r != %r" % (t, got, v_i))
    expect(poses[0].header.frame_id == "world" and odometry[0].child_frame_id == "imu0",
           "ground truth frames")


def check_camera(i, features, infos, mav0):
    cam = os.path.join(mav0, "cam%d" % i)
    frame_stamps = read_frame_list(os.path.join(cam, "data.csv"))
    expect([nsec(m.header.stamp) for m in features] == frame_stamps,
           "cam%d: feature message stamps differ from the frame list" % i)
    rows = {}
    with open(os.path.join(cam, "features.csv")) as f:
        for r in csv.reader(f):
            if r and not r[0].startswith("#"):
                rows.setdefault(int(r[0]), []).append([int(r[1])] + [float(v) for v in r[2:]])
    observations = 0
    wide_rays = 0
    previous, previous_t, checked_velocities = {}, 0, 0
    for m in features:
        expected = rows.get(nsec(m.header.stamp), [])
        expect(m.header.frame_id == "cam%d" % i, "cam%d: frame_id %s" % (i, m.header.frame_id))
        names = [c.name for c in m.channels]
        expect(names == ["id_of_point", "u_of_point", "v_of_point", "velocity_x_of_point",
                         "velocity_y_of_point", "u_true_of_point", "v_true_of_point"],
               "channel names %r" % names)
        expect(len(m.points) == len(expected), "cam%d: %d points, %d CSV rows at %d" % (
            i, len(m.points), len(expected), nsec(m.header.stamp)))
        for k, (fid, u, v, ut, vt) in enumerate(expected):
            got = [m.channels[c].values[k] for c in (0, 1, 2, 5, 6)]
            want = [float(np.float32(x)) for x in (fid, u, v, ut, vt)]
            expect(got == want, "cam%d observation %d at %d: %r != %r" % (
                i, k, nsec(m.header.stamp), got, want))
            # On the z = 1 plane, or (rays at or past 90 degrees, wide fisheye) a unit bearing.
            p = m.points[k]
            on_plane = math.isfinite(p.x) and math.isfinite(p.y) and p.z == 1.0
            unit = p.z <= 0 and abs(math.sqrt(p.x * p.x + p.y * p.y + p.z * p.z) - 1) < 1e-6
            expect(on_plane or unit, "cam%d: point %d (%r, %r, %r) is neither on the z = 1 "
                   "plane nor a unit bearing" % (i, k, p.x, p.y, p.z))
            wide_rays += 0 if on_plane else 1
        observations += len(expected)
        # Velocity channels: change of the normalised point since the previous frame per second
        # (from float32 points, so within float precision), 0 for a feature new in this frame.
        t = nsec(m.header.stamp)
        current = {}
        for k, fid in enumerate(m.channels[0].values):
            p = m.points[k]
            vx, vy = m.channels[3].values[k], m.channels[4].values[k]
            if p.z == 1.0:
                current[int(fid)] = (p.x, p.y)
            if int(fid) in previous and p.z == 1.0:
                dt = (t - previous_t) * 1e-9
                want = [(p.x - previous[int(fid)][0]) / dt, (p.y - previous[int(fid)][1]) / dt]
                expect(all(abs(g - w) <= 1e-5 + 1e-4 * abs(w) for g, w in zip((vx, vy), want)),
                       "cam%d: velocity of %d at %d: %r != %r" % (i, int(fid), t, (vx, vy), want))
                checked_velocities += 1
            elif int(fid) not in previous:
                expect(vx == 0.0 and vy == 0.0, "cam%d: new feature %d has a velocity" % (i, fid))
        previous, previous_t = current, t
    expect(checked_velocities > 0, "cam%d: no velocity checked" % i)
    expect(observations == sum(len(v) for v in rows.values()), "cam%d: rows missing" % i)
    if infos is not None:
        expect([nsec(m.header.stamp) for m in infos] == frame_stamps,
               "cam%d: camera_info stamps differ from the frame list" % i)
        yaml = read_sensor_yaml(os.path.join(cam, "sensor.yaml"))
        fx, fy, cx, cy = numbers(yaml["intrinsics"])
        width, height = numbers(yaml["resolution"])
        info = infos[0]
        expect(list(info.K) == [fx, 0, cx, 0, fy, cy, 0, 0, 1], "cam%d: K %r" % (i, info.K))
        expect((info.width, info.height) == (width, height), "cam%d: size" % i)
        d = numbers(yaml["distortion_coefficients"])
        # EuRoC's sensor.yaml names the lens by camera_model (pinhole) plus distortion_model.
        if yaml.get("distortion_model") == "equidistant":
            expect(info.distortion_model == "equidistant" and list(info.D) == d, "cam%d: D" % i)
        else:
            expect(info.distortion_model == "plumb_bob" and
                   list(info.D) == (d + [0.0] * 5)[:5], "cam%d: D %r" % (i, info.D))
    return observations, wide_rays


def check_images(by_topic, png_dir):
    import cv2  # only this check needs OpenCV
    checked = 0
    for topic, msgs in by_topic.items():
        if not topic.endswith("/image_raw"):
            continue
        cam = topic.strip("/").split("/")[0]
        for m in msgs:
            png = cv2.imread(os.path.join(png_dir, cam, "%d.png" % nsec(m.header.stamp)),
                             cv2.IMREAD_UNCHANGED)
            expect(png is not None, "%s: no PNG for %d" % (topic, nsec(m.header.stamp)))
            bits = 16 if png.dtype == np.uint16 else 8
            expect(m.encoding == ("mono16" if bits == 16 else "mono8"), "%s: encoding" % topic)
            expect((m.height, m.width, m.step) == (png.shape[0], png.shape[1],
                                                   png.shape[1] * bits // 8),
                   "%s: size/step" % topic)
            expect(m.header.frame_id == cam, "%s: frame_id %s" % (topic, m.header.frame_id))
            expect(m.is_bigendian == 0 and bytes(m.data) == png.astype("<u%d" % (bits // 8)).tobytes(),
                   "%s: pixels at %d differ from the PNG" % (topic, nsec(m.header.stamp)))
            checked += 1
    expect(checked > 0, "no Image message checked")
    return checked


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bag", required=True)
    parser.add_argument("--summary", required=True)
    parser.add_argument("--euroc")
    parser.add_argument("--compression")
    parser.add_argument("--png_dir")
    args = parser.parse_args()
    with open(args.summary) as f:
        summary = json.load(f)["outputs"]["rosbag"]
    try:
        with rosbag.Bag(args.bag) as bag:
            topics = check_summary(bag, summary, args.compression)
            by_topic = messages_by_topic(bag)
        report = ["%s %s %d" % (t, v["type"], v["messages"]) for t, v in sorted(topics.items())]
        if args.euroc:
            check_imu(by_topic["/imu0"], args.euroc)
            check_groundtruth(by_topic["/groundtruth/pose"], by_topic["/groundtruth/odometry"],
                              args.euroc)
            for i, note in enumerate(summary["camera_info"]):
                infos = by_topic.get("/cam%d/camera_info" % i)
                expect((infos is not None) == (note in ("plumb_bob", "equidistant")),
                       "cam%d: camera_info present = %s but summary says %s" % (
                           i, infos is not None, note))
                n, wide = check_camera(i, by_topic.get("/cam%d/features" % i, []), infos,
                                       args.euroc)
                report.append("cam%d: %d observations (%d past 90 degrees), camera_info %s" % (
                    i, n, wide, note))
        if args.png_dir:
            report.append("%d images equal to their PNGs" % check_images(by_topic, args.png_dir))
    except Mismatch as e:
        print("MISMATCH: %s" % e)
        return 1
    print("OK\n" + "\n".join(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
