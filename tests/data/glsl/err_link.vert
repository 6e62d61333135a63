#version 130
in vec4 aPosition;
out vec3 vColor;
void main(void) {
    vColor = vec3(1.0);
    gl_Position = aPosition;
}
