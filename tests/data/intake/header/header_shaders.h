#ifndef HEADER_SHADERS_H
#define HEADER_SHADERS_H
static const char* vertex_shader =
    "attribute vec4 aPosition;\n"
    "void main() { gl_Position = aPosition; }\n";
static const char* fragment_shader =
    "void main() { gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0); }\n";
#endif
