#!/usr/bin/env python3
"""Scores an EKF run's associations against the truth of a simulated scenario, as the oracle
(src/smooth/oracle_association.cpp) matches them: each associations.csv row, placed with the
true pose of its step, belongs to the nearest true point reflector within 0.3 m, or to the wall
within 0.3 m / 15 degrees whose extent the robot's foot of the perpendicular reaches (0.3 m).
Walls are grouped into true lines (collinear faces with the same normal, e.g. a corridor wall
broken by doors; faces under 0.5 m, door jambs and recess sides, are left out), so a landmark
spanning a door is one line, not an error. Each EKF landmark (after merges.csv) stands for the
true feature most of its rows point at.

Reports: wrong pairings (rows not pointing at their landmark's true feature), duplicates (a
landmark whose true feature an older landmark already stands for: the step it was made, the
EKF's position and heading error then), bad merges. With --ablate MODE it copies the folder,
relabels with the truth only the duplicates (dup: every landmark joins the oldest one of its
true feature), only the wrong pairings (wrong), or both, reruns `sonarslam smooth` on the copy
and prints its ATE: what that failure class costs the smoother.

  build/bin/true_features_dump datasets/scenarios/pioneer_office.ini > world.txt
  build/bin/sonarslam run office3.rawlog --config config/pioneer_p3dx.ini --out DIR
  tools/association_audit.py --world world.txt DIR [--verbose]
  tools/association_audit.py --world world.txt DIR --ablate dup --rawlog office3.rawlog --out COPY
"""
import argparse, collections, csv, json, math, os, shutil, subprocess, sys


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class World:
    def __init__(self, path):
        self.walls, self.points = [], []
        for line in open(path):
            f = line.split()
            if f[0] == 'wall':
                self.walls.append(tuple(map(float, f[1:5])) + (f[5],))
            elif f[0] == 'point':
                self.points.append((float(f[1]), float(f[2]), f[4]))
        self.groups, self.group_of = [], {}
        for i, w in enumerate(self.walls):
            if math.hypot(w[2] - w[0], w[3] - w[1]) < 0.5:
                self.group_of[i] = None
                continue
            rho, n = self.line(w)
            for g, (r2, n2, members) in enumerate(self.groups):
                if abs(wrap(n - n2)) < 1e-3 and abs(rho - r2) < 1e-3:
                    members.append(i)
                    self.group_of[i] = g
                    break
            else:
                self.groups.append((rho, n, [i]))
                self.group_of[i] = len(self.groups) - 1

    @staticmethod
    def line(w):
        n = math.atan2(w[2] - w[0], -(w[3] - w[1]))
        return w[0] * math.cos(n) + w[1] * math.sin(n), n

    def name(self, key):
        if key is None:
            return 'none'
        if key[0] == 'P':
            return 'point ' + self.points[key[1]][2]
        return 'line ' + '+'.join(self.walls[i][4] for i in self.groups[key[1]][2])

    def match(self, row, pose):
        x, y, th = pose
        z0, z1 = float(row['z0']), float(row['z1'])
        best, gate = None, 0.3
        if row['type'] == 'point':
            wx = x + math.cos(th) * z0 - math.sin(th) * z1
            wy = y + math.sin(th) * z0 + math.cos(th) * z1
            for i, p in enumerate(self.points):
                d = math.hypot(wx - p[0], wy - p[1])
                if d <= gate:
                    best, gate = ('P', i), d
            return best
        for i, w in enumerate(self.walls):
            if self.group_of[i] is None:
                continue
            rho, n = self.line(w)
            r, a = rho - (x * math.cos(n) + y * math.sin(n)), n - th
            if r < 0:
                r, a = -r, a + math.pi
            if abs(wrap(a - z1)) > math.radians(15):
                continue
            dx, dy = w[2] - w[0], w[3] - w[1]
            length = math.hypot(dx, dy)
            along = ((x - w[0]) * dx + (y - w[1]) * dy) / length
            if max(-along, along - length, 0.0) > 0.3:
                continue
            if abs(r - z0) <= gate:
                best, gate = ('L', self.group_of[i]), abs(r - z0)
        return best


def tum(path):
    out = []
    for line in open(path):
        f = line.split()
        out.append((float(f[1]), float(f[2]), 2 * math.atan2(float(f[6]), float(f[7]))))
    return out


