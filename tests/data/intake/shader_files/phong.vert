#version 140
in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;
uniform vec4 light_position;
void main(void) {
  vColor = vec4(normalize(aNormal.xyz) * 0.5 + 0.5, 1.0);
  gl_Position = aPosition;
}
