#!/usr/bin/python3
"""Check the VTK output of an mpmcd run.

Usage:
  /usr/bin/python3 tests/python/check_vtk_output.py DIR [--particles N]
      [--particle-arrays a,b,c] [--grid-arrays x,y] [--outline-bodies K]

Reads DIR with VTK's own XML readers and checks that
  * DIR/particles.pvd exists, lists at least one dataset, every listed file
    exists (with every piece of a .pvtu) and the timesteps increase;
  * the last particles dataset has exactly N points (N = 0 or no --particles:
    not counted), carries every named point-data array, and no array (nor
    the point coordinates) holds a NaN;
  * DIR/grid.pvd likewise, its last dataset having at least one point and
    the named arrays;
  * with --outline-bodies K: the last DIR/outlines-NNNNN.vtu (highest
    number) has K distinct values in its point array body_id and at least
    3 points for each of them.

Prints one line per check in a fixed, path- and time-free form, e.g.
  particles: datasets ok
  particles: points = 100
  particles: array velocity ok (3 components)
and 'ok' at the end (exit 0), or stops at the first failed check with
'FAILED: ...' (exit 1).
"""

import argparse
import glob
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def parse_pvd(directory, name):
    """[(timestep, file path)] of DIR/name, in file order, after checking it."""
    path = os.path.join(directory, name)
    check(os.path.isfile(path), "%s does not exist" % name)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise Failure("%s is not valid XML: %s" % (name, e))
    check(root.tag == "VTKFile" and root.get("type") == "Collection",
          "%s is not a VTK Collection file" % name)
    datasets = root.findall("./Collection/DataSet")
    check(len(datasets) > 0, "%s lists no dataset" % name)
    entries = []
    previous = None
    for k, ds in enumerate(datasets):
        file_attr = ds.get("file")
        check(file_attr, "%s: dataset %d has no file attribute" % (name, k))
        try:
            t = float(ds.get("timestep", ""))
        except ValueError:
            raise Failure("%s: dataset %s has no numeric timestep"
                          % (name, file_attr))
        check(not math.isnan(t), "%s: dataset %s has timestep NaN"
              % (name, file_attr))
        if previous is not None:
            check(t > previous, "%s: timestep %r of %s does not increase "
                  "(previous %r)" % (name, t, file_attr, previous))
        previous = t
        file_path = os.path.join(os.path.dirname(path), file_attr)
        check(os.path.isfile(file_path), "%s: listed file %s does not exist"
              % (name, file_attr))
        if file_path.endswith(".pvtu"):
            pvtu_pieces(file_path, file_attr)
        entries.append((t, file_path))
    return entries


