// CSE HW#22 -- Phong ambient + diffuse with distance attenuation (per vertex)
// Author: J. Park
// Build: g++ hw22.cpp -lGLEW -lglut -lGL
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <fstream>
#include <iostream>
#include <vector>

static const char* kVertexShader = R"glsl(
#version 330 core
layout(location = 0) in vec4 aPosition;
layout(location = 1) in vec4 aNormal;

uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

out vec4 vColor;

void main()
{
    mat4 M = uscale * utranslate;
    vec4 worldPos = M * aPosition;
    vec3 n = normalize(mat3(transpose(inverse(M))) * aNormal.xyz);

    vec3 l = light_position.xyz - worldPos.xyz;   // direction to the light
    float dist = length(l);
    float attenuation = 1.0 / (light_att.x + light_att.y * dist + light_att.z * dist * dist);

    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = light_diffuse * material_diffuse * max(dot(n, l), 0.0) * attenuation;

    vColor = ambient + diffuse;
    gl_Position = worldPos;
}
)glsl";

static const char* kFragmentShader = R"glsl(
#version 330 core
in vec4 vColor;
out vec4 FragColor;
void main()
{
    FragColor = vColor;
}
)glsl";

struct Mesh {
    std::vector<GLfloat> positions;
    std::vector<GLfloat> normals;
    std::vector<GLuint> indices;
};

static GLuint gProgram = 0;
static GLuint gVao = 0;
static Mesh gMesh;

static bool loadTeapot(const char* path, Mesh& mesh)
{
    std::ifstream file(path);
    if (!file) {
        std::cerr << "could not open " << path << "\n";
        return false;
    }
    int nv = 0, nf = 0;
    file >> nv >> nf;
    mesh.positions.resize(4 * nv);
    mesh.normals.resize(4 * nv);
    mesh.indices.resize(3 * nf);
    for (int i = 0; i < nv; ++i) {
        file >> mesh.positions[4 * i] >> mesh.positions[4 * i + 1] >> mesh.positions[4 * i + 2];
        mesh.positions[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < nv; ++i) {
        file >> mesh.normals[4 * i] >> mesh.normals[4 * i + 1] >> mesh.normals[4 * i + 2];
        mesh.normals[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < 3 * nf; ++i) file >> mesh.indices[i];
    return true;
}

static GLuint compile(GLenum type, const char* src)
{
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &src, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        std::cerr << log << "\n";
    }
    return shader;
}

static void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.2f, 0.2f, 0.2f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 0.9f, 0.9f, 0.9f, 1.0f };

    glUniform4fv(glGetUniformLocation(gProgram, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(gProgram, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(gProgram, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(gProgram, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(gProgram, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(gProgram, "material_diffuse"), 1, mat_dif);
}

static void init()
{
    gProgram = glCreateProgram();
    glAttachShader(gProgram, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(gProgram, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(gProgram);
    glUseProgram(gProgram);

    if (!loadTeapot("teapot.obj", gMesh)) std::exit(1);

    GLuint vbo[3];
    glGenVertexArrays(1, &gVao);
    glBindVertexArray(gVao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, gMesh.positions.size() * sizeof(GLfloat), gMesh.positions.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, gMesh.normals.size() * sizeof(GLfloat), gMesh.normals.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, gMesh.indices.size() * sizeof(GLuint), gMesh.indices.data(), GL_STATIC_DRAW);

    GLfloat scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -12, 0, 1 };
    glUniformMatrix4fv(glGetUniformLocation(gProgram, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(gProgram, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();

    glEnable(GL_DEPTH_TEST);
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
}

static void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(gVao);
    glDrawElements(GL_TRIANGLES, (GLsizei)gMesh.indices.size(), GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
