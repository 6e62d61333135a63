/* Backslash-newline continuation without \n: the whole shader is one GLSL line. */
static const char *vs = "attribute vec4 aPosition; \
varying vec4 vColor; \
uniform vec4 light_diffuse; \
void main() { \
  vColor = light_diffuse * gl_LightSource[0].diffuse; \
  gl_Position = aPosition; \
}";
static const char *fs = "varying vec4 vColor; \
void main() { gl_FragColor = vColor; }";
