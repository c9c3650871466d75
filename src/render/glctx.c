/* glctx: creates the headless GL 3.3 core context (OSMesa, or EGL on the
 * surfaceless/device platform rendering into an FBO), loads the GL entry
 * points into a table, and reads frames back top-down. This is the only file
 * that includes the OSMesa and EGL headers. */
#include "glctx.h"

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <GL/osmesa.h>
#ifdef TAXIS_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include "model/util.h"
#endif

struct taxis_glctx {
    enum taxis_backend backend;
    int width, height;
    struct taxis_gl gl;
    uint8_t *pixels; /* the frame: OSMesa's colour buffer; EGL: a flipped copy */
    uint8_t *own;    /* the context's own frame buffer (pixels unless lent one) */
    char info[256];

    OSMesaContext osmesa;

#ifdef TAXIS_HAVE_EGL
    EGLDisplay dpy;
    EGLContext ctx;
    uint8_t *readback; /* EGL: bottom-up rows from glReadPixels */
    GLuint fbo, rbo;
#endif
};

typedef void (*proc_fn)(void);

static int load_table(struct taxis_gl *gl, proc_fn (*lookup)(const char *), char *err, size_t errlen)
{
    /* Each entry is looked up by name; a missing one is reported by name. */
#define TAXIS_GL_LOAD(ret, name, args)                                     \
    {                                                                      \
        proc_fn p = lookup("gl" #name);                                    \
        if (!p) {                                                          \
            snprintf(err, errlen, "GL entry point gl%s not found", #name); \
            return -1;                                                     \
        }                                                                  \
        memcpy(&gl->name, &p, sizeof p);                                   \
    }
    TAXIS_GL_FUNCS(TAXIS_GL_LOAD)
#undef TAXIS_GL_LOAD
    return 0;
}

static proc_fn osmesa_lookup(const char *name) { return (proc_fn)OSMesaGetProcAddress(name); }

static void set_info(struct taxis_glctx *c, const char *prefix)
{
    const GLubyte *ver = c->gl.GetString(GL_VERSION);
    const GLubyte *ren = c->gl.GetString(GL_RENDERER);
    snprintf(c->info, sizeof c->info, "%s: %s, %s", prefix, ver ? (const char *)ver : "?",
             ren ? (const char *)ren : "?");
}

static int create_osmesa(struct taxis_glctx *c, char *err, size_t errlen)
{
    static const int attribs[] = { OSMESA_FORMAT,
                                   OSMESA_RGBA,
                                   OSMESA_DEPTH_BITS,
                                   0,
                                   OSMESA_STENCIL_BITS,
                                   0,
                                   OSMESA_ACCUM_BITS,
                                   0,
                                   OSMESA_PROFILE,
                                   OSMESA_CORE_PROFILE,
                                   OSMESA_CONTEXT_MAJOR_VERSION,
                                   3,
                                   OSMESA_CONTEXT_MINOR_VERSION,
                                   3,
                                   0 };
    c->osmesa = OSMesaCreateContextAttribs(attribs, NULL);
    if (!c->osmesa) {
        snprintf(err, errlen, "OSMesa: cannot create an OpenGL 3.3 core context");
        return -1;
    }
    c->pixels = c->own = taxis_malloc2((size_t)c->width * (size_t)c->height, 4);
    if (!c->pixels) {
        snprintf(err, errlen, "OSMesa: out of memory for a %dx%d buffer", c->width, c->height);
        return -1;
    }
    if (!OSMesaMakeCurrent(c->osmesa, c->pixels, GL_UNSIGNED_BYTE, c->width, c->height)) {
        snprintf(err, errlen, "OSMesa: OSMesaMakeCurrent failed for %dx%d", c->width, c->height);
        return -1;
    }
    /* Row 0 of the buffer is the top of the image: no flip needed. */
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    if (load_table(&c->gl, osmesa_lookup, err, errlen) != 0) return -1;
    set_info(c, "OSMesa");
    return 0;
}

#ifdef TAXIS_HAVE_EGL
static int egl_display_refs; /* displays are shared per process: terminate on last free */

static proc_fn egl_lookup(const char *name) { return (proc_fn)eglGetProcAddress(name); }

static int has_ext(const char *list, const char *ext)
{
    size_t n = strlen(ext);
    for (const char *p = list; p && (p = strstr(p, ext)) != NULL; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
    return 0;
}

static EGLDisplay egl_open_display(char *why, size_t whylen)
{
    const char *cext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress(
        "eglGetPlatformDisplayEXT");
    if (!cext || !get_display) {
        snprintf(why, whylen, "no EGL client extensions / eglGetPlatformDisplayEXT");
        return EGL_NO_DISPLAY;
    }
    EGLDisplay dpy = EGL_NO_DISPLAY;
    if (has_ext(cext, "EGL_MESA_platform_surfaceless")) {
        dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
        if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, NULL, NULL)) return dpy;
    }
    if (has_ext(cext, "EGL_EXT_platform_device")) {
        PFNEGLQUERYDEVICESEXTPROC query_devices = (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress(
            "eglQueryDevicesEXT");
        EGLDeviceEXT devs[8];
        EGLint ndev = 0;
        if (query_devices && query_devices(8, devs, &ndev)) {
            for (EGLint i = 0; i < ndev; i++) {
                dpy = get_display(EGL_PLATFORM_DEVICE_EXT, devs[i], NULL);
                if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, NULL, NULL)) return dpy;
            }
        }
    }
    snprintf(why, whylen,
             "no surfaceless or device EGL display could be initialised "
             "(client extensions: %s)",
             cext);
    return EGL_NO_DISPLAY;
}

