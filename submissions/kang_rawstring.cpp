// HW#22 Kang (C++)
// Correct. The shaders are C++11 raw string literals R"(...)", GLSL 1.50.
// The teapot is read with std::ifstream into std::vector.
// Light and material: the lecture's "Diffuse + Ambient Example (1)".
#include <GL/glew.h>
#include <GL/glut.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <vector>

static const char* vsSource = R"(#version 150
in vec4 aPosition;
in vec4 aNormal;
out vec4 vColor;

uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;

void main(void) {
    vec4 vPosition = uscale * utranslate * aPosition;
    vec4 ambient = light_ambient * material_ambient;

    mat4 mNormal = transpose(inverse(uscale * utranslate));
    vec3 N = normalize((mNormal * aNormal).xyz);
    vec3 L = normalize(light_position.xyz - vPosition.xyz);

    float d = distance(light_position.xyz, vPosition.xyz);
    float denom = light_att.x + light_att.y * d + light_att.z * d * d;
    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;

    vColor = ambient + diffuse;
    gl_Position = vPosition;
}
)";

static const char* fsSource = R"(#version 150
in vec4 vColor;
out vec4 outColor;
void main(void) {
    outColor = vColor;
}
)";

GLuint prog;
std::vector<GLfloat> vertices, normals;
std::vector<GLuint> indices;

bool readModel(const char* filename) {
    std::ifstream in(filename);
    if (!in) {
        std::cerr << "cannot open " << filename << std::endl;
        return false;
    }
    int nv = 0, nf = 0;
    in >> nv >> nf;
    vertices.resize(4 * nv);
    normals.resize(4 * nv);
    indices.resize(3 * nf);
    for (int i = 0; i < nv; i++) {
        in >> vertices[4 * i] >> vertices[4 * i + 1] >> vertices[4 * i + 2];
        vertices[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < nv; i++) {
        in >> normals[4 * i] >> normals[4 * i + 1] >> normals[4 * i + 2];
        normals[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < 3 * nf; i++)
        in >> indices[i];
    return true;
}

void setLightAndMaterial() {
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLint loc;

    loc = glGetUniformLocation(prog, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

GLuint makeShader(GLenum kind, const char* text) {
    GLuint shader = glCreateShader(kind);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
        std::cerr << log << std::endl;
    }
    return shader;
}

void myinit() {
    prog = glCreateProgram();
    glAttachShader(prog, makeShader(GL_VERTEX_SHADER, vsSource));
    glAttachShader(prog, makeShader(GL_FRAGMENT_SHADER, fsSource));
    glBindFragDataLocation(prog, 0, "outColor");
    glLinkProgram(prog);
    glUseProgram(prog);

    if (!readModel("teapot.obj")) std::exit(1);

    GLuint vao, vbo[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(GLfloat), vertices.data(), GL_STATIC_DRAW);
    GLint loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, normals.size() * sizeof(GLfloat), normals.data(), GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLuint), indices.data(), GL_STATIC_DRAW);

    GLfloat scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0f, 0, 1 };
    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();

    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay() {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, (GLsizei)indices.size(), GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 - Kang");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
