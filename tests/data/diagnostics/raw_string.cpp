// A raw string literal: an undeclared name, reported at its own line.
const char* vertexShaderSource = R"glsl(
#version 330 core
layout (location = 0) in vec3 aPos;
out vec3 color;
void main()
{
    color = lightColour * aPos;
    gl_Position = vec4(aPos, 1.0);
}
)glsl";
const char* fragmentShaderSource = R"glsl(
#version 330 core
in vec3 color;
out vec4 FragColor;
void main() { FragColor = vec4(color, 1.0); }
)glsl";
