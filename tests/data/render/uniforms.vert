#version 130
// A bool (stored as uint), an int, and initializers GL applies until the program sets a value.
in vec4 aPosition;
out vec4 vColor;
uniform bool lit;
uniform int count;
uniform float strength = 0.5;
uniform vec4 tint = vec4(0.25);
uniform mat3 basis = mat3(2.0);
uniform float weights[3];
void main() {
    vec4 c = tint * strength * float(count) * weights[2];
    if (lit) c += vec4(basis * vec3(1.0), 1.0);
    vColor = c;
    gl_Position = aPosition;
}
