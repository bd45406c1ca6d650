#!/usr/bin/env python3
"""How fast a region's tracked surface moves against the fluid at it (2D runs).

    scripts/interface_speed.py DIR [--region 1] [--skip 5]

DIR is an output directory written with -output_every 1 (particles_*.h5 and fields_*.h5 of
every step, and energy.csv for the step times). For each pair of consecutive steps, the
surface's normal displacement at each particle of --region is read from the next step's
particles (the mean of the 3 nearest, projected on the particle's normal) and divided by the
step; the fluid's normal velocity there is the step's cell-centre velocity (fields_*.h5, the
velocity the particles moved with), interpolated bilinearly. The ratio printed is the
least-squares slope of the first against the second over the particles where |u_n| exceeds a
third of its largest value.

Why: the mode-2 drop's frequency goes as the square root of this ratio (the surface's
stiffness acts through how far the surface moves per unit of fluid motion). On
inputs/validation/oscillating_drop_2d.opts (D/h 12.8), -tracking_settle_passes 1 gives a
median ratio of 1.004 and omega -2.6% against Lamb; 4 passes give 1.054 and +0.4%.
"""
import argparse
import csv
import os

import h5py
import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.spatial import cKDTree


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory")
    parser.add_argument("--region", type=int, default=1)
    parser.add_argument("--skip", type=int, default=5, help="first output steps left out")
    args = parser.parse_args()
    with open(os.path.join(args.directory, "energy.csv")) as f:
        rows = list(csv.DictReader(f))
    steps = [int(r["step"]) for r in rows]
    times = [float(r["time"]) for r in rows]
    if len(steps) < args.skip + 2 or any(b - a != 1 for a, b in zip(steps, steps[1:])):
        raise SystemExit("interface_speed: needs every step's output (-output_every 1)")
    ratios = []
    for a in range(args.skip, len(steps) - 1):
        dt = times[a + 1] - times[a]
        with h5py.File(os.path.join(args.directory, f"particles_{steps[a]:06d}.h5")) as g:
            x0, n0, r0 = g["position"][:, :2], g["normal"][:, :2], g["region"][:]
        with h5py.File(os.path.join(args.directory, f"particles_{steps[a + 1]:06d}.h5")) as g:
            x1, r1 = g["position"][:, :2], g["region"][:]
        with h5py.File(os.path.join(args.directory, f"fields_{steps[a + 1]:06d}.h5")) as f:
            u = f["velocity"][:]  # (y, x, component)
        mine0, mine1 = r0 == args.region, r1 == args.region
        if mine0.sum() < 10 or mine1.sum() < 10:
            continue
        p, n = x0[mine0], n0[mine0]
        _, nearest = cKDTree(x1[mine1]).query(p, k=3)
        moved = ((x1[mine1][nearest] - p[:, None, :]) * n[:, None, :]).sum(2).mean(1) / dt
        cells = u.shape[0]
        centres = (np.arange(cells) + 0.5) / cells
        velocity = [RegularGridInterpolator((centres, centres), u[:, :, c], bounds_error=False,
                                            fill_value=None)(p[:, [1, 0]]) for c in range(2)]
        u_n = velocity[0] * n[:, 0] + velocity[1] * n[:, 1]
        used = np.abs(u_n) > np.abs(u_n).max() / 3
        if used.sum() > 0:
            ratios.append((moved[used] * u_n[used]).sum() / (u_n[used] ** 2).sum())
    if not ratios:
        raise SystemExit("interface_speed: no step with a moving surface of that region")
    print(f"region {args.region}: surface normal speed / fluid normal speed: median "
          f"{np.median(ratios):.4f}, mean {np.mean(ratios):.4f} over {len(ratios)} steps")


if __name__ == "__main__":
    main()
