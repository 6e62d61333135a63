#version 330 core
// Correct, written differently: GLSL 3.30 core, layout(location) attributes, shaded per
// fragment (the position and the normal interpolated), the normal matrix as a mat3.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
out vec3 worldPosition;
out vec3 worldNormal;
uniform mat4 uscale;
uniform mat4 utranslate;

void main()
{
    mat4 model = uscale * utranslate;
    vec4 p = model * vec4(aPosition, 1.0);
    worldPosition = p.xyz;
    worldNormal = normalize(transpose(inverse(mat3(model))) * aNormal);
    gl_Position = p;
}
