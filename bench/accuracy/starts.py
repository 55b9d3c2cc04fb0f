#!/usr/bin/env python3
"""How much of a model's error is the station's and how much each decalibration's.

  bench/accuracy/starts.py [--stage coarse|fine] REPORT [REPORT ...]

REPORT: random-protocol report folders of `radcam eval` on the same test set with different
`--seed`s, so each frame was corrected from several decalibrations. For k = 1, 2, ... reports,
the stage's signed errors of each frame are averaged over its first k decalibrations (frames
with fewer are left out) and the mean absolute error and the bias (mean signed error) printed,
degrees. What averaging over decalibrations removes is the error that changes with the start;
what it leaves, as k grows, is the error that is the frame's or the station's (docs/experiments/accuracy.md,
"Averaged radar input in training"). The part of a decalibration a stage leaves uncorrected
averages out too: an axis it does not correct at all (report.md's "left" near 1, roll for most
models) goes towards 0 as k grows, its error being the decalibration itself.
"""
import collections
import csv
import os
import sys

AXES = ("tilt", "pan", "roll")


def main():
    args = sys.argv[1:]
    stage = "fine"
    if len(args) >= 2 and args[0] == "--stage":
        stage, args = args[1], args[2:]
    if not args or stage not in ("coarse", "fine"):
        sys.exit(__doc__.strip())
    by_frame = collections.defaultdict(list)
    for report in args:
        path = os.path.join(report, "samples.csv")
        if not os.path.exists(path):
            sys.exit("%s: no samples.csv (a random-protocol report folder of radcam eval?)" % report)
        with open(path) as f:
            for row in csv.DictReader(f):
                by_frame[row["frame"]].append([float(row["%s_%s_deg" % (stage, a)]) for a in AXES])
    print("%s stage, %d reports, %d frames" % (stage, len(args), len(by_frame)))
    print("| decalibrations per frame | frames | mean absolute tilt / pan / roll | bias tilt / pan / roll |")
    print("|---|---|---|---|")
    for k in range(1, len(args) + 1):
        means = [[sum(e[i] for e in errs[:k]) / k for i in range(3)]
                 for errs in by_frame.values() if len(errs) >= k]
        mae = [sum(abs(m[i]) for m in means) / len(means) for i in range(3)]
        bias = [sum(m[i] for m in means) / len(means) for i in range(3)]
        print("| %d | %d | %s | %s |" % (k, len(means), " / ".join("%.2f" % v for v in mae),
                                        " / ".join("%+.2f" % v for v in bias)))


if __name__ == "__main__":
    main()
