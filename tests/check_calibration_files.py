#!/usr/bin/env python3
"""Checks the YAML files of a visim output folder with readers visim did not write.

Every YAML file must load with PyYAML and with OpenCV's FileStorage, and both readers must see
the same top-level keys. The calibration files are checked against the formats their tools
document:
  - Kalibr camchain-imucam.yaml: per camera T_cam_imu (IMU coordinates to camera coordinates),
    T_cn_cnm1 (previous camera to this one) for every camera after the first, camera_model,
    distortion_model, intrinsics, distortion_coeffs, resolution, timeshift_cam_imu
    (t_imu = t_cam + shift), rostopic, cam_overlaps.
  - Kalibr imu.yaml: the noise densities, rostopic and update_rate at the top level.
  - OpenVINS kalibr_imucam_chain.yaml: T_imu_cam (the camera in the IMU frame), four coefficients.
  - EuRoC sensor.yaml: T_BS (sensor in body) as cols/rows/data, intrinsics [fu, fv, cu, cv].
The transforms are compared with calibration/true.json (visim's T_IC: the camera in the IMU).

Usage: check_calibration_files.py OUT_DIR
Exit code 0 when every check passes; otherwise each failure is printed and the code is 1.
"""

import json
import os
import sys

import cv2
import numpy as np
import yaml

KALIBR_CAMERA_KEYS = {"T_cam_imu", "cam_overlaps", "camera_model", "distortion_coeffs",
                      "distortion_model", "intrinsics", "resolution", "rostopic",
                      "timeshift_cam_imu"}
KALIBR_CAMERA_MODELS = {"pinhole": 4, "omni": 5, "ds": 6, "eucm": 6}  # intrinsics lengths
KALIBR_DISTORTION_MODELS = {"radtan": 4, "equidistant": 4, "fov": 1, "none": 0}
KALIBR_IMU_KEYS = {"accelerometer_noise_density", "accelerometer_random_walk",
                   "gyroscope_noise_density", "gyroscope_random_walk", "rostopic", "update_rate"}
EUROC_DISTORTION_MODELS = {"radial-tangential", "equidistant", "none"}


class Checker:
    def __init__(self):
        self.failures = []

    def expect(self, ok, what):
        if not ok:
            self.failures.append(what)
        return ok

    def near(self, a, b, what, tol=1e-9):
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        ok = a.shape == b.shape and np.allclose(a, b, rtol=0, atol=tol)
        return self.expect(ok, f"{what}: {a.tolist()} != {b.tolist()}")


