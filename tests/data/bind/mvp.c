/* HW#22  —  per-vertex ambient + diffuse with attenuation
 *
 * 행렬은 CPU 에서 미리 곱해서 넘김: uMVP = projection * view * model.
 * 이 숙제에는 카메라/투영이 없으니 view = projection = I, 즉 MVP = scale * translate.
 * 법선 행렬(uNormalMatrix)은 MVP 왼쪽 위 3x3 의 역행렬의 전치 (cofactor / det).
 * 조명 계수 이름은 교과서 기호 그대로: La, Ld (광원), Ka, Kd (재질).
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

static GLuint program;
static int nVerts, nTris;
static GLfloat *posData, *nrmData;
static GLuint *triData;

static const char *vs =
    "#version 130\n"
    "in vec4 position;\n"
    "in vec4 normal;\n"
    "out vec4 vColor;\n"
    "uniform mat4 uMVP;\n"
    "uniform mat3 uNormalMatrix;\n"
    "uniform vec4 lightPosition;\n"
    "uniform vec4 La, Ld;\n"
    "uniform vec4 Ka, Kd;\n"
    "uniform vec4 attenuation;\n"
    "void main() {\n"
    "    vec4 vPosition = uMVP * position;\n"
    "    vec3 N = normalize(uNormalMatrix * normal.xyz);\n"
    "    vec3 L = normalize(lightPosition.xyz - vPosition.xyz);\n"
    "    float d = length(lightPosition.xyz - vPosition.xyz);\n"
    "    float denom = attenuation.x + attenuation.y * d + attenuation.z * d * d;\n"
    "    vColor = La * Ka + max(dot(L, N), 0.0) * Ld * Kd / denom;\n"
    "    gl_Position = vPosition;\n"
    "}\n";

static const char *fs =
    "#version 130\n"
    "in vec4 vColor;\n"
    "void main() {\n"
    "    gl_FragColor = vColor;\n"
    "}\n";

/* column-major 4x4: m[col * 4 + row] (OpenGL 과 같음) */
static void mat4Mul(GLfloat *out, const GLfloat *a, const GLfloat *b) {
    int r, c, k;
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++) {
            out[c * 4 + r] = 0.0f;
            for (k = 0; k < 4; k++) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
        }
}

/* inverse(A)^T = cofactor(A) / det(A), A = 왼쪽 위 3x3 */
static void normalMatrix(GLfloat *n, const GLfloat *m) {
    float A[3][3], C[3][3], det = 0.0f;
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) A[r][c] = m[c * 4 + r];
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            C[r][c] = A[(r + 1) % 3][(c + 1) % 3] * A[(r + 2) % 3][(c + 2) % 3]
                    - A[(r + 1) % 3][(c + 2) % 3] * A[(r + 2) % 3][(c + 1) % 3];
    for (c = 0; c < 3; c++) det += A[0][c] * C[0][c];
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) n[c * 3 + r] = C[r][c] / det;
}

static void setLightAndMaterial(void) {
    GLfloat lightPosition[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat La[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat Ld[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat Ka[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat Kd[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat attenuation[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
    glUniform4fv(glGetUniformLocation(program, "lightPosition"), 1, lightPosition);
    glUniform4fv(glGetUniformLocation(program, "La"), 1, La);
    glUniform4fv(glGetUniformLocation(program, "Ld"), 1, Ld);
    glUniform4fv(glGetUniformLocation(program, "Ka"), 1, Ka);
    glUniform4fv(glGetUniformLocation(program, "Kd"), 1, Kd);
    glUniform4fv(glGetUniformLocation(program, "attenuation"), 1, attenuation);
}

static void readModel(const char *name) {
    int i;
    FILE *f = fopen(name, "r");
    if (!f) { printf("no %s\n", name); exit(1); }
    fscanf(f, "%d %d", &nVerts, &nTris);
    posData = malloc(sizeof(GLfloat) * 4 * nVerts);
    nrmData = malloc(sizeof(GLfloat) * 4 * nVerts);
    triData = malloc(sizeof(GLuint) * 3 * nTris);
    for (i = 0; i < nVerts; i++) {
        fscanf(f, "%f %f %f", posData + 4 * i, posData + 4 * i + 1, posData + 4 * i + 2);
        posData[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < nVerts; i++) {
        fscanf(f, "%f %f %f", nrmData + 4 * i, nrmData + 4 * i + 1, nrmData + 4 * i + 2);
        nrmData[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < 3 * nTris; i++) fscanf(f, "%u", triData + i);
    fclose(f);
}

static void init(void) {
    GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3];
    GLint posAttr, nrmAttr;
    GLfloat scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0f, 0, 1 };
    GLfloat mvp[16], nmat[9];

    glShaderSource(v, 1, &vs, NULL); glCompileShader(v);
    glShaderSource(f, 1, &fs, NULL); glCompileShader(f);
    program = glCreateProgram();
    glAttachShader(program, v); glAttachShader(program, f);
    glLinkProgram(program);
    glUseProgram(program);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    posAttr = glGetAttribLocation(program, "position");
    nrmAttr = glGetAttribLocation(program, "normal");
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVerts, posData, GL_STATIC_DRAW);
    glVertexAttribPointer(posAttr, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(posAttr);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVerts, nrmData, GL_STATIC_DRAW);
    glVertexAttribPointer(nrmAttr, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(nrmAttr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * nTris, triData, GL_STATIC_DRAW);

    mat4Mul(mvp, scale, translate);
    normalMatrix(nmat, mvp);
    glUniformMatrix4fv(glGetUniformLocation(program, "uMVP"), 1, GL_FALSE, mvp);
    glUniformMatrix3fv(glGetUniformLocation(program, "uNormalMatrix"), 1, GL_FALSE, nmat);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

static void display(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * nTris, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 (MVP)");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
