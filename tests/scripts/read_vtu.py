#!/usr/bin/python3
"""Read rbcsph output back with VTK's own XML readers and dump what VTK saw, one item a line.

Run it with Debian's /usr/bin/python3 (package python3-vtk9). Used by tests/unit/test_vtk_output.cpp,
which compares the dump with what it wrote.

    read_vtu.py FILE.vtu   -> the unstructured grid: points, point arrays, field data, cells
    read_vtu.py FILE.vtp   -> the polydata: points, point arrays, lines
    read_vtu.py FILE.pvd   -> the collection (parsed as XML; VTK has no reader for it outside
                              ParaView), then every listed dataset read with the XML reader

Output lines (values in full precision, repr of Python floats/ints):
    points N x0 y0 z0 x1 ...
    array NAME TYPE NCOMP NTUPLES v0 v1 ...
    field NAME TYPE NCOMP NTUPLES v0 ...
    cells N type0 type1 ...            (unstructured grid: VTK cell types)
    line NPTS id0 id1 ...              (polydata: one per polyline)
    dataset TIMESTEP FILE NPOINTS      (collection)
Exit status: 0 read, 2 usage, 3 VTK missing, 4 VTK reported an error or the file is unreadable.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_STRING
    from vtkmodules.vtkCommonCore import vtkCommand, vtkIdList
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
except ImportError as e:
    print(f"read_vtu.py: VTK for Python is missing ({e}); install Debian's python3-vtk9 "
          "(the README's test command installs it) and run with /usr/bin/python3", file=sys.stderr)
    sys.exit(3)


def read(reader_cls, path):
    """Read `path` with a VTK XML reader; any VTK error or warning is a failure."""
    reader = reader_cls()
    messages = []

    @calldata_type(VTK_STRING)
    def on_message(_obj, event, text):
        messages.append(f"{event}: {str(text).strip()}")

    reader.AddObserver(vtkCommand.ErrorEvent, on_message)
    reader.AddObserver(vtkCommand.WarningEvent, on_message)
    reader.SetFileName(str(path))
    if not reader.CanReadFile(str(path)):
        fail(f"{path}: VTK's {reader_cls.__name__} cannot read this file")
    reader.Update()
    if messages:
        fail(f"{path}: VTK reported: {'; '.join(messages)}")
    return reader.GetOutput()


def fail(msg):
    print(f"read_vtu.py: {msg}", file=sys.stderr)
    sys.exit(4)


def values(arr):
    n, c = arr.GetNumberOfTuples(), arr.GetNumberOfComponents()
    integer = arr.GetDataTypeAsString() not in ("float", "double")
    out = []
    for i in range(n):
        for k in range(c):
            v = arr.GetComponent(i, k)
            out.append(repr(int(v)) if integer else repr(v))
    # Int64 values above 2^53 would lose digits through GetComponent (a double): use GetValue.
    if arr.GetDataTypeAsString() in ("long long", "vtkIdType", "long") and c == 1:
        out = [repr(arr.GetValue(i)) for i in range(n)]
    return out


def dump_arrays(kind, data):
    for j in range(data.GetNumberOfArrays()):
        a = data.GetAbstractArray(j)
        print(kind, a.GetName(), a.GetDataTypeAsString().replace(" ", "_"), a.GetNumberOfComponents(),
              a.GetNumberOfTuples(), *values(a))


def dump_points(ds):
    pts = ds.GetPoints()
    n = ds.GetNumberOfPoints()
    coords = []
    for i in range(n):
        coords.extend(repr(c) for c in pts.GetPoint(i))
    print("points", n, *coords)


def dump_vtu(path):
    ug = read(vtkXMLUnstructuredGridReader, path)
    dump_points(ug)
    dump_arrays("array", ug.GetPointData())
    dump_arrays("field", ug.GetFieldData())
    print("cells", ug.GetNumberOfCells(), *(ug.GetCellType(i) for i in range(ug.GetNumberOfCells())))
    return ug


def dump_vtp(path):
    pd = read(vtkXMLPolyDataReader, path)
    dump_points(pd)
    dump_arrays("array", pd.GetPointData())
    lines = pd.GetLines()
    lines.InitTraversal()
    ids = vtkIdList()
    while lines.GetNextCell(ids):
        print("line", ids.GetNumberOfIds(), *(ids.GetId(k) for k in range(ids.GetNumberOfIds())))


def dump_pvd(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        fail(f"{path}: not well-formed XML: {e}")
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(f"{path}: expected <VTKFile type=\"Collection\">")
    coll = root.find("Collection")
    if coll is None:
        fail(f"{path}: no <Collection> element")
    for ds in coll.findall("DataSet"):
        f = ds.get("file")
        t = ds.get("timestep")
        if f is None or t is None:
            fail(f"{path}: DataSet without file or timestep")
        target = path.parent / f
        if not target.is_file():
            fail(f"{path}: listed file {f} does not exist")
        ug = read(vtkXMLUnstructuredGridReader, target)
        print("dataset", repr(float(t)), f, ug.GetNumberOfPoints())


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    path = Path(sys.argv[1])
    if not path.is_file():
        fail(f"{path}: no such file")
    ext = path.suffix
    if ext == ".vtu":
        dump_vtu(path)
    elif ext == ".vtp":
        dump_vtp(path)
    elif ext == ".pvd":
        dump_pvd(path)
    else:
        print(f"read_vtu.py: unknown extension {ext}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