static int create_egl(struct taxis_glctx *c, char *err, size_t errlen)
{
    char why[512];
    c->dpy = egl_open_display(why, sizeof why);
    if (c->dpy == EGL_NO_DISPLAY) {
        snprintf(err, errlen, "EGL: %s", why);
        return -1;
    }
    egl_display_refs++;
    if (!eglBindAPI(EGL_OPENGL_API)) {
        snprintf(err, errlen, "EGL: desktop OpenGL API not available (eglBindAPI: 0x%x)", eglGetError());
        return -1;
    }
    const char *dext = eglQueryString(c->dpy, EGL_EXTENSIONS);
    if (!has_ext(dext, "EGL_KHR_surfaceless_context")) {
        snprintf(err, errlen, "EGL: display lacks EGL_KHR_surfaceless_context");
        return -1;
    }
    EGLConfig config = (EGLConfig)0;
    if (!has_ext(dext, "EGL_KHR_no_config_context")) {
        static const EGLint cattr[] = { EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                        EGL_PBUFFER_BIT, EGL_NONE };
        EGLint n = 0;
        if (!eglChooseConfig(c->dpy, cattr, &config, 1, &n) || n < 1) {
            snprintf(err, errlen, "EGL: no config with desktop OpenGL");
            return -1;
        }
    }
    static const EGLint ctxattr[] = { EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE };
    c->ctx = eglCreateContext(c->dpy, config, EGL_NO_CONTEXT, ctxattr);
    if (c->ctx == EGL_NO_CONTEXT) {
        snprintf(err, errlen, "EGL: cannot create an OpenGL 3.3 core context (0x%x)", eglGetError());
        return -1;
    }
    if (!eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx)) {
        snprintf(err, errlen, "EGL: eglMakeCurrent failed (0x%x)", eglGetError());
        return -1;
    }
    if (load_table(&c->gl, egl_lookup, err, errlen) != 0) return -1;

    const struct taxis_gl *gl = &c->gl;
    gl->GenFramebuffers(1, &c->fbo);
    gl->GenRenderbuffers(1, &c->rbo);
    gl->BindRenderbuffer(GL_RENDERBUFFER, c->rbo);
    gl->RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, c->width, c->height);
    gl->BindFramebuffer(GL_FRAMEBUFFER, c->fbo);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c->rbo);
    GLenum st = gl->CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (st != GL_FRAMEBUFFER_COMPLETE) {
        snprintf(err, errlen, "EGL: framebuffer incomplete (0x%x)", st);
        return -1;
    }
    size_t bytes = (size_t)c->width * (size_t)c->height * 4;
    c->pixels = c->own = malloc(bytes);
    c->readback = malloc(bytes);
    if (!c->pixels || !c->readback) {
        snprintf(err, errlen, "EGL: out of memory for a %dx%d buffer", c->width, c->height);
        return -1;
    }
    set_info(c, "EGL");
    return 0;
}
#endif

