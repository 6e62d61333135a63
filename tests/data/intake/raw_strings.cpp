// C++ raw strings: R"(...)", a delimiter R"GLSL(...)GLSL" whose text holds )" itself,
// and u8R / LR prefixes. Backslashes and "quotes" inside stay as written.
#include <string>

const char* vertexShaderSource = R"(#version 330 core
layout (location = 0) in vec3 aPos;
out vec3 vNormal; // "not a C string"
void main() { vNormal = aPos; gl_Position = vec4(aPos, 1.0); }
)";

std::string fragmentShaderSource = u8R"GLSL(#version 330 core
in vec3 vNormal; // a comment with )" and \n in it
out vec4 FragColor;
void main() { FragColor = vec4(normalize(vNormal), 1.0); }
)GLSL";

const wchar_t* note = LR"(not a shader)";
