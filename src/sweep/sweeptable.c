/* sweeptable: a run's row (from its series.csv), its status file (YAML,
 * libyaml reads it back) and results.csv. */
#include "sweeptable.h"

#include <yaml.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/safefile.h"
#include "io/runfiles.h"
#include "run/joinshares.h"

static const char *const status_names[] = { "pending", "ok", "failed", "interrupted" };

const char *taxis_run_status_name(enum taxis_run_status s) { return status_names[s]; }

void taxis_sweep_row_clear(struct taxis_sweep_row *row)
{
    memset(row, 0, sizeof *row);
    row->wall_seconds = row->structures = row->active = row->max_density = NAN;
    row->signal_total = row->cfl = row->structures_mean = row->groups = row->ari = row->joins = NAN;
    for (int q = 0; q < 4; q++) row->join_first[q] = NAN;
}

/* results.csv's and the status file's names of the join figures. */
static const char *const join_names[5] = { "joins", "join_closest", "join_youngest", "join_least_dense",
                                           "join_smallest" };
static double *join_field(struct taxis_sweep_row *row, int k)
{
    return k ? &row->join_first[k - 1] : &row->joins;
}
static double join_value(const struct taxis_sweep_row *row, int k)
{
    return k ? row->join_first[k - 1] : row->joins;
}

/* ---- series.csv ------------------------------------------------------------ */

enum { C_STEP, C_STRUCT, C_ACTIVE, C_MAXD, C_SIGNAL, C_CFL, C_GROUPS, C_ARI, NCOL };
static const char *const series_cols[NCOL] = { "step",         "structures", "active", "max_density",
                                               "signal_total", "cfl",        "groups", "ari" };

void taxis_sweep_row_summarize(struct taxis_sweep_row *row, const char *rundir)
{
    char path[TAXIS_PATH_MAX + 32], line[4096];
    taxis_runfile_path(path, sizeof path, rundir, TAXIS_RUNFILE_SERIES, 0);
    FILE *f = taxis_fopen_regular(path);
    if (!f) return;
    int col[NCOL];
    for (int c = 0; c < NCOL; c++) col[c] = -1;
    if (fgets(line, sizeof line, f)) {
        int i = 0;
        for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), i++)
            for (int c = 0; c < NCOL; c++)
                if (!strcmp(tok, series_cols[c])) col[c] = i;
    }
    /* every row's structure count (for the mean over the last tenth), the
     * last row's figures */
    size_t n = 0, cap = 0;
    double *st = NULL, last[NCOL], groups = NAN, ari = NAN;
    while (col[C_STEP] >= 0 && col[C_STRUCT] >= 0 && fgets(line, sizeof line, f)) {
        double v[NCOL];
        for (int c = 0; c < NCOL; c++) v[c] = NAN;
        int i = 0;
        for (char *p = line; p && *p && *p != '\n'; i++) {
            for (int c = 0; c < NCOL; c++) /* an empty cell (groups, ari) stays NaN */
                if (col[c] == i && *p != ',' && *p != '\n' && *p != '\r') v[c] = strtod(p, NULL);
            p = strchr(p, ',');
            if (p) p++;
        }
        if (isnan(v[C_STEP])) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 1024;
            double *g = realloc(st, cap * sizeof *st);
            if (!g) break;
            st = g;
        }
        st[n++] = v[C_STRUCT];
        memcpy(last, v, sizeof last);
        if (!isnan(v[C_GROUPS])) {
            groups = v[C_GROUPS];
            ari = v[C_ARI];
        }
    }
    fclose(f);
    if (n > 0) {
        row->steps = (long)last[C_STEP];
        row->structures = last[C_STRUCT];
        row->active = last[C_ACTIVE];
        row->max_density = last[C_MAXD];
        row->signal_total = last[C_SIGNAL];
        row->cfl = last[C_CFL];
        size_t tenth = n / 10 ? n / 10 : 1;
        double sum = 0.0;
        for (size_t k = n - tenth; k < n; k++) sum += st[k];
        row->structures_mean = sum / (double)tenth;
        row->groups = groups;
        row->ari = ari;
    }
    free(st);
    struct taxis_join_shares sh = { 0 };
    taxis_runfile_path(path, sizeof path, rundir, TAXIS_RUNFILE_JOINS, 0);
    if (taxis_join_shares_read(&sh, path, -1) == 0) {
        row->joins = (double)sh.joins;
        for (int q = 0; q < 4; q++) row->join_first[q] = taxis_join_share(&sh, q);
    }
}