def audit(world, run):
    truth, ekf = tum(run + '/ground_truth.tum'), tum(run + '/ekf.tum')
    rows = list(csv.DictReader(open(run + '/associations.csv')))
    merges = list(csv.DictReader(open(run + '/merges.csv')))
    into = {int(m['absorbed_id']): int(m['into_id']) for m in merges}

    def final(i):
        while i in into:
            i = into[i]
        return i

    labelled = []  # (step, id, final id, true key, initialised)
    for r in rows:
        s = int(r['step'])
        labelled.append((s, int(r['landmark_id']), final(int(r['landmark_id'])),
                         world.match(r, truth[s]), r['initialised'] == '1'))
    votes = collections.defaultdict(collections.Counter)
    for s, i, f, k, first in labelled:
        if k:
            votes[f][k] += 1
    stands_for = {f: c.most_common(1)[0][0] for f, c in votes.items()}
    created = {}
    for s, i, f, k, first in labelled:
        if first:
            created.setdefault(i, s)
    by_feature = collections.defaultdict(list)
    for f, k in stands_for.items():
        by_feature[k].append(f)
    duplicates = []
    for k, ids in by_feature.items():
        ids.sort(key=lambda f: created.get(f, 1 << 30))
        duplicates += [(created.get(f), f, ids[0], k) for f in ids[1:]]
    wrong = [(s, f, k, stands_for.get(f)) for s, i, f, k, first in labelled
             if k and stands_for.get(f) != k]

    def error(s):
        return (math.hypot(ekf[s][0] - truth[s][0], ekf[s][1] - truth[s][1]),
                math.degrees(wrap(ekf[s][2] - truth[s][2])))

    return dict(rows=rows, labelled=labelled, stands_for=stands_for, created=created,
                duplicates=sorted(duplicates, key=lambda d: d[0] or 0), wrong=wrong,
                merges=merges, error=error, truth=truth)


def ablate(world, run, result, mode, rawlog, out, sonarslam):
    if os.path.exists(out):
        shutil.rmtree(out)
    shutil.copytree(run, out)
    oldest = {}
    for f, k in sorted(result['stands_for'].items(), key=lambda fk: result['created'].get(fk[0], 1 << 30)):
        oldest.setdefault(k, f)
    kept = []
    for r, (s, i, f, k, first) in zip(result['rows'], result['labelled']):
        label = f
        if mode in ('dup', 'both') and f in result['stands_for']:
            label = oldest[result['stands_for'][f]]
        if mode in ('wrong', 'both') and k is not None and result['stands_for'].get(f) != k:
            if k not in oldest:
                continue  # its true feature has no landmark: the row is dropped
            label = oldest[k]
        r = dict(r)
        r['landmark_id'] = str(label)
        kept.append(r)
    seen = set()
    for r in sorted(kept, key=lambda r: int(r['step'])):
        r['initialised'] = '0' if r['landmark_id'] in seen else '1'
        seen.add(r['landmark_id'])
    with open(out + '/associations.csv', 'w', newline='') as fh:
        writer = csv.DictWriter(fh, fieldnames=list(result['rows'][0].keys()))
        writer.writeheader()
        writer.writerows(kept)
    with open(out + '/merges.csv', 'w') as fh:
        fh.write('step,time,absorbed_id,into_id\n')  # already applied above
    used = {int(r['landmark_id']) for r in kept}
    m = json.load(open(run + '/map.json'))
    m['landmarks'] = [l for l in m['landmarks'] if l['id'] in used]
    json.dump(m, open(out + '/map.json', 'w'))
    subprocess.run([sonarslam, 'smooth', '--rawlog', rawlog, '--slam', out, '--no-oracle'],
                   stdout=subprocess.DEVNULL, check=True)
    return json.load(open(out + '/metrics.json'))['ate_rmse_m']['smoother']


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('run', help='a `sonarslam run` output folder of a simulated log')
    p.add_argument('--world', required=True, help='true_features_dump output of its scenario')
    p.add_argument('--verbose', action='store_true', help='list every error')
    p.add_argument('--ablate', choices=['dup', 'wrong', 'both'])
    p.add_argument('--rawlog', help='the rawlog of the run (with --ablate)')
    p.add_argument('--out', help='the folder of the relabelled copy (with --ablate)')
    p.add_argument('--sonarslam', default='build/bin/sonarslam')
    a = p.parse_args()
    world = World(a.world)
    r = audit(world, a.run)
    summary = dict(rows=len(r['rows']), wrong=len(r['wrong']), duplicates=len(r['duplicates']),
                   duplicated_lines=sum(1 for d in r['duplicates'] if d[3][0] == 'L'),
                   merges=len(r['merges']),
                   unmatched=sum(1 for x in r['labelled'] if x[3] is None))
    print(json.dumps(summary))
    if a.verbose:
        for s, f, k, m in r['wrong']:
            e, h = r['error'](s)
            print(f'wrong      step {s}: landmark {f} ({world.name(m)}) paired with {world.name(k)};'
                  f' EKF error {e:.2f} m, {h:.1f} deg')
        for s, f, f0, k in r['duplicates']:
            e, h = r['error'](s) if s is not None else (float('nan'), float('nan'))
            t = r['truth'][s] if s is not None else (float('nan'),) * 2
            print(f'duplicate  step {s}: landmark {f} is {world.name(k)} again (landmark {f0},'
                  f' step {r["created"].get(f0)}); robot at ({t[0]:.1f}, {t[1]:.1f}),'
                  f' EKF error {e:.2f} m, {h:.1f} deg')
    if a.ablate:
        if not (a.rawlog and a.out):
            p.error('--ablate needs --rawlog and --out')
        print(f'smoother ATE with the {a.ablate} rows relabelled by the truth: '
              f'{ablate(world, a.run, r, a.ablate, a.rawlog, a.out, a.sonarslam):.3f} m')


if __name__ == '__main__':
    sys.exit(main())
