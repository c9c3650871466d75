/* render_program: the renderer's GLSL programs, from the shaders built into
 * the library or, with render.shader_dir, from that folder; a shader that
 * does not compile or link is reported with its file and GL's info log. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/safefile.h"
#include "model/util.h"
#include "render_internal.h"
#include "shaders.h"

static char *read_text(const char *path)
{
    FILE *f = taxis_fopen_regular(path); /* a FIFO would block for ever */
    if (!f) return NULL;
    char *buf = NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1)) != NULL) {
            if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
                free(buf);
                buf = NULL;
            } else {
                buf[n] = '\0';
            }
        }
    }
    fclose(f);
    return buf;
}

const char *taxis_renderer_shader_name(int i)
{
    for (int k = 0; taxis_embedded_shaders[k].name; k++)
        if (k == i) return taxis_embedded_shaders[k].name;
    return NULL;
}

/* The source of shader `name`: from r->shader_dir when one is set (a copy
 * to free), else the one embedded at build time (not to free). NULL with
 * err filled when there is none. */
static const char *shader_text(const struct taxis_renderer *r, const char *name, char **owned, char *err,
                               size_t errlen)
{
    *owned = NULL;
    if (!r->shader_dir[0]) {
        for (const struct taxis_shader_source *e = taxis_embedded_shaders; e->name; e++)
            if (!strcmp(e->name, name)) return e->text;
        snprintf(err, errlen, "shader %s: not among the shaders built in", name);
        return NULL;
    }
    char path[TAXIS_PATH_MAX + 64];
    if (taxis_path_join(path, sizeof path, r->shader_dir, name)) {
        snprintf(err, errlen, "shader %s: render.shader_dir is too long", name);
        return NULL;
    }
    *owned = read_text(path);
    if (!*owned) snprintf(err, errlen, "shader %s: cannot read %s: %s", name, path, strerror(errno));
    return *owned;
}

/* GL's info log as one line of a message: its lines joined by "; ", the
 * white space at its end dropped. */
static void log_line(const char *log, char *out, size_t n)
{
    size_t used = 0;
    for (const char *p = log; *p && used + 3 < n;) {
        if (*p != '\n') {
            out[used++] = *p++;
            continue;
        }
        while (used > 0 && (out[used - 1] == ' ' || out[used - 1] == '\r')) used--;
        p += strspn(p, "\r\n");
        if (*p) used += (size_t)snprintf(out + used, n - used, "; ");
    }
    while (used > 0 && (out[used - 1] == ' ' || out[used - 1] == '\r')) used--;
    out[used] = '\0';
}

static GLuint compile_shader(struct taxis_renderer *r, GLenum type, const char *name, char *err,
                             size_t errlen)
{
    const struct taxis_gl *gl = r->gl;
    char *owned;
    const char *src = shader_text(r, name, &owned, err, errlen);
    if (!src) return 0;
    char path[TAXIS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s%s%s", r->shader_dir, r->shader_dir[0] ? "/" : "", name);
    GLuint sh = gl->CreateShader(type);
    const GLchar *srcs[1] = { src };
    gl->ShaderSource(sh, 1, srcs, NULL);
    gl->CompileShader(sh);
    free(owned);
    GLint ok = 0;
    gl->GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[TAXIS_MSG_MAX] = "", line[TAXIS_MSG_MAX];
        gl->GetShaderInfoLog(sh, sizeof log, NULL, log);
        log_line(log, line, sizeof line);
        snprintf(err, errlen, "shader %s: compile error: %s", path, line);
        gl->DeleteShader(sh);
        return 0;
    }
    return sh;
}

GLuint taxis_render_program(struct taxis_renderer *r, const char *vbase, const char *fbase, char *err,
                            size_t errlen)
{
    const struct taxis_gl *gl = r->gl;
    char vname[64], fname[64];
    snprintf(vname, sizeof vname, "%s.vert", vbase);
    snprintf(fname, sizeof fname, "%s.frag", fbase);
    GLuint vs = compile_shader(r, GL_VERTEX_SHADER, vname, err, errlen);
    if (!vs) return 0;
    GLuint fs = compile_shader(r, GL_FRAGMENT_SHADER, fname, err, errlen);
    if (!fs) {
        gl->DeleteShader(vs);
        return 0;
    }
    GLuint p = gl->CreateProgram();
    gl->AttachShader(p, vs);
    gl->AttachShader(p, fs);
    gl->LinkProgram(p);
    gl->DeleteShader(vs);
    gl->DeleteShader(fs);
    GLint ok = 0;
    gl->GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[TAXIS_MSG_MAX] = "", line[TAXIS_MSG_MAX];
        gl->GetProgramInfoLog(p, sizeof log, NULL, log);
        log_line(log, line, sizeof line);
        snprintf(err, errlen, "shader %s%s%s + %s: link error: %s", r->shader_dir,
                 r->shader_dir[0] ? "/" : "", vname, fname, line);
        gl->DeleteProgram(p);
        return 0;
    }
    return p;
}
