"""paraview_picture.py RUN_DIR OUT.png [STEP]: a picture of a taxis run made
by ParaView without a display (pvbatch --force-offscreen-rendering): the
signal grid of signal.pvd under the agents of particles.pvd coloured by
structure, and the links as lines coloured by weight, at STEP (default: the
last dump). The picture in docs/paraview.md was made with it."""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetDisplayProperties, Hide, PVDReader, ResetCamera,
                             SaveScreenshot, Show, Threshold)

run, out = sys.argv[1], sys.argv[2]
particles = PVDReader(FileName=os.path.join(run, "particles.pvd"))
signal = PVDReader(FileName=os.path.join(run, "signal.pvd"))
times = particles.TimestepValues
times = [float(x) for x in times] if hasattr(times, "__len__") else [float(times)]
t = times[-1] if len(sys.argv) < 4 else times[[round(x, 12) for x in times].index(
    round(float(sys.argv[3]), 12))]

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 900]
view.ViewTime = t
view.OrientationAxesVisibility = 0
view.Background = [0.08, 0.08, 0.1]
try:                              # ParaView 5.10 on: the palette wins otherwise
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

sd = Show(signal, view)
sd.Representation = "Surface"
ColorBy(sd, ("CELLS", "signal"))
sl = GetColorTransferFunction("signal")
sl.ApplyPreset("Viridis (matplotlib)", True)
sl.UseLogScale = 1

links = Threshold(Input=particles)
links.Scalars = ["CELLS", "link"]
try:
    links.LowerThreshold, links.UpperThreshold = 0.5, 1.5
except AttributeError:            # ParaView before 5.10
    links.ThresholdRange = [0.5, 1.5]
ld = Show(links, view)
ColorBy(ld, ("CELLS", "weight"))
GetColorTransferFunction("weight").ApplyPreset("Grayscale", True)
ld.LineWidth = 1.0

pd = Show(particles, view)
pd.Representation = "Points"
pd.PointSize = 2
ColorBy(pd, ("POINTS", "structure"))
GetColorTransferFunction("structure").ApplyPreset("Rainbow Uniform", True)

ResetCamera(view)
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.52 * (signal.GetDataInformation().GetBounds()[1] -
                                   signal.GetDataInformation().GetBounds()[0])
SaveScreenshot(out, view, ImageResolution=[900, 900])
print(f"paraview_picture: {out} at time {t}")
