/* joinshares: how the joins of a run went (joins.csv, docs/OUTPUT.md): how
 * many, and the shares of them whose structure was the closest, youngest,
 * least dense and smallest the agent perceived -- the paper's proximity-,
 * fashion- and economic-paths counted. For the run's summary and a
 * sweep's results.csv. */
#ifndef TAXIS_JOINSHARES_H
#define TAXIS_JOINSHARES_H

#include <stddef.h>

struct taxis_join;

struct taxis_join_shares {
    long joins, from_other; /* rows; those from another structure */
    long first[4];          /* closest, youngest, least dense, smallest */
};

/* Count n joins in. */
void taxis_join_shares_add(struct taxis_join_shares *s, const struct taxis_join *j, size_t n);
/* Count the rows of the joins.csv at path, its first max_bytes bytes
 * (< 0: all). Returns 0, or -1 when it cannot be read (s then counts what
 * was read). */
int taxis_join_shares_read(struct taxis_join_shares *s, const char *path, long max_bytes);
/* The share of the joins whose structure ranked first by kind k (0..3),
 * NaN with no join. */
double taxis_join_share(const struct taxis_join_shares *s, int k);

#endif
