// Which way is up: dFdy of a height that grows towards the top of the window is positive in
// GL, for a varying and for gl_FragCoord.y alike.
varying vec2 vPosition;

void main() {
    float up = dFdy(vPosition.y) > 0.0 ? 1.0 : 0.0;
    float fragUp = dFdyFine(gl_FragCoord.y) > 0.0 ? 1.0 : 0.0;
    float right = dFdx(vPosition.x) > 0.0 ? 1.0 : 0.0;
    gl_FragColor = vec4(up, fragUp, right, 1.0);
}
