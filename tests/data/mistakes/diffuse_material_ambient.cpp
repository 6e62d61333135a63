/*
 * HW#22  -  Ambient + diffuse reflection (per vertex), GLSL 3.30
 * C++ raw string shaders; teapot read with fscanf.
 */
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <cstdio>
#include <cstdlib>

static GLuint prog, vao;
static int vertexNum, faceNum;
static float* vertexPos;
static float* vertexNormal;
static unsigned* faceIndex;

static const char* vsSource = R"(
#version 330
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
void main(void)
{
    vec4 vPosition = uscale * utranslate * aPosition;
    mat4 mNormal = transpose(inverse(uscale * utranslate));
    vec3 N = normalize((mNormal * aNormal).xyz);
    vec3 L = normalize(light_position.xyz - vPosition.xyz);
    float d = length(light_position.xyz - vPosition.xyz);
    float denom = light_att.x + light_att.y * d + light_att.z * d * d;
    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_ambient / denom;
    vColor = ambient + diffuse;
    gl_Position = vPosition;
}
)";

static const char* fsSource = R"(
#version 330
in vec4 vColor;
out vec4 fragColor;
void main(void)
{
    fragColor = vColor;
}
)";

static void readModel(const char* filename)
{
    FILE* fp = std::fopen(filename, "r");
    if (!fp) { std::printf("model not found\n"); std::exit(1); }
    std::fscanf(fp, "%d %d", &vertexNum, &faceNum);
    vertexPos = new float[4 * vertexNum];
    vertexNormal = new float[4 * vertexNum];
    faceIndex = new unsigned[3 * faceNum];
    for (int i = 0; i < vertexNum; i++) {
        std::fscanf(fp, "%f %f %f", &vertexPos[4 * i], &vertexPos[4 * i + 1], &vertexPos[4 * i + 2]);
        vertexPos[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < vertexNum; i++) {
        std::fscanf(fp, "%f %f %f", &vertexNormal[4 * i], &vertexNormal[4 * i + 1], &vertexNormal[4 * i + 2]);
        vertexNormal[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < 3 * faceNum; i++) std::fscanf(fp, "%u", &faceIndex[i]);
    std::fclose(fp);
}

static void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 0.4f, 0.4f, 0.4f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 0.9f, 0.3f, 1.0f };
    GLuint loc;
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

static void myinit()
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(vs, 1, &vsSource, nullptr);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fsSource, nullptr);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glBindAttribLocation(prog, 0, "aPosition");
    glBindAttribLocation(prog, 1, "aNormal");
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    GLuint vbo[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * vertexNum, vertexPos, GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * vertexNum, vertexNormal, GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(unsigned) * 3 * faceNum, faceIndex, GL_STATIC_DRAW);

    GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void mydisplay()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, 3 * faceNum, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_COMPATIBILITY_PROFILE);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
