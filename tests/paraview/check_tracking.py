# Opens particles.xmf and surfaces.xmf in ParaView (issue 4): what a user loads to see the
# MLSLS particles and the regions' surfaces. Checks the arrays, the time steps, unit normals,
# and, at t = 0, that the particles and surface segments of bubble 1 lie on its circle.
import math
import sys

from paraview import servermanager
from paraview.simple import MergeBlocks, XDMFReader

directory = sys.argv[1]
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


h = 1.0 / 48
centre, radius = (0.32, 0.32), 0.15  # bubble 1 of the default scene

particles = XDMFReader(FileNames=[directory + "/particles.xmf"])
particles.UpdatePipeline()
names = sorted(particles.PointData.keys())
check(names == ["normal", "region"], "particle arrays %s" % names)
times = list(particles.TimestepValues)
check(len(times) == 4 and times[0] == 0.0, "particles: 4 time steps from t = 0: %s" % times)
particles.UpdatePipeline(times[0])
data = servermanager.Fetch(particles)
points, region, normal = data.GetPoints(), data.GetPointData().GetArray("region"), \
    data.GetPointData().GetArray("normal")
count = data.GetNumberOfPoints()
check(count > 1000, "%d particles at t = 0" % count)
worst_unit, worst_off, on_bubble = 0.0, 0.0, 0
for p in range(count):
    n = normal.GetTuple3(p)
    worst_unit = max(worst_unit, abs(math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2) - 1.0))
    if region.GetValue(p) == 1:
        x = points.GetPoint(p)
        worst_off = max(worst_off, abs(math.hypot(x[0] - centre[0], x[1] - centre[1]) - radius))
        on_bubble += 1
check(worst_unit < 1e-12, "normals are unit vectors (worst |n| - 1 = %.2e)" % worst_unit)
# Seeded on the bilinear interpolant of the exact level set: off the circle by O(h^2 / r).
check(on_bubble > 100 and worst_off < 0.05 * h,
      "%d particles of bubble 1, worst distance to its circle %.2e h" % (on_bubble, worst_off / h))

surfaces = XDMFReader(FileNames=[directory + "/surfaces.xmf"])
surfaces.UpdatePipeline()
names = sorted(surfaces.CellData.keys())
check(names == ["phase", "region"], "surface arrays %s" % names)
times = list(surfaces.TimestepValues)
check(len(times) == 4 and times[0] == 0.0, "surfaces: 4 time steps from t = 0: %s" % times)
merged = MergeBlocks(Input=surfaces)  # the reader gives one block per output piece
merged.UpdatePipeline(times[0])
data = servermanager.Fetch(merged)
region = data.GetCellData().GetArray("region")
length = 0.0
for c in range(data.GetNumberOfCells()):
    if region.GetValue(c) != 1:
        continue
    ids = data.GetCell(c).GetPointIds()
    a, b = data.GetPoint(ids.GetId(0)), data.GetPoint(ids.GetId(1))
    length += math.hypot(b[0] - a[0], b[1] - a[1])
# Marching squares on a D/h = 14.4 circle: chords, within 1% of 2 pi r.
exact = 2 * math.pi * radius
check(abs(length / exact - 1.0) < 0.01, "bubble 1's surface length %.5f, 2 pi r %.5f" % (length, exact))
sys.exit(1 if failures else 0)
