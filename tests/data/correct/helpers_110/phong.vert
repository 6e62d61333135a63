// Correct, written differently: GLSL 1.10 (no #version line), attribute/varying, the model in
// helper functions, d from distance(), the attenuation in Horner form, and the normal matrix
// without inverse() (not in GLSL 1.10): uscale is a diagonal scale and utranslate a
// translation, so the inverse transpose of their product divides the normal by the scale.
attribute vec4 aPosition;
attribute vec4 aNormal;
varying vec4 vColor;
uniform mat4 uscale, utranslate;
uniform vec4 light_position, light_ambient, light_diffuse, light_att;
uniform vec4 material_ambient, material_diffuse;

float attenuation(float d)
{
    return 1.0 / (light_att.x + d * (light_att.y + d * light_att.z));
}

vec3 transformNormal(vec4 n)
{
    vec3 scale = vec3(uscale[0][0], uscale[1][1], uscale[2][2]);
    return normalize(n.xyz / scale);
}

vec4 shade(vec3 p, vec3 n)
{
    vec3 toLight = light_position.xyz - p;
    float d = distance(light_position.xyz, p);
    float lambert = max(dot(toLight / d, n), 0.0);
    return light_ambient * material_ambient
        + attenuation(d) * lambert * (light_diffuse * material_diffuse);
}

void main()
{
    vec4 p = uscale * (utranslate * aPosition);
    vColor = shade(p.xyz, transformNormal(aNormal));
    gl_Position = p;
}
