"""ctest io_xdmf_paraview (only where pvpython is installed): ParaView's two XDMF readers open the
sample run's particles.xdmf as a time series of particle clouds.

Usage: pvpython check_xdmf_paraview.py XDMF_FILE --times T... --points N...
"""
import argparse
import sys

from paraview import simple

parser = argparse.ArgumentParser()
parser.add_argument("xmf")
parser.add_argument("--times", type=float, nargs="+", required=True)
parser.add_argument("--points", type=int, nargs="+", required=True)
args = parser.parse_args()

failures = []
readers = {"XDMFReader": lambda: simple.XDMFReader(FileNames=[args.xmf]),
           "Xdmf3ReaderS": lambda: simple.Xdmf3ReaderS(FileName=[args.xmf])}
for name, make in readers.items():
    reader = make()
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues or [])
    if times != args.times:
        failures.append(f"{name}: times {times}, expected {args.times}")
        continue
    for time, points in zip(args.times, args.points):
        reader.UpdatePipeline(time)
        info = reader.GetDataInformation()
        arrays = sorted(reader.PointData.keys())
        if (info.GetNumberOfPoints(), info.GetNumberOfCells()) != (points, points):
            failures.append(f"{name} t={time}: {info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells,"
                            f" expected {points} of each")
        if arrays != ["id", "omega", "radius", "velocity"]:
            failures.append(f"{name} t={time}: point arrays {arrays}")
    print(f"{name}: {len(times)} time steps read")

for failure in failures:
    print(f"FAIL: {failure}")
sys.exit(1 if failures else 0)
