/* glrender: draws a model with given GLSL shaders and uniform values through the machine's
 * real OpenGL (Mesa llvmpipe over EGL, surfaceless, compatibility profile, as freeglut gives
 * the course's program) and writes the pixels. It is the judge of shadegrade's fidelity:
 * tests render the same scene with both and compare (tests/fidelity.rs).
 *
 * Usage: glrender [--glx] VERTEX.glsl FRAGMENT.glsl MODEL UNIFORMS OUT.rgba
 *   --glx     a GLX context on the X server that DISPLAY names (Xvfb, as a TA's script runs a
 *             freeglut program) instead of surfaceless EGL; the drawing is the same
 *   MODEL     the course's teapot.obj format: "NV NF", NV positions, NV normals, NF triangles
 *   UNIFORMS  lines "name v1 v2 ..." (the count and GL's reflected type decide the call),
 *             plus "@resolution W H", "@background R G B A" and
 *             "@attribute NAME position|normal"
 *   OUT.rgba  W*H*4 bytes, row 0 at the top
 * Attributes are fed as the course program feeds them: positions as vec4 with w = 1 and
 * normals as vec4 with w = 0, bound by the names the @attribute lines give. Exit code 0 on success, 1 when a
 * shader does not compile or link (the log goes to stderr), 2 on a usage or system error. */
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static char *read_text(const char *path) {
    FILE *file = fopen(path, "rb");
    if (!file) { fprintf(stderr, "glrender: cannot read %s\n", path); exit(2); }
    fseek(file, 0, SEEK_END);
    long size = ftell(file);
    fseek(file, 0, SEEK_SET);
    char *text = malloc(size + 1);
    if (fread(text, 1, size, file) != (size_t)size) { fprintf(stderr, "glrender: short read\n"); exit(2); }
    text[size] = 0;
    fclose(file);
    return text;
}

static GLuint compile(GLenum stage, const char *path) {
    char *source = read_text(path);
    GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, (const GLchar **)&source, NULL);
    glCompileShader(shader);
    GLint ok = 0;
    char log[8192] = "";
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    glGetShaderInfoLog(shader, sizeof log, NULL, log);
    if (!ok) { fprintf(stderr, "%s: compile error\n%s", path, log); exit(1); }
    free(source);
    return shader;
}

/* A compatibility context current on a 1x1 pbuffer of the X display (drawing goes to the
 * framebuffer object below, as with EGL). */
static int make_glx_context(void) {
    Display *display = XOpenDisplay(NULL);
    if (!display) {
        const char *name = getenv("DISPLAY");
        fprintf(stderr, "glrender: cannot open the X display '%s'\n", name ? name : "");
        return 0;
    }
    int attributes[] = {GLX_DRAWABLE_TYPE, GLX_PBUFFER_BIT, GLX_RENDER_TYPE, GLX_RGBA_BIT, None};
    int n_configs = 0;
    GLXFBConfig *configs = glXChooseFBConfig(display, DefaultScreen(display), attributes, &n_configs);
    if (!configs || n_configs == 0) { fprintf(stderr, "glrender: no GLX pbuffer config\n"); return 0; }
    int pbuffer_attributes[] = {GLX_PBUFFER_WIDTH, 1, GLX_PBUFFER_HEIGHT, 1, None};
    GLXPbuffer pbuffer = glXCreatePbuffer(display, configs[0], pbuffer_attributes);
    GLXContext context = glXCreateNewContext(display, configs[0], GLX_RGBA_TYPE, NULL, True);
    return context && glXMakeContextCurrent(display, pbuffer, pbuffer, context);
}

