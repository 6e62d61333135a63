/* A missing semicolon inside a C string literal: reported at the .c file's line and column. */
#include <GL/glew.h>

static char* vsSource = "#version 130 \n"
    "in vec4 aPosition; \n"
    "out vec4 vColor; \n"
    "uniform mat4 uscale; \n"
    "void main(void) { \n"
    "    vec4 p = uscale * aPosition \n"
    "    vColor = vec4(1.0); \n"
    "    gl_Position = p; \n"
    "}";

static char* fsSource = "#version 130 \n"
    "in vec4 vColor; \n"
    "void main(void) { gl_FragColor = vColor; }";
