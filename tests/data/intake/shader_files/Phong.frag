#version 140
in vec4 vColor;
void main(void) {
  gl_FragColor = vColor;
}
