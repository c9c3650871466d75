/* sim_create: a simulation made from a scene (taxis/sim.h's
 * taxis_sim_create). The model takes only its parameters and the agents'
 * places; reading agents.init_file and keeping the scene for
 * taxis_sim_scene happen here, a layer above it. */
#ifndef TAXIS_SIM_CREATE_H
#define TAXIS_SIM_CREATE_H

#include <stddef.h>

struct taxis_scene;
struct taxis_sim;

/* Give sim a copy of *s, its parameters those sim runs (agents.count as
 * placed), for taxis_sim_scene, and the run's options the step follows
 * (the groups are counted at every dump). Returns 0, or -1 with err (out of memory;
 * errno ENOMEM). */
int taxis_sim_attach_scene(struct taxis_sim *sim, const struct taxis_scene *s, char *err, size_t errlen);

#endif
