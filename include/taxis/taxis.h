/* taxis: every public header of libtaxis's model, for programs that embed
 * it (examples/embed.c). taxis/scene.h (parameters, loading), taxis/sim.h
 * (a run: its state, read through accessors, and its step), taxis/detect.h
 * (structures), taxis/kernel.h (the SPH kernels), taxis/snapshot.h (a
 * frame's copy of the state), taxis/output.h and taxis/vtk.h (the data
 * files), taxis/checkpoint.h (saving and resuming a run). The drawing and
 * media parts (taxis/render.h, taxis/image.h, taxis/video.h) exist in the
 * full build only (pkg-config's taxis.pc says which: Requires.private names
 * osmesa when they do), and are included one by one. */
#ifndef TAXIS_TAXIS_H
#define TAXIS_TAXIS_H

#include "taxis/checkpoint.h"
#include "taxis/detect.h"
#include "taxis/kernel.h"
#include "taxis/output.h"
#include "taxis/scene.h"
#include "taxis/sim.h"
#include "taxis/snapshot.h"
#include "taxis/vtk.h"

#endif
