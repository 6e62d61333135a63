#version 130
in vec4 vColor;
void main(void)
{
    gl_FragColor = vColor;
}
