#version 410 core

in vec4 vColor;
out vec4 outColor;

void main()
{
    outColor = vColor;
}
