"""Open a densa run directory in ParaView: particles as spheres of their true size, the
contact network as tubes coloured by |force|, and the sheared periodic box.

    pvpython examples/paraview_state.py RUN_DIR                  # writes RUN_DIR/densa.pvsm
    pvpython examples/paraview_state.py RUN_DIR --screenshot a.png [--size 1600x1200]
    pvpython examples/paraview_state.py RUN_DIR --interact       # keep a window open

then File > Load State... > RUN_DIR/densa.pvsm in the ParaView GUI (choose "Search files
under specified directory" if the run directory has moved). The script can also be run from
the GUI (View > Python Shell > Run Script); it then uses the current directory, or the
directory in the DENSA_RUN_DIR environment variable.

Written against the paraview.simple API of ParaView 5.11 (Debian 12's), which the test
tests/paraview/state_script_test.py runs. See docs/paraview.md.
"""

import argparse
import os
import sys

from paraview.simple import (ColorBy, ExtractSurface, GetActiveViewOrCreate,
                             GetAnimationScene, GetColorTransferFunction,
                             GetOpacityTransferFunction, GetScalarBar, Glyph, Interact,
                             PVDReader, Render, SaveScreenshot, SaveState, Show, Threshold,
                             Tube)

# Colour range of the contact force magnitude, in simulation force units: densa render's
# default scale (its --cap).
FORCE_RANGE = (0.0, 0.5)

# The colours of `densa render`'s force scale (render/colormap.cpp): matplotlib's inferno
# reversed, its palest end trimmed, from pale yellow at |F_c| = 0 to near-black at the top of
# the range, linear in RGB between these equally spaced points. ParaView's own "Inferno" preset
# runs the other way (black for weak forces) and to a paler yellow.
FORCE_COLOURS = ["#f7d13d", "#fb9b06", "#ed6925", "#cf4446", "#a52c60", "#781c6d",
                 "#4a0c6b", "#1b0c41", "#000004"]

# Text (colour bar labels, title) and box edges: dark on the white background. ParaView's
# default text colour is white, which on a white background hides the colour bar's labels.
FOREGROUND = [0.1, 0.1, 0.1]


def image_size(text):
    """--size WxH: two whole numbers of pixels, 16 to 16384 each (densa render's limits)."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError("expected WxH, e.g. 1600x1200, not " + repr(text))
    if not (16 <= width <= 16384 and 16 <= height <= 16384):
        raise argparse.ArgumentTypeError("W and H must be from 16 to 16384: " + repr(text))
    return [width, height]


def parse_arguments():
    argv = [a for a in getattr(sys, "argv", [])[1:] if a]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", nargs="?",
                        default=os.environ.get("DENSA_RUN_DIR", os.getcwd()),
                        help="directory holding particles.pvd, contacts.pvd, box.pvd")
    parser.add_argument("--state", default=None,
                        help="state file to write (default RUN_DIR/densa.pvsm; '' for none)")
    parser.add_argument("--screenshot", default=None, help="PNG of the last time step")
    parser.add_argument("--size", type=image_size, default=[1600, 1200],
                        help="screenshot size WxH in pixels (default 1600x1200, as densa render)")
    parser.add_argument("--interact", action="store_true",
                        help="keep an interactive render window open (pvpython only)")
    parser.add_argument("--tube-radius", type=float, default=None,
                        help="contact tube radius (default 0.15 x the smallest particle radius)")
    return parser.parse_args(argv)


def open_collection(run_dir, name):
    path = os.path.join(run_dir, name + ".pvd")
    if not os.path.exists(path):
        return None
    return PVDReader(registrationName=name + ".pvd", FileName=path)


def show_particles(particles, view):
    """Spheres of the particles' own size: ParaView's Glyph defaults to a subset of the
    points and spheres of radius 0.5 whatever the data, so set both explicitly."""
    glyph = Glyph(registrationName="particle spheres", Input=particles, GlyphType="Sphere")
    glyph.OrientationArray = ["POINTS", "No orientation array"]
    glyph.ScaleArray = ["POINTS", "diameter"]  # unit-diameter sphere x diameter = the particle
    glyph.ScaleFactor = 1.0
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.Radius = 0.5
    glyph.GlyphType.ThetaResolution = 16
    glyph.GlyphType.PhiResolution = 12
    display = Show(glyph, view)
    ColorBy(display, ("POINTS", "type"))
    type_lut = GetColorTransferFunction("type")
    type_lut.ApplyPreset("Cool to Warm", True)
    type_lut.RescaleTransferFunction(0.0, 1.0)
    display.Opacity = 0.35  # see the force chains through the particles
    return glyph, display


def smallest_radius(particles):
    particles.UpdatePipeline()
    info = particles.PointData["radius"] if "radius" in particles.PointData.keys() else None
    if info is None:
        return 1.0
    low = info.GetRange()[0]
    return low if low > 0.0 else 1.0


def show_contacts(contacts, view, radius):
    # Touching pairs only, as densa render draws them: a run with
    # output.vtk_lubrication_pairs = true also writes the lubrication-only pairs.
    contacts.UpdatePipeline()
    if "lubrication_only" in contacts.CellData.keys():
        touching = Threshold(registrationName="touching pairs", Input=contacts)
        touching.Scalars = ["CELLS", "lubrication_only"]
        # After Scalars, which resets the range to the array's.
        touching.ThresholdMethod = "Between"
        touching.LowerThreshold = 0.0
        touching.UpperThreshold = 0.0
        contacts = touching
    # Tube takes polygonal data only; Extract Surface turns the .vtu's line cells (and their
    # cell data) into polydata lines.
    lines = ExtractSurface(registrationName="contact lines", Input=contacts)
    tube = Tube(registrationName="contact tubes", Input=lines)
    tube.Radius = radius
    tube.NumberofSides = 8
    tube.Capping = 1
    tube.VaryRadius = "Off"  # constant radius; the colour carries |force|
    display = Show(tube, view)
    ColorBy(display, ("CELLS", "force_magnitude"))
    lut = GetColorTransferFunction("force_magnitude")
    lut.AutomaticRescaleRangeMode = "Never"  # same colours at every time step
    lut.ColorSpace = "RGB"
    lut.RGBPoints = force_colour_points(*FORCE_RANGE)
    GetOpacityTransferFunction("force_magnitude").RescaleTransferFunction(*FORCE_RANGE)
    display.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "contact force"
    bar.ComponentTitle = ""
    bar.TitleColor = FOREGROUND
    bar.LabelColor = FOREGROUND
    bar.DrawTickLabels = 1
    bar.DrawTickMarks = 1
    bar.AddRangeLabels = 1
    bar.RangeLabelFormat = "%.1f"
    return tube, display


def force_colour_points(low, high):
    """ParaView's RGBPoints (x, r, g, b, ...) for FORCE_COLOURS spread over [low, high]."""
    points = []
    last = len(FORCE_COLOURS) - 1
    for k, colour in enumerate(FORCE_COLOURS):
        rgb = [int(colour[c:c + 2], 16) / 255.0 for c in (1, 3, 5)]
        points += [low + (high - low) * k / last] + rgb
    return points


