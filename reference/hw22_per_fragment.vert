#version 140
// HW#22 shaded per fragment: the same model as hw22.vert, with the position and normal
// interpolated and the lighting computed in the fragment shader. Students who shade per
// fragment are graded against this form too (both are correct Phong ambient + diffuse).
in vec4 aPosition;
in vec4 aNormal;
out vec3 vPosition;
out vec3 vNormal;
uniform mat4 uscale;
uniform mat4 utranslate;
void main(void) {
    vec4 position = uscale * utranslate * aPosition;
    vPosition = position.xyz;
    vNormal = (transpose(inverse(uscale * utranslate)) * aNormal).xyz;
    gl_Position = position;
}
