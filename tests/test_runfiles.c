/* test_runfiles DIR [--every]: every file and folder in the run folder
 * DIR is a row of the run folder's table (src/io/runfiles.h), of the
 * right kind (a folder row a folder, a file row a regular file), at the
 * right place; with --every, each row but a resume's leftover has a file
 * there, so that the run exercised every writer the table names. Prints
 * each entry that is not in the table ("not in the table: PATH"); exit 1
 * if any. tests/runfiles_test.sh runs it on a run of every format. */
#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "io/runfiles.h"

static int seen[TAXIS_RUNFILE_COUNT];

static int is_folder(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_file(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The entries of folder `path`, the run folder (in: TOP) or one of its
 * folders: the number not in the table. */
static int walk(const char *path, enum taxis_runfile_id in)
{
    DIR *d = opendir(path);
    if (!d) {
        printf("cannot read %s\n", path);
        return 1;
    }
    int bad = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char sub[4096];
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        int temp = 0;
        const int k = taxis_runfile_match(in, e->d_name, &temp);
        const int folder = k >= 0 && taxis_runfiles[k].kind == TAXIS_RUNFILE_FOLDER;
        if (k < 0 || temp || (folder ? !is_folder(sub) : !is_file(sub))) {
            printf("not in the table: %s%s\n", sub, temp ? " (a temporary name left)" : "");
            bad++;
            continue;
        }
        seen[k] = 1;
        if (folder) bad += walk(sub, (enum taxis_runfile_id)k);
    }
    closedir(d);
    return bad;
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3 || (argc == 3 && strcmp(argv[2], "--every"))) {
        fprintf(stderr, "usage: test_runfiles DIR [--every]\n");
        return 2;
    }
    int bad = walk(argv[1], TAXIS_RUNFILE_TOP);
    for (int k = 0; argc == 3 && k < TAXIS_RUNFILE_COUNT; k++) {
        if (seen[k] || taxis_runfiles[k].resume == TAXIS_RESUME_REMOVES) continue;
        char name[256];
        taxis_runfile_name(name, sizeof name, (enum taxis_runfile_id)k, 0);
        printf("no file of the row %s (written by %s) in %s\n", name, taxis_runfiles[k].written_by, argv[1]);
        bad++;
    }
    if (bad) printf("%d entries wrong\n", bad);
    return bad ? 1 : 0;
}