def leaves(node, where=""):
    """(path, value) of every scalar below node."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from leaves(value, f"{where}.{key}" if where else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from leaves(value, f"{where}[{i}]")
    else:
        yield where, node


def looks_like_number(value):
    """A string that Python reads as a number: a number written so that PyYAML's YAML 1.1
    resolver did not (such as 1e-04, which needs a point to be a YAML 1.1 float)."""
    if not isinstance(value, str):
        return False
    try:
        float(value)
        return True
    except ValueError:
        return False


def load_both(path, check):
    """The file through PyYAML, after checking that OpenCV reads the same top-level keys and
    that PyYAML's libyaml loader (CSafeLoader, which rejects a `%YAML 1.0` directive) reads what
    its pure-Python loader does."""
    with open(path) as f:
        text = f.read()
    data = yaml.safe_load(text)
    if hasattr(yaml, "CSafeLoader"):
        try:
            fast = yaml.load(text, Loader=yaml.CSafeLoader)
            check.expect(fast == data, f"{path}: PyYAML's CSafeLoader reads other values")
        except yaml.YAMLError as error:
            check.expect(False, f"{path}: PyYAML's CSafeLoader cannot read it: {error}")
    storage = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    check.expect(storage.isOpened(), f"{path}: cv2.FileStorage cannot open it")
    opencv_keys = set(storage.root().keys())
    check.expect(isinstance(data, dict), f"{path}: PyYAML does not read a mapping")
    for where, value in leaves(data):
        check.expect(not looks_like_number(value),
                     f"{path}: {where}: PyYAML reads the number {value!r} as text")
    check.expect(opencv_keys == set(data), f"{path}: OpenCV reads keys {sorted(opencv_keys)}, "
                 f"PyYAML {sorted(data)}")
    return data, storage


def is_rigid(T):
    T = np.asarray(T, dtype=float)
    R = T[:3, :3]
    return (T.shape == (4, 4) and np.allclose(R @ R.T, np.eye(3), atol=1e-9)
            and np.isclose(np.linalg.det(R), 1.0, atol=1e-9)
            and np.allclose(T[3], [0, 0, 0, 1]))


def check_kalibr_camchain(path, cameras, check):
    data, storage = load_both(path, check)
    check.expect(sorted(data) == [f"cam{i}" for i in range(len(cameras))],
                 f"{path}: cameras {sorted(data)}")
    T_cam_imu = []
    for i, camera in enumerate(cameras):
        name = f"cam{i}"
        cam = data.get(name, {})
        expected_keys = KALIBR_CAMERA_KEYS | ({"T_cn_cnm1"} if i > 0 else set())
        check.expect(set(cam) == expected_keys,
                     f"{path}: {name} keys {sorted(cam)}, Kalibr's are {sorted(expected_keys)}")
        T = np.array(cam.get("T_cam_imu", np.zeros((4, 4))), dtype=float)
        check.expect(is_rigid(T), f"{path}: {name}.T_cam_imu is not a rigid transform")
        T_IC = np.array(camera["T_IC"], dtype=float)
        # IMU coordinates to camera coordinates: p_C = T_cam_imu p_I.
        check.near(T @ T_IC, np.eye(4), f"{path}: {name}.T_cam_imu * T_IC")
        check.near(storage.getNode(name).getNode("T_cam_imu").at(0).at(3).real(), T[0, 3],
                   f"{path}: OpenCV's {name}.T_cam_imu[0][3]")
        T_cam_imu.append(T)
        if i > 0 and "T_cn_cnm1" in cam:
            # Takes the previous camera's coordinates to this camera's.
            check.near(np.array(cam["T_cn_cnm1"]), T @ np.linalg.inv(T_cam_imu[i - 1]),
                       f"{path}: {name}.T_cn_cnm1")
        model, distortion = cam.get("camera_model"), cam.get("distortion_model")
        check.expect(model in KALIBR_CAMERA_MODELS, f"{path}: {name}.camera_model {model}")
        check.expect(distortion in KALIBR_DISTORTION_MODELS,
                     f"{path}: {name}.distortion_model {distortion}")
        if model in KALIBR_CAMERA_MODELS:
            check.expect(len(cam.get("intrinsics", [])) == KALIBR_CAMERA_MODELS[model],
                         f"{path}: {name}.intrinsics has {len(cam.get('intrinsics', []))} values")
        if distortion in KALIBR_DISTORTION_MODELS:
            check.expect(len(cam.get("distortion_coeffs", [])) ==
                         KALIBR_DISTORTION_MODELS[distortion],
                         f"{path}: {name}.distortion_coeffs")
        lens = camera["model"]
        k = [lens["fx"], lens["fy"], lens["cx"], lens["cy"]]
        check.near(cam.get("intrinsics", [])[-4:], k, f"{path}: {name}.intrinsics fu fv pu pv")
        check.near(cam.get("resolution"), [lens["width"], lens["height"]],
                   f"{path}: {name}.resolution")
        check.near(cam.get("timeshift_cam_imu"), camera.get("time_offset_s", 0.0),
                   f"{path}: {name}.timeshift_cam_imu")
        overlaps = cam.get("cam_overlaps")
        check.expect(isinstance(overlaps, list) and all(
            isinstance(j, int) and 0 <= j < len(cameras) and j != i for j in overlaps),
            f"{path}: {name}.cam_overlaps {overlaps}")


def check_kalibr_imu(path, imu, check):
    data, _ = load_both(path, check)
    check.expect(set(data) == KALIBR_IMU_KEYS,
                 f"{path}: keys {sorted(data)}, Kalibr's are {sorted(KALIBR_IMU_KEYS)}")
    check.near(data.get("update_rate"), imu["rate_hz"], f"{path}: update_rate")


def check_openvins_imucam(path, cameras, check):
    data, _ = load_both(path, check)
    for i, camera in enumerate(cameras):
        cam = data.get(f"cam{i}", {})
        check.near(cam.get("T_imu_cam"), camera["T_IC"], f"{path}: cam{i}.T_imu_cam")
        check.expect(cam.get("distortion_model") in ("radtan", "equidistant"),
                     f"{path}: cam{i}.distortion_model")
        check.expect(len(cam.get("distortion_coeffs", [])) == 4, f"{path}: cam{i} coefficients")


def check_euroc_camera(path, camera, check):
    data, _ = load_both(path, check)
    T_BS = data.get("T_BS", {})
    check.expect(T_BS.get("cols") == 4 and T_BS.get("rows") == 4, f"{path}: T_BS cols/rows")
    check.near(np.array(T_BS.get("data", [])).reshape(4, 4), camera["T_IC"], f"{path}: T_BS")
    check.expect(data.get("distortion_model") in EUROC_DISTORTION_MODELS,
                 f"{path}: distortion_model {data.get('distortion_model')}")
    lens = camera["model"]
    check.near(data.get("intrinsics", [])[-4:], [lens["fx"], lens["fy"], lens["cx"], lens["cy"]],
               f"{path}: intrinsics")
    for key in ("sensor_type", "camera_model", "distortion_coefficients", "resolution", "rate_hz"):
        check.expect(key in data, f"{path}: no {key}")


def main(out):
    check = Checker()
    yaml_files = []
    for root, _, files in os.walk(out):
        yaml_files += [os.path.join(root, f) for f in files if f.endswith(".yaml")]
    check.expect(yaml_files, f"{out}: no YAML files")
    for path in sorted(yaml_files):
        load_both(path, check)
    calib = os.path.join(out, "calibration")
    for suffix, truth_name in (("", "true.json"), ("_perturbed", "perturbed.json")):
        with open(os.path.join(calib, truth_name)) as f:
            truth = json.load(f)
        if "cameras" in truth:
            check_kalibr_camchain(os.path.join(calib, f"camchain-imucam{suffix}.yaml"),
                                  truth["cameras"], check)
            check_openvins_imucam(os.path.join(calib, f"kalibr_imucam_chain{suffix}.yaml"),
                                  truth["cameras"], check)
        if "imu" in truth:
            check_kalibr_imu(os.path.join(calib, f"imu{suffix}.yaml"), truth["imu"], check)
        if suffix == "" and "cameras" in truth:
            for i, camera in enumerate(truth["cameras"]):
                check_euroc_camera(os.path.join(out, "mav0", f"cam{i}", "sensor.yaml"), camera,
                                   check)
    for failure in check.failures:
        print("FAIL:", failure)
    print(f"checked {len(yaml_files)} YAML files: {len(check.failures)} failures")
    return 1 if check.failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
