// HW#22 -- shaders in lighting.vert / lighting.frag, read with std::ifstream.
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

GLuint prog, vao;
GLsizei nIndices;

std::string loadText(const char* path)
{
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

GLuint compileFile(GLenum type, const char* path)
{
    std::string text = loadText(path);
    const char* src = text.c_str();
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(s, 1024, nullptr, log);
        std::cerr << path << ": " << log << std::endl;
    }
    return s;
}

void readModel(const char* path, std::vector<float>& v, std::vector<float>& n, std::vector<unsigned>& f)
{
    std::ifstream in(path);
    int nv, nf;
    in >> nv >> nf;
    v.resize(4 * nv); n.resize(4 * nv); f.resize(3 * nf);
    for (int i = 0; i < nv; i++) { in >> v[4*i] >> v[4*i+1] >> v[4*i+2]; v[4*i+3] = 1.0f; }
    for (int i = 0; i < nv; i++) { in >> n[4*i] >> n[4*i+1] >> n[4*i+2]; n[4*i+3] = 0.0f; }
    for (auto& x : f) in >> x;
}

void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 1.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLint loc;
    loc = glGetUniformLocation(prog, "light_position"); glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "light_ambient"); glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "light_diffuse"); glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "light_att"); glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

void init()
{
    prog = glCreateProgram();
    glAttachShader(prog, compileFile(GL_VERTEX_SHADER, "lighting.vert"));
    glAttachShader(prog, compileFile(GL_FRAGMENT_SHADER, "lighting.frag"));
    glLinkProgram(prog);
    glUseProgram(prog);

    std::vector<float> v, n;
    std::vector<unsigned> f;
    readModel("teapot.obj", v, n, f);
    nIndices = (GLsizei)f.size();
    GLuint vbo[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, v.size() * sizeof(float), v.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, n.size() * sizeof(float), n.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, f.size() * sizeof(unsigned), f.data(), GL_STATIC_DRAW);

    GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, nIndices, GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 helper");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
