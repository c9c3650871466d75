/* test_scene_doc: docs/SCENE.md says what taxis enforces. Every key of
 * the key table has one row in SCENE.md's tables and every row is a key;
 * a row's default is the table's; a bounded key's range cell holds its
 * bounds as an error message says them ("1..8192", "[0, 1]", "(0, 64]");
 * every key has a doc line in the table, and taxis_scene_key_doc says the
 * same bounds.
 *
 *   test_scene_doc docs/SCENE.md */
#include "scene/scene_keys.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* Text without backticks, quotes, brackets and spaces: "`[a, b]`" -> "a,b". */
static void squeeze(const char *in, char *out, size_t n)
{
    size_t k = 0;
    for (; *in && k + 1 < n; in++)
        if (!strchr("`\"[] ", *in)) out[k++] = *in;
    out[k] = '\0';
}

/* The cells of a table row "| a | b | c |" (pipes escaped as \| stay in
 * a cell), into cell[] (at most max); returns their number. */
static int cells(char *line, char **cell, int max)
{
    int n = 0;
    char *p = strchr(line, '|');
    while (p && n < max) {
        char *q = p + 1;
        while (*q && !(*q == '|' && q[-1] != '\\')) q++;
        if (!*q) break;
        *q = '\0';
        char *c = p + 1;
        while (*c == ' ') c++;
        for (char *e = c + strlen(c); e > c && e[-1] == ' ';) *--e = '\0';
        cell[n++] = c;
        p = q;
    }
    return n;
}

int main(int argc, char **argv)
{
    if (argc != 2) return fprintf(stderr, "usage: test_scene_doc SCENE.md\n"), 2;
    FILE *f = fopen(argv[1], "r");
    if (!f) return perror(argv[1]), 2;
    int rows[TAXIS_SCENE_NKEYS] = { 0 };
    char line[8192];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *c[8];
        if (strncmp(line, "| `", 3) != 0) continue;
        int n = cells(line, c, 8);
        if (n != 5) continue; /* the key tables: key, type, default, range, meaning */
        char key[128];
        squeeze(c[0], key, sizeof key);
        int i = taxis_scene_key_index(key);
        CHECKF(i >= 0, "%s:%d: %s is no key of the table", argv[1], lineno, key);
        if (i < 0) continue;
        rows[i]++;
        const struct taxis_key *k = &taxis_scene_keys[i];
        char def[512], want[512];
        squeeze(c[2], def, sizeof def);
        squeeze(k->def, want, sizeof want);
        if (i > 0) /* (name's default is the file's name, said in words) */
            CHECKF(!strcmp(def, want), "%s:%d: %s: default %s, the table's %s", argv[1], lineno, key, c[2],
                   k->def);
        if (k->lo_kind) {
            char b[96];
            int integer = k->type == K_LONG || k->type == K_INT || k->type == K_ULONG || k->type == K_STEPS;
            const char *bound = taxis_scene_bound_text(k, integer, b, sizeof b);
            if (!strncmp(bound, "in ", 3)) bound += 3;
            CHECKF(strstr(c[3], bound) != NULL, "%s:%d: %s: range '%s' does not say the enforced %s", argv[1],
                   lineno, key, c[3], bound);
            CHECKF(strstr(taxis_scene_key_doc(i), bound) != NULL, "%s: doc '%s' does not say %s", key,
                   taxis_scene_key_doc(i), bound);
        }
    }
    fclose(f);
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        CHECKF(k->doc && *k->doc && !strchr(k->doc, '\n'), "%s: no one-line doc in scene_keys.c", k->name);
    }
    for (int i = 0; i < taxis_scene_nkeys; i++)
        CHECKF(rows[i] == 1, "%s: %d rows in %s (one wanted)", taxis_scene_keys[i].name, rows[i], argv[1]);
    if (check_failures) {
        fprintf(stderr, "test_scene_doc: %d failed\n", check_failures);
        return 1;
    }
    printf("test_scene_doc: all %d keys agree with %s\n", taxis_scene_nkeys, argv[1]);
    return 0;
}
