// The colour copied to a global as the fragment starts, then written out.
varying vec4 vColor;
vec4 shade = vColor;

void main() {
    gl_FragColor = shade;
}