struct taxis_glctx *taxis_glctx_create(enum taxis_backend backend, int width, int height, char *err,
                                       size_t errlen)
{
    const char *env = getenv("TAXIS_GL_BACKEND");
    if (env && *env) {
        if (strcmp(env, "osmesa") == 0) backend = TAXIS_BACKEND_OSMESA;
        else if (strcmp(env, "egl") == 0) backend = TAXIS_BACKEND_EGL;
        else {
            snprintf(err, errlen, "TAXIS_GL_BACKEND=%s: expected osmesa or egl", env);
            return NULL;
        }
    }
    if (width < 1 || height < 1) {
        snprintf(err, errlen, "invalid frame size %dx%d", width, height);
        return NULL;
    }
    /* llvmpipe allocates and frees large blocks every frame; without these
     * glibc trims and regrows the heap each time, which slows a frame down severalfold. */
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    mallopt(M_TOP_PAD, 64 * 1024 * 1024);

    struct taxis_glctx *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    c->backend = backend;
    c->width = width;
    c->height = height;
    int rc;
    if (backend == TAXIS_BACKEND_EGL) {
#ifdef TAXIS_HAVE_EGL
        rc = create_egl(c, err, errlen);
#else
        snprintf(err, errlen, "EGL backend not built (libEGL not found at configure time)");
        rc = -1;
#endif
    } else {
        rc = create_osmesa(c, err, errlen);
    }
    if (rc != 0) {
        taxis_glctx_free(c);
        return NULL;
    }
    return c;
}

void taxis_glctx_free(struct taxis_glctx *c)
{
    if (!c) return;
    if (c->osmesa) OSMesaDestroyContext(c->osmesa);
#ifdef TAXIS_HAVE_EGL
    if (c->dpy != EGL_NO_DISPLAY && c->dpy) {
        if (c->ctx != EGL_NO_CONTEXT && c->ctx) {
            if (eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx) && c->gl.DeleteFramebuffers) {
                if (c->fbo) c->gl.DeleteFramebuffers(1, &c->fbo);
                if (c->rbo) c->gl.DeleteRenderbuffers(1, &c->rbo);
            }
            eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(c->dpy, c->ctx);
        }
        if (--egl_display_refs == 0) {
            eglTerminate(c->dpy);
            eglReleaseThread();
        }
    }
    free(c->readback);
#endif
    free(c->own);
    free(c);
}

const struct taxis_gl *taxis_glctx_gl(const struct taxis_glctx *c) { return &c->gl; }

int taxis_glctx_set_frame(struct taxis_glctx *c, uint8_t *frame)
{
    uint8_t *to = frame ? frame : c->own;
    if (to == c->pixels) return 0;
    if (c->backend == TAXIS_BACKEND_OSMESA) {
        /* the same size and format: OSMesa keeps its buffer and only
         * writes its frames to the new memory */
        if (!OSMesaMakeCurrent(c->osmesa, to, GL_UNSIGNED_BYTE, c->width, c->height)) return -1;
        OSMesaPixelStore(OSMESA_Y_UP, 0);
    }
    c->pixels = to;
    return 0;
}

void taxis_glctx_bind_target(struct taxis_glctx *c)
{
    /* Several renderers may live in one thread: make ours current first. */
    if (c->backend == TAXIS_BACKEND_OSMESA) {
        if (OSMesaGetCurrentContext() != c->osmesa) {
            OSMesaMakeCurrent(c->osmesa, c->pixels, GL_UNSIGNED_BYTE, c->width, c->height);
            OSMesaPixelStore(OSMESA_Y_UP, 0);
        }
        return;
    }
#ifdef TAXIS_HAVE_EGL
    if (eglGetCurrentContext() != c->ctx) eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx);
    c->gl.BindFramebuffer(GL_FRAMEBUFFER, c->fbo);
#endif
}

uint8_t *taxis_glctx_read(struct taxis_glctx *c)
{
    c->gl.Finish();
#ifdef TAXIS_HAVE_EGL
    if (c->backend == TAXIS_BACKEND_EGL) {
        /* glReadPixels starts at the bottom row: the one flip of the project. */
        size_t stride = (size_t)c->width * 4;
        c->gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
        c->gl.ReadPixels(0, 0, c->width, c->height, GL_RGBA, GL_UNSIGNED_BYTE, c->readback);
        for (int y = 0; y < c->height; y++)
            memcpy(c->pixels + (size_t)y * stride, c->readback + (size_t)(c->height - 1 - y) * stride,
                   stride);
    }
#endif
    return c->pixels;
}

const char *taxis_glctx_info(const struct taxis_glctx *c) { return c->info; }

enum taxis_backend taxis_glctx_backend(const struct taxis_glctx *c) { return c->backend; }
