uniform vec4 light_position, light_diffuse, light_ambient;
varying vec3 vNormal;
varying vec3 vPosition;
void main() {
  vec3 N = normalize(vNormal);
  vec3 L = normalize(light_position.xyz - vPosition);
  gl_FragColor = light_ambient + max(dot(L, N), 0.0) * light_diffuse;
}
