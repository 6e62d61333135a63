#version 130
in vec4 aPosition;
out vec4 vColor;
uniform vec4 light_ambient;
void main(void) {
    vec3 c = light_ambient;
    vColor = vec4(c, 1.0);
    gl_Position = aPosition;
}
