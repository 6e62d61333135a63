#version 130
/* HW#22 vertex shader (Gouraud).
   Half-Lambert so the dark side is not completely black. */

in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;

uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

void main(void)
{
    mat4 modelMatrix = uscale * utranslate;
    vec4 worldPosition = modelMatrix * aPosition;
    vec3 N = normalize((transpose(inverse(modelMatrix)) * aNormal).xyz);
    vec3 L = normalize(light_position.xyz - worldPosition.xyz);
    float d = length(light_position.xyz - worldPosition.xyz);
    float denom = light_att.x + light_att.y * d + light_att.z * d * d;

    float wrap = dot(L, N) * 0.5 + 0.5;
    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = wrap * light_diffuse * material_diffuse / denom;

    vColor = ambient + diffuse;
    gl_Position = worldPosition;
}