def show_box(box, view):
    """The sheared cell as its edges. 'Outline' would draw the axis-aligned bounding box of
    the parallelepiped, not the cell, so use the wireframe of the hexahedron."""
    display = Show(box, view)
    display.SetRepresentationType("Wireframe")
    # Solid colour: no array ("ColorBy(display, None)" raises "invalid association string
    # 'NONE'" in ParaView 5.11).
    display.ColorArrayName = ["POINTS", ""]
    display.AmbientColor = FOREGROUND
    display.DiffuseColor = FOREGROUND
    display.LineWidth = 2.0
    return display


def main():
    args = parse_arguments()
    run_dir = os.path.abspath(args.run_dir)
    particles = open_collection(run_dir, "particles")
    contacts = open_collection(run_dir, "contacts")
    box = open_collection(run_dir, "box")
    if particles is None and contacts is None:
        raise SystemExit("no particles.pvd or contacts.pvd in " + run_dir +
                         " (was output.vtk_every > 0?)")

    view = GetActiveViewOrCreate("RenderView")
    view.Background = [1.0, 1.0, 1.0]
    try:  # ParaView >= 5.10: the palette background overrides Background unless told not to
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1
    view.OrientationAxesLabelColor = FOREGROUND

    radius = 1.0
    if particles is not None:
        show_particles(particles, view)
        radius = smallest_radius(particles)
    if contacts is not None:
        show_contacts(contacts, view, args.tube_radius or 0.15 * radius)
    if box is not None:
        show_box(box, view)

    # Time = strain (the .pvd timestep); start at the last frame.
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.GoToLast()
    # x the flow, y the gradient, looking along -z in parallel projection, as densa render's xy
    # view and the paper's figures. The direction is set outright: the camera properties read
    # back after a ResetCamera are not the camera's until the next render.
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [0.0, 0.0, 1.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    if args.screenshot:
        view.ViewSize = args.size  # text at its own size, not scaled up with the picture
    view.ResetCamera()
    Render(view)

    state = args.state if args.state is not None else os.path.join(run_dir, "densa.pvsm")
    if state:
        SaveState(state)
        print("state written to " + state)
    if args.screenshot:
        SaveScreenshot(args.screenshot, view, ImageResolution=args.size)
        print("screenshot written to " + args.screenshot)
    if args.interact:
        Interact(view)


if __name__ == "__main__":
    main()
