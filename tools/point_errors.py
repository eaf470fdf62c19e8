#!/usr/bin/env python3
"""How a run's TBF point features of poles err against the truth, as the EKF's point models
see them: against the pole's centre (point_model = point) and against the surface point facing
a viewpoint LAG metres behind the robot (point_model = cylinder, [slam] cylinder_view_lag_m).

Reads the features.csv `sonarslam detect` writes, the scenario's [pole ...] sections (centre,
radius) and the true trajectory (ground_truth.tum of `sonarslam slam` on the same log). Each
point feature (robot frame) is placed with the true pose of its step and belongs to the
nearest pole within 0.4 m (features of corners and edges are left out).

  build/bin/sonarslam detect --rawlog L --config C --out DET
  build/bin/sonarslam slam --rawlog L --config C --out RUN
  tools/point_errors.py --scenario datasets/scenarios/hall.ini --truth RUN/ground_truth.tum \
      DET/features.csv [--lags 0,0.5,1,1.5]

Prints, per model, the features' NEES mean and median (2 dof: 2 expected) and the median and
RMS of the error's length; and the lag whose viewpoint the features face (the travel back
along the true path to the position that sees the pole from the feature's direction).
"""
import argparse
import bisect
import csv
import math
import sys


def poles_of(path):
    poles, section = [], None
    with open(path) as f:
        for raw in f:
            line = raw.split(';')[0].strip()
            if line.startswith('['):
                section = {} if line.startswith('[pole') else None
                if section is not None:
                    poles.append(section)
            elif section is not None and '=' in line:
                key, value = (s.strip() for s in line.split('=', 1))
                section[key] = value
    out = []
    for p in poles:
        x, y = map(float, p['centre'].split())
        out.append((x, y, float(p.get('radius', 0))))
    return out


def trajectory(path):
    times, poses = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            times.append(v[0])
            poses.append((v[1], v[2], 2 * math.atan2(v[6], v[7])))
    return times, poses


def nearest(times, t):
    i = bisect.bisect_left(times, t)
    return min((j for j in (i - 1, i) if 0 <= j < len(times)), key=lambda j: abs(times[j] - t))


def mahalanobis(e, c):  # e robot frame, c = (xx, xy, yy)
    det = c[0] * c[2] - c[1] * c[1]
    return (c[2] * e[0] ** 2 - 2 * c[1] * e[0] * e[1] + c[0] * e[1] ** 2) / det


def median(x):
    x = sorted(x)
    return 0.5 * (x[(len(x) - 1) // 2] + x[len(x) // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--scenario', required=True)
    ap.add_argument('--truth', required=True)
    ap.add_argument('--lags', default='0,0.5,1,1.5')
    ap.add_argument('features')
    a = ap.parse_args()
    poles = poles_of(a.scenario)
    if not poles:
        sys.exit(f'{a.scenario}: no [pole ...] section')
    times, poses = trajectory(a.truth)
    travel = [0.0]
    for i in range(1, len(poses)):
        travel.append(travel[-1] + math.hypot(poses[i][0] - poses[i - 1][0], poses[i][1] - poses[i - 1][1]))
    seen = []  # (pose index, world feature, pole, robot-frame covariance)
    total = 0
    with open(a.features) as f:
        for r in csv.DictReader(f):
            if r['type'] != 'point':
                continue
            total += 1
            i = nearest(times, float(r['time']))
            x, y, th = poses[i]
            c, s = math.cos(th), math.sin(th)
            fx, fy = float(r['x']), float(r['y'])
            w = (x + c * fx - s * fy, y + s * fx + c * fy)
            pole = min(poles, key=lambda p: (p[0] - w[0]) ** 2 + (p[1] - w[1]) ** 2)
            if math.hypot(pole[0] - w[0], pole[1] - w[1]) <= 0.4:
                seen.append((i, w, pole, (float(r['cov_xx']), float(r['cov_xy']), float(r['cov_yy']))))
    if not seen:
        sys.exit(f'{a.features}: no point feature within 0.4 m of a pole')
    print(f'{len(seen)} of {total} point features lie within 0.4 m of a pole')

    def report(label, target):
        nees, err = [], []
        for i, w, pole, cov in seen:
            x, y, th = poses[i]
            tx, ty = target(i, pole)
            ex, ey = w[0] - tx, w[1] - ty
            c, s = math.cos(th), math.sin(th)
            nees.append(mahalanobis((c * ex + s * ey, -s * ex + c * ey), cov))
            err.append(math.hypot(ex, ey))
        rms = math.sqrt(sum(e * e for e in err) / len(err))
        print(f'{label:34s} NEES mean {sum(nees) / len(nees):6.2f} median {median(nees):6.2f}   '
              f'error median {median(err):.3f} m, RMS {rms:.3f} m')

    report('against the centre', lambda i, p: (p[0], p[1]))
    for lag in (float(v) for v in a.lags.split(',')):
        def surface(i, p, lag=lag):
            x, y, th = poses[i]
            vx, vy = x - lag * math.cos(th) - p[0], y - lag * math.sin(th) - p[1]
            n = math.hypot(vx, vy)
            return p[0] + p[2] * vx / n, p[1] + p[2] * vy / n
        report(f'against the surface, lag {lag:g} m', surface)
    lags = []
    for i, w, pole, cov in seen:
        direction = math.atan2(w[1] - pole[1], w[0] - pole[0])
        best, j = None, i
        while j >= 0 and travel[i] - travel[j] <= 4.0:
            off = abs(math.remainder(direction - math.atan2(poses[j][1] - pole[1], poses[j][0] - pole[0]), 2 * math.pi))
            if best is None or off < best[0]:
                best = (off, travel[i] - travel[j])
            j -= 1
        lags.append(best[1])
    lags.sort()
    q = [lags[min(len(lags) - 1, int(len(lags) * f))] for f in (0.1, 0.25, 0.5, 0.75, 0.9)]
    print('the viewpoint the features face, metres of travel back (10/25/50/75/90 %): ' +
          ' / '.join(f'{v:.2f}' for v in q))


if __name__ == '__main__':
    main()
