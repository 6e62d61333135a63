// GLSL 1.10: no #version line, attribute/varying, loose uniforms of several types.
attribute vec4 aPosition;
attribute vec3 aNormal;
varying vec4 vColor;
uniform mat4 uscale, utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;
uniform float light_att[3];
void main()
{
    vec4 p = uscale * utranslate * aPosition;
    vec3 N = normalize((uscale * utranslate * vec4(aNormal, 0.0)).xyz);
    vec3 L = normalize(light_position.xyz - p.xyz);
    float d = length(light_position.xyz - p.xyz);
    float att = 1.0 / (light_att[0] + light_att[1] * d + light_att[2] * d * d);
    vColor = light_ambient * material_ambient
           + att * max(dot(L, N), 0.0) * light_diffuse * material_diffuse;
    gl_Position = p;
}
