#version 410 core
// HW#22 vertex shader: lighting per vertex

in vec4 aPosition;
in vec4 aNormal;

uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

out vec4 vColor;

void main()
{
    mat4 modelMat = uscale * utranslate;
    mat4 normalMat = transpose(inverse(modelMat));

    vec4 P = modelMat * aPosition;
    vec3 N = normalize((normalMat * aNormal).xyz);

    // put the light in the same space as the teapot
    vec4 lightPos = modelMat * light_position;
    vec3 Lvec = lightPos.xyz - P.xyz;
    vec3 L = normalize(Lvec);
    float d = length(Lvec);

    float denom = light_att.x + light_att.y * d + light_att.z * d * d;
    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = light_diffuse * material_diffuse * max(dot(L, N), 0.0) / denom;

    vColor = ambient + diffuse;
    gl_Position = P;
}
