/* No stage in the names: the text decides. A misnamed variable: the text wins. */
GLuint a = compile(GL_VERTEX_SHADER, "attribute vec4 p; void main() { gl_Position = p; }");
GLuint b = compile(GL_FRAGMENT_SHADER, "void main() { gl_FragColor = vec4(1.0); }");
const char* fsSource = "attribute vec4 p; void main() { gl_Position = p; }";
