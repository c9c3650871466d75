/* vtk: a dump in VTK's XML formats, for ParaView, OVITO and VisIt
 * (docs/OUTPUT.md), written by taxis itself: binary data appended raw
 * after the XML (header_type UInt64, the machine's byte order), every
 * file under NAME.part until complete.
 *
 *   particles/NNNNNN.vtu   an UnstructuredGrid: one point an agent at
 *                          (x, y, 0), the dump's columns as point data (id,
 *                          x, y, u, h, vx, vy, ax, ay, state, structure);
 *                          cells: first one VTK_VERTEX an agent (so that
 *                          every agent is drawn), then one VTK_LINE a link
 *                          (i, j), with cell data `weight` (the link's
 *                          weight; 0 on the agents' vertices) and `link`
 *                          (1 on links, 0 on vertices: threshold on it)
 *   signal/NNNNNN.vti      an ImageData of P x P cells spanning the domain
 *                          [-a, a]^2, the signal as cell data `signal`
 *   structures/NNNNNN.vtp  (detection on) a PolyData of the structures'
 *                          centroids, one vertex each, with point data id,
 *                          members, area, mean_weight, max_weight, birth_step
 *   particles.pvd, signal.pvd, structures.pvd
 *                          the time collections: every dump from step 0
 *                          to this one, time = step * dt
 */
#ifndef TAXIS_VTK_H
#define TAXIS_VTK_H

#include <stddef.h>

struct taxis_sim;

/* The VTK files of the sim's last step into dir, and the collections
 * listing every dump up to it (one every dump_every steps from 0).
 * Returns 0, or -1 with err. */
int taxis_vtk_dump(const char *dir, const struct taxis_sim *sim, long dump_every, char *err, size_t errlen);

#endif
