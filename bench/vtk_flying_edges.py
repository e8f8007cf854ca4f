#!/usr/bin/python3
"""VTK's vtkFlyingEdges3D on an NRRD volume: the peer chiaro's isosurfaces are compared and
timed against (Debian's python3-vtk9, VTK 9.1).

  bench/vtk_flying_edges.py FILE.nrrd VALUE [--threads N] [--repeats N]

Prints one JSON line: triangles, area (vtkMassProperties), best and median milliseconds of
the filter alone (the volume is in memory before the clock starts), the SMP backend and
thread count. VTK 9.1's NRRD reader cannot read gzip data, so the file is read here (the
fields chiaro writes and the usual ones of a 3-D scalar NRRD) and handed to VTK through
NumPy without a copy.
"""
import argparse, gzip, json, sys, time
import numpy as np
import vtkmodules.all as vtk
from vtkmodules.util import numpy_support

TYPES = {"float": "<f4", "double": "<f8", "uchar": "u1", "uint8": "u1", "short": "<i2",
         "int16": "<i2", "ushort": "<u2", "uint16": "<u2", "int": "<i4", "int32": "<i4"}


def read_nrrd(path):
    data = open(path, "rb").read()
    end = data.index(b"\n\n")
    fields = {}
    for line in data[:end].decode().splitlines()[1:]:
        if line.startswith("#") or ": " not in line:
            continue
        k, v = line.split(": ", 1)
        fields[k.strip().lower()] = v.strip()
    sizes = [int(s) for s in fields["sizes"].split()]
    dtype = np.dtype(TYPES[fields["type"].lower()])
    if fields.get("endian", "little") == "big":
        dtype = dtype.newbyteorder(">")
    payload = data[end + 2:]
    if fields["encoding"] in ("gz", "gzip"):
        payload = gzip.decompress(payload)
    values = np.frombuffer(payload, dtype=dtype).astype(np.float32)
    spacing, origin = [1.0, 1.0, 1.0], [0.0, 0.0, 0.0]
    if "space directions" in fields:
        vecs = [[float(x) for x in v.strip("()").split(",")]
                for v in fields["space directions"].split()]
        spacing = [np.linalg.norm(v) for v in vecs]  # axis-aligned grids only
    if "space origin" in fields:
        origin = [float(x) for x in fields["space origin"].strip("()").split(",")]
    return sizes, values, spacing, origin


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("value", type=float)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=1)
    a = ap.parse_args()
    sizes, values, spacing, origin = read_nrrd(a.file)
    image = vtk.vtkImageData()
    image.SetDimensions(*sizes)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    array = numpy_support.numpy_to_vtk(values, deep=False)
    array.SetName("scalars")
    image.GetPointData().SetScalars(array)
    if a.threads:
        vtk.vtkSMPTools.Initialize(a.threads)
    times = []
    out = None
    for _ in range(max(1, a.repeats)):
        f = vtk.vtkFlyingEdges3D()
        f.SetInputData(image)
        f.SetValue(0, a.value)
        f.ComputeNormalsOn()  # as chiaro's default: gradient normals
        f.ComputeScalarsOff()
        t = time.perf_counter()
        f.Update()
        # The previous output is released here, after the clock. Released before Update
        # (with its filter), this VM's page faults on the memory glibc then hands back cost
        # VTK 4x (135 ms instead of 33 at 256^3): best-of-N should be the warm case, as it
        # is for chiaro's in-process repeats.
        out = f.GetOutput()
        times.append((time.perf_counter() - t) * 1000)
    mass = vtk.vtkMassProperties()
    mass.SetInputData(out)
    mass.Update()
    times.sort()
    print(json.dumps({"triangles": out.GetNumberOfCells(), "vertices": out.GetNumberOfPoints(),
                      "area": mass.GetSurfaceArea(), "best_ms": times[0],
                      "median_ms": times[len(times) // 2],
                      "backend": vtk.vtkSMPTools.GetBackend(),
                      "threads": vtk.vtkSMPTools.GetEstimatedNumberOfThreads()}))


if __name__ == "__main__":
    sys.exit(main())
