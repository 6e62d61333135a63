#version 140
in vec4 vColor;
void main(void) {
    vec4 c = vColor;
    // a brighter red in the lower rows... and a loop that never ends there:
    // f + 1.0 == f once f reaches 2^24, so f >= 0.0 stays true
    if (gl_FragCoord.y > 40.0) {
        float f = 0.0;
        while (f >= 0.0) {
            f = f + 1.0;
        }
        c.r = f;
    }
    gl_FragColor = c;
}
