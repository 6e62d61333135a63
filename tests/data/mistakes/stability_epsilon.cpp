// HW22 - Phong ambient + diffuse with attenuation (per vertex)
// I divide by (dist + EPS) so that a light sitting on a vertex never divides by zero.
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <cstdio>
#include <vector>

static const char *vertexSrc = R"GLSL(
#version 330 core
layout(location = 0) in vec4 aPosition;
layout(location = 1) in vec4 aNormal;
out vec4 vColor;

uniform mat4 uscale, utranslate;
uniform vec4 light_position, light_ambient, light_diffuse, light_att;
uniform vec4 material_ambient, material_diffuse;

const float EPS = 0.0001;

void main()
{
    mat4 model = uscale * utranslate;
    vec4 pos = model * aPosition;
    vec3 n = normalize(mat3(transpose(inverse(model))) * aNormal.xyz);
    vec3 toLight = light_position.xyz - pos.xyz;
    float dist = length(toLight);
    vec3 l = toLight / (dist + EPS);
    float att = 1.0 / (light_att.x + light_att.y * dist + light_att.z * dist * dist);
    vColor = light_ambient * material_ambient
           + att * max(dot(n, l), 0.0) * light_diffuse * material_diffuse;
    gl_Position = pos;
}
)GLSL";

static const char *fragmentSrc = R"GLSL(
#version 330 core
in vec4 vColor;
out vec4 fragColor;
void main() { fragColor = vColor; }
)GLSL";

std::vector<float> verts, norms;

static GLuint compile(GLenum type, const char *src)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    return s;
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutCreateWindow("hw22");
    glewInit();
    GLuint prog = glCreateProgram();
    glAttachShader(prog, compile(GL_VERTEX_SHADER, vertexSrc));
    glAttachShader(prog, compile(GL_FRAGMENT_SHADER, fragmentSrc));
    glLinkProgram(prog);
    glUseProgram(prog);
    GLfloat lp[] = {1.0f, 1.0f, -1.0f, 1.0f}, la[] = {0.3f, 0.3f, 0.3f, 1.0f};
    GLfloat ld[] = {1.0f, 1.0f, 1.0f, 1.0f}, at[] = {1.0f, 1.0f, 0.0f, 1.0f};
    glUniform4fv(glGetUniformLocation(prog, "light_position"), 1, lp);
    glUniform4fv(glGetUniformLocation(prog, "light_ambient"), 1, la);
    glUniform4fv(glGetUniformLocation(prog, "light_diffuse"), 1, ld);
    glUniform4fv(glGetUniformLocation(prog, "light_att"), 1, at);
    glutMainLoop();
    return 0;
}
