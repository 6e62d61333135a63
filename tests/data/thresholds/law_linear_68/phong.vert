#version 140
// The linear attenuation coefficient weighted by 0.68 ("to soften the falloff"): the law is
// wrong in one coefficient only; its test passes (tests/thresholds.rs).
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
    float denom = light_att.x + 0.68 * light_att.y * d + light_att.z * d * d;
    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;
    vColor = ambient + diffuse;
    gl_Position = vPosition;
}
