#version 130
// Red is a / zero and alpha w / zero, computed at run time: NaN for a = zero = 0, +Inf for
// a = 1 and zero = 0, finite for zero = 1. The non-finite flag looks at RGB only, not alpha.
in vec4 vColor;
uniform float zero;
uniform float a;
uniform float w;
void main() {
    gl_FragColor = vec4(a / zero, vColor.g, 0.5, w / zero);
}