/* ---- status text ------------------------------------------------------------- */

static void num(char *buf, size_t len, double v)
{
    if (isnan(v)) snprintf(buf, len, ".nan");
    else snprintf(buf, len, "%.17g", v);
}

int taxis_sweep_row_format(const struct taxis_sweep_row *row, const char *name, char *buf, size_t len)
{
    char msg[2 * sizeof row->message + 8], *q = msg;
    for (const char *s = row->message; *s && q < msg + sizeof msg - 3; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            *q++ = '\\';
            *q++ = (char)c;
        } else if (c >= 0x20) *q++ = (char)c;
    }
    *q = 0;
    const double v[] = { row->wall_seconds,    row->structures,   row->active,
                         row->max_density,     row->signal_total, row->cfl,
                         row->structures_mean, row->groups,       row->ari };
    char t[9][40];
    for (int i = 0; i < 9; i++) num(t[i], sizeof t[i], v[i]);
    int w = snprintf(buf, len,
                     "run: \"%s\"\nstatus: %s\nmessage: \"%s\"\nsteps: %ld\nwall_seconds: %s\n"
                     "structures: %s\nactive: %s\nmax_density: %s\nsignal_total: %s\ncfl: %s\n"
                     "structures_mean: %s\ngroups: %s\nari: %s\nscene_hash: \"%016llx\"\nrank: %d\n",
                     name, status_names[row->status], msg, row->steps, t[0], t[1], t[2], t[3], t[4], t[5],
                     t[6], t[7], t[8], row->hash, row->rank);
    for (int k = 0; k < 5 && w >= 0 && (size_t)w < len; k++) {
        char j[40];
        num(j, sizeof j, join_value(row, k));
        int more = snprintf(buf + w, len - (size_t)w, "%s: %s\n", join_names[k], j);
        w = more < 0 ? -1 : w + more;
    }
    return w < 0 || (size_t)w >= len ? -1 : w;
}

static double parse_num(const char *s)
{
    if (!strcmp(s, ".nan")) return NAN;
    char *end;
    double v = strtod(s, &end);
    return *end ? NAN : v;
}

/* One "key: value" of a status mapping into the row. */
static void row_field(struct taxis_sweep_row *row, const char *k, const char *v, int *have)
{
    double *nums[] = { &row->wall_seconds,    &row->structures,   &row->active,
                       &row->max_density,     &row->signal_total, &row->cfl,
                       &row->structures_mean, &row->groups,       &row->ari };
    static const char *const names[] = { "wall_seconds",    "structures",   "active",
                                         "max_density",     "signal_total", "cfl",
                                         "structures_mean", "groups",       "ari" };
    for (int i = 0; i < 9; i++)
        if (!strcmp(k, names[i])) *nums[i] = parse_num(v);
    for (int j = 0; j < 5; j++)
        if (!strcmp(k, join_names[j])) *join_field(row, j) = parse_num(v);
    if (!strcmp(k, "status")) {
        for (int s = 0; s < 4; s++)
            if (!strcmp(v, status_names[s])) {
                row->status = s;
                *have |= 1;
            }
    } else if (!strcmp(k, "message")) {
        snprintf(row->message, sizeof row->message, "%s", v);
    } else if (!strcmp(k, "rank")) {
        row->rank = atoi(v);
    } else if (!strcmp(k, "steps")) {
        row->steps = strtol(v, NULL, 10);
    } else if (!strcmp(k, "scene_hash")) {
        row->hash = strtoull(v, NULL, 16);
        *have |= 2;
    }
}

int taxis_sweep_row_parse(struct taxis_sweep_row *row, const char *text, size_t len, char *err, size_t errlen)
{
    taxis_sweep_row_clear(row);
    yaml_parser_t p;
    yaml_document_t doc;
    yaml_parser_initialize(&p);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    int rc = -1, have = 0;
    if (!yaml_parser_load(&p, &doc)) {
        snprintf(err, errlen, "line %d: %s", (int)p.problem_mark.line + 1,
                 p.problem ? p.problem : "not YAML");
        yaml_parser_delete(&p);
        return -1;
    }
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    if (root && root->type == YAML_MAPPING_NODE) {
        for (yaml_node_pair_t *q = root->data.mapping.pairs.start; q < root->data.mapping.pairs.top; q++) {
            yaml_node_t *k = yaml_document_get_node(&doc, q->key),
                        *v = yaml_document_get_node(&doc, q->value);
            if (k->type == YAML_SCALAR_NODE && v->type == YAML_SCALAR_NODE)
                row_field(row, (const char *)k->data.scalar.value, (const char *)v->data.scalar.value, &have);
        }
    }
    if (have == 3) rc = 0;
    else snprintf(err, errlen, "no status or scene_hash");
    yaml_document_delete(&doc);
    yaml_parser_delete(&p);
    return rc;
}

