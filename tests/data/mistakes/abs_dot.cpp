// ----------------------------------------------------------------------------
//  HW#22 : Ambient + Diffuse reflection with distance attenuation
//  GLSL 4.50 core, C++17, freeglut + GLEW
//  The teapot normals look inverted on some triangles, so I use abs() to be safe.
// ----------------------------------------------------------------------------
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

const char* VERT = R"(#version 450 core
layout (location = 0) in vec4 aPosition;
layout (location = 1) in vec4 aNormal;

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
    mat4 model = uscale * utranslate;
    vec4 pos = model * aPosition;
    vec3 N = normalize(vec3(transpose(inverse(model)) * aNormal));
    vec3 toLight = light_position.xyz - pos.xyz;
    vec3 L = normalize(toLight);
    float d = length(toLight);
    float atten = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);
    float cosTheta = abs(dot(N, L));
    vColor = light_ambient * material_ambient
           + atten * cosTheta * light_diffuse * material_diffuse;
    gl_Position = pos;
}
)";

const char* FRAG = R"(#version 450 core
in vec4 vColor;
layout (location = 0) out vec4 outColor;
void main()
{
    outColor = vColor;
}
)";

GLuint program = 0, vao = 0;
GLsizei indexCount = 0;

struct Teapot {
    std::vector<std::array<float, 4>> pos, nrm;
    std::vector<unsigned> tri;
};

bool readTeapot(const std::string& path, Teapot& t)
{
    std::ifstream in(path);
    if (!in) return false;
    size_t nv, nf;
    in >> nv >> nf;
    t.pos.resize(nv);
    t.nrm.resize(nv);
    t.tri.resize(nf * 3);
    for (auto& p : t.pos) { in >> p[0] >> p[1] >> p[2]; p[3] = 1.0f; }
    for (auto& n : t.nrm) { in >> n[0] >> n[1] >> n[2]; n[3] = 0.0f; }
    for (auto& i : t.tri) in >> i;
    return true;
}

GLuint buildProgram()
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(vs, 1, &VERT, nullptr);
    glShaderSource(fs, 1, &FRAG, nullptr);
    glCompileShader(vs);
    glCompileShader(fs);
    GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    return p;
}

void setLightAndMaterial()
{
    const GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    const GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    const GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    const GLfloat light_att[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
    const GLfloat mat_amb[4] = { 0.7f, 0.7f, 0.7f, 1.0f };
    const GLfloat mat_dif[4] = { 0.7f, 0.7f, 0.7f, 1.0f };
    glUniform4fv(glGetUniformLocation(program, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(program, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(program, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(program, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(program, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(program, "material_diffuse"), 1, mat_dif);
}

void init()
{
    program = buildProgram();
    glUseProgram(program);

    Teapot t;
    if (!readTeapot("teapot.obj", t)) {
        std::fprintf(stderr, "teapot.obj missing\n");
        std::exit(1);
    }
    indexCount = static_cast<GLsizei>(t.tri.size());

    GLuint vbo[3];
    glCreateVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, t.pos.size() * sizeof(t.pos[0]), t.pos.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, t.nrm.size() * sizeof(t.nrm[0]), t.nrm.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, t.tri.size() * sizeof(unsigned), t.tri.data(), GL_STATIC_DRAW);

    const GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    const GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();

    glEnable(GL_DEPTH_TEST);
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
}

void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

} // namespace

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(4, 5);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 Phong ambient+diffuse");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
