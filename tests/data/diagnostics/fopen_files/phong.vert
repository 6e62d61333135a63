#version 140
in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;
uniform mat4 uModel;
void main() {
    vec3 N = normalize(aNormal.xyz);
    vColor = vec4(N, 1.0);
    gl_Position = uModel * aPosition;
}