/* ---- status files ------------------------------------------------------------- */

int taxis_sweep_status_write(const char *dir, const char *name, const struct taxis_sweep_row *row, char *err,
                             size_t errlen)
{
    char path[TAXIS_PATH_MAX + 64], text[4096];
    snprintf(path, sizeof path, "%s/status/%s.yaml", dir, name);
    int n = taxis_sweep_row_format(row, name, text, sizeof text);
    if (n < 0) {
        snprintf(err, errlen, "%s: status too long", path);
        return -1;
    }
    return taxis_write_atomic(path, text, (size_t)n, err, errlen);
}

int taxis_sweep_status_read(const char *dir, const char *name, struct taxis_sweep_row *row, char *err,
                            size_t errlen)
{
    char path[TAXIS_PATH_MAX + 64], text[4096], e[512];
    snprintf(path, sizeof path, "%s/status/%s.yaml", dir, name);
    FILE *f = taxis_fopen_regular(path);
    if (!f) {
        if (errno == ENOENT) return 0;
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    size_t n = fread(text, 1, sizeof text, f);
    fclose(f);
    if (n == sizeof text || taxis_sweep_row_parse(row, text, n, e, sizeof e)) {
        snprintf(err, errlen, "%s: not a run's status (%s)", path, n == sizeof text ? "too long" : e);
        return -1;
    }
    return 1;
}

/* ---- results.csv ---------------------------------------------------------------- */

/* A CSV field, quoted when it holds a comma, a quote or a line break. */
static void put_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void put_num(FILE *f, double v, const char *fmt)
{
    fputc(',', f);
    if (!isnan(v)) fprintf(f, fmt, v);
}

int taxis_sweep_table_write(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows,
                            const char *path, char *err, size_t errlen)
{
    char *text = NULL, name[32];
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) {
        snprintf(err, errlen, "out of memory for the table");
        return -1;
    }
    fprintf(f, "run");
    for (int k = 0; k < sw->nkeys; k++) fprintf(f, ",%s", sw->key[k].name);
    fprintf(f, ",seed,status,message,steps,wall_seconds,structures,active,max_density,"
               "signal_total,cfl,structures_mean,groups,ari,joins,join_closest,join_youngest,"
               "join_least_dense,join_smallest\n");
    for (long r = 0; r < sw->nruns; r++) {
        const struct taxis_sweep_row *row = &rows[r];
        long p = taxis_sweep_point(sw, r);
        taxis_sweep_run_name(sw, r, name, sizeof name);
        fputs(name, f);
        for (int k = 0; k < sw->nkeys; k++) {
            fputc(',', f);
            put_field(f, sw->key[k].values[taxis_sweep_value_index(sw, p, k)]);
        }
        fprintf(f, ",%lu,%s,", taxis_sweep_seed(sw, r), status_names[row->status]);
        put_field(f, row->message);
        if (row->status == TAXIS_RUN_PENDING) fprintf(f, ",");
        else fprintf(f, ",%ld", row->steps);
        put_num(f, row->wall_seconds, "%.3f");
        put_num(f, row->structures, "%.17g");
        put_num(f, row->active, "%.17g");
        put_num(f, row->max_density, "%.17g");
        put_num(f, row->signal_total, "%.17g");
        put_num(f, row->cfl, "%.17g");
        put_num(f, row->structures_mean, "%.17g");
        put_num(f, row->groups, "%.17g");
        put_num(f, row->ari, "%.17g");
        for (int k = 0; k < 5; k++) put_num(f, join_value(row, k), k ? "%.17g" : "%.0f");
        fputc('\n', f);
    }
    int bad = ferror(f);
    fclose(f);
    int rc = bad ? -1 : taxis_write_atomic(path, text, len, err, errlen);
    if (bad) snprintf(err, errlen, "out of memory for the table");
    free(text);
    return rc;
}
