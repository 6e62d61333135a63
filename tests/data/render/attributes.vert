#version 130
// A vec3 normal (gets xyz), a vec4 position, and an attribute whose name says neither
// (fed zeros unless a mapping names its source).
in vec3 aNormal;
in vec4 aPosition;
in vec2 aTexCoord;
out vec4 vColor;
void main() {
    vColor = vec4(aNormal, 1.0) + vec4(aTexCoord, 0.0, 0.0);
    gl_Position = aPosition;
}
