#version 140
// The quadratic attenuation term with d^1.45 instead of d^2: between the lecture's law and
// attenuation_wrong_formula (c d); diagnosis: named attenuation_wrong_formula (tests/thresholds.rs).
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
void main(void) {
    vec4 vPosition = uscale * utranslate * aPosition;
    vec4 ambient = light_ambient * material_ambient;
    mat4 mNormal = transpose(inverse(uscale * utranslate));
    vec4 vNormal = mNormal * aNormal;
    vec3 N = normalize(vNormal.xyz);
    vec3 L = normalize(light_position.xyz - vPosition.xyz);
    float d = length(light_position.xyz - vPosition.xyz);
    float denom = light_att.x + light_att.y * d + light_att.z * pow(d, 1.45);
    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;
    vColor = ambient + diffuse;
    gl_Position = vPosition;
}