static int make_egl_context(void) {
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display = (void *)eglGetProcAddress("eglGetPlatformDisplayEXT");
    EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (!eglInitialize(display, NULL, NULL)) { fprintf(stderr, "glrender: no EGL display\n"); return 0; }
    eglBindAPI(EGL_OPENGL_API);
    EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n_configs = 0;
    eglChooseConfig(display, config_attributes, &config, 1, &n_configs);
    EGLint context_attributes[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    return context && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
}

int main(int argc, char **argv) {
    int glx = argc > 1 && strcmp(argv[1], "--glx") == 0;
    argc -= glx;
    argv += glx;
    if (argc != 6) { fprintf(stderr, "usage: glrender [--glx] VS FS MODEL UNIFORMS OUT.rgba\n"); return 2; }
    if (!(glx ? make_glx_context() : make_egl_context())) {
        fprintf(stderr, "glrender: no OpenGL context\n");
        return 2;
    }

    GLuint program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, argv[1]));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, argv[2]));
    glLinkProgram(program);
    GLint linked = 0;
    char log[8192] = "";
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    glGetProgramInfoLog(program, sizeof log, NULL, log);
    if (!linked) { fprintf(stderr, "link error\n%s", log); return 1; }
    glUseProgram(program);

    /* The model, in the course's format. */
    FILE *model = fopen(argv[3], "r");
    if (!model) { fprintf(stderr, "glrender: cannot read %s\n", argv[3]); return 2; }
    int n_vertices = 0, n_faces = 0;
    if (fscanf(model, "%d %d", &n_vertices, &n_faces) != 2) { fprintf(stderr, "glrender: bad model\n"); return 2; }
    GLfloat *positions = malloc(sizeof(GLfloat) * 4 * n_vertices);
    GLfloat *normals = malloc(sizeof(GLfloat) * 4 * n_vertices);
    GLuint *indices = malloc(sizeof(GLuint) * 3 * n_faces);
    for (int i = 0; i < n_vertices; i++) {
        if (fscanf(model, "%f %f %f", &positions[4 * i], &positions[4 * i + 1], &positions[4 * i + 2]) != 3) return 2;
        positions[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < n_vertices; i++) {
        if (fscanf(model, "%f %f %f", &normals[4 * i], &normals[4 * i + 1], &normals[4 * i + 2]) != 3) return 2;
        normals[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < 3 * n_faces; i++)
        if (fscanf(model, "%u", &indices[i]) != 1) return 2;
    fclose(model);

    GLuint buffers[3];
    glGenBuffers(3, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, positions, GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, normals, GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * n_faces, indices, GL_STATIC_DRAW);

    /* Attributes by name, as "@attribute NAME position|normal" lines say (shadegrade's own
     * binding, so both draw the same data); an attribute not named reads GL's default current
     * value (0, 0, 0, 1). gl_Vertex and gl_Normal come through the fixed-function arrays. */
    char *bindings = read_text(argv[4]);
    for (char *line = strtok(bindings, "\n"); line; line = strtok(NULL, "\n")) {
        char name[256], source[32];
        if (sscanf(line, "@attribute %255s %31s", name, source) != 2) continue;
        int is_normal = strcmp(source, "normal") == 0;
        glBindBuffer(GL_ARRAY_BUFFER, buffers[is_normal ? 1 : 0]);
        if (strcmp(name, "gl_Vertex") == 0) {
            glEnableClientState(GL_VERTEX_ARRAY);
            glVertexPointer(4, GL_FLOAT, 0, 0);
        } else if (strcmp(name, "gl_Normal") == 0) {
            glEnableClientState(GL_NORMAL_ARRAY);
            glNormalPointer(GL_FLOAT, 4 * sizeof(GLfloat), 0);
        } else {
            GLint location = glGetAttribLocation(program, name);
            if (location < 0) continue;
            glEnableVertexAttribArray(location);
            glVertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, 0, 0);
        }
    }
    free(bindings);

    /* Uniforms by name, with GL's own reflected type deciding the call. */
    int width = 500, height = 500;
    float background[4] = {1, 1, 1, 1};
    char *uniforms = read_text(argv[4]);
    for (char *line = strtok(uniforms, "\n"); line; line = strtok(NULL, "\n")) {
        char name[256];
        int consumed = 0;
        if (sscanf(line, "%255s%n", name, &consumed) != 1) continue;
        float values[64];
        int n_values = 0, used = 0;
        while (n_values < 64 && sscanf(line + consumed, "%f%n", &values[n_values], &used) == 1) {
            consumed += used;
            n_values++;
        }
        if (strcmp(name, "@attribute") == 0) continue;
        if (strcmp(name, "@resolution") == 0) { width = (int)values[0]; height = (int)values[1]; continue; }
        if (strcmp(name, "@background") == 0) { memcpy(background, values, sizeof background); continue; }
        if (strcmp(name, "gl_ModelViewMatrix") == 0) { glMatrixMode(GL_MODELVIEW); glLoadMatrixf(values); continue; }
        if (strcmp(name, "gl_ProjectionMatrix") == 0) { glMatrixMode(GL_PROJECTION); glLoadMatrixf(values); continue; }
        GLint location = glGetUniformLocation(program, name);
        if (location < 0) continue;
        GLint n_uniforms = 0;
        glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &n_uniforms);
        GLenum type = 0;
        for (GLint u = 0; u < n_uniforms; u++) {
            char active[256];
            GLint size;
            GLenum active_type;
            glGetActiveUniform(program, u, sizeof active, NULL, &size, &active_type, active);
            char *bracket = strchr(active, '[');
            if (bracket) *bracket = 0;
            if (strcmp(active, name) == 0) type = active_type;
        }
        switch (type) {
        case GL_FLOAT: glUniform1fv(location, n_values, values); break;
        case GL_FLOAT_VEC2: glUniform2fv(location, n_values / 2, values); break;
        case GL_FLOAT_VEC3: glUniform3fv(location, n_values / 3, values); break;
        case GL_FLOAT_VEC4: glUniform4fv(location, n_values / 4, values); break;
        case GL_FLOAT_MAT3: glUniformMatrix3fv(location, n_values / 9, GL_FALSE, values); break;
        case GL_FLOAT_MAT4: glUniformMatrix4fv(location, n_values / 16, GL_FALSE, values); break;
        case GL_INT: case GL_BOOL: glUniform1i(location, (GLint)values[0]); break;
        default: fprintf(stderr, "glrender: uniform %s has a type this program does not set\n", name);
        }
    }

    /* An 8-bit RGBA framebuffer with a depth buffer, as the course's GLUT window has. */
    GLuint framebuffer, color, depth;
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) { fprintf(stderr, "glrender: no framebuffer\n"); return 2; }

    glViewport(0, 0, width, height);
    glClearColor(background[0], background[1], background[2], background[3]);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * n_faces, GL_UNSIGNED_INT, 0);
    glFinish();

    unsigned char *pixels = malloc((size_t)width * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    FILE *out = fopen(argv[5], "wb");
    if (!out) { fprintf(stderr, "glrender: cannot write %s\n", argv[5]); return 2; }
    /* GL's row 0 is the bottom; images have row 0 at the top. */
    for (int row = height - 1; row >= 0; row--) fwrite(pixels + (size_t)row * width * 4, 1, (size_t)width * 4, out);
    fclose(out);
    GLenum error = glGetError();
    if (error != GL_NO_ERROR) { fprintf(stderr, "glrender: GL error 0x%x\n", error); return 2; }
    return 0;
}
