#version 330 core
// Ambient + attenuated diffuse per fragment, in helper functions, to a user output.
in vec3 worldPosition;
in vec3 worldNormal;
out vec4 fragColor;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

float falloff(float d)
{
    return 1.0 / dot(light_att.xyz, vec3(1.0, d, d * d));
}

vec4 diffuseTerm(vec3 n, vec3 toLight)
{
    float d = length(toLight);
    return max(dot(n, toLight / d), 0.0) * falloff(d) * light_diffuse * material_diffuse;
}

void main()
{
    vec3 n = normalize(worldNormal);
    fragColor = light_ambient * material_ambient + diffuseTerm(n, light_position.xyz - worldPosition);
}
