--Vertex--
#version 330 core
layout (location = 0) in vec3 aPos;
out vec3 vColor;
void main() { vColor = aPos; gl_Position = vec4(aPos, 1.0); }
--Fragment--
#version 330 core
in vec3 vColor;
out vec4 FragColor;
void main() { FragColor = vec4(vColor, 1.0); }
