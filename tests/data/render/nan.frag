#version 130
// 0/0, 1/0 and -1/0 computed at run time (a literal 0.0/0.0 would be folded by naga, which
// rejects a NaN constant), so the float image must show NaN, +Inf and -Inf.
in vec4 vColor;
uniform float zero;
void main() {
    gl_FragColor = vec4(zero / zero, 1.0 / zero, -1.0 / zero, vColor.a);
}
