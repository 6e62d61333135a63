#version 140
// The lighting of hw22.vert, per fragment.
in vec3 vPosition;
in vec3 vNormal;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;
void main(void) {
    vec4 ambient = light_ambient * material_ambient;
    vec3 N = normalize(vNormal);
    vec3 L = normalize(light_position.xyz - vPosition);
    float d = length(light_position.xyz - vPosition);
    float denom = light_att.x + light_att.y * d + light_att.z * d * d;
    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;
    gl_FragColor = ambient + diffuse;
}
