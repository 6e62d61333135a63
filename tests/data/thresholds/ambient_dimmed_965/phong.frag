#version 140
// The lecture's fragment shader: the interpolated vertex colour.
in vec4 vColor;
void main(void) {
    gl_FragColor = vColor;
}
