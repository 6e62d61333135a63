#version 300 es
precision mediump float;
in vec3 vNormal;
out vec4 fragColor;
void main() {
    fragColor = vec4(0.5 * vNormal + 0.5, 1.0);
}
