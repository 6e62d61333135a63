/*
 * HW#22  Phong ambient + diffuse (per vertex)
 * 빛과 재질은 RGB 세 개만 있으면 되니까 vec3 로 넘김 (glUniform3fv).
 * 감쇠 계수도 (a, b, c) vec3 하나로.  알파는 셰이더에서 1.0 으로 붙임.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint shaderProgram;
int numVertices, numFaces;
float *vertexData, *normalData;   /* x y z  (3 floats per vertex) */
unsigned int *faceData;

const char *vertexShaderSource =
"#version 150\n"
"in vec3 vertexPosition;\n"
"in vec3 vertexNormal;\n"
"out vec4 shade;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec3 lightPos;\n"
"uniform vec3 lightAmbient;\n"
"uniform vec3 lightDiffuse;\n"
"uniform vec3 attenuation;   // a, b, c\n"
"uniform vec3 matAmbient;\n"
"uniform vec3 matDiffuse;\n"
"void main() {\n"
"    mat4 M = uscale * utranslate;\n"
"    vec4 P = M * vec4(vertexPosition, 1.0);\n"
"    vec3 N = normalize((transpose(inverse(M)) * vec4(vertexNormal, 0.0)).xyz);\n"
"    vec3 L = lightPos - P.xyz;\n"
"    float d = length(L);\n"
"    L = L / d;\n"
"    float f = 1.0 / dot(attenuation, vec3(1.0, d, d * d));\n"
"    vec3 ambient = lightAmbient * matAmbient;\n"
"    vec3 diffuse = f * max(dot(N, L), 0.0) * lightDiffuse * matDiffuse;\n"
"    shade = vec4(ambient + diffuse, 1.0);\n"
"    gl_Position = P;\n"
"}\n";

const char *fragmentShaderSource =
"#version 150\n"
"in vec4 shade;\n"
"out vec4 color;\n"
"void main() {\n"
"    color = shade;\n"
"}\n";

void setLightAndMaterial(void)
{
    GLfloat lightPos[3]     = { 2.0f, 2.0f, -2.0f };
    GLfloat lightAmbient[3] = { 0.3f, 0.3f, 0.3f };
    GLfloat lightDiffuse[3] = { 1.0f, 1.0f, 1.0f };
    GLfloat attenuation[3]  = { 1.0f, 0.0f, 0.0f };
    GLfloat matAmbient[3]   = { 1.0f, 1.0f, 1.0f };
    GLfloat matDiffuse[3]   = { 1.0f, 1.0f, 1.0f };

    glUniform3fv(glGetUniformLocation(shaderProgram, "lightPos"), 1, lightPos);
    glUniform3fv(glGetUniformLocation(shaderProgram, "lightAmbient"), 1, lightAmbient);
    glUniform3fv(glGetUniformLocation(shaderProgram, "lightDiffuse"), 1, lightDiffuse);
    glUniform3fv(glGetUniformLocation(shaderProgram, "attenuation"), 1, attenuation);
    glUniform3fv(glGetUniformLocation(shaderProgram, "matAmbient"), 1, matAmbient);
    glUniform3fv(glGetUniformLocation(shaderProgram, "matDiffuse"), 1, matDiffuse);
}

/* 수업에서 준 teapot.obj 형식: 개수, 정점, 법선, 삼각형 인덱스 */
int loadModel(const char *path)
{
    FILE *fp = fopen(path, "r");
    int i;
    if (!fp) return 0;
    fscanf(fp, "%d %d", &numVertices, &numFaces);
    vertexData = (float *)malloc(3 * numVertices * sizeof(float));
    normalData = (float *)malloc(3 * numVertices * sizeof(float));
    faceData = (unsigned int *)malloc(3 * numFaces * sizeof(unsigned int));
    for (i = 0; i < 3 * numVertices; i++) fscanf(fp, "%f", &vertexData[i]);
    for (i = 0; i < 3 * numVertices; i++) fscanf(fp, "%f", &normalData[i]);
    for (i = 0; i < 3 * numFaces; i++) fscanf(fp, "%u", &faceData[i]);
    fclose(fp);
    return 1;
}

GLuint makeShader(GLenum type, const char *src)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    return s;
}

void init(void)
{
    GLuint buf[3];
    GLint attr;
    GLfloat S[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat T[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };

    shaderProgram = glCreateProgram();
    glAttachShader(shaderProgram, makeShader(GL_VERTEX_SHADER, vertexShaderSource));
    glAttachShader(shaderProgram, makeShader(GL_FRAGMENT_SHADER, fragmentShaderSource));
    glLinkProgram(shaderProgram);
    glUseProgram(shaderProgram);

    if (!loadModel("teapot.obj")) { printf("teapot.obj 없음\n"); exit(1); }
    glGenBuffers(3, buf);
    glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
    glBufferData(GL_ARRAY_BUFFER, 3 * numVertices * sizeof(float), vertexData, GL_STATIC_DRAW);
    attr = glGetAttribLocation(shaderProgram, "vertexPosition");
    glVertexAttribPointer(attr, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(attr);
    glBindBuffer(GL_ARRAY_BUFFER, buf[1]);
    glBufferData(GL_ARRAY_BUFFER, 3 * numVertices * sizeof(float), normalData, GL_STATIC_DRAW);
    attr = glGetAttribLocation(shaderProgram, "vertexNormal");
    glVertexAttribPointer(attr, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(attr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, 3 * numFaces * sizeof(unsigned int), faceData,
                 GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(shaderProgram, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(shaderProgram, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * numFaces, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(600, 600);
    glutCreateWindow("HW22 vec3");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
