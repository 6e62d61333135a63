/* The program reads its shaders with fopen: errors point into the shader files. */
#include <stdio.h>
char *readShaderSource(const char *name);
void init(void) {
    char *vs = readShaderSource("Shaders/phong.vert");
    char *fs = readShaderSource("Shaders/PHONG.FRAG");
}