def pvtu_pieces(path, shown):
    """The Source of every Piece of a .pvtu, after checking each exists."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise Failure("%s is not valid XML: %s" % (shown, e))
    pieces = root.findall("./PUnstructuredGrid/Piece")
    check(len(pieces) > 0, "%s lists no piece" % shown)
    sources = []
    for piece in pieces:
        source = piece.get("Source")
        check(source, "%s: piece without Source" % shown)
        check(os.path.isfile(os.path.join(os.path.dirname(path), source)),
              "%s: piece %s does not exist" % (shown, source))
        sources.append(source)
    return sources


# VTK reports errors through its output window and, in VTK 9, also prints
# them to stderr through vtkLogger with timestamps.  Collect them instead, so
# that a read error becomes a FAILED line and the output stays diff-able.
_vtk_messages = vtk.vtkStringOutputWindow()
vtk.vtkOutputWindow.SetInstance(_vtk_messages)
if hasattr(vtk, "vtkLogger"):
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)


def _read(reader, path, shown):
    """Run reader on path; fail if it reported any error."""
    errors = []

    def on_error(obj, event):
        errors.append(event)

    reader.AddObserver("ErrorEvent", on_error)
    reader.GetExecutive().AddObserver("ErrorEvent", on_error)
    before = len(_vtk_messages.GetOutput() or "")
    reader.SetFileName(path)
    reader.Update()
    new_messages = (_vtk_messages.GetOutput() or "")[before:]
    grid = reader.GetOutput()
    check(not errors and "ERROR" not in new_messages and grid is not None,
          "%s could not be read by %s" % (shown, reader.GetClassName()))
    return grid


def read_grid(path, shown):
    """vtkUnstructuredGrid from a .vtu or .pvtu file; fails on reader errors.

    A .pvtu's pieces are also read one by one, and the whole must have as
    many points as its pieces together.
    """
    if path.endswith(".vtu"):
        return _read(vtk.vtkXMLUnstructuredGridReader(), path, shown)
    check(path.endswith(".pvtu"), "%s: not a .vtu or .pvtu file" % shown)
    piece_points = 0
    for source in pvtu_pieces(path, shown):
        piece = _read(vtk.vtkXMLUnstructuredGridReader(),
                      os.path.join(os.path.dirname(path), source), source)
        piece_points += piece.GetNumberOfPoints()
    grid = _read(vtk.vtkXMLPUnstructuredGridReader(), path, shown)
    check(grid.GetNumberOfPoints() == piece_points,
          "%s: %d points, but its pieces have %d"
          % (shown, grid.GetNumberOfPoints(), piece_points))
    return grid


def array_has_nan(array):
    values = vtk_to_numpy(array)
    return values.dtype.kind == "f" and bool(np.isnan(values).any())


def check_no_nan(grid, label):
    points = grid.GetPoints()
    if points is not None and points.GetNumberOfPoints() > 0:
        check(not array_has_nan(points.GetData()),
              "%s: NaN in point coordinates" % label)
    for kind, data in (("point", grid.GetPointData()),
                       ("cell", grid.GetCellData())):
        for i in range(data.GetNumberOfArrays()):
            array = data.GetArray(i)  # None for non-numeric arrays
            if array is None:
                continue
            check(not array_has_nan(array), "%s: NaN in %s array %s"
                  % (label, kind, array.GetName()))


def check_arrays(grid, names, label):
    data = grid.GetPointData()
    for name in names:
        array = data.GetArray(name)
        check(array is not None, "%s: no point array %s" % (label, name))
        check(array.GetNumberOfTuples() == grid.GetNumberOfPoints(),
              "%s: array %s has %d tuples for %d points"
              % (label, name, array.GetNumberOfTuples(),
                 grid.GetNumberOfPoints()))
        n = array.GetNumberOfComponents()
        print("%s: array %s ok (%d component%s)"
              % (label, name, n, "" if n == 1 else "s"))


def check_collection(directory, label, arrays, n_points):
    """Check DIR/label.pvd and its last dataset."""
    entries = parse_pvd(directory, label + ".pvd")
    print("%s: datasets ok" % label)
    _, last = entries[-1]
    grid = read_grid(last, os.path.relpath(last, directory))
    count = grid.GetNumberOfPoints()
    if n_points is None:
        check(count > 0, "%s: last dataset has no points" % label)
        print("%s: points ok" % label)
    elif n_points > 0:
        check(count == n_points, "%s: points = %d, expected %d"
              % (label, count, n_points))
        print("%s: points = %d" % (label, count))
    else:
        print("%s: points not counted" % label)
    check_arrays(grid, arrays, label)
    check_no_nan(grid, label)
    print("%s: no NaN" % label)


def check_outlines(directory, bodies):
    label = "outlines"
    numbered = []
    for path in glob.glob(os.path.join(directory, "outlines-*.vtu")):
        m = re.match(r"outlines-(\d+)\.vtu$", os.path.basename(path))
        if m:
            numbered.append((int(m.group(1)), path))
    check(numbered, "no outlines-NNNNN.vtu file")
    _, last = max(numbered)
    grid = read_grid(last, os.path.basename(last))
    body_id = grid.GetPointData().GetArray("body_id")
    check(body_id is not None, "%s: no point array body_id" % label)
    check(body_id.GetNumberOfComponents() == 1,
          "%s: body_id has %d components" % (label,
                                             body_id.GetNumberOfComponents()))
    ids = vtk_to_numpy(body_id)
    check(ids.size == grid.GetNumberOfPoints(),
          "%s: body_id has %d values for %d points"
          % (label, ids.size, grid.GetNumberOfPoints()))
    values, counts = np.unique(ids, return_counts=True)
    check(values.size == bodies, "%s: %d distinct body_id values, expected %d"
          % (label, values.size, bodies))
    print("%s: bodies = %d" % (label, values.size))
    few = [(v, c) for v, c in zip(values, counts) if c < 3]
    check(not few, "%s: body %s has %d point(s), expected at least 3"
          % ((label,) + (few[0] if few else (0, 0))))
    print("%s: at least 3 points per body" % label)
    check_no_nan(grid, label)
    print("%s: no NaN" % label)


def comma_list(text):
    return [s.strip() for s in text.split(",") if s.strip()]


def main():
    p = argparse.ArgumentParser(description="Check an mpmcd run's VTK output.")
    p.add_argument("directory", metavar="DIR", help="the run's output directory")
    p.add_argument("--particles", type=int, default=0, metavar="N",
                   help="number of particles expected (0: do not count)")
    p.add_argument("--particle-arrays", type=comma_list, default=[],
                   metavar="a,b,c", help="point arrays the particles must have")
    p.add_argument("--grid-arrays", type=comma_list, default=[],
                   metavar="x,y", help="point arrays the grid must have")
    p.add_argument("--outline-bodies", type=int, default=None, metavar="K",
                   help="number of distinct body_id values in the outlines")
    args = p.parse_args()
    check_arg = args.particles >= 0 and (args.outline_bodies is None
                                         or args.outline_bodies >= 0)
    if not check_arg:
        p.error("--particles and --outline-bodies must not be negative")

    try:
        check(os.path.isdir(args.directory), "output directory does not exist")
        check_collection(args.directory, "particles", args.particle_arrays,
                         args.particles)
        check_collection(args.directory, "grid", args.grid_arrays, None)
        if args.outline_bodies is not None:
            check_outlines(args.directory, args.outline_bodies)
    except Failure as e:
        sys.stdout.flush()
        print("FAILED: %s" % e)
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
