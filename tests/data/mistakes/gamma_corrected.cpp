// HW#22 -- ambient + diffuse + attenuation, Gouraud, GLSL 3.30 core
// I added gamma correction in the fragment shader (LearnOpenGL says monitors need it).
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <cstdio>
#include <fstream>
#include <vector>

GLuint program, vao;
std::vector<float> verts, norms;
std::vector<unsigned> tris;

const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec4 aPosition;
layout(location = 1) in vec4 aNormal;
out vec3 vColor;
uniform mat4 uscale;
uniform mat4 utranslate;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;
void main()
{
    mat4 model = uscale * utranslate;
    vec3 P = vec3(model * aPosition);
    vec3 N = normalize(mat3(transpose(inverse(model))) * aNormal.xyz);
    vec3 L = normalize(light_position.xyz - P);
    float d = length(light_position.xyz - P);
    float att = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);
    vec3 ambient = light_ambient.rgb * material_ambient.rgb;
    vec3 diffuse = att * max(dot(N, L), 0.0) * light_diffuse.rgb * material_diffuse.rgb;
    vColor = ambient + diffuse;
    gl_Position = model * aPosition;
}
)";

const char* fragment_shader = R"(#version 330 core
in vec3 vColor;
out vec4 FragColor;
void main()
{
    const float gamma = 2.2;
    FragColor = vec4(pow(vColor, vec3(1.0 / gamma)), 1.0);
}
)";

bool loadModel(const char* name)
{
    std::ifstream in(name);
    if (!in.is_open()) return false;
    int nv, nf;
    in >> nv >> nf;
    verts.assign(4 * nv, 0.0f);
    norms.assign(4 * nv, 0.0f);
    tris.assign(3 * nf, 0);
    for (int i = 0; i < nv; ++i) { in >> verts[4*i] >> verts[4*i+1] >> verts[4*i+2]; verts[4*i+3] = 1.0f; }
    for (int i = 0; i < nv; ++i) { in >> norms[4*i] >> norms[4*i+1] >> norms[4*i+2]; }
    for (auto& t : tris) in >> t;
    return true;
}

void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.1f, 0.1f, 0.1f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 0.2f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 0.8f, 0.3f, 0.3f, 1.0f };
    glUniform4fv(glGetUniformLocation(program, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(program, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(program, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(program, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(program, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(program, "material_diffuse"), 1, mat_dif);
}

GLuint compile(GLenum type, const char* src)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    return s;
}

void init()
{
    program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, vertex_shader));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, fragment_shader));
    glLinkProgram(program);
    glUseProgram(program);
    if (!loadModel("teapot.obj")) { std::puts("teapot.obj?"); std::exit(1); }

    GLuint vbo[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, verts.size() * 4, verts.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, norms.size() * 4, norms.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, tris.size() * 4, tris.data(), GL_STATIC_DRAW);

    GLfloat s[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat t[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, s);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, t);
    setLightAndMaterial();
    glEnable(GL_DEPTH_TEST);
    glClearColor(1, 1, 1, 1);
}

void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, (GLsizei)tris.size(), GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 gamma");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
