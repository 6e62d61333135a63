/* Shader files opened by name: a case mismatch and an absolute Windows path. */
#include <stdio.h>

char* readShaderSource(const char* name);

void myinit(void) {
    FILE* fp = fopen("PHONG.VERT", "r");
    char* fs = readShaderSource(R"(C:\Users\student\Desktop\hw22\Phong.frag)");
    char* unused = readShaderSource("C:\\Users\\student\\Desktop\\hw22\\toon.frag");
    FILE* model = fopen("teapot.obj", "r");
}
