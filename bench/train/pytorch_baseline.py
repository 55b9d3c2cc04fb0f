#!/usr/bin/env python3
"""The identical network in Python PyTorch (Debian's python3-torch), for radcam_bench_train.

Prints two lines the C++ benchmark parses:
  train_samples_per_s <float>
  inference_ms <float>
"""
import argparse
import time

import numpy as np
import torch
from torch import nn


def conv_bn_relu6(cin, cout, k, stride, groups):
    layers = []
    if stride == 2:
        layers.append(nn.ZeroPad2d((0, 1, 0, 1)))
    layers += [nn.Conv2d(cin, cout, k, stride=stride, padding=0 if stride == 2 else k // 2,
                         groups=groups, bias=False),
               nn.BatchNorm2d(cout, eps=1e-3, momentum=0.01), nn.Hardtanh(0, 6)]
    return layers


def conv_prelu(cin, cout, k):
    return [nn.Conv2d(cin, cout, k, padding=k // 2), nn.PReLU(cout)]


class CalibNet(nn.Module):
    def __init__(self, h=150, w=240):
        super().__init__()
        self.backbone = nn.Sequential(*(conv_bn_relu6(3, 32, 3, 2, 1) + conv_bn_relu6(32, 32, 3, 1, 32) +
                                        conv_bn_relu6(32, 64, 1, 1, 1) + conv_bn_relu6(64, 64, 3, 2, 64) +
                                        conv_bn_relu6(64, 128, 1, 1, 1) + conv_bn_relu6(128, 128, 3, 1, 128)))
        self.mlpconv = nn.Sequential(*(conv_prelu(128, 16, 5) + conv_prelu(16, 16, 1) + conv_prelu(16, 16, 1) +
                                       conv_prelu(16, 16, 5) + conv_prelu(16, 16, 1) + conv_prelu(16, 16, 1)))
        h2 = ((h + 1) // 2 + 1 - 3) // 2 + 1
        w2 = ((w + 1) // 2 + 1 - 3) // 2 + 1
        self.rgb_embedding = nn.Sequential(nn.Flatten(), nn.Linear(16 * h2 * w2, 50), nn.PReLU(50))
        self.radar_embedding = nn.Sequential(nn.MaxPool2d(2), nn.Flatten(),
                                             nn.Linear((h // 2) * (w // 2), 50), nn.PReLU(50))
        self.head = nn.Sequential(nn.Linear(100, 512), nn.PReLU(512), nn.Dropout(0.5),
                                  nn.Linear(512, 256), nn.PReLU(256), nn.Linear(256, 4))

    def forward(self, rgb, radar):
        a = self.rgb_embedding(self.mlpconv(self.backbone(rgb)))
        return self.head(torch.cat([a, self.radar_embedding(radar)], 1))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--steps", type=int, default=20)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(1)
    net = CalibNet()
    adam = torch.optim.Adam(net.parameters(), lr=0.002)
    rgb, radar = torch.randn(a.batch, 3, 150, 240), torch.rand(a.batch, 1, 150, 240)
    q = torch.randn(a.batch, 4)
    net.train()
    for step in range(a.steps + 2):
        if step == 2:
            t0 = time.perf_counter()
        adam.zero_grad()
        loss = (q - net(rgb, radar)).norm(dim=1).mean()
        loss.backward()
        adam.step()
    print("train_samples_per_s", a.steps * a.batch / (time.perf_counter() - t0))

    # Inference per frame: coarse, re-projection of 20 detections, fine; batch 1.
    coarse, fine = CalibNet().eval(), CalibNet().eval()
    points = np.random.rand(20, 3) * [150, 10, 2] + [50, -5, -1]
    K = np.array([[533.0, 0, 119.5], [0, 533.0, 74.5], [0, 0, 1]])
    image, radar1 = torch.randn(1, 3, 150, 240), torch.rand(1, 1, 150, 240)
    runs = 20
    with torch.no_grad():
        for i in range(runs + 2):
            if i == 2:
                t0 = time.perf_counter()
            qc = coarse(image, radar1)[0]
            w, x, y, z = (qc / qc.norm()).tolist()
            R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
            cam = (R @ points[:, [1, 2, 0]].T).T
            uv = (K @ cam.T).T
            reprojected = torch.zeros(1, 1, 150, 240)
            for u, v, d in uv:
                if d > 0 and 0 <= u / d < 240 and 0 <= v / d < 150:
                    reprojected[0, 0, int(v / d), int(u / d)] = 1.0 / d
            fine(image, reprojected)
    print("inference_ms", 1e3 * (time.perf_counter() - t0) / runs)


if __name__ == "__main__":
    main()
