#version 140
// Toon shading: every channel rounded to 6 levels. The bands are edges the smooth
// reference lacks; naturalness' facet test passes (tests/thresholds.rs).
in vec4 vColor;
void main(void) {
    gl_FragColor = floor(vColor * 6.0 + 0.5) / 6.0;
}
