#shader vertex
#version 330 core
layout(location = 0) in vec3 position;
out vec3 vNormal;
void main() { vNormal = position; gl_Position = vec4(position, 1.0); }

#shader fragment
#version 330 core
in vec3 vNormal;
out vec4 color;
void main() { color = vec4(vNormal, 1.0); }
