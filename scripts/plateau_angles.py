#!/usr/bin/env python3
"""Plateau junction angles of a 2D run (VALIDATION.md "Flow": four bubbles, every angle
within 2% of 120 degrees; the paper's Table 2 reaches 5.25%).

    python3 scripts/plateau_angles.py OUTPUT_DIR [--from T] [--step N]

Reads fields_<step>.h5 (chi) and particles_<step>.h5 (position, region) of OUTPUT_DIR.
A junction is a cluster of 2x2 cell blocks holding three regions. The film between two of
its regions is made of the particles of the one that lie within h/2 of a particle of the
other; its direction is the mean unit vector from the junction to those particles between
3 h and 8 h from it. Each region's angle is the angle between its two films. Prints, for
every output step from time T on (default 0), the number of junctions and the worst and
mean |angle - 120| / 120, then the angles of the last step (or of step N).
Needs python3-h5py, python3-numpy, python3-scipy.
"""
import argparse
import csv
import glob
import os

import h5py
import numpy as np
from scipy.spatial import cKDTree


def junction_angles(fields, particles, r_in=3.0, r_out=8.0):
    chi = np.rint(h5py.File(fields, "r")["chi"][:]).astype(int)  # [y][x]
    if chi.ndim != 2:
        raise SystemExit("plateau_angles.py: %s is not a 2D field" % fields)
    n = chi.shape[1]
    h = 1.0 / n
    with h5py.File(particles, "r") as p:
        x = p["position"][:][:, :2]
        region = p["region"][:]
    blocks = []
    for j in range(chi.shape[0] - 1):
        for i in range(n - 1):
            s = {chi[j, i], chi[j, i + 1], chi[j + 1, i], chi[j + 1, i + 1]}
            if len(s) == 3:
                blocks.append((np.array([(i + 1) * h, (j + 1) * h]), tuple(sorted(s))))
    used = [False] * len(blocks)
    junctions = []
    for a, (xa, triple) in enumerate(blocks):
        if used[a]:
            continue
        group = [b for b, (xb, t) in enumerate(blocks)
                 if not used[b] and t == triple and np.linalg.norm(xb - xa) < 3 * h]
        for b in group:
            used[b] = True
        centre = np.mean([blocks[b][0] for b in group], axis=0)
        directions = {}
        for pair in [(triple[0], triple[1]), (triple[1], triple[2]), (triple[0], triple[2])]:
            pa, pb = x[region == pair[0]], x[region == pair[1]]
            if len(pa) == 0 or len(pb) == 0:
                break
            distance, _ = cKDTree(pb).query(pa)
            film = pa[distance < 0.5 * h]
            r = np.linalg.norm(film - centre, axis=1)
            film = film[(r > r_in * h) & (r < r_out * h)]
            if len(film) < 4:
                break
            v = (film - centre) / np.linalg.norm(film - centre, axis=1)[:, None]
            m = v.mean(axis=0)
            directions[pair] = m / np.linalg.norm(m)
        if len(directions) < 3:
            continue
        angles = {}
        for r in triple:
            f = [d for pair, d in directions.items() if r in pair]
            angles[r] = float(np.degrees(np.arccos(np.clip(f[0] @ f[1], -1.0, 1.0))))
        junctions.append((centre / h, triple, angles))
    return junctions


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("output_dir")
    parser.add_argument("--from", dest="start", type=float, default=0.0)
    parser.add_argument("--step", type=int, default=None)
    args = parser.parse_args()
    times = {}
    with open(os.path.join(args.output_dir, "regions.csv")) as f:
        for row in csv.DictReader(f):
            times[int(row["step"])] = float(row["time"])
    steps = sorted(int(os.path.basename(f)[7:-3])
                   for f in glob.glob(os.path.join(args.output_dir, "fields_*.h5")))
    steps = [s for s in steps
             if os.path.exists(os.path.join(args.output_dir, "particles_%06d.h5" % s))]
    if not steps:
        raise SystemExit("plateau_angles.py: no fields/particles pairs in " + args.output_dir)

    def at(step):
        return junction_angles(os.path.join(args.output_dir, "fields_%06d.h5" % step),
                               os.path.join(args.output_dir, "particles_%06d.h5" % step))

    for step in steps:
        t = times.get(step, float("nan"))
        if not t >= args.start:
            continue
        errors = [abs(a - 120.0) / 120.0 for _, _, angles in at(step) for a in angles.values()]
        if errors:
            print("step %6d  t %.4f  junctions %d  worst %.2f%%  mean %.2f%%"
                  % (step, t, len(errors) // 3, 100 * max(errors), 100 * np.mean(errors)))
    last = args.step if args.step is not None else steps[-1]
    for centre, triple, angles in at(last):
        print("step %d junction at (%.1f, %.1f) cells, regions %s: %s" % (
            last, centre[0], centre[1], "-".join(map(str, triple)),
            "  ".join("%d: %.1f" % (r, a) for r, a in angles.items())))


if __name__ == "__main__":
    main()
