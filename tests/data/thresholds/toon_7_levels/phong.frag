#version 140
// Toon shading: every channel rounded to 7 levels. The bands are edges the smooth
// reference lacks; naturalness' facet test fails (tests/thresholds.rs).
in vec4 vColor;
void main(void) {
    gl_FragColor = floor(vColor * 7.0 + 0.5) / 7.0;
}
