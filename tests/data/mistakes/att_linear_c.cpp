// HW#22  Phong: ambient + diffuse, attenuation 1/(a + b d + c d^2)
// C++ / freeglut, shaders in raw strings, GLSL 1.40
#include <GL/glew.h>
#include <GL/glut.h>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace std;

GLuint shaderProg;
vector<GLfloat> V, N;
vector<GLuint> F;

const char* vsCode = R"(#version 140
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

float attenuate(float d)
{
    // a + b*d + c*d^2
    return 1.0 / (light_att.x + light_att.y * d + light_att.z * d);
}

void main()
{
    vec4 p = uscale * utranslate * aPosition;
    vec3 n = normalize((transpose(inverse(uscale * utranslate)) * aNormal).xyz);
    vec3 l = normalize(light_position.xyz - p.xyz);
    float dist = length(light_position.xyz - p.xyz);

    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = attenuate(dist) * max(dot(l, n), 0.0) * light_diffuse * material_diffuse;
    vColor = ambient + diffuse;
    gl_Position = p;
}
)";

const char* fsCode = R"(#version 140
in vec4 vColor;
void main()
{
    gl_FragColor = vColor;
}
)";

void readModel(const char* fname)
{
    FILE* fp = fopen(fname, "r");
    if (!fp) { printf("cannot open %s\n", fname); exit(1); }
    int nv, nf;
    fscanf(fp, "%d %d", &nv, &nf);
    V.resize(nv * 4);
    N.resize(nv * 4);
    F.resize(nf * 3);
    for (int i = 0; i < nv; i++) {
        fscanf(fp, "%f %f %f", &V[i * 4], &V[i * 4 + 1], &V[i * 4 + 2]);
        V[i * 4 + 3] = 1.0f;
    }
    for (int i = 0; i < nv; i++) {
        fscanf(fp, "%f %f %f", &N[i * 4], &N[i * 4 + 1], &N[i * 4 + 2]);
        N[i * 4 + 3] = 0.0f;
    }
    for (int i = 0; i < nf * 3; i++) fscanf(fp, "%u", &F[i]);
    fclose(fp);
}

void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.2f, 0.2f, 0.2f, 1.0f };
    GLfloat light_dif[4] = { 3.0f, 3.0f, 3.0f, 1.0f };
    GLfloat light_att[4] = { 0.5f, 0.2f, 0.5f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLint loc;
    loc = glGetUniformLocation(shaderProg, "light_position"); glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(shaderProg, "light_ambient"); glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(shaderProg, "light_diffuse"); glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(shaderProg, "light_att"); glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(shaderProg, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(shaderProg, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

void init()
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(vs, 1, &vsCode, NULL);
    glShaderSource(fs, 1, &fsCode, NULL);
    glCompileShader(vs);
    glCompileShader(fs);
    shaderProg = glCreateProgram();
    glAttachShader(shaderProg, vs);
    glAttachShader(shaderProg, fs);
    glLinkProgram(shaderProg);
    glUseProgram(shaderProg);

    readModel("teapot.obj");
    GLuint buf[3];
    glGenBuffers(3, buf);
    glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
    glBufferData(GL_ARRAY_BUFFER, V.size() * sizeof(GLfloat), &V[0], GL_STATIC_DRAW);
    GLint posLoc = glGetAttribLocation(shaderProg, "aPosition");
    glEnableVertexAttribArray(posLoc);
    glVertexAttribPointer(posLoc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, buf[1]);
    glBufferData(GL_ARRAY_BUFFER, N.size() * sizeof(GLfloat), &N[0], GL_STATIC_DRAW);
    GLint norLoc = glGetAttribLocation(shaderProg, "aNormal");
    glEnableVertexAttribArray(norLoc);
    glVertexAttribPointer(norLoc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, F.size() * sizeof(GLuint), &F[0], GL_STATIC_DRAW);

    GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(shaderProg, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(shaderProg, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, (GLsizei)F.size(), GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 Phong");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
