#version 330 core
// HW#22 vertex shader: the lighting is split into a helper with out parameters.

layout(location = 0) in vec4 aPosition;
layout(location = 1) in vec4 aNormal;

uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

out vec4 vColor;

void lightVector(in vec3 p, out vec3 dir, out float dist)
{
    vec3 v = light_position.xyz - p;
    dist = length(v);
    dir = normalize(v);
}

void shade(in vec3 p, in vec3 n, out vec4 amb, out vec4 dif)
{
    vec3 L;
    float d;
    lightVector(p, L, d);
    float k = light_att.x + light_att.y * d + light_att.z * d * d;
    amb = light_ambient * material_ambient;
    dif = (max(dot(n, L), 0.0) / k) * (light_diffuse * material_diffuse);
}

void main()
{
    mat4 model = uscale * utranslate;
    vec4 p = model * aPosition;
    vec3 n = normalize((transpose(inverse(model)) * aNormal).xyz);
    vec4 a, d;
    shade(p.xyz, n, a, d);
    vColor = a + d;
    gl_Position = p;
}
