/* Reads its shaders from files that were not handed in. */
#include <stdio.h>

void myinit(void) {
    FILE* vertex_file = fopen("phong.vert", "r");
    printf("void main is not here\n");
    glUniform4f(glGetUniformLocation(prog, "light_ambient"), 0.3, 0.3, 0.3, 1.0);
}
