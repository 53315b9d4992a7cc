"""ParaView (pvpython) reads a densa run's three .pvd series as docs/paraview.md describes them:
every array the document names, with its type and number of components, and nothing it does
not name; the field data of every file; one time step per frame at the strain of the frame.

    pvpython read_series_test.py RUN_DIR docs/paraview.md

RUN_DIR is a run of tests/paraview/small_run.toml (lubrication-only pairs written, so that
contacts carry `lubrication_only`). Exits 1 naming every difference.
"""

import json
import os
import re
import sys
import xml.etree.ElementTree as ElementTree

from paraview import servermanager
from paraview.simple import PVDReader

# docs/paraview.md's type names, as (integer?, bytes) of the array ParaView reads.
DOC_TYPES = {"Int32": (True, 4), "Int64": (True, 8), "Float64": (False, 8)}
VTK_FLOAT, VTK_DOUBLE = 10, 11
VTK_LINE, VTK_VERTEX, VTK_HEXAHEDRON = 3, 1, 12

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def documented_arrays(doc_text, heading):
    """{name: (type, components)} from the table under the heading that starts with
    `heading`; the field-data table has no components column (1)."""
    section = doc_text.split("\n## " + heading, 1)
    if len(section) != 2:
        raise SystemExit("docs/paraview.md has no section '## " + heading + "'")
    body = section[1].split("\n## ", 1)[0]
    arrays = {}
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`"):
            continue
        components = int(cells[2]) if cells[2].isdigit() else 1
        for name in re.findall(r"`([^`]+)`", cells[0]):
            arrays[name] = (cells[1], components)
    if not arrays:
        raise SystemExit("docs/paraview.md: no arrays under '## " + heading + "'")
    return arrays


def pvd_timesteps(path):
    root = ElementTree.parse(path).getroot()
    return [float(d.get("timestep")) for d in root.iter("DataSet")]


def check_arrays(label, data, expected):
    """data: a vtkDataSetAttributes or vtkFieldData; expected: {name: (type, components)}."""
    found = {data.GetArrayName(k) for k in range(data.GetNumberOfArrays())}
    check(found == set(expected),
          "{}: ParaView reads {} but docs/paraview.md names {} (missing {}, undocumented {})"
          .format(label, sorted(found), sorted(expected), sorted(set(expected) - found),
                  sorted(found - set(expected))))
    for name, (doc_type, components) in expected.items():
        array = data.GetAbstractArray(name)
        if array is None:
            continue
        integral = array.GetDataType() not in (VTK_FLOAT, VTK_DOUBLE)
        check((integral, array.GetDataTypeSize()) == DOC_TYPES[doc_type],
              "{} {}: {} ({} bytes), documented {}".format(
                  label, name, array.GetDataTypeAsString(), array.GetDataTypeSize(), doc_type))
        check(array.GetNumberOfComponents() == components,
              "{} {}: {} components, documented {}".format(
                  label, name, array.GetNumberOfComponents(), components))


def field_value(data, name):
    array = data.GetFieldData().GetArray(name)
    return array.GetValue(0) if array is not None and array.GetNumberOfTuples() > 0 else None


def main():
    run_dir, doc_path = sys.argv[1], sys.argv[2]
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    field = documented_arrays(doc, "Field data")
    expected = {
        "particles": documented_arrays(doc, "Particles (point data"),
        "contacts": documented_arrays(doc, "Contacts (cell data"),
    }
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        n = json.load(f)["config"]["system"]["n"]

    strains = None
    for series in ("particles", "contacts", "box"):
        path = os.path.join(run_dir, series + ".pvd")
        reader = PVDReader(FileName=path)
        times = list(reader.TimestepValues)
        written = pvd_timesteps(path)
        check(len(written) >= 3, "{}: {} frames, the test run writes 3".format(path, len(written)))
        check(times == written, "{}: ParaView's time steps {} are not the file's {}".format(
            path, times, written))
        if strains is None:
            strains = written
        check(written == strains, "{}: time steps {} differ from particles.pvd's {}".format(
            path, written, strains))
        for t in times:
            reader.UpdatePipeline(t)
            data = servermanager.Fetch(reader)
            label = "{} at strain {}".format(series, t)
            check_arrays(label + " field data", data.GetFieldData(), field)
            for name in ("TimeValue", "Strain"):
                value = field_value(data, name)
                check(value is not None and abs(value - t) <= 1e-9 * (1.0 + abs(t)),
                      "{}: {} = {}, not the time step".format(label, name, value))
            cell_types = {data.GetCellType(c) for c in range(data.GetNumberOfCells())}
            if series == "particles":
                check(data.GetNumberOfPoints() == n,
                      "{}: {} points for {} particles".format(label, data.GetNumberOfPoints(), n))
                check(cell_types == {VTK_VERTEX}, "{}: cell types {}".format(label, cell_types))
                check_arrays(label + " point data", data.GetPointData(), expected[series])
            elif series == "contacts":
                check(data.GetNumberOfCells() > 0, label + ": no contact cells")
                check(cell_types <= {VTK_LINE}, "{}: cell types {}".format(label, cell_types))
                check_arrays(label + " cell data", data.GetCellData(), expected[series])
                check(data.GetPointData().GetNumberOfArrays() == 0,
                      label + ": point data, documented none")
            else:
                check(data.GetNumberOfCells() == 1 and cell_types == {VTK_HEXAHEDRON},
                      "{}: {} cells of types {}, documented one hexahedron".format(
                          label, data.GetNumberOfCells(), cell_types))
    check(strains == sorted(strains) and len(set(strains)) == len(strains),
          "time steps {} are not increasing".format(strains))

    for message in failures:
        print("FAIL: " + message)
    if failures:
        sys.exit(1)
    print("read {} frames of particles, contacts and box (strain {} .. {}), every array "
          "of docs/paraview.md".format(len(strains), strains[0], strains[-1]))


if __name__ == "__main__":
    main()
