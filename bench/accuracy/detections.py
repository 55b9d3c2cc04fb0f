#!/usr/bin/env python3
"""The fine tilt and pan bias against the detections in the image, as a picture.

  bench/accuracy/detections.py OUT.svg LABEL=REPORT [LABEL=REPORT ...]

REPORT: a random-protocol report folder of `radcam eval` (its samples.csv). Each line is one
report's samples in eighths by their detections in the image: the mean count of each eighth
against its mean fine signed error minus the report's mean (so stations with different offsets
share one axis). Plain SVG, no plotting library (docs/experiments/accuracy.md, "The number of detections").
"""
import csv
import os
import sys

COLOURS = ["#888888", "#9ecae1", "#e6550d", "#3182bd", "#31a354", "#756bb1", "#d62728", "#8c564b"]
W, H, L, R, T, B = 420, 300, 55, 15, 30, 45


def eighths(report, axis, parts=8):
    with open(os.path.join(report, "samples.csv")) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["detections"]))
    column = "fine_%s_deg" % axis
    mean = sum(float(r[column]) for r in rows) / len(rows)
    out = []
    for i in range(parts):
        part = rows[i * len(rows) // parts:(i + 1) * len(rows) // parts]
        out.append((sum(int(r["detections"]) for r in part) / len(part),
                    sum(float(r[column]) for r in part) / len(part) - mean))
    return out


def main():
    if len(sys.argv) < 3 or any("=" not in a for a in sys.argv[2:]):
        sys.exit(__doc__.strip())
    runs = [a.split("=", 1) for a in sys.argv[2:]]
    lines = {axis: [eighths(report, axis) for _, report in runs] for axis in ("tilt", "pan")}
    points = [p for axis in lines.values() for line in axis for p in line]
    xmin, xmax = 5 * int(min(x for x, _ in points) // 5), 5 * int(max(x for x, _ in points) // 5 + 1)
    ymin = min(-0.5, 0.5 * int(min(y for _, y in points) // 0.5))
    ymax = max(0.5, 0.5 * int(max(y for _, y in points) // 0.5 + 1))

    def X(x):
        return L + (x - xmin) / (xmax - xmin) * (W - L - R)

    def Y(y):
        return T + (ymax - y) / (ymax - ymin) * (H - T - B)

    rows_of_legend = (len(runs) + 2) // 3
    svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
           'font-family="sans-serif" font-size="11">' % (2 * W + 10, H + 30 + 20 * rows_of_legend),
           '<rect width="100%" height="100%" fill="white"/>']
    for panel, axis in enumerate(("tilt", "pan")):
        svg.append('<g transform="translate(%d,0)">' % (panel * (W + 10)))
        svg.append('<text x="%d" y="18" font-size="13" text-anchor="middle">fine %s bias minus '
                   'its mean (deg)</text>' % (W / 2 + 20, axis))
        y = ymin
        while y <= ymax + 1e-9:
            svg.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="%s"/>'
                       % (L, W - R, Y(y), Y(y), "#000" if abs(y) < 1e-9 else "#ddd"))
            svg.append('<text x="%d" y="%.1f" text-anchor="end">%+.1f</text>' % (L - 5, Y(y) + 4, y))
            y += 0.5
        for x in range(xmin, xmax + 1, 5):
            svg.append('<line x1="%.1f" x2="%.1f" y1="%d" y2="%d" stroke="#ddd"/>'
                       % (X(x), X(x), T, H - B))
            svg.append('<text x="%.1f" y="%d" text-anchor="middle">%d</text>' % (X(x), H - B + 15, x))
        svg.append('<text x="%d" y="%d" text-anchor="middle">detections in the image (mean of each '
                   'eighth of the samples)</text>' % (W / 2 + 20, H - B + 32))
        for k, line in enumerate(lines[axis]):
            colour = COLOURS[k % len(COLOURS)]
            svg.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>'
                       % (colour, " ".join("%.1f,%.1f" % (X(x), Y(y)) for x, y in line)))
            svg += ['<circle cx="%.1f" cy="%.1f" r="2.5" fill="%s"/>' % (X(x), Y(y), colour)
                    for x, y in line]
        svg.append("</g>")
    for k, (label, _) in enumerate(runs):
        x, y = 60 + (k % 3) * 280, H + 25 + (k // 3) * 20
        svg.append('<line x1="%d" x2="%d" y1="%d" y2="%d" stroke="%s" stroke-width="3"/>'
                   '<text x="%d" y="%d">%s</text>'
                   % (x, x + 20, y - 4, y - 4, COLOURS[k % len(COLOURS)], x + 26, y, label))
    svg.append("</svg>")
    tmp = sys.argv[1] + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(svg) + "\n")
    os.replace(tmp, sys.argv[1])


if __name__ == "__main__":
    main()
