/* Adjacent string literals: the compiler joins "a" "b" into "ab", across lines. */
#include <GL/glew.h>

static const char* vsSource =
    "#version 140\n"
    "in vec4 aPosition;\n"
    "out vec4 vColor;\n"
    "uniform vec4 light_ambient;\n"
    "void main(void) {\n"
    "  vColor = light_ambient;\n"  /* a comment between literals */
    "  gl_Position = aPosition;\n"
    "}\n";

static const char* fsSource = "#version 140\n" "in vec4 vColor;\n"
                              "void main(void) { gl_FragColor = vColor; }\n";

void myinit(void) {
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, &vsSource, NULL);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, &fsSource, NULL);
}
