/* Escapes: \t, \", \\, octal \043 and hex \x23 (both '#'), \r\n line ends. */
static char* vsSource = "\043version 120\r\n\tattribute vec4 aPosition;\r\n"
    "\tvarying vec4 vColor; // say \"hi\" and C:\\temp\r\n"
    "\x23" "define SCALE 1.0\r\n"
    "void main() { vColor = aPosition * SCALE; gl_Position = aPosition; }\r\n";

static char* fsSource = "varying vec4 vColor;\nvoid main() { gl_FragColor = vColor; }\n";
