#version 130
// Uniform initializers GL applies until the program sets a value, beyond single literals: a
// struct with an array member, an array of vectors, and an array with a macro in it (as
// piglit's uniform-initializer and *-nan-builtin-* tests declare them), and `tint`, which only
// the vertex stage (uniforms.vert) initializes.
#define BIG 3.40282347E+38
struct S { int i; float f; vec4 v[2]; };
uniform S s = S(9, 33.3, vec4[2](vec4(1, 2, 3, 4), vec4(9, 8, 7, 6)));
uniform vec2[2] pair = vec2[2](vec2(0.0, 1.0), vec2(-2.0, 0.5));
uniform vec4 tint;
uniform float data[3] = float[](1.0, -BIG, (BIG));
in vec4 vColor;
out vec4 color;
void main() {
    color = vColor * tint + vec4(float(s.i) + s.f + s.v[1].x, pair[1].y, data[0] + data[2], 1.0);
}
