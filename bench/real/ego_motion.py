#!/usr/bin/env python3
"""A recording's own calibration checked against the ego's motion.

  bench/real/ego_motion.py NUSCENES_FOLDER [CAMERA_CHANNEL (CAM_FRONT)] [RADAR_CHANNEL (RADAR_FRONT)]
  bench/real/ego_motion.py AIMOTIVE_FOLDER   (F_MIDLONGRANGECAM_CL and F_LRR_C)

A targetless method cannot be more right than the calibration it is scored against. Both
sensors of a moving car see the car's motion, and the ego poses say what it was:
- the camera: the direction of travel between two consecutive frames (SIFT matches, the
  essential matrix, OpenCV's recoverPose) against the one the ego poses and the camera's
  calibration predict;
- the radar: the radial velocities of its stationary detections (dyn_prop 1) are minus the
  radar's own velocity along each line of sight; a least-squares fit gives that velocity's
  direction in the radar frame, against the one the ego poses (velocity and yaw rate by central
  differences) and the radar's calibration predict.
Each gives the yaw (about the ego's up axis, degrees, + turns the sensor left) to add to the
sensor's calibration so that it agrees with the motion; their difference is the error of the
radar-to-camera yaw (pan) in the files. An aiMotive sample has no ego poses: there each
sensor's direction of travel is taken into the body frame by its calibration and compared with
the body's x axis (a car driving straight, no side slip), and the radar's velocity is fitted to
the targets' range rates by RANSAC (the stationary ones agree on it, the traffic does not); the
difference of the two sensors does not depend on that assumption. Printed: per sensor the median
over frame pairs or frames with its standard error, for nuScenes a sign check (the estimate again
with the calibration turned by +1 deg, which must move it by -1 deg), and the difference. Needs
python3-numpy and python3-opencv (docs/experiments/ego-rigs.md, "The recordings' own
calibrations against the ego's motion").
"""
import json
import math
import os
import struct
import sys

import cv2
import numpy as np


