attribute vec4 aPosition;
attribute vec4 aNormal;
uniform vec4 light_position, light_diffuse, material_diffuse;
varying vec4 vColor;
void main() {
  vec3 L = normalize(light_position.xyz - aPosition.xyz);
  vColor = max(dot(L, normalize(aNormal.xyz)), 0.0) * light_diffuse * material_diffuse;
  gl_Position = aPosition;
}
