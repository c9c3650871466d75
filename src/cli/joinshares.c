/* joinshares: the shares of a run's joins (joinshares.h). */
#include "joinshares.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "taxis/sim.h"

void taxis_join_shares_add(struct taxis_join_shares *s, const struct taxis_join *j, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        s->joins++;
        s->from_other += j[k].from_structure >= 0;
        for (int q = 0; q < 4; q++) s->first[q] += (j[k].first >> q) & 1;
    }
}

/* joins.csv's columns: from_structure is the 4th, the four flags the 9th
 * to 12th (output.c writes them so). */
enum { COL_FROM = 3, COL_FIRST = 8, NCOLS = 12 };

int taxis_join_shares_read(struct taxis_join_shares *s, const char *path, long max_bytes)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[1024];
    long at = 0;
    int header = 1;
    while ((max_bytes < 0 || at < max_bytes) && fgets(line, sizeof line, f)) {
        at += (long)strlen(line);
        if (header || (max_bytes >= 0 && at > max_bytes) || !strchr(line, '\n')) {
            header = 0;
            continue; /* the header, or a row past the bytes counted */
        }
        long v[NCOLS];
        int c = 0;
        for (char *p = line; p && c < NCOLS; c++) {
            v[c] = strtol(p, NULL, 10);
            p = strchr(p, ',');
            if (p) p++;
        }
        if (c < NCOLS) continue;
        s->joins++;
        s->from_other += v[COL_FROM] >= 0;
        for (int q = 0; q < 4; q++) s->first[q] += v[COL_FIRST + q] != 0;
    }
    fclose(f);
    return 0;
}

double taxis_join_share(const struct taxis_join_shares *s, int k)
{
    return s->joins ? (double)s->first[k] / (double)s->joins : NAN;
}
