#!/usr/bin/env python3
"""How a run's line features err against the truth: NEES by origin and the correlation of the
errors of one face's features as a function of the true travel between them.

Reads the line_errors.csv files `sonarslam detect` writes when it scores against a scenario
(every correct line: its step, matched face, origin, true travel, (rho, alpha) error and the
detector's covariance).

  tools/line_errors.py OUT1/line_errors.csv [OUT2/line_errors.csv ...]

Each file is one run; pairs are formed within a run only. For every pair of features of the
same face (same origin class, or any) the per-component normalised errors e / sigma are
correlated, bin by bin of the travel between them:
  r0   = sum(x_i x_j) / sqrt(sum x_i^2 sum x_j^2), about zero (a common bias counts as
         correlation: it is what makes a filter counting the features as independent
         overconfident), and
  r    = Pearson's (centred per bin).
"""
import csv
import math
import sys
from collections import defaultdict

BINS = [0.0, 0.02, 0.25, 0.5, 1.0, 2.0, 4.0, float("inf")]


def read(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            cov = [[float(r["cov_rho_rho"]), float(r["cov_rho_alpha"])],
                   [float(r["cov_rho_alpha"]), float(r["cov_alpha_alpha"])]]
            e = [float(r["error_rho"]), float(r["error_alpha"])]
            rows.append({"face": int(r["face"]), "origin": r["line_origin"],
                         "travel": float(r["true_travel_m"]), "e": e, "cov": cov,
                         "readings": int(r["readings"])})
    return rows


def nees(e, c):
    det = c[0][0] * c[1][1] - c[0][1] ** 2
    if det <= 0:
        return float("nan")
    return (c[1][1] * e[0] ** 2 - 2 * c[0][1] * e[0] * e[1] + c[0][0] * e[1] ** 2) / det


def normalised(row, k):
    return row["e"][k] / math.sqrt(row["cov"][k][k])


def main(paths):
    runs = [read(p) for p in paths]
    print(f"{len(runs)} runs, {sum(len(r) for r in runs)} correct lines")
    print("origin   count  NEES(2dof)  rho^2/var  alpha^2/var  mean(e_rho/s)  mean(e_alpha/s)  "
          "rms e_rho[m]  rms e_alpha[deg]")
    for origin in ("triplet", "motion", "all"):
        sel = [r for run in runs for r in run if origin in ("all", r["origin"])]
        if not sel:
            continue
        n = [nees(r["e"], r["cov"]) for r in sel]
        n = [x for x in n if x == x]
        z = [[normalised(r, k) for r in sel] for k in (0, 1)]
        print(f"{origin:8s} {len(sel):6d} {sum(n) / len(n):10.2f} "
              f"{sum(x * x for x in z[0]) / len(sel):10.2f} {sum(x * x for x in z[1]) / len(sel):12.2f} "
              f"{sum(z[0]) / len(sel):14.2f} {sum(z[1]) / len(sel):16.2f} "
              f"{math.sqrt(sum(r['e'][0] ** 2 for r in sel) / len(sel)):13.4f} "
              f"{math.degrees(math.sqrt(sum(r['e'][1] ** 2 for r in sel) / len(sel))):16.3f}")

    print("\ncorrelation of one face's normalised errors against the travel between the two "
          "features (r0 uncentred, r Pearson; pairs)")
    for origin in ("triplet", "motion", "all"):
        acc = defaultdict(lambda: [[0.0] * 5 for _ in range(2)] + [0])
        for run in runs:
            byFace = defaultdict(list)
            for r in run:
                if origin in ("all", r["origin"]):
                    byFace[r["face"]].append(r)
            for rows in byFace.values():
                rows.sort(key=lambda r: r["travel"])
                for i in range(len(rows)):
                    for j in range(i + 1, len(rows)):
                        d = rows[j]["travel"] - rows[i]["travel"]
                        b = next(k for k in range(len(BINS) - 1) if d < BINS[k + 1])
                        a = acc[b]
                        a[2] += 1
                        for k in (0, 1):
                            x, y = normalised(rows[i], k), normalised(rows[j], k)
                            s = a[k]
                            s[0] += x * y; s[1] += x * x; s[2] += y * y; s[3] += x; s[4] += y
        print(f"  {origin}:")
        for b in range(len(BINS) - 1):
            if b not in acc:
                continue
            a = acc[b]
            n = a[2]
            out = []
            for k in (0, 1):
                sxy, sxx, syy, sx, sy = a[k]
                r0 = sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")
                cxy, cxx, cyy = sxy / n - sx * sy / n**2, sxx / n - (sx / n) ** 2, syy / n - (sy / n) ** 2
                r = cxy / math.sqrt(cxx * cyy) if cxx > 0 and cyy > 0 else float("nan")
                out.append(f"r0 {r0:5.2f} r {r:5.2f}")
            print(f"    travel {BINS[b]:4.2f}-{BINS[b + 1]:<4.2f} m  pairs {n:7d}  rho: {out[0]}   "
                  f"alpha: {out[1]}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: tools/line_errors.py RUN/line_errors.csv ...")
    main(sys.argv[1:])
