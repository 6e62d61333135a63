#version 300 es
// Correct, written differently: GLSL ES 3.00 (WebGL 2), precision qualifiers, per vertex, the
// light vector normalized with inversesqrt, the colour built per channel.
precision highp float;
in vec4 aPosition;
in vec4 aNormal;
out vec3 vColor;
uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

void main() {
    mat4 model = uscale * utranslate;
    vec4 position = model * aPosition;
    vec3 normal = normalize(mat3(transpose(inverse(model))) * aNormal.xyz);
    vec3 toLight = light_position.xyz - position.xyz;
    float d2 = dot(toLight, toLight);
    float d = sqrt(d2);
    vec3 l = toLight * inversesqrt(d2);
    float kd = max(dot(normal, l), 0.0) / (light_att.x + light_att.y * d + light_att.z * d2);
    vColor = light_ambient.rgb * material_ambient.rgb
        + kd * light_diffuse.rgb * material_diffuse.rgb;
    gl_Position = position;
}
