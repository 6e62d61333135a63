/* 컴퓨터그래픽스 HW#22 - ambient + diffuse (감쇠 포함)
 * 학번 2021xxxxxx
 * 수업 예제 코드 수정해서 작성함. 정점 셰이더에서 조명 계산 (per vertex)
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int nVert, nFace;
GLfloat *vPos, *vNor;
GLuint *fIdx;

/* 정점 셰이더 */
static char* vsSource = "#version 130 \n"
"in vec4 aPosition; \n"
"in vec4 aNormal; \n"
"out vec4 vColor; \n"
"uniform mat4 uscale; \n"
"uniform mat4 utranslate; \n"
"uniform vec4 light_position; \n"
"uniform vec4 light_ambient; \n"
"uniform vec4 light_diffuse; \n"
"uniform vec4 light_att; \n"
"uniform vec4 material_ambient; \n"
"uniform vec4 material_diffuse; \n"
"void main(void) { \n"
"    vec4 p = uscale * utranslate * aPosition; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec3 N = normalize((mNormal * aNormal).xyz); \n"
"    // 빛 방향: 정점에서 눈(원점) 쪽으로 \n"
"    vec3 L = normalize(-p.xyz); \n"
"    float d = length(light_position.xyz - p.xyz); \n"
"    float att = light_att.x + light_att.y * d + light_att.z * d * d; \n"
"    vec4 amb = light_ambient * material_ambient; \n"
"    vec4 dif = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / att; \n"
"    vColor = amb + dif; \n"
"    gl_Position = p; \n"
"}";

/* 프래그먼트 셰이더 */
static char* fsSource = "#version 130 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    gl_FragColor = vColor; \n"
"}";

void setLightAndMaterial(void) {
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 0.8, 0.2, 1.0 };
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

/* teapot.obj 읽기 (정점 수, 면 수 / 정점 / 법선 / 인덱스) */
void readTeapot(const char* fname) {
    FILE* fp = fopen(fname, "r");
    int i;
    if (!fp) { fprintf(stderr, "%s 파일을 열 수 없음\n", fname); exit(1); }
    fscanf(fp, "%d %d", &nVert, &nFace);
    vPos = (GLfloat*)malloc(sizeof(GLfloat) * 4 * nVert);
    vNor = (GLfloat*)malloc(sizeof(GLfloat) * 4 * nVert);
    fIdx = (GLuint*)malloc(sizeof(GLuint) * 3 * nFace);
    for (i = 0; i < nVert; i++) {
        fscanf(fp, "%f %f %f", &vPos[i * 4], &vPos[i * 4 + 1], &vPos[i * 4 + 2]);
        vPos[i * 4 + 3] = 1.0f;
    }
    for (i = 0; i < nVert; i++) {
        fscanf(fp, "%f %f %f", &vNor[i * 4], &vNor[i * 4 + 1], &vNor[i * 4 + 2]);
        vNor[i * 4 + 3] = 0.0f;
    }
    for (i = 0; i < nFace; i++)
        fscanf(fp, "%u %u %u", &fIdx[i * 3], &fIdx[i * 3 + 1], &fIdx[i * 3 + 2]);
    fclose(fp);
}

void myinit(void) {
    GLuint vs, fs, buf[3], loc;
    GLfloat scale[16] = { 0.012, 0, 0, 0, 0, 0.012, 0, 0, 0, 0, 0.012, 0, 0, 0, 0, 1 };
    GLfloat trans[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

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

    readTeapot("teapot.obj");
    glGenBuffers(3, buf);
    glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVert, vPos, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, buf[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVert, vNor, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * nFace, fIdx, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, trans);
    setLightAndMaterial();

    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, nFace * 3, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 ambient diffuse");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
