#version 130
in vec4 vColor;
void main() {
    gl_FragColor = vColor;
}
