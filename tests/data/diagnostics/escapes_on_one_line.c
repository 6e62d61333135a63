/* Several GLSL lines in one C literal, separated by \n escapes: the error is at its column. */
const char *vertex_shader = "#version 120\nattribute vec4 aPosition;\nvarying vec3 vColor;\nvoid main() {\n  vColor = aPosition;\n  gl_Position = aPosition;\n}\n";
const char *fragment_shader = "#version 120\nvarying vec3 vColor;\nvoid main() { gl_FragColor = vec4(vColor, 1.0); }\n";
