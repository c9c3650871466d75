/* glctx: the headless OpenGL 3.3 core context (OSMesa or EGL surfaceless)
 * and the table of GL entry points the renderer calls through, so the same
 * drawing code runs on either backend. */
#ifndef TAXIS_GLCTX_H
#define TAXIS_GLCTX_H

#include <stddef.h>
#include <stdint.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include "scene/render_options.h"

/* X(return type, name without the gl prefix, parameter list) */
#define TAXIS_GL_FUNCS(X)                                                                                 \
    X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                                                   \
    X(void, Scissor, (GLint, GLint, GLsizei, GLsizei))                                                    \
    X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                                             \
    X(void, Clear, (GLbitfield))                                                                          \
    X(void, Enable, (GLenum))                                                                             \
    X(void, Disable, (GLenum))                                                                            \
    X(void, BlendFunc, (GLenum, GLenum))                                                                  \
    X(void, BlendFuncSeparate, (GLenum, GLenum, GLenum, GLenum))                                          \
    X(void, LineWidth, (GLfloat))                                                                         \
    X(void, Finish, (void))                                                                               \
    X(GLenum, GetError, (void))                                                                           \
    X(const GLubyte *, GetString, (GLenum))                                                               \
    X(void, GetIntegerv, (GLenum, GLint *))                                                               \
    X(void, PixelStorei, (GLenum, GLint))                                                                 \
    X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void *))                         \
    X(void, GenVertexArrays, (GLsizei, GLuint *))                                                         \
    X(void, BindVertexArray, (GLuint))                                                                    \
    X(void, DeleteVertexArrays, (GLsizei, const GLuint *))                                                \
    X(void, GenBuffers, (GLsizei, GLuint *))                                                              \
    X(void, BindBuffer, (GLenum, GLuint))                                                                 \
    X(void, BufferData, (GLenum, GLsizeiptr, const void *, GLenum))                                       \
    X(void, BufferSubData, (GLenum, GLintptr, GLsizeiptr, const void *))                                  \
    X(void, DeleteBuffers, (GLsizei, const GLuint *))                                                     \
    X(void, VertexAttribPointer, (GLuint, GLint, GLenum, GLboolean, GLsizei, const void *))               \
    X(void, EnableVertexAttribArray, (GLuint))                                                            \
    X(GLuint, CreateShader, (GLenum))                                                                     \
    X(void, ShaderSource, (GLuint, GLsizei, const GLchar *const *, const GLint *))                        \
    X(void, CompileShader, (GLuint))                                                                      \
    X(void, GetShaderiv, (GLuint, GLenum, GLint *))                                                       \
    X(void, GetShaderInfoLog, (GLuint, GLsizei, GLsizei *, GLchar *))                                     \
    X(void, DeleteShader, (GLuint))                                                                       \
    X(GLuint, CreateProgram, (void))                                                                      \
    X(void, AttachShader, (GLuint, GLuint))                                                               \
    X(void, LinkProgram, (GLuint))                                                                        \
    X(void, GetProgramiv, (GLuint, GLenum, GLint *))                                                      \
    X(void, GetProgramInfoLog, (GLuint, GLsizei, GLsizei *, GLchar *))                                    \
    X(void, DeleteProgram, (GLuint))                                                                      \
    X(void, UseProgram, (GLuint))                                                                         \
    X(GLint, GetUniformLocation, (GLuint, const GLchar *))                                                \
    X(void, Uniform1i, (GLint, GLint))                                                                    \
    X(void, Uniform1f, (GLint, GLfloat))                                                                  \
    X(void, Uniform2f, (GLint, GLfloat, GLfloat))                                                         \
    X(void, Uniform3f, (GLint, GLfloat, GLfloat, GLfloat))                                                \
    X(void, Uniform4f, (GLint, GLfloat, GLfloat, GLfloat, GLfloat))                                       \
    X(void, GenTextures, (GLsizei, GLuint *))                                                             \
    X(void, BindTexture, (GLenum, GLuint))                                                                \
    X(void, ActiveTexture, (GLenum))                                                                      \
    X(void, TexImage2D, (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void *))    \
    X(void, TexSubImage2D, (GLenum, GLint, GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, const void *)) \
    X(void, TexParameteri, (GLenum, GLenum, GLint))                                                       \
    X(void, DeleteTextures, (GLsizei, const GLuint *))                                                    \
    X(void, DrawArrays, (GLenum, GLint, GLsizei))                                                         \
    X(void, DrawElements, (GLenum, GLsizei, GLenum, const void *))                                        \
    X(void, GenFramebuffers, (GLsizei, GLuint *))                                                         \
    X(void, BindFramebuffer, (GLenum, GLuint))                                                            \
    X(void, DeleteFramebuffers, (GLsizei, const GLuint *))                                                \
    X(GLenum, CheckFramebufferStatus, (GLenum))                                                           \
    X(void, GenRenderbuffers, (GLsizei, GLuint *))                                                        \
    X(void, BindRenderbuffer, (GLenum, GLuint))                                                           \
    X(void, RenderbufferStorage, (GLenum, GLenum, GLsizei, GLsizei))                                      \
    X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint))                                    \
    X(void, DeleteRenderbuffers, (GLsizei, const GLuint *))

#define TAXIS_GL_MEMBER(ret, name, args) ret(APIENTRY *name) args;
struct taxis_gl {
    TAXIS_GL_FUNCS(TAXIS_GL_MEMBER)
};
#undef TAXIS_GL_MEMBER

struct taxis_glctx;

/* Create a width x height context with the given backend; the environment
 * variable TAXIS_GL_BACKEND=osmesa|egl overrides it. The context is current
 * on return, with its target framebuffer bound. Returns NULL, err filled. */
struct taxis_glctx *taxis_glctx_create(enum taxis_backend backend, int width, int height, char *err,
                                       size_t errlen);
void taxis_glctx_free(struct taxis_glctx *c);

/* Entry points loaded for this context. */
const struct taxis_gl *taxis_glctx_gl(const struct taxis_glctx *c);

/* Bind the context's target framebuffer (0 for OSMesa, the FBO for EGL). */
void taxis_glctx_bind_target(struct taxis_glctx *c);

/* Frames land in `frame` (width x height RGBA, the caller's) from now on;
 * NULL: in the context's own buffer again. Returns 0, -1 on failure. */
int taxis_glctx_set_frame(struct taxis_glctx *c, uint8_t *frame);

/* Finish drawing and return the frame as RGBA, row 0 at the top, valid
 * until the next call or free. */
uint8_t *taxis_glctx_read(struct taxis_glctx *c);

/* "OSMesa: 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM ...)" */
const char *taxis_glctx_info(const struct taxis_glctx *c);
enum taxis_backend taxis_glctx_backend(const struct taxis_glctx *c);

#endif
