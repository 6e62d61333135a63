/* Text that looks like a shader but is not one the program uses.
   static const char* vsOld = "void main() { gl_Position = vec4(0.0); }";
*/
// const char* fsOld = "void main() { gl_FragColor = vec4(1.0); }";
char quote = '"';
char other = '\'';
#if 0
const char* vsDisabled = "void main() { gl_Position = vec4(2.0); }";
#endif
const char* message = "gl_Position is not set";  /* a message, not GLSL: no main */
const char* vsSource = "void main() { gl_Position = vec4(3.0); }";
const char* fsSource = "void main() { gl_FragColor = vec4(0.5); }";