def quaternion(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def yaw_matrix(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def transform(rotation, translation):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = rotation, translation
    return m


def read_pcd(path):
    """A nuScenes radar PCD v0.7 (binary) as a list of dicts."""
    data = open(path, "rb").read()
    start = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    head = dict((line.split()[0], line.split()[1:]) for line in data[:start].decode().splitlines()
                if line and not line.startswith("#"))
    codes = {("F", "4"): "f", ("I", "1"): "b", ("U", "1"): "B", ("I", "2"): "h", ("U", "2"): "H",
             ("I", "4"): "i", ("U", "4"): "I"}
    fmt = "<" + "".join(codes[(t, s)] for t, s in zip(head["TYPE"], head["SIZE"]))
    size, n = struct.calcsize(fmt), int(head["POINTS"][0])
    return [dict(zip(head["FIELDS"], struct.unpack_from(fmt, data, start + k * size)))
            for k in range(n)]


class Recording:
    def __init__(self, root, channel):
        table = lambda name: json.load(open(os.path.join(root, "v1.0-mini", name)))
        sensors = {s["token"]: s["channel"] for s in table("sensor.json")}
        calibrations = {c["token"]: c for c in table("calibrated_sensor.json")}
        poses = {p["token"]: p for p in table("ego_pose.json")}
        self.frames = []
        for d in table("sample_data.json"):
            c = calibrations[d["calibrated_sensor_token"]]
            if sensors[c["sensor_token"]] != channel:
                continue
            p = poses[d["ego_pose_token"]]
            self.frames.append((d["timestamp"] * 1e-6, os.path.join(root, d["filename"]),
                                transform(quaternion(p["rotation"]), p["translation"])))
            self.calibration = transform(quaternion(c["rotation"]), c["translation"])
            self.intrinsic = np.array(c["camera_intrinsic"]) if c["camera_intrinsic"] else None
        if not self.frames:
            sys.exit(f"{root}: no sample_data of channel {channel}")
        self.frames.sort(key=lambda f: f[0])


def wrap(deg):
    return (deg + 180.0) % 360.0 - 180.0


def camera_yaws(rec, turn_deg=0.0, features=None):
    """Per pair of consecutive frames: the yaw to add to the camera's calibration."""
    T_e_c = transform(yaw_matrix(turn_deg), [0, 0, 0]) @ rec.calibration
    K, sift, matcher = rec.intrinsic, cv2.SIFT_create(4000), cv2.BFMatcher()
    if features is None:
        features = [sift.detectAndCompute(cv2.imread(f[1], cv2.IMREAD_GRAYSCALE), None)
                    for f in rec.frames]
    out = []
    for k in range(len(rec.frames) - 1):
        (kp1, d1), (kp2, d2) = features[k], features[k + 1]
        good = [a for a, b in matcher.knnMatch(d1, d2, k=2) if a.distance < 0.75 * b.distance]
        p1 = np.float32([kp1[a.queryIdx].pt for a in good])
        p2 = np.float32([kp2[a.trainIdx].pt for a in good])
        E, mask = cv2.findEssentialMat(p1, p2, K, cv2.RANSAC, 0.999, 0.7)
        _, _, t, _ = cv2.recoverPose(E, p1, p2, K, mask=mask)  # x2 = R x1 + t
        T_c2_c1 = np.linalg.inv(rec.frames[k + 1][2] @ T_e_c) @ (rec.frames[k][2] @ T_e_c)
        expected = T_c2_c1[:3, 3]
        if np.linalg.norm(expected) < 1.0:  # too little motion for a direction
            continue
        yaw = lambda v: math.degrees(math.atan2(v[0], v[2]))  # camera: x right, z ahead
        # The travel seen to the right of where the calibration puts it: the camera is turned
        # left of its calibration.
        out.append(wrap(yaw(t.ravel()) - yaw(expected)))
    return out, features


def radar_yaws(rec, turn_deg=0.0):
    """Per frame: the yaw to add to the radar's calibration."""
    R_e_r = yaw_matrix(turn_deg) @ rec.calibration[:3, :3]
    p_r = rec.calibration[:3, 3]
    out = []
    for k, (_, path, T_g_e) in enumerate(rec.frames):
        a, b = max(k - 1, 0), min(k + 1, len(rec.frames) - 1)
        dt = rec.frames[b][0] - rec.frames[a][0]
        Ta, Tb = rec.frames[a][2], rec.frames[b][2]
        v_g = (Tb[:3, 3] - Ta[:3, 3]) / dt
        heading = lambda T: math.atan2(T[1, 0], T[0, 0])
        rate = wrap(math.degrees(heading(Tb) - heading(Ta))) * math.pi / 180 / dt
        v_e = T_g_e[:3, :3].T @ v_g + np.cross([0, 0, rate], p_r)
        v_r = R_e_r.T @ v_e  # the radar's velocity in its frame, as the calibration has it
        static = [p for p in read_pcd(path) if p["dyn_prop"] == 1]
        if len(static) < 8 or np.linalg.norm(v_r[:2]) < 1.0:
            continue
        xy = np.array([[p["x"], p["y"]] for p in static])
        r = np.linalg.norm(xy, axis=1)
        radial = np.array([p["vx"] * p["x"] + p["vy"] * p["y"] for p in static]) / r
        fitted, *_ = np.linalg.lstsq(-xy / r[:, None], radial, rcond=None)
        # The travel seen to the left of where the calibration puts it: the radar is turned right.
        seen = math.degrees(math.atan2(fitted[1], fitted[0]))
        out.append(-wrap(seen - math.degrees(math.atan2(v_r[1], v_r[0]))))
    return out


def aimotive(root):
    """Per frame (pair): each sensor's direction of travel in the body frame, degrees of yaw."""
    calibration = json.load(open(os.path.join(root, "sensor/calibration/calibration.json")))
    cam, rad = calibration["F_MIDLONGRANGECAM_CL"], calibration["F_LRR_C"]
    R_b_c = np.array(cam["RT_body_from_sensor"])[:3, :3]
    R_b_r = np.array(rad["RT_body_from_sensor"])[:3, :3]
    K = np.array([[cam["focal_length_px"][0], 0, cam["principal_point_px"][0]],
                  [0, cam["focal_length_px"][1], cam["principal_point_px"][1]], [0, 0, 1]])
    dist = np.array(cam["distortion_coeffs"])
    folder = os.path.join(root, "sensor/camera/F_MIDLONGRANGECAM_CL")
    images = sorted(os.listdir(folder))
    sift, matcher = cv2.SIFT_create(4000), cv2.BFMatcher()
    features = [sift.detectAndCompute(cv2.imread(os.path.join(folder, f), cv2.IMREAD_GRAYSCALE),
                                      None) for f in images]
    yaw = lambda d: math.degrees(math.atan2(d[1], d[0]))
    camera = []
    for k in range(len(images) - 1):
        (kp1, d1), (kp2, d2) = features[k], features[k + 1]
        good = [a for a, b in matcher.knnMatch(d1, d2, k=2) if a.distance < 0.75 * b.distance]
        undistort = lambda pts: cv2.undistortPoints(np.float32(pts).reshape(-1, 1, 2), K, dist,
                                                    P=K).reshape(-1, 2)
        p1 = undistort([kp1[a.queryIdx].pt for a in good])
        p2 = undistort([kp2[a.trainIdx].pt for a in good])
        E, mask = cv2.findEssentialMat(p1, p2, K, cv2.RANSAC, 0.999, 0.7)
        _, _, t, _ = cv2.recoverPose(E, p1, p2, K, mask=mask)
        camera.append(yaw(R_b_c @ -t.ravel()))  # the travel, in the body frame
    radar = []
    rng = np.random.default_rng(1)
    folder = os.path.join(root, "sensor/radar/F_LRR_C")
    for f in sorted(os.listdir(folder)):
        targets = json.load(open(os.path.join(folder, f)))["targets"]
        az = np.array([t["azimuth"] for t in targets])
        u = np.stack([np.cos(az), np.sin(az)], axis=1)
        rate = np.array([t["speed"] for t in targets])
        best = None
        for _ in range(300):  # RANSAC over pairs: rate = -u . v
            pick = rng.choice(len(targets), 2, replace=False)
            try:
                v = np.linalg.solve(-u[pick], rate[pick])
            except np.linalg.LinAlgError:
                continue
            inliers = np.abs(rate + u @ v) < 0.3
            if best is None or inliers.sum() > best.sum():
                best = inliers
        if best is None or best.sum() < 8:
            continue
        v, *_ = np.linalg.lstsq(-u[best], rate[best], rcond=None)
        if np.linalg.norm(v) < 1.0:
            continue
        radar.append(yaw(R_b_r @ np.array([v[0], v[1], 0.0])))
    return camera, radar


def summary(values):
    """Median, its standard error from the median absolute deviation (robust to the pairs whose
    matches fail, as at night), count."""
    v = np.array(values)
    med = np.median(v)
    return med, 1.2533 * 1.4826 * np.median(np.abs(v - med)) / math.sqrt(len(v)), len(v)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    if os.path.exists(os.path.join(root, "sensor/calibration/calibration.json")):
        camera, radar = aimotive(root)
        print("| sensor | travel in the body frame, yaw, median +- s.e. | pairs or frames |")
        print("|---|---|---|")
        for name, v in (("camera", camera), ("radar", radar)):
            med, se, n = summary(v)
            print(f"| {name} | {med:+.2f} +- {se:.2f} deg | {n} |")
        dc, dr = summary(camera), summary(radar)
        print(f"\nradar-to-camera yaw (pan) in the files against the motion: {dr[0] - dc[0]:+.2f} "
              f"+- {math.hypot(dc[1], dr[1]):.2f} deg; +: the camera is turned further left of the "
              "radar than the files say")
        return
    cam = Recording(root, sys.argv[2] if len(sys.argv) > 2 else "CAM_FRONT")
    rad = Recording(root, sys.argv[3] if len(sys.argv) > 3 else "RADAR_FRONT")
    c, features = camera_yaws(cam)
    r = radar_yaws(rad)
    c_turned, _ = camera_yaws(cam, 1.0, features)
    r_turned = radar_yaws(rad, 1.0)
    print("| sensor | yaw to add to its calibration, median +- s.e. | pairs or frames | "
          "sign check (calibration +1 deg) |")
    print("|---|---|---|---|")
    for name, v, turned in (("camera", c, c_turned), ("radar", r, r_turned)):
        med, se, n = summary(v)
        shift = summary(turned)[0] - med
        print(f"| {name} | {med:+.2f} +- {se:.2f} deg | {n} | {shift:+.2f} deg |")
    dc, dr = summary(c), summary(r)
    print(f"\nradar-to-camera yaw (pan) in the files against the motion: {dc[0] - dr[0]:+.2f} +- "
          f"{math.hypot(dc[1], dr[1]):.2f} deg; +: the camera is turned further left of the radar "
          "than the files say")


if __name__ == "__main__":
    main()
