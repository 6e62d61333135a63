#version 130
// Passes positions straight to clip space and colours each fragment by its GL clip z,
// mapped from [-1, 1] to [0, 1], so a test can tell which triangle won the depth test.
in vec4 aPosition;
out vec4 vColor;
void main() {
    vColor = vec4(vec3(0.5 * aPosition.z + 0.5), 1.0);
    gl_Position = aPosition;
}
