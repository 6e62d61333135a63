// hw22.c  -- ambient + diffuse, per vertex
// 2학년 컴그 과제. 감쇠식 1/(a + b*d + c*d*d)
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

static GLuint sProgram;
static int sNV, sNF;
static GLfloat* sPos;
static GLfloat* sNrm;
static GLuint* sIdx;

// 셰이더 소스
static const char* VS =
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
    "    mat4 m = uscale * utranslate;\n"
    "    vec4 vp = m * aPosition;\n"
    "    vec3 vn = normalize((transpose(inverse(m)) * aNormal).xyz);\n"
    "    vec3 lv = light_position.xyz - vp.xyz;\n"
    "    float d = length(lv);\n"
    "    float a = light_att.x, b = light_att.y, c = light_att.z;\n"
    "    float denom = a + b + c * d * d;\n"
    "    float ndotl = max(dot(normalize(lv), vn), 0.0);\n"
    "    vColor = light_ambient * material_ambient\n"
    "           + ndotl * light_diffuse * material_diffuse / denom;\n"
    "    gl_Position = vp;\n"
    "}\n";

static const char* FS =
    "#version 140\n"
    "in vec4 vColor;\n"
    "void main(void) {\n"
    "    gl_FragColor = vColor;\n"
    "}\n";

// 모델 읽기
static void loadModel(const char* path)
{
    FILE* fp = fopen(path, "r");
    if (fp == NULL) {
        printf("모델 파일 열기 실패: %s\n", path);
        exit(1);
    }
    fscanf(fp, "%d %d", &sNV, &sNF);
    sPos = (GLfloat*)malloc(sizeof(GLfloat) * 4 * sNV);
    sNrm = (GLfloat*)malloc(sizeof(GLfloat) * 4 * sNV);
    sIdx = (GLuint*)malloc(sizeof(GLuint) * 3 * sNF);
    for (int i = 0; i < sNV; i++) {
        fscanf(fp, "%f %f %f", &sPos[4 * i], &sPos[4 * i + 1], &sPos[4 * i + 2]);
        sPos[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < sNV; i++) {
        fscanf(fp, "%f %f %f", &sNrm[4 * i], &sNrm[4 * i + 1], &sNrm[4 * i + 2]);
        sNrm[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < sNF; i++)
        fscanf(fp, "%u %u %u", &sIdx[3 * i], &sIdx[3 * i + 1], &sIdx[3 * i + 2]);
    fclose(fp);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 2.0, 2.0, 2.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.3, 1.0 };
    GLfloat mat_amb[4] = { 0.8, 0.8, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 0.8, 0.8, 1.0, 1.0 };
    GLuint loc;

    loc = glGetUniformLocation(sProgram, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(sProgram, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(sProgram, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(sProgram, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(sProgram, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(sProgram, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

static void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3];
    GLint loc;
    GLfloat scale[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    glShaderSource(vs, 1, &VS, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &FS, NULL);
    glCompileShader(fs);
    sProgram = glCreateProgram();
    glAttachShader(sProgram, vs);
    glAttachShader(sProgram, fs);
    glLinkProgram(sProgram);
    glUseProgram(sProgram);

    loadModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * sNV, sPos, GL_STATIC_DRAW);
    loc = glGetAttribLocation(sProgram, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * sNV, sNrm, GL_STATIC_DRAW);
    loc = glGetAttribLocation(sProgram, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * sNF, sIdx, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(sProgram, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(sProgram, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * sNF, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("hw22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
