// Lights summed in a do-while, a light behind the surface skipped with `continue`: the
// `continue` goes to the loop's condition, so the loop ends after the first two lights.
void main() {
    vec3 N = vec3(0.0, 0.0, 1.0);
    vec3 lights[3];
    lights[0] = vec3(0.0, 0.6, 0.8);
    lights[1] = vec3(0.0, 0.0, -1.0);
    lights[2] = vec3(0.0, 0.0, 1.0);
    float lit = 0.0;
    int i = 0;
    do {
        vec3 L = lights[i];
        i++;
        if (dot(N, L) < 0.0)
            continue;
        lit += dot(N, L);
    } while (i < 2);
    gl_FragColor = vec4(vec3(lit * 0.5), 1.0);
}
