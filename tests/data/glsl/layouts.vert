#version 150
// std140 layout of loose uniforms of every kind, a struct, and a uniform block.
struct Light { vec4 position; vec3 color; float intensity; };
in vec4 aPosition;
uniform float f;
uniform vec3 v3;
uniform float g;
uniform vec2 v2;
uniform float arr[3];
uniform vec4 v4s[2];
uniform mat3 m3;
uniform Light light;
uniform Transform { mat4 mvp; } transform;
out vec4 vColor;
void main() {
    vColor = vec4(f + g + arr[2], v2, 1.0) + v4s[1] + vec4(m3 * v3, 0.0) + light.position * light.intensity;
    gl_Position = transform.mvp * aPosition;
}
