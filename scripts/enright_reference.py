#!/usr/bin/env python3
"""The exact surface area of Enright's deformed sphere over time, against a run's.

    scripts/enright_reference.py [DIR] [--level 5] [--times 0,0.25,...]

The sphere of inputs/validation/enright_3d.opts (r 0.15 at (0.35, 0.35, 0.35), T = 3) is
sampled at the vertices of an icosphere (--level subdivisions: 10242 vertices at 5), each
carried with its deformation gradient F (dF/dt = grad u F) by the Enright field (RK4, step
1e-3). The area is Nanson's integral over the sphere, A = sum_v w_v det F |F^-T N_v|, with
w_v the vertex's share of the sphere's area: the integrand stays smooth on the sphere however
thin the sheet gets, so it converges with the level (1.2057, 1.1704, 1.1652 at T / 2 at
levels 3, 4, 5). The area of the advected triangles does not: their needles overshoot the
sheet (Schwarz's lantern; 3.44, 2.97, 2.15 at levels 5, 6, 7). With DIR, the liquid regions'
area and volume from DIR/regions.csv are printed beside it at the nearest output step.

Why: the tracked surface and the particle count (16 a cell in 3D) grow with the exact area,
4.12 times the sphere's at T / 2; a run's area beyond the exact one is surface the tracking
made up (at 64^3 from t = 1: +13% at t = 1, +52% at t = 1.65).
"""
import argparse
import csv
import math
import os

import numpy as np


def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    vertices = [np.array(v, float) for v in
                [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                 [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]]
    vertices = [v / np.linalg.norm(v) for v in vertices]
    faces = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
             [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
             [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(levels):
        midpoint = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoint[key] = len(vertices) - 1
            return midpoint[key]

        finer = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            finer += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = finer
    return np.array(vertices), np.array(faces)


def velocity_and_gradient(t, points, period):
    """The Enright field u and its gradient G[:, i, j] = du_i / dx_j at the points."""
    x, y, z = points.T
    s, co, pi = np.sin, np.cos, math.pi
    c = math.cos(pi * t / period)
    u = np.stack([2 * s(pi * x) ** 2 * s(2 * pi * y) * s(2 * pi * z) * c,
                  -s(2 * pi * x) * s(pi * y) ** 2 * s(2 * pi * z) * c,
                  -s(2 * pi * x) * s(2 * pi * y) * s(pi * z) ** 2 * c], 1)
    g = np.zeros((len(x), 3, 3))
    g[:, 0, 0] = 2 * pi * s(2 * pi * x) * s(2 * pi * y) * s(2 * pi * z) * c
    g[:, 0, 1] = 4 * pi * s(pi * x) ** 2 * co(2 * pi * y) * s(2 * pi * z) * c
    g[:, 0, 2] = 4 * pi * s(pi * x) ** 2 * s(2 * pi * y) * co(2 * pi * z) * c
    g[:, 1, 0] = -2 * pi * co(2 * pi * x) * s(pi * y) ** 2 * s(2 * pi * z) * c
    g[:, 1, 1] = -pi * s(2 * pi * x) * s(2 * pi * y) * s(2 * pi * z) * c
    g[:, 1, 2] = -2 * pi * s(2 * pi * x) * s(pi * y) ** 2 * co(2 * pi * z) * c
    g[:, 2, 0] = -2 * pi * co(2 * pi * x) * s(2 * pi * y) * s(pi * z) ** 2 * c
    g[:, 2, 1] = -2 * pi * s(2 * pi * x) * co(2 * pi * y) * s(pi * z) ** 2 * c
    g[:, 2, 2] = -pi * s(2 * pi * x) * s(2 * pi * y) * s(2 * pi * z) * c
    return u, g


def exact_areas(level, times, period, step=1e-3):
    """Nanson's area of the deformed sphere at each of the sorted times."""
    vertices, faces = icosphere(level)
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    shares = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    weight = np.zeros(len(vertices))
    for k in range(3):
        np.add.at(weight, faces[:, k], shares / 3)
    weight *= 4 * math.pi * 0.15 ** 2 / weight.sum()
    x = 0.35 + 0.15 * vertices
    f = np.tile(np.eye(3), (len(vertices), 1, 1))

    def rate(t, x, f):
        u, g = velocity_and_gradient(t, x, period)
        return u, g @ f

    def area(f):
        element = np.linalg.det(f) * np.linalg.norm(
            np.einsum('nji,nj->ni', np.linalg.inv(f), vertices), axis=1)
        return float((weight * element).sum())

    areas, t = [], 0.0
    for target in times:
        while t < target - 1e-12:
            dt = min(step, target - t)
            k1 = rate(t, x, f)
            k2 = rate(t + dt / 2, x + dt / 2 * k1[0], f + dt / 2 * k1[1])
            k3 = rate(t + dt / 2, x + dt / 2 * k2[0], f + dt / 2 * k2[1])
            k4 = rate(t + dt, x + dt * k3[0], f + dt * k3[1])
            x = x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            f = f + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            t += dt
        areas.append(area(f))
    return areas


def run_rows(directory):
    rows = {}
    with open(os.path.join(directory, 'regions.csv')) as f:
        for row in csv.DictReader(f):
            if row['phase'] == 'liquid':
                t = float(row['time'])
                rows.setdefault(t, [0.0, 0.0])
                rows[t][0] += float(row['area'])
                rows[t][1] += float(row['volume'])
    return sorted((t, a, v) for t, (a, v) in rows.items())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('directory', nargs='?', help='an output directory of the Enright run')
    parser.add_argument('--level', type=int, default=5, help='icosphere subdivisions')
    parser.add_argument('--times', default='0,0.25,0.5,0.75,1,1.25,1.5',
                        help='comma-separated times (the field reverses at T / 2, so the '
                             'second half mirrors the first)')
    parser.add_argument('--period', type=float, default=3.0)
    args = parser.parse_args()
    times = sorted(float(t) for t in args.times.split(','))
    areas = exact_areas(args.level, times, args.period)
    sphere = 4 * math.pi * 0.15 ** 2
    exact_volume = 4 / 3 * math.pi * 0.15 ** 3
    run = run_rows(args.directory) if args.directory else []
    print('# time  exact_area  x_sphere' +
          ('  run_time  run_area  run/exact  run_volume_error' if run else ''))
    for t, area in zip(times, areas):
        line = '%6.3f  %.5f  %6.3f' % (t, area, area / sphere)
        if run:
            rt, ra, rv = min(run, key=lambda r: abs(r[0] - t))
            line += '  %6.3f  %.5f  %6.3f  %+.3e' % (rt, ra, ra / area, rv / exact_volume - 1)
        print(line)


if __name__ == '__main__':
    main()
