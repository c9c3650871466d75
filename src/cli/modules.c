/* modules: opening the command's modules on first use (modules.h). */
#define _GNU_SOURCE
#include "modules.h"

#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef TAXIS_MODULE_DIR
#define TAXIS_MODULE_DIR "../lib/taxis"
#endif

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static struct {
    const char *name;
    void *handle;
    const void *table; /* its getter's table, once asked */
    char why[PATH_MAX + 256];
} opened[4];

/* The folder of the running executable, with its trailing slash; "" when
 * unknown. */
static void exe_dir(char *dir, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", dir, len - 1);
    if (n <= 0) n = 0;
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (slash) slash[1] = '\0';
    else dir[0] = '\0';
}

/* The module's handle, NULL with why filled; called under the lock. */
static void *open_module(const char *module, char *why, size_t whylen)
{
    char dir[PATH_MAX], path[2 * PATH_MAX];
    exe_dir(dir, sizeof dir);
    const char *where[] = { "", TAXIS_MODULE_DIR "/" };
    why[0] = '\0';
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s%s%s", dir, where[k], module);
        if (access(path, F_OK) != 0) continue;
        void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (h) return h;
        snprintf(why, whylen, "%s", dlerror());
        return NULL;
    }
    snprintf(why, whylen, "%s: not found beside the command (%s) nor in %s%s", module, dir, dir,
             TAXIS_MODULE_DIR);
    return NULL;
}

/* The module's slot in opened[], opening it on first use; under the lock. */
static int slot_of(const char *module)
{
    int k = 0;
    while (k < 4 && opened[k].name && strcmp(opened[k].name, module)) k++;
    if (k == 4) {
        fprintf(stderr, "taxis: cannot load %s: too many modules\n", module);
        exit(1);
    }
    if (!opened[k].name) {
        opened[k].name = module;
        opened[k].handle = open_module(module, opened[k].why, sizeof opened[k].why);
    }
    return k;
}

static void *handle_of(const char *module, const char **why)
{
    pthread_mutex_lock(&lock);
    const int k = slot_of(module);
    void *h = opened[k].handle;
    *why = opened[k].why;
    pthread_mutex_unlock(&lock);
    return h;
}

int taxis_module_available(const char *module)
{
    const char *why;
    return handle_of(module, &why) != NULL;
}

void *taxis_module_symbol(const char *module, const char *name)
{
    const char *why;
    void *h = handle_of(module, &why);
    if (!h) {
        fprintf(stderr, "taxis: cannot load %s: %s\n", module, why);
        exit(1);
    }
    void *f = dlsym(h, name);
    if (!f) {
        fprintf(stderr, "taxis: %s lacks %s (a module of another build?)\n", module, name);
        exit(1);
    }
    return f;
}

const void *taxis_module_table(const char *module, const char *getter)
{
    pthread_mutex_lock(&lock);
    const int k = slot_of(module);
    const void *t = opened[k].table;
    pthread_mutex_unlock(&lock);
    if (t) return t;
    const void *(*get)(void);
    void *p = taxis_module_symbol(module, getter);
    memcpy(&get, &p, sizeof get); /* ISO C has no cast from void * to a function */
    t = get();
    pthread_mutex_lock(&lock);
    opened[k].table = t;
    pthread_mutex_unlock(&lock);
    return t;
}
