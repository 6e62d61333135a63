#version 120
// Each light's diffuse term added into one channel of the colour by a helper with an inout
// argument, the channel chosen by a uniform.
attribute vec4 aPosition;
uniform int channel;
varying vec4 vColor;

void addLight(inout float sum, vec3 N, vec3 L) {
    sum += max(dot(N, L), 0.0);
}

void main() {
    vec4 c = vec4(0.0, 0.0, 0.0, 1.0);
    vec3 N = vec3(0.0, 0.0, 1.0);
    addLight(c[channel], N, vec3(0.0, 0.6, 0.8));
    addLight(c[channel], N, vec3(0.0, 0.0, -1.0));
    addLight(c[channel], N, vec3(0.0, 0.28, 0.96));
    vColor = c * 0.5;
    gl_Position = aPosition;
}
