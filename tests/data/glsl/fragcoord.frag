// A "scan line" effect in window coordinates: the rows near the window's bottom edge are
// darker, and blue ramps up every 64 rows from the bottom, from GL's gl_FragCoord (origin at
// the bottom left).
void main() {
    float shade = gl_FragCoord.y < 8.0 ? 0.2 : 0.8;
    gl_FragColor = vec4(shade, fract(gl_FragCoord.x / 64.0), fract(gl_FragCoord.y / 64.0), 1.0);
}
