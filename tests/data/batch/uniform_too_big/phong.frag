#version 140
// The lecture's own fragment shader for HW#22: the interpolated vertex colour.
in vec4 vColor;
void main(void) {
    gl_FragColor = vColor;
}
