// HW#22 Phong (ambient + diffuse), per vertex
// my uniform names: lightPosition, lightAmbient, lightDiffuse, lightAttenuation,
// materialAmbient, materialDiffuse (set in setLightAndMaterial from the light_/mat_ arrays)
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint program;
int numV, numT;
GLfloat *arrV, *arrN;
GLuint *arrT;

const char* vertexSrc =
"#version 150\n"
"in vec4 aPosition;\n"
"in vec4 aNormal;\n"
"out vec4 color;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec4 lightPosition;\n"
"uniform vec4 lightAmbient;\n"
"uniform vec4 lightDiffuse;\n"
"uniform vec4 lightAttenuation;\n"
"uniform vec4 materialAmbient;\n"
"uniform vec4 materialDiffuse;\n"
"void main() {\n"
"    mat4 modelMatrix = uscale * utranslate;\n"
"    vec4 position = modelMatrix * aPosition;\n"
"    vec3 normal = normalize((transpose(inverse(modelMatrix)) * aNormal).xyz);\n"
"    vec3 lightVec = normalize(lightPosition.xyz - position.xyz);\n"
"    float dist = length(lightPosition.xyz - position.xyz);\n"
"    float attFactor = lightAttenuation.x + lightAttenuation.y * dist + lightAttenuation.z * dist * dist;\n"
"    float lambert = dot(normal, lightVec);\n"
"    vec4 ambientTerm = lightAmbient * materialAmbient;\n"
"    vec4 diffuseTerm = lambert * lightDiffuse * materialDiffuse / attFactor;\n"
"    color = ambientTerm + diffuseTerm;\n"
"    gl_Position = position;\n"
"}\n";

const char* fragmentSrc =
"#version 150\n"
"in vec4 color;\n"
"out vec4 outColor;\n"
"void main() {\n"
"    outColor = color;\n"
"}\n";

void readModel(const char* file)
{
    FILE* fp = fopen(file, "r");
    int i;
    if (!fp) { printf("can't open %s\n", file); exit(1); }
    fscanf(fp, "%d %d", &numV, &numT);
    arrV = (GLfloat*)malloc(sizeof(GLfloat) * 4 * numV);
    arrN = (GLfloat*)malloc(sizeof(GLfloat) * 4 * numV);
    arrT = (GLuint*)malloc(sizeof(GLuint) * 3 * numT);
    for (i = 0; i < numV; i++) {
        fscanf(fp, "%f %f %f", &arrV[4 * i], &arrV[4 * i + 1], &arrV[4 * i + 2]);
        arrV[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < numV; i++) {
        fscanf(fp, "%f %f %f", &arrN[4 * i], &arrN[4 * i + 1], &arrN[4 * i + 2]);
        arrN[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < numT; i++)
        fscanf(fp, "%u %u %u", &arrT[3 * i], &arrT[3 * i + 1], &arrT[3 * i + 2]);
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

    glUniform4fv(glGetUniformLocation(program, "lightPosition"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(program, "lightAmbient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(program, "lightDiffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(program, "lightAttenuation"), 1, light_att);
    glUniform4fv(glGetUniformLocation(program, "materialAmbient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(program, "materialDiffuse"), 1, mat_dif);
}

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3];
    GLint loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    glShaderSource(vs, 1, &vertexSrc, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fragmentSrc, NULL);
    glCompileShader(fs);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glUseProgram(program);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * numV, arrV, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * numV, arrN, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * numT, arrT, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * numT, GL_UNSIGNED_INT, 0);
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
