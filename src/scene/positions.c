/* positions: the x,y columns of a CSV file of agents' positions
 * (agents.init_file), read with every line and number checked. */
#include "positions.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/safefile.h"
#include "model/util.h"

/* A CSV cell: white space and one pair of double quotes around it off. */
static char *csv_cell(char *s)
{
    s = taxis_trim(s);
    size_t l = strlen(s);
    if (l >= 2 && s[0] == '"' && s[l - 1] == '"') {
        s[l - 1] = 0;
        s = taxis_trim(s + 1);
    }
    return s;
}

/* The next field of a CSV row at *p: cut at the next comma (an empty field
 * stays a field: "1,,2" is three), *p moved past it, NULL past the last. */
static char *next_field(char **p)
{
    char *f = *p;
    if (!f) return NULL;
    char *comma = strchr(f, ',');
    if (comma) {
        *comma = 0;
        *p = comma + 1;
    } else {
        *p = NULL;
    }
    return f;
}

int taxis_positions_header(char *line, int *cx, int *cy)
{
    int col = 0;
    char *rest = line;
    *cx = *cy = -1;
    for (char *tok; (tok = next_field(&rest)); col++) {
        char *t = csv_cell(tok);
        if (!strcmp(t, "x")) *cx = col;
        if (!strcmp(t, "y")) *cy = col;
    }
    return *cx < 0 || *cy < 0 ? -1 : 0;
}

long taxis_read_positions(const char *path, double **px, double **py, char *err, size_t errlen)
{
    FILE *f = taxis_fopen_regular(path);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, taxis_open_why(errno));
        return -1;
    }
    char *line = NULL; /* rows of any length (getline) */
    size_t linecap = 0;
    int cx = -1, cy = -1;
    size_t count = 0, cap = 0;
    long lineno = 0;
    double *x = NULL, *y = NULL;
    if (getline(&line, &linecap, f) < 0) {
        snprintf(err, errlen, "%s:1: empty file, expected a header with x,y columns", path);
        goto fail;
    }
    lineno = 1;
    if (taxis_positions_header(line, &cx, &cy) != 0) {
        snprintf(err, errlen, "%s:1: header has no x and y columns", path);
        goto fail;
    }
    while (getline(&line, &linecap, f) >= 0) {
        lineno++;
        char *t = taxis_trim(line);
        if (!*t) continue;
        double vx = NAN, vy = NAN;
        int col = 0, seen = 0;
        char *rest = t;
        for (char *tok; (tok = next_field(&rest)); col++) {
            if (col != cx && col != cy) continue;
            char *end;
            char *v = csv_cell(tok);
            const char *what = col == cx ? "x" : "y";
            if (!*v) {
                snprintf(err, errlen, "%s:%ld: %s: empty field", path, lineno, what);
                goto fail;
            }
            double d = strtod(v, &end);
            if (end == v || *end || !isfinite(d)) {
                snprintf(err, errlen, "%s:%ld: %s: not a finite number: '%.64s'", path, lineno, what, v);
                goto fail;
            }
            if (col == cx) vx = d;
            else vy = d;
            seen++;
        }
        if (seen < 2) {
            snprintf(err, errlen, "%s:%ld: missing x or y value", path, lineno);
            goto fail;
        }
        size_t had = cap;
        if (taxis_grow((void **)&x, &cap, count + 1, sizeof *x)) goto oom;
        if (cap != had) {
            double *ny = taxis_realloc2(y, cap, sizeof *y); /* fits: taxis_grow checked cap * 8 */
            if (!ny) goto oom;
            y = ny;
        }
        x[count] = vx;
        y[count] = vy;
        count++;
    }
    if (ferror(f)) {
        snprintf(err, errlen, "%s: read error: %s", path, strerror(errno));
        goto fail;
    }
    if (count > LONG_MAX) goto oom;
    fclose(f);
    free(line);
    if (!x) { /* a header and no rows */
        x = malloc(sizeof *x);
        y = malloc(sizeof *y);
        if (!x || !y) {
            free(x);
            free(y);
            snprintf(err, errlen, "%s: out of memory", path);
            return -1;
        }
    }
    *px = x;
    *py = y;
    return (long)count;
oom:
    snprintf(err, errlen, "%s: out of memory", path);
fail:
    fclose(f);
    free(line);
    free(x);
    free(y);
    return -1;
}
