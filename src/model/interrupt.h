/* interrupt: the caller's flag that stops a long step part-way
 * (taxis_sim_set_interrupt). The core only reads it: whoever sets it (the
 * command's signal handler, another thread of an embedding program) is no
 * concern of the core's. A poll is one relaxed load -- the flag carries no
 * data, only "stop" -- so the long loops can afford one every agent or
 * every block of agents. */
#ifndef TAXIS_INTERRUPT_H
#define TAXIS_INTERRUPT_H

#include <stdatomic.h>

static inline int taxis_interrupted(const atomic_int *flag)
{
    return flag && atomic_load_explicit(flag, memory_order_relaxed) != 0;
}

#endif
