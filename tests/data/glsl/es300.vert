#version 300 es
precision highp float;
in vec4 aPosition;
in vec4 aNormal;
uniform mat4 uscale;
uniform mat4 utranslate;
out vec3 vNormal;
void main() {
    vNormal = normalize((uscale * utranslate * aNormal).xyz);
    gl_Position = uscale * utranslate * aPosition;
}
