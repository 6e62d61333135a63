attribute vec4 aPosition;
attribute vec4 aNormal;
uniform vec4 light_position, light_diffuse, light_ambient;
varying vec4 vColor;
void main() {
  vec3 N = normalize(aNormal.xyz);
  vec3 L = normalize(light_position.xyz - aPosition.xyz);
  vColor = light_ambient + max(dot(L, N), 0.0) * light_diffuse;
  gl_Position = aPosition;
}
