#!/usr/bin/env python3
"""Damping and frequency of the inviscid mode-2 drop from a run's energy.csv.

The kinetic energy peaks twice a period; the peaks are located by a parabola through the
three samples around each local maximum, the damping rate is the slope of log(peak) against
time (per second, positive for decay), omega is 2 pi / (2 x mean spacing of the peaks),
compared with Lamb's for mode 2:
  2D: omega^2 = 6 gamma / ((rho_l + rho_g) R^3)
  3D: omega^2 = 24 gamma / ((3 rho_l + 2 rho_g) R^3)
Defaults are those of inputs/validation/oscillating_drop_{2d,3d}.opts.
  scripts/mode2_energy.py RUN/energy.csv [--dim 3] [--end 0.5] [--radius 0.1] ...
"""
import argparse
import math

import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("energy_csv")
parser.add_argument("--dim", type=int, default=2, choices=(2, 3))
parser.add_argument("--end", type=float, default=float("inf"), help="last time read, s")
parser.add_argument("--radius", type=float, default=0.1)
parser.add_argument("--surface_tension", type=float, default=1.0)
parser.add_argument("--liquid_density", type=float, default=1.0)
parser.add_argument("--gas_density", type=float, default=1e-3)
a = parser.parse_args()

if a.dim == 2:
    lamb = math.sqrt(6 * a.surface_tension / ((a.liquid_density + a.gas_density) * a.radius**3))
else:
    lamb = math.sqrt(24 * a.surface_tension /
                     ((3 * a.liquid_density + 2 * a.gas_density) * a.radius**3))
data = np.genfromtxt(a.energy_csv, delimiter=",", names=True)
t, k = data["time"], data["kinetic"]
half = math.pi / lamb  # half a period: the spacing of the kinetic-energy peaks
peaks = []
for i in range(1, len(t) - 1):
    if t[i] > a.end:
        break
    window = (t >= t[i] - 0.4 * half) & (t <= t[i] + 0.4 * half)
    if k[i] != k[window].max() or t[i] - 0.4 * half <= 0:
        continue
    t0, t1, t2 = t[i - 1:i + 2]
    k0, k1, k2 = k[i - 1:i + 2]
    d01, d12 = (k1 - k0) / (t1 - t0), (k2 - k1) / (t2 - t1)
    c = (d12 - d01) / (t2 - t0)
    if c < 0:
        b = d01 - c * (t0 + t1)
        at = min(max(-b / (2 * c), t0), t2)
        peaks.append((at, k1 + d01 * (at - t1) + c * (at - t0) * (at - t1)))
    else:
        peaks.append((t1, k1))
if len(peaks) < 3:
    raise SystemExit(f"{a.energy_csv}: {len(peaks)} kinetic-energy peaks, need 3")
times = np.array([p[0] for p in peaks])
rate = -np.polyfit(times, np.log([p[1] for p in peaks]), 1)[0]
omega = 2 * math.pi / (2 * np.mean(np.diff(times)))
print(f"{a.energy_csv}: {len(peaks)} peaks to t = {times[-1]:.4f} s, damping {rate:.3f} /s, "
      f"omega {omega:.3f} against Lamb's {lamb:.3f} ({100 * (omega / lamb - 1):+.2f}%), "
      f"total energy {data['total'][0]:.5e} -> {data['total'][-1]:.5e}")
