#!/usr/bin/env python3
"""Plateau junction angles of a 2D run (VALIDATION.md "Flow": four bubbles, every angle
within 2% of 120 degrees; the paper's Table 2 reaches 5.25%).

    python3 scripts/plateau_angles.py OUTPUT_DIR [--from T] [--step N] [--average]

Reads fields_<step>.h5 (chi) and particles_<step>.h5 (position, region) of OUTPUT_DIR.
A junction is a cluster of 2x2 cell blocks holding three regions. The film between two of
its regions is made of the particles of each that lie within h/2 of a particle of the
other; the part of it between
r_in h and r_out h from it (3 h and 8 h) gets a circle fit (a line where flat), whose
tangent where it passes the junction is the film's direction; the junction moves to the
point nearest the three tangent lines and the fits are redone (chords would misread curved
films by s kappa / 2). Each region's angle is the angle between its two films. Prints, for
every output step from time T on (default 0), the number of junctions and the worst and
mean |angle - 120| / 120, then the angles of the last step (or of step N), or with
--average each junction's angles averaged over those steps (a resting cluster still jitters
by about 1.5 degrees; test_foam's Plateau case averages from t = 2 s to 3 s).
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
        films = {}
        for pair in [(triple[0], triple[1]), (triple[1], triple[2]), (triple[0], triple[2])]:
            pa, pb = x[region == pair[0]], x[region == pair[1]]
            if len(pa) == 0 or len(pb) == 0:
                break
            da, _ = cKDTree(pb).query(pa)
            db, _ = cKDTree(pa).query(pb)
            films[pair] = np.concatenate([pa[da < 0.5 * h], pb[db < 0.5 * h]])
        if len(films) < 3:
            continue
        # Each film is curved (the outer arcs have radius ~20 h), so a chord from the
        # junction misreads its tangent by s kappa / 2 (about 7 degrees at s = 5.5 h), and a
        # quadratic in the chord's frame still misses 1.6 degrees on an arc of radius 12.8 h.
        # Fit a circle (Kasa; a line where the film is flat) to the film, take its tangent
        # where it passes the junction, and move the junction to the least-squares meeting
        # point of the three tangent lines; three times. (src/levelset/film_geometry.cpp.)
        directions = {}
        for _ in range(3):
            directions, points = {}, {}
            for pair, film in films.items():
                r = np.linalg.norm(film - centre, axis=1)
                near = film[(r > r_in * h) & (r < r_out * h)]
                if len(near) < 6:
                    break
                v = near - centre
                m = (v / np.linalg.norm(v, axis=1)[:, None]).mean(axis=0)
                m /= np.linalg.norm(m)
                n = np.array([-m[1], m[0]])
                a = np.column_stack([near, np.ones(len(near))])
                d, e, f = np.linalg.lstsq(a, -(near ** 2).sum(axis=1), rcond=None)[0]
                c = -0.5 * np.array([d, e])
                radius = np.sqrt(max(c @ c - f, 0.0))
                if radius < 1e3 * h:
                    radial = (centre - c) / np.linalg.norm(centre - c)
                    points[pair] = c + radius * radial
                    t = np.array([-radial[1], radial[0]])
                else:
                    s, y = v @ m, v @ n
                    a1, a0 = np.polyfit(s, y, 1)
                    points[pair] = centre + a0 * n
                    t = m + a1 * n
                t = t if t @ m > 0 else -t
                directions[pair] = t / np.linalg.norm(t)
            if len(directions) < 3:
                break
            # The point nearest the three tangent lines through `points`.
            a = np.zeros((2, 2))
            b = np.zeros(2)
            for pair, t in directions.items():
                projector = np.eye(2) - np.outer(t, t)
                a += projector
                b += projector @ points[pair]
            centre = np.linalg.solve(a, b)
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
    parser.add_argument("--average", action="store_true")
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

    averaged = []  # [centre, triple, sums of the angles, samples]
    for step in steps:
        t = times.get(step, float("nan"))
        if not t >= args.start:
            continue
        junctions = at(step)
        for centre, triple, angles in junctions:
            match = [a for a in averaged
                     if a[1] == triple and np.linalg.norm(a[0] - centre) < 4.0]
            if not match:
                averaged.append([centre, triple, {r: 0.0 for r in triple}, 0])
                match = [averaged[-1]]
            for r, angle in angles.items():
                match[0][2][r] += angle
            match[0][3] += 1
        errors = [abs(a - 120.0) / 120.0 for _, _, angles in junctions for a in angles.values()]
        if errors:
            print("step %6d  t %.4f  junctions %d  worst %.2f%%  mean %.2f%%"
                  % (step, t, len(errors) // 3, 100 * max(errors), 100 * np.mean(errors)))
    if args.average:
        worst = 0.0
        for centre, triple, sums, samples in averaged:
            means = {r: sums[r] / samples for r in triple}
            worst = max([worst] + [abs(a - 120.0) / 120.0 for a in means.values()])
            print("junction at (%.1f, %.1f) cells, regions %s, %d samples: %s" % (
                centre[0], centre[1], "-".join(map(str, triple)), samples,
                "  ".join("%d: %.2f" % (r, a) for r, a in means.items())))
        print("worst averaged angle %.2f%% off 120 degrees" % (100 * worst))
        return
    last = args.step if args.step is not None else steps[-1]
    for centre, triple, angles in at(last):
        print("step %d junction at (%.1f, %.1f) cells, regions %s: %s" % (
            last, centre[0], centre[1], "-".join(map(str, triple)),
            "  ".join("%d: %.1f" % (r, a) for r, a in angles.items())))


if __name__ == "__main__":
    main()
