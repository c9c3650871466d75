/* taxis: every public header of libtaxis's model, for programs that embed
 * it (examples/embed.c): taxis/status.h (what functions return),
 * taxis/scene.h (parameters by dotted key), taxis/sim.h (a run: its step,
 * its state read through accessors), taxis/detect.h (structures),
 * taxis/checkpoint.h (saving and resuming a run). Drawing a simulation,
 * taxis/render.h, exists in the full build only (pkg-config's taxis.pc
 * says which: Requires.private names osmesa when it does), and is
 * included on its own. */
#ifndef TAXIS_TAXIS_H
#define TAXIS_TAXIS_H

#include "taxis/checkpoint.h"
#include "taxis/detect.h"
#include "taxis/scene.h"
#include "taxis/sim.h"
#include "taxis/status.h"

#endif
