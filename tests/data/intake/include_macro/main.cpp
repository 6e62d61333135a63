// The shader files are themselves raw string literals, pulled in by a macro-named #include.
#define VSHADER "shader.vert"
#define FSHADER "shader.frag"

void compile() {
    const GLchar* vertexSource =
    #include VSHADER
    ;
    const GLchar* fragmentSource =
    #include FSHADER
    ;
}
