#!/usr/bin/env python3
"""A classical radar-camera calibrator for `radcam score`, written from the outside.

    python3 examples/edge_calibrator.py CASE_FOLDER ANSWER_PATH

It reads only the case folder radcam score writes (docs/score.md): case.yaml, the frames in
data/ and the initial extrinsic in OpenCV form, and writes the corrected extrinsic in OpenCV
form. The idea (edge alignment, as targetless LiDAR-camera methods do it): a radar detection is
a reflection off a vehicle, and vehicles are where an image of a road has strong edges, so the
right rotation is the one under which the projected detections land on the most edge energy.
It searches a correction C (camera side: H = C H_initial) over tilt, pan and roll, coarse to
fine, maximising the mean of a blurred gradient-magnitude image at the projections, summed
over the case's frames. No network, no training, nothing of radcam's code.

Needs python3-numpy, python3-opencv and python3-yaml.
"""

import csv
import os
import sys

import cv2
import numpy as np
import yaml


def rotation(tilt_deg, pan_deg, roll_deg):
    """The rotation that tilts (about the camera's x, image rows), pans (about y) and rolls (about
    z, the optical axis), composed as R_z R_y R_x."""
    t, p, r = np.radians([tilt_deg, pan_deg, roll_deg])
    rx = np.array([[1, 0, 0], [0, np.cos(t), -np.sin(t)], [0, np.sin(t), np.cos(t)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return rz @ ry @ rx


def read_case(folder):
    fs = cv2.FileStorage(os.path.join(folder, "initial.opencv.yaml"), cv2.FILE_STORAGE_READ)
    R0, t0 = fs.getNode("R").mat(), fs.getNode("T").mat().reshape(3)
    fs.release()
    data = os.path.join(folder, "data")
    with open(os.path.join(data, "dataset.yaml")) as f:
        camera = yaml.safe_load(f)["rigs"][0]["camera"]
    K = np.array([[camera["fx_px"], 0, camera["cx_px"]], [0, camera["fy_px"], camera["cy_px"]],
                  [0, 0, 1]])
    frames = []
    with open(os.path.join(data, "frames.csv")) as f:
        for row in csv.DictReader(f):
            image = cv2.imread(os.path.join(data, row["image"]), cv2.IMREAD_GRAYSCALE)
            with open(os.path.join(data, row["radar"])) as r:
                points = np.array([[float(d["x_m"]), float(d["y_m"]), float(d["z_m"])]
                                   for d in csv.DictReader(r)]).reshape(-1, 3)
            frames.append((edge_energy(image), points))
    return R0, t0, K, frames


def edge_energy(gray):
    g = gray.astype(np.float32)
    gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3)
    m = cv2.GaussianBlur(np.sqrt(gx * gx + gy * gy), (0, 0), sigmaX=max(1.5, g.shape[1] / 160))
    return m / (m.mean() + 1e-6)


def score(C, R0, t0, K, frames):
    """Mean edge energy at the detections projected through C [R0 | t0]."""
    R, t = C @ R0, C @ t0
    total, count = 0.0, 0
    for energy, points in frames:
        if len(points) == 0:
            continue
        p = points @ R.T + t
        front = p[:, 2] > 0.5
        uv = (p[front] @ K.T)
        uv = uv[:, :2] / uv[:, 2:3]
        h, w = energy.shape
        u, v = np.round(uv[:, 0]).astype(int), np.round(uv[:, 1]).astype(int)
        inside = (u >= 0) & (u < w) & (v >= 0) & (v < h)
        total += energy[v[inside], u[inside]].sum()
        count += len(points)  # a detection outside the image scores nothing
    return total / max(count, 1)


def search(R0, t0, K, frames):
    best = (0.0, 0.0, 0.0)
    # Coarse to fine: the paper's decalibrations reach +-10 deg in tilt and pan, +-5 in roll.
    for step, reach in ((2.0, (12, 12, 6)), (0.5, (2, 2, 2)), (0.125, (0.5, 0.5, 0.5))):
        axes = [np.arange(b - r, b + r + 1e-9, step) for b, r in zip(best, reach)]
        scored = ((score(rotation(a, b, c), R0, t0, K, frames), (a, b, c))
                  for a in axes[0] for b in axes[1] for c in axes[2])
        best = max(scored)[1]
    return rotation(*best)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: edge_calibrator.py CASE_FOLDER ANSWER_PATH")
    R0, t0, K, frames = read_case(sys.argv[1])
    C = search(R0, t0, K, frames)
    out = cv2.FileStorage(sys.argv[2], cv2.FILE_STORAGE_WRITE | cv2.FILE_STORAGE_FORMAT_YAML)
    out.write("R", C @ R0)
    out.write("T", (C @ t0).reshape(3, 1))
    out.release()


if __name__ == "__main__":
    main()
