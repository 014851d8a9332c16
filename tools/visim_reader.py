"""A reference reader of a visim output folder for an estimator's file-based runner (numpy).

    import visim_reader
    run = visim_reader.load("visim_out")
    run.initial_state            # the ground-truth row at the first IMU stamp
    for kind, t_ns, data in run.events():
        ...                      # ("imu", t, row of imu) or ("frames", t, {camera: Frame})

IMU samples and frames come in time order on the IMU clock (the IMU sample first at equal
times, as the simulator hands them out); frames of several cameras taken at the same IMU time are
joined into one event, the stereo join: a camera's stamp plus its time_offset_s (sensor.yaml) is
its IMU-clock time.
"""

import gzip
import os
from dataclasses import dataclass, field

import numpy as np
import yaml


@dataclass
class Frame:
    camera: int
    stamp_ns: int  # on the camera's clock, as in mav0/cam<i>/data.csv
    ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    uv: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # noisy pixels


@dataclass
class Run:
    imu_t_ns: np.ndarray       # (N,) int64
    imu: np.ndarray            # (N, 6): w_x w_y w_z [rad/s], a_x a_y a_z [m/s^2]
    groundtruth_t_ns: np.ndarray
    groundtruth: np.ndarray    # (N, 16): p (3), q (w x y z), v (3), b_w (3), b_a (3)
    frames: dict               # IMU-clock time [ns] -> {camera: Frame}

    @property
    def initial_state(self):
        """(t_ns, row) of the ground truth at the first IMU stamp, what initialises an estimator."""
        if len(self.imu_t_ns) == 0:
            return None
        i = int(np.searchsorted(self.groundtruth_t_ns, self.imu_t_ns[0]))
        if i >= len(self.groundtruth_t_ns) or self.groundtruth_t_ns[i] != self.imu_t_ns[0]:
            raise ValueError("no ground-truth row at the first IMU stamp")
        return int(self.groundtruth_t_ns[i]), self.groundtruth[i]

    def events(self):
        """("imu", t_ns, row) and ("frames", t_ns, {camera: Frame}) in time order."""
        frame_times = sorted(self.frames)
        i = j = 0
        while i < len(self.imu_t_ns) or j < len(frame_times):
            if j == len(frame_times) or (i < len(self.imu_t_ns)
                                         and self.imu_t_ns[i] <= frame_times[j]):
                yield "imu", int(self.imu_t_ns[i]), self.imu[i]
                i += 1
            else:
                yield "frames", frame_times[j], self.frames[frame_times[j]]
                j += 1


def _plain_or_gzip(path):
    """path, or path + ".gz" for a folder written with "compression": "gzip" (None if neither)."""
    for candidate in (path, path + ".gz"):
        if os.path.exists(candidate):
            return candidate
    return None


def _csv(path, columns, integer_columns=1):
    """The first integer_columns columns (stamps, ids: exact int64, which a float64 holds only
    below 2^53) and the other columns of a visim CSV with a '#' header, plain or gzipped
    (numpy.loadtxt opens a .gz file itself)."""
    found = _plain_or_gzip(path)
    if found is None:
        for link in (path, path + ".gz"):
            if os.path.islink(link):  # a run's link into its batch's shared/ whose file is gone
                raise FileNotFoundError(f"{link}: links to {os.readlink(link)}, which is missing")
        integers = np.zeros((0, integer_columns) if integer_columns > 1 else 0, dtype=np.int64)
        return integers, np.zeros((0, columns - integer_columns))
    path = found
    try:
        integers = np.loadtxt(path, delimiter=",", comments="#", dtype=np.int64,
                              usecols=range(integer_columns) if integer_columns > 1 else 0,
                              ndmin=2 if integer_columns > 1 else 1)
        if columns == integer_columns:
            return integers, np.zeros((len(integers), 0))
        values = np.loadtxt(path, delimiter=",", comments="#",
                            usecols=range(integer_columns, columns), ndmin=2)
    except ValueError as error:  # numpy's message names the row and column, not the file
        raise ValueError(f"{path}: {error}") from error
    return integers, values


