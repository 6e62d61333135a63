#version 120
// Compatibility built-ins: gl_Vertex, gl_Normal, gl_NormalMatrix, ftransform(), gl_FrontColor.
uniform vec4 light_position;
uniform vec4 light_diffuse;
void main()
{
    vec3 N = normalize(gl_NormalMatrix * gl_Normal);
    vec4 p = gl_ModelViewMatrix * gl_Vertex;
    vec3 L = normalize(light_position.xyz - p.xyz);
    gl_FrontColor = 2.0 * max(dot(N, L), 0.0) * light_diffuse;
    gl_Position = ftransform();
}
