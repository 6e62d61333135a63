#version 130
in vec4 aPosition;
out vec4 vColor;
uniform mat4 uscale;
void main(void) {
    vec4 p = uscale * aPosition
    gl_Position = p;
    vColor = p;
}
