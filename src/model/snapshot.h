/* snapshot: a read-only copy of what one frame shows, handed from the
 * simulation to the renderer so that drawing never touches the live state. */
#ifndef TAXIS_SNAPSHOT_H
#define TAXIS_SNAPSHOT_H

#include <stdatomic.h>
#include <stddef.h>

struct taxis_snapshot {
    long step;         /* step number after which this was taken */
    double time;       /* step * dt */
    double half_width; /* domain is [-a, a]^2 */
    int periodic;      /* 1: torus (links crossing an edge are split) */

    size_t n;       /* agents */
    double *x, *y;  /* positions, n each */
    double *u;      /* SPH density u_i */
    int *state;     /* detection state E_i (0/1), may be NULL */
    int *structure; /* structure id or -1, may be NULL */

    int patches;           /* P: the grid is P x P */
    double *signal;        /* P*P, index iy*P + ix, iy = 0 at y = -a (bottom) */
    double *density_field; /* P*P SPH density sampled at patch centres, may be NULL */

    size_t nlinks;        /* detected-structure links */
    int *link_i, *link_j; /* agent indices, n each */
    double *link_w;       /* weights P_ij */
    size_t link_cap;      /* room in the link arrays (taxis_snapshot_reserve_links) */

    /* The paths layer's trails (trails.h; none unless the simulation keeps
     * them): trail k is the points path_start[k] .. path_start[k + 1] of
     * path_x, path_y, oldest first, of an agent that joined structure
     * path_structure[k] lately. */
    size_t npaths;
    size_t *path_start; /* npaths + 1 */
    int *path_structure;
    double *path_x, *path_y;
    size_t path_cap, point_cap; /* room in those arrays (taxis_snapshot_reserve_paths) */

    int structures;      /* number of structures at this step */
    double mean_density; /* N m / (2a)^2, for colour ranges */
};

/* A snapshot with room for n agents, patches x patches patches and nlinks
 * links, every value 0 (taxis_sim_snapshot_create sizes one for a
 * simulation). The caller owns it and its arrays (taxis_snapshot_free).
 * NULL out of memory. */
struct taxis_snapshot *taxis_snapshot_create(size_t n, int patches, size_t nlinks);
/* Grow the link arrays to hold at least nlinks links, keeping the links
 * already there. Returns 0, or -1 out of memory (s is then unchanged but
 * for the arrays already grown). */
int taxis_snapshot_reserve_links(struct taxis_snapshot *s, size_t nlinks);
/* Room for npaths trails of npoints points in all, the trails already
 * there lost. Returns 0, or -1 out of memory. */
int taxis_snapshot_reserve_paths(struct taxis_snapshot *s, size_t npaths, size_t npoints);
/* from's trails into to. Returns 0, or -1 out of memory (to then holds
 * none). */
int taxis_snapshot_copy_paths(struct taxis_snapshot *to, const struct taxis_snapshot *from);
/* Free s and its arrays. NULL: nothing. */
void taxis_snapshot_free(struct taxis_snapshot *s);

/* A simulation's snapshots (made in sim.c). */
struct taxis_sim;
/* A snapshot sized for sim (model/snapshot.h), owned by the caller
 * (taxis_snapshot_free). NULL out of memory. */
struct taxis_snapshot *taxis_sim_snapshot_create(const struct taxis_sim *sim);
/* Copy the state a frame shows (positions, densities, signal, states,
 * links) into snap, made by taxis_sim_snapshot_create for this sim: the
 * renderer draws from it while the simulation steps on. The whole domain;
 * no density field (the renderer's taxis_frame_snapshot adds it and the
 * window of render.view). Returns 0, or -1 out of memory for the links. */
int taxis_sim_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap);
/* Keep each agent's last K positions and its last join from this step on
 * (trails.h), for the paths layer: the snapshots then carry the trails; a simulation that keeps them with this
 * K already (a checkpoint's) goes on with them. Changes no bit of the run.
 * 0, or -1 out of memory. */
int taxis_sim_keep_trails(struct taxis_sim *sim, int K);

/* The flag taxis_sim_set_interrupt gave sim (NULL: none), for the work
 * done on its behalf outside the step. */
const atomic_int *taxis_sim_interrupt_flag(const struct taxis_sim *sim);

#endif
