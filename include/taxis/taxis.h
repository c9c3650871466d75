/* taxis: every public header of libtaxis, for programs that embed the
 * model (examples/embed.c). The simulation: taxis/scene.h (parameters,
 * loading), taxis/sim.h (the state and its step), taxis/detect.h
 * (structures), taxis/output.h (the data files); the drawing and media
 * parts (taxis/render.h, taxis/image.h, taxis/video.h) exist in the full
 * build only (pkg-config's taxis.pc says which: Requires.private names
 * osmesa when they do). */
#ifndef TAXIS_TAXIS_H
#define TAXIS_TAXIS_H

#include "taxis/scene.h"
#include "taxis/sim.h"
#include "taxis/detect.h"
#include "taxis/output.h"
#include "taxis/snapshot.h"

#endif
