/* The shaders live in a header next to this file. */
#include <stdio.h>
#include "header_shaders.h"

void myinit(void) {
    glShaderSource(vs, 1, &vertex_shader, NULL);
    glShaderSource(fs, 1, &fragment_shader, NULL);
}
