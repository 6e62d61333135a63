#version 110
varying vec4 vColor;
void main() {
    vec3 N = normalize(gl_NormalMatrix * gl_Normal);
    vec3 L = normalize(gl_LightSource[0].position.xyz);
    vColor = gl_FrontMaterial.diffuse * max(dot(N, L), 0.0);
    gl_Position = ftransform();
}
