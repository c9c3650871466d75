/* positions: agents' initial positions read from a CSV file
 * (agents.init_file; a run's particles/NNNNNN.csv dump is one). */
#ifndef TAXIS_POSITIONS_H
#define TAXIS_POSITIONS_H

#include <stddef.h>

/* The x,y columns of the CSV file path (agents.init_file): *x and *y are
 * malloc'ed, the caller's to free. Returns their count, or -1 with err
 * naming the file and line. */
long taxis_read_positions(const char *path, double **x, double **y, char *err, size_t errlen);
/* The columns of x and y in a CSV header line (names may be quoted; the
 * line is cut up in place). Returns 0, or -1 when either is missing. */
int taxis_positions_header(char *line, int *cx, int *cy);

#endif
