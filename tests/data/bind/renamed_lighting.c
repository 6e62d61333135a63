/* HW#22 ambient + diffuse (감쇠 포함), per-vertex
   수업 코드를 바탕으로 작성. 조명 관련 uniform 이름만 uLight..., uMat... 로 바꿈
   (이름이 길어서 줄였음). 변환과 attribute 이름은 수업 그대로. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int nv, nf;
GLfloat *vtx, *nrm;
GLuint *idx;

static char* vsSource = "#version 140 \n"
"in vec4 aPosition; \n"
"in vec4 aNormal; \n"
"out vec4 vColor; \n"
"uniform mat4 uscale; \n"
"uniform mat4 utranslate; \n"
"uniform vec4 uLightPos; \n"
"uniform vec4 uLightAmb; \n"
"uniform vec4 uLightDif; \n"
"uniform vec4 uLightAtt; \n"
"uniform vec4 uMatAmb; \n"
"uniform vec4 uMatDif; \n"
"void main(void) { \n"
"    vec4 vPosition = uscale * utranslate * aPosition; \n"
"    vec4 ambient = uLightAmb * uMatAmb; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec3 N = normalize((mNormal * aNormal).xyz); \n"
"    vec3 toLight = uLightPos.xyz - vPosition.xyz; \n"
"    vec3 L = normalize(toLight); \n"
"    float d = length(toLight); \n"
"    float denom = uLightAtt.x + uLightAtt.y * d + uLightAtt.z * d * d; \n"
"    vec4 diffuse = max(dot(L, N), 0.0) * uLightDif * uMatDif / denom; \n"
"    vColor = ambient + diffuse; \n"
"    gl_Position = vPosition; \n"
"}";

static char* fsSource = "#version 140 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    gl_FragColor = vColor; \n"
"}";

/* 조명, 재질 설정 (Diffuse + Ambient Example (1) 값) */
void setLightAndMaterial(void) {
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLuint loc;

    loc = glGetUniformLocation(prog, "uLightPos");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "uLightAmb");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "uLightDif");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "uLightAtt");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "uMatAmb");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "uMatDif");
    glUniform4fv(loc, 1, mat_dif);
}

/* teapot.obj: 정점 수, 면 수, 정점들, 법선들, 인덱스들 */
void readModel(const char* name) {
    FILE* f = fopen(name, "r");
    int i;
    if (f == NULL) { printf("file open error: %s\n", name); exit(1); }
    fscanf(f, "%d %d", &nv, &nf);
    vtx = (GLfloat*)malloc(sizeof(GLfloat) * 4 * nv);
    nrm = (GLfloat*)malloc(sizeof(GLfloat) * 4 * nv);
    idx = (GLuint*)malloc(sizeof(GLuint) * 3 * nf);
    for (i = 0; i < nv; i++) {
        fscanf(f, "%f %f %f", &vtx[4 * i], &vtx[4 * i + 1], &vtx[4 * i + 2]);
        vtx[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < nv; i++) {
        fscanf(f, "%f %f %f", &nrm[4 * i], &nrm[4 * i + 1], &nrm[4 * i + 2]);
        nrm[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < 3 * nf; i++)
        fscanf(f, "%u", &idx[i]);
    fclose(f);
}

void myinit(void) {
    GLuint vs, fs, vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0, 0, 1 };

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
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nv, vtx, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nv, nrm, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * nf, idx, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();

    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * nf, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 ambient + diffuse");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
