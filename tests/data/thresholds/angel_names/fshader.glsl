#version 140
in vec4 color;
void main()
{
    gl_FragColor = color;
}
