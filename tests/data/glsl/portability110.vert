// GLSL 1.10 has no matrix-from-matrix constructors and no float suffix.
attribute vec4 aPosition;
attribute vec3 aNormal;
varying vec3 vNormal;
uniform mat4 uModel;
void main() {
    vNormal = mat3(uModel) * aNormal * 1.0f;
    gl_Position = uModel * aPosition;
}
