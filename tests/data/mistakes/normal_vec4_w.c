/* HW#22 -- ambient, diffuse reflection + attenuation (per-vertex)
 * 법선은 vec4 그대로 정규화 (vec3 로 바꾸는 게 귀찮아서)
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int vn, fn;
GLfloat *vx, *nx;
GLuint *ix;

static char* vsSource = "#version 140 \n"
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
"    vec4 vPosition = uscale * utranslate * aPosition; \n"
"    vec4 ambient = light_ambient * material_ambient; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec4 N = normalize(mNormal * aNormal); \n"
"    vec4 L = vec4(normalize(light_position.xyz - vPosition.xyz), 0.0); \n"
"    float d = length(light_position.xyz - vPosition.xyz); \n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom; \n"
"    vColor = ambient + diffuse; \n"
"    gl_Position = vPosition; \n"
"}";

static char* fsSource = "#version 140 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    gl_FragColor = vColor; \n"
"}";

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

/* 모델 읽기 */
void readModel(const char* name)
{
    FILE* f = fopen(name, "r");
    int i;
    fscanf(f, "%d %d", &vn, &fn);
    vx = (GLfloat*)malloc(sizeof(GLfloat) * 4 * vn);
    nx = (GLfloat*)malloc(sizeof(GLfloat) * 4 * vn);
    ix = (GLuint*)malloc(sizeof(GLuint) * 3 * fn);
    for (i = 0; i < vn; i++) {
        fscanf(f, "%f %f %f", &vx[4 * i], &vx[4 * i + 1], &vx[4 * i + 2]);
        vx[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < vn; i++) {
        fscanf(f, "%f %f %f", &nx[4 * i], &nx[4 * i + 1], &nx[4 * i + 2]);
        nx[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < fn; i++)
        fscanf(f, "%u %u %u", &ix[3 * i], &ix[3 * i + 1], &ix[3 * i + 2]);
    fclose(f);
}

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };
    glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
    glCompileShader(vs);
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
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vn, vx, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vn, nx, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * fn, ix, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * fn, GL_UNSIGNED_INT, 0);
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
