"""examples/paraview_state.py on a densa run, under ParaView (pvpython) with an X display:
it exits 0 and writes a state file and a screenshot that is not blank; the state, loaded
back, draws the touching pairs only (as densa render does), colours them by force_magnitude
with densa render's colour map (the same colours, pale for weak forces, dark for strong ones:
render/colormap.cpp) on a fixed range, and draws a colour bar whose title and tick labels
contrast with the background.

    pvpython state_script_test.py PVPYTHON RUN_DIR examples/paraview_state.py
        render/colormap.cpp WORK_DIR

Exits 1 naming every failure.
"""

import os
import re
import subprocess
import sys

import numpy
from paraview import servermanager
from paraview.simple import (FindSource, GetActiveView, GetColorTransferFunction, GetScalarBar,
                             GetSources, LoadState)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

failures = []
SIZE = [640, 480]


def check(condition, message):
    if not condition:
        failures.append(message)


def densa_control_points(colormap_cpp):
    """The control points of render/colormap.cpp's table, weak force first, as 0..1 RGB."""
    with open(colormap_cpp, encoding="utf-8") as f:
        text = f.read()
    block = text.split("control_points", 1)[1].split("}};", 1)[0]
    points = [[int(h, 16) / 255.0 for h in m]
              for m in re.findall(r"\{0x([0-9a-fA-F]{2}), 0x([0-9a-fA-F]{2}), "
                                  r"0x([0-9a-fA-F]{2})\}", block)]
    if len(points) < 2:
        raise SystemExit(colormap_cpp + ": no control_points table")
    return points


def densa_colour(points, t):
    """densa render's colour at t = force / cap in [0, 1]: linear between the control points."""
    x = min(max(t, 0.0), 1.0) * (len(points) - 1)
    k = min(int(x), len(points) - 2)
    w = x - k
    return [(1.0 - w) * a + w * b for a, b in zip(points[k], points[k + 1])]


def luminance(rgb):
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    pixels = vtk_to_numpy(scalars).reshape(height, width, scalars.GetNumberOfComponents())
    return pixels[:, :, :3].astype(float) / 255.0


def main():
    pvpython, run_dir, script, colormap_cpp, work = sys.argv[1:6]
    os.makedirs(work, exist_ok=True)
    state = os.path.join(work, "densa.pvsm")
    screenshot = os.path.join(work, "screenshot.png")
    for f in (state, screenshot):
        if os.path.exists(f):
            os.remove(f)

    # As a user runs it.
    # A small picture: software rendering of translucent spheres costs time by the pixel.
    done = subprocess.run([pvpython, script, run_dir, "--state", state, "--screenshot",
                           screenshot, "--size", "{}x{}".format(*SIZE)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          check=False)
    check(done.returncode == 0,
          "{} exited with {}:\n{}".format(script, done.returncode, done.stdout))
    if done.returncode != 0:
        return

    check(os.path.getsize(state) > 0, state + " is empty")
    pixels = read_png(screenshot)
    height, width = pixels.shape[:2]
    check([width, height] == SIZE, "screenshot is {}x{}, not {}x{}".format(width, height, *SIZE))
    grey = pixels.mean(axis=2)
    # A blank picture (the background alone) has no variance; the particles, tubes, box and
    # colour bar cover a good part of it.
    check(grey.var() > 1e-3, "screenshot variance {:.3g}: blank".format(grey.var()))
    background = numpy.median(pixels.reshape(-1, 3), axis=0)
    drawn = (numpy.abs(pixels - background).max(axis=2) > 0.1).mean()
    check(drawn > 0.05, "only {:.1%} of the screenshot differs from the background".format(
        drawn))

    # The state file, loaded into this pvpython process, holds what the script set up.
    LoadState(state, DataDirectory=run_dir, OnlyUseFilesInDataDirectory=True)
    names = sorted(k[0] for k in GetSources())
    for reader in ("particles.pvd", "contacts.pvd", "box.pvd"):
        check(reader in names, "the state has no {} (sources {})".format(reader, names))
    # The tubes are the touching pairs alone (the test run also writes lubrication-only pairs).
    lines = FindSource("contact lines")
    check(lines is not None, "the state has no 'contact lines'")
    if lines is not None:
        lines.UpdatePipeline(max(FindSource("contacts.pvd").TimestepValues))
        data = servermanager.Fetch(lines)
        flags = data.GetCellData().GetArray("lubrication_only")
        check(data.GetNumberOfCells() > 0, "no contact lines at the last frame")
        check(flags is not None and flags.GetRange()[1] == 0.0,
              "the contact tubes include lubrication-only pairs")
    view = GetActiveView()
    lut = GetColorTransferFunction("force_magnitude")
    check(lut.AutomaticRescaleRangeMode == "Never", "the force range rescales with the data")
    rgb_points = list(lut.RGBPoints)
    low, high = rgb_points[0], rgb_points[-4]
    check((low, high) == (0.0, 0.5), "force range {}..{}, densa render's is 0..0.5".format(
        low, high))
    points = densa_control_points(colormap_cpp)
    ctf = lut.GetClientSideObject()

    def paraview_colour(force):
        rgb = [0.0, 0.0, 0.0]
        ctf.GetColor(force, rgb)
        return rgb

    for k in range(11):
        t = k / 10.0
        paraview_rgb = paraview_colour(low + t * (high - low))
        densa_rgb = densa_colour(points, t)
        check(max(abs(a - b) for a, b in zip(paraview_rgb, densa_rgb)) < 0.02,
              "|F_c| = {:.2f}: ParaView colours it {}, densa render {}".format(
                  t * high, [round(c, 3) for c in paraview_rgb],
                  [round(c, 3) for c in densa_rgb]))
    check(luminance(paraview_colour(low)) > luminance(paraview_colour(high)) + 0.5,
          "weak forces are not the pale end of the colour map")

    bar = GetScalarBar(lut, view)
    check(bar.Visibility == 1, "no colour bar")
    check(bar.DrawTickLabels == 1, "the colour bar has no tick labels")
    check(bar.AddRangeLabels == 1, "the colour bar does not label its ends")
    back = list(view.Background)
    for name in ("LabelColor", "TitleColor"):
        colour = list(getattr(bar, name))
        check(abs(luminance(colour) - luminance(back)) > 0.5,
              "colour bar {} {} does not contrast with the background {}".format(
                  name, colour, back))


if __name__ == "__main__":
    main()
    for message in failures:
        print("FAIL: " + message)
    if failures:
        sys.exit(1)
    print("state script: state file, screenshot and colour map as densa render's")
