#version 130
in vec4 vColor;
in vec4 vNormal;
void main(void) {
    gl_FragColor = vColor + vNormal;
}
