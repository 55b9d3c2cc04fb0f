#!/usr/bin/env python3
"""A moving camera's roll from the world's verticals, checked against a nuScenes recording.

  bench/real/vertical_roll.py NUSCENES_FOLDER [CAMERA_CHANNEL (CAM_FRONT)]

Roll is what radcam's car models do not correct on real frames (docs/experiments/ego-rigs.md):
the car's motion measures pan, not roll. A street has verticals (poles, building edges, sign
posts); their image lines meet at the vertical vanishing point, the world's up in the camera
frame, from one image. Per frame: LSD line segments at least 40 px long and within 15 deg of the
image's vertical, RANSAC over pairs (a segment agrees within 0.5 deg of its interpretation
plane), the length-weighted least-squares direction of the agreeing ones. Its roll (about the
optical axis) is compared with
- the world's up as the ego pose (lidar localisation) and the camera's calibration predict it:
  what the verticals measure;
- the car's up as the calibration alone predicts it: what a calibration relative to the car
  (as the radar's, mounted level with the car) needs, off by the car's own roll on the road.
Printed: per frame both, the car's roll relative to the world, and medians with the median
absolute deviation over the frames whose fit kept at least MIN_LINES segments. Needs
python3-numpy and python3-opencv (docs/experiments/ego-rigs.md, "Roll from the world's
verticals").
"""
import math
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ego_motion import Recording  # noqa: E402

MIN_LINES = 8


def vertical_direction(gray, K, rng):
    """The world's up in the camera frame (x right, y down, z ahead) and the segments that agree."""
    lines = cv2.createLineSegmentDetector().detect(gray)[0]
    if lines is None:
        return None, 0
    lines = lines.reshape(-1, 4)
    length = np.hypot(lines[:, 2] - lines[:, 0], lines[:, 3] - lines[:, 1])
    off_vertical = np.degrees(np.arctan2(np.abs(lines[:, 2] - lines[:, 0]),
                                         np.abs(lines[:, 3] - lines[:, 1])))
    keep = (length > 40) & (off_vertical < 15)
    if keep.sum() < 2:
        return None, 0
    seg, w = lines[keep], length[keep]
    Ki = np.linalg.inv(K)
    a = np.c_[seg[:, 0:2], np.ones(len(seg))] @ Ki.T
    b = np.c_[seg[:, 2:4], np.ones(len(seg))] @ Ki.T
    n = np.cross(a, b)
    n /= np.linalg.norm(n, axis=1)[:, None]
    best = None
    for _ in range(500):
        i, j = rng.choice(len(n), 2, replace=False)
        d = np.cross(n[i], n[j])
        if np.linalg.norm(d) < 1e-9:
            continue
        d /= np.linalg.norm(d)
        agree = np.abs(n @ d) < math.sin(math.radians(0.5))
        if best is None or w[agree].sum() > w[best].sum():
            best = agree
    m = n[best] * w[best, None]
    d = np.linalg.eigh(m.T @ m)[1][:, 0]
    return (d if d[1] < 0 else -d), int(best.sum())


def roll_between(d, ref):
    """Degrees to turn `ref` about the optical axis onto `d` (both up vectors, camera frame)."""
    return math.degrees(math.atan2(d[0], -d[1]) - math.atan2(ref[0], -ref[1]))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    channel = sys.argv[2] if len(sys.argv) > 2 else "CAM_FRONT"
    rec = Recording(sys.argv[1], channel)
    R_e_c = rec.calibration[:3, :3]
    car_up = R_e_c.T @ np.array([0, 0, 1.0])
    rng = np.random.default_rng(1)
    world_rows, car_rows = [], []
    print("frame  lines  roll vs world  roll vs car  car's roll on the road (deg)")
    for k, (_, path, T_w_e) in enumerate(rec.frames):
        d, agreeing = vertical_direction(cv2.imread(path, cv2.IMREAD_GRAYSCALE), rec.intrinsic, rng)
        world_up = R_e_c.T @ T_w_e[:3, :3].T @ np.array([0, 0, 1.0])
        car_roll = roll_between(world_up, car_up)
        if d is None:
            print(f"{k:5d}  {agreeing:5d}  (no verticals)")
            continue
        vs_world, vs_car = roll_between(d, world_up), roll_between(d, car_up)
        print(f"{k:5d}  {agreeing:5d}  {vs_world:13.2f}  {vs_car:11.2f}  {car_roll:8.2f}")
        if agreeing >= MIN_LINES:
            world_rows.append(vs_world)
            car_rows.append(vs_car)
    for name, rows in (("against the world's up (ego poses)", world_rows),
                       ("against the car's up (calibration alone)", car_rows)):
        r = np.array(rows)
        med = np.median(r)
        print(f"{name}: {len(r)} of {len(rec.frames)} frames with >= {MIN_LINES} lines, "
              f"median {med:+.2f}, median absolute deviation {np.median(np.abs(r - med)):.2f}, "
              f"mean |roll| {np.mean(np.abs(r)):.2f} deg")


if __name__ == "__main__":
    main()
