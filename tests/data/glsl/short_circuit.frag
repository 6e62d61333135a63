// Two lights, the second tested only when the first does not reach the surface (`||`), and
// counters stepped only when the light test lets them (`&&`): GLSL evaluates the right side
// of `&&` and `||` only when the left one does not decide.
float tested = 0.0;

bool reaches(vec3 N, vec3 L, float d) {
    tested += 1.0;
    return dot(N, L) > 0.0 && d < 5.0;
}

void main() {
    vec3 N = vec3(0.0, 0.0, 1.0);
    bool lit = reaches(N, vec3(0.0, 0.6, 0.8), 2.0) || reaches(N, vec3(0.0, 0.0, 1.0), 3.0);
    int n = 0;
    float shade = 0.0;
    if (lit && ++n > 5)
        shade = 1.0;
    if (!lit && ++n > 0)
        shade = 1.0;
    gl_FragColor = vec4(tested * 0.2, float(n) * 0.4, shade, 1.0);
}
