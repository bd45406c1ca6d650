# Opens fields.xmf in ParaView and checks what a user would see: the arrays, the time steps,
# the bounds, and known values (region index and level set at the first bubble's centre).
import math
import sys

from paraview import servermanager
from paraview.simple import XDMFReader

path = sys.argv[1] + "/fields.xmf"
reader = XDMFReader(FileNames=[path])
reader.UpdatePipeline()
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


names = sorted(reader.CellData.keys())
check(names == ["chi", "density", "phi", "pressure", "velocity"], "arrays %s" % names)
times = list(reader.TimestepValues)
check(len(times) == 4 and times[0] == 0.0, "4 time steps, first at t = 0: %s" % times)
bounds = reader.GetDataInformation().GetBounds()
h = 1.0 / 48
expected = (0.0, 1.0, 0.0, 1.0, 0.0, h)
check(all(abs(a - b) < 1e-12 for a, b in zip(bounds, expected)), "bounds %s" % (bounds,))

reader.UpdatePipeline(times[0])
data = servermanager.Fetch(reader)
check(data.GetNumberOfCells() == 48 * 48, "%d cells" % data.GetNumberOfCells())
chi = data.GetCellData().GetArray("chi")
phi = data.GetCellData().GetArray("phi")
# Bubble 1: centre (0.32, 0.32), radius 0.15. Cell (15, 15) has its centre at 15.5 h.
i = j = 15
cell = j * 48 + i
x = y = (15.5) * h
check(chi.GetValue(cell) == 1.0, "chi at the first bubble's centre = %g" % chi.GetValue(cell))
exact_phi = math.hypot(x - 0.32, y - 0.32) - 0.15
check(abs(phi.GetValue(cell) - exact_phi) < 1e-12,
      "phi there %.15g, exact %.15g" % (phi.GetValue(cell), exact_phi))
check(chi.GetRange() == (0.0, 4.0), "chi range %s" % (chi.GetRange(),))
sys.exit(1 if failures else 0)
