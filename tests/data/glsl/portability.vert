#version 130
in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;
uniform mat4 uModel;
void main(void) {
    mat4 mNormal = transpose(inverse(uModel));
    vColor = mNormal * aNormal * 0.5f;
    gl_Position = uModel * aPosition;
}
