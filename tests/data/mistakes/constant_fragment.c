/* HW#22 -- ambient + diffuse (Gouraud)
 * Fragment shader copied from HW#21 template. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int vertexN, faceN;
GLfloat *posData, *normData;
GLuint *idxData;

static char* vsSource =
"#version 140\n"
"in vec4 aPosition;\n"
"in vec4 aNormal;\n"
"out vec4 vColor;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec4 light_position;\n"
"uniform vec4 light_ambient;\n"
"uniform vec4 light_diffuse;\n"
"uniform vec4 light_att;\n"
"uniform vec4 material_ambient;\n"
"uniform vec4 material_diffuse;\n"
"void main(void) {\n"
"    vec4 vPosition = uscale * utranslate * aPosition;\n"
"    vec4 ambient = light_ambient * material_ambient;\n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate));\n"
"    vec3 N = normalize((mNormal * aNormal).xyz);\n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
"    float d = length(light_position.xyz - vPosition.xyz);\n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
"    vColor = ambient + diffuse;\n"
"    gl_Position = vPosition;\n"
"}\n";

static char* fsSource =
"#version 140\n"
"in vec4 vColor;\n"
"out vec4 fragColor;\n"
"void main(void) {\n"
"    fragColor = vec4(1.0, 0.5, 0.2, 1.0);\n"
"}\n";

void readModel(const char* path)
{
    FILE* fp = fopen(path, "r");
    int i;
    if (fp == NULL) { printf("error\n"); exit(0); }
    fscanf(fp, "%d %d", &vertexN, &faceN);
    posData = (GLfloat*)malloc(sizeof(GLfloat) * 4 * vertexN);
    normData = (GLfloat*)malloc(sizeof(GLfloat) * 4 * vertexN);
    idxData = (GLuint*)malloc(sizeof(GLuint) * 3 * faceN);
    for (i = 0; i < vertexN; i++) {
        fscanf(fp, "%f %f %f", &posData[4 * i], &posData[4 * i + 1], &posData[4 * i + 2]);
        posData[4 * i + 3] = 1.0;
    }
    for (i = 0; i < vertexN; i++) {
        fscanf(fp, "%f %f %f", &normData[4 * i], &normData[4 * i + 1], &normData[4 * i + 2]);
        normData[4 * i + 3] = 0.0;
    }
    for (i = 0; i < faceN; i++)
        fscanf(fp, "%d %d %d", &idxData[3 * i], &idxData[3 * i + 1], &idxData[3 * i + 2]);
    fclose(fp);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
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

void myinit(void)
{
    GLuint vs, fs, vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, (const GLchar**)&fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexN, posData, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexN, normData, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * faceN, idxData, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * faceN, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