def _header_columns(path):
    """The columns of a visim CSV's '#' header line (plain or gzipped)."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return len(f.readline().split(","))


def load(folder):
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"{folder}: no such folder")
    mav0 = os.path.join(folder, "mav0")
    if not os.path.isdir(mav0):
        raise FileNotFoundError(f"{folder}: no mav0 folder (not the output of visim's euroc sink)")
    imu_t, imu = _csv(os.path.join(mav0, "imu0", "data.csv"), 7)
    gt_dir = os.path.join(mav0, "state_groundtruth_estimate0")
    data_csv = os.path.join(gt_dir, "data.csv")
    if _plain_or_gzip(os.path.join(gt_dir, "biases.csv")) and not (
            _plain_or_gzip(data_csv) or os.path.islink(data_csv) or os.path.islink(data_csv + ".gz")):
        raise FileNotFoundError(
            f"{gt_dir}: biases.csv without data.csv (the euroc output's groundtruth_columns "
            "\"biases\" alone): the ground truth's pose and velocity are missing")
    if _plain_or_gzip(os.path.join(gt_dir, "biases.csv")):
        # A Monte Carlo run of the shared layout: pose and velocity in data.csv (shared by the
        # batch), this run's biases in biases.csv, row for row.
        gt_t, pose_velocity = _csv(os.path.join(gt_dir, "data.csv"), 11)
        bias_t, biases = _csv(os.path.join(gt_dir, "biases.csv"), 7)
        if not np.array_equal(gt_t, bias_t):
            raise ValueError(f"{gt_dir}: biases.csv does not have the stamps of data.csv")
        gt = np.hstack([pose_velocity, biases])
    else:
        found = _plain_or_gzip(data_csv)
        if found is not None and _header_columns(found) == 11:
            raise ValueError(
                f"{found}: holds the 11 pose and velocity columns only (the euroc output's "
                "groundtruth_columns \"pose_velocity\") and no biases.csv is beside it: the "
                "reader needs the biases too")
        gt_t, gt = _csv(data_csv, 17)
    frames = {}
    cam = 0
    while os.path.isdir(os.path.join(mav0, f"cam{cam}")):
        cam_dir = os.path.join(mav0, f"cam{cam}")
        with open(os.path.join(cam_dir, "sensor.yaml")) as f:
            offset_ns = round(yaml.safe_load(f).get("time_offset_s", 0.0) * 1e9)
        stamps, _ = _csv(os.path.join(cam_dir, "data.csv"), 1)
        # stamp, id, u, v (u_true, v_true optional)
        stamp_id, obs = _csv(os.path.join(cam_dir, "features.csv"), 4, integer_columns=2)
        obs_t = stamp_id[:, 0]
        # features.csv rows are grouped by frame, in frame order.
        starts = np.searchsorted(obs_t, stamps, side="left")
        ends = np.searchsorted(obs_t, stamps, side="right")
        for stamp, a, b in zip(stamps, starts, ends):
            frame = Frame(cam, int(stamp), stamp_id[a:b, 1], obs[a:b, 0:2])
            frames.setdefault(int(stamp) + offset_ns, {})[cam] = frame
        cam += 1
    return Run(imu_t, imu, gt_t, gt, frames)


def main(argv):
    """Prints what the reader found in a folder as JSON (used by the tests)."""
    import argparse
    import json
    parser = argparse.ArgumentParser(
        prog="visim_reader.py",
        description="Reads a visim output folder (EuRoC layout, plain or gzipped CSV, either "
        "Monte Carlo layout) and prints what it found as JSON.")
    parser.add_argument("folder", help="the run's output folder (the one holding mav0/)")
    args = parser.parse_args(argv[1:])
    try:
        run = load(args.folder)
    except (OSError, ValueError) as error:
        parser.exit(2, f"visim_reader.py: {error}\n")
    times = [t for _, t, _ in run.events()]
    frames = [f for fs in run.frames.values() for f in fs.values()]
    initial = run.initial_state
    print(json.dumps({
        "imu_samples": len(run.imu_t_ns),
        "camera_frames": len(frames),
        "frame_events": len(run.frames),
        "joined_events": sum(1 for fs in run.frames.values() if len(fs) > 1),
        "observations": int(sum(len(f.ids) for f in frames)),
        "max_feature_id": max((int(f.ids.max()) for f in frames if len(f.ids)), default=None),
        "time_ordered": bool(all(a <= b for a, b in zip(times, times[1:]))),
        "initial_t_ns": initial[0] if initial else None,
        "first_imu_t_ns": int(run.imu_t_ns[0]) if len(run.imu_t_ns) else None,
        # Shape and exact sum of the ground-truth values: two layouts of one run compare equal.
        "groundtruth_shape": list(run.groundtruth.shape),
        "groundtruth_sum": float(np.sum(run.groundtruth)),
    }))


if __name__ == "__main__":
    import sys
    main(sys.argv)
