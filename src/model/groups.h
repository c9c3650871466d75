/* groups: taxis's own count of density groups, the check every run carries
 * of its detector (docs/MODEL.md section 6, docs/OUTPUT.md): the
 * friends-of-friends components of the agents' positions, and the adjusted
 * Rand index between two partitions (internal). */
#ifndef TAXIS_GROUPS_H
#define TAXIS_GROUPS_H

#include <stddef.h>
#include <stdint.h>

struct taxis_neighbours;

/* The scratch of a count for n agents (taxis_groups_free); NULL out of memory. */
struct taxis_groups *taxis_groups_create(size_t n);
void taxis_groups_free(struct taxis_groups *g);

/* Friends-of-friends on the positions the grid nb was last built on: two
 * agents closer than b (<= b; minimum image on a periodic domain) are
 * friends, a group is a connected component of friends of at least
 * min_members agents. Serial, so the same for any thread count. Returns
 * the number of groups; label[i] (agent ids, n entries, the caller's) is
 * agent i's group, 0 .. count - 1 in the order of the groups' first agent
 * by rank, or -1 outside any group. */
long taxis_groups_fof(struct taxis_groups *g, const struct taxis_neighbours *nb, double b, int min_members,
                      int *label);

/* The two ways taxis_groups_fof chooses between, the same labels (for the
 * tests). _pairs, the readable one: each pair of agents in the 3 x 3 cells
 * at least b wide about each agent is tested once (O(N) agents, but O(N)
 * tests an agent where a cell holds many). _cells: on cells at most
 * b / sqrt(2) wide, any two agents of a cell are friends, so a cell starts
 * as one component, and two cells within reach merge at their first pair
 * of friends and are not looked at once they share a component; -1 where
 * no level's cells fit (b below the finest grid's cells, or so near the
 * domain's width that the cells within reach of one would repeat). */
long taxis_groups_fof_pairs(struct taxis_groups *g, const struct taxis_neighbours *nb, double b,
                            int min_members, int *label);
long taxis_groups_fof_cells(struct taxis_groups *g, const struct taxis_neighbours *nb, double b,
                            int min_members, int *label);

/* The adjusted Rand index (Hubert and Arabie) between the partitions of n
 * items a and b, labels >= 0 naming a part and -1 a singleton of its own:
 * (index - expected) / (max - expected) with index = sum C(n_ij, 2) over
 * the contingency table, max = (sum C(a_i, 2) + sum C(b_j, 2)) / 2 and
 * expected = sum C(a_i, 2) sum C(b_j, 2) / C(n, 2); 1 when max = expected
 * (e.g. both all singletons). ka, kb bound the labels (a[i] < ka, b[i] <
 * kb). Returns NAN out of memory. */
double taxis_adjusted_rand(size_t n, const int *a, int ka, const int *b, int kb);

#endif
