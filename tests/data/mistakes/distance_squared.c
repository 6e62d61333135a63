/* ======================================================
   HW#22  Ambient & Diffuse reflection
   - per-vertex lighting (Gouraud)
   - 거리 감쇠: 1 / (a + b*d + c*d^2)
   ====================================================== */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

#define BUFFER_OFFSET(i) ((char *)NULL + (i))

GLuint h_prog;
GLuint h_vbo[3];
int n_vertex, n_face;
GLfloat *model_v, *model_n;
GLuint *model_f;

const GLchar *vs_src =
    "#version 140                                                \n"
    "in vec4 aPosition;                                          \n"
    "in vec4 aNormal;                                            \n"
    "out vec4 vColor;                                            \n"
    "uniform mat4 uscale;                                        \n"
    "uniform mat4 utranslate;                                    \n"
    "uniform vec4 light_position;                                \n"
    "uniform vec4 light_ambient;                                 \n"
    "uniform vec4 light_diffuse;                                 \n"
    "uniform vec4 light_att;                                     \n"
    "uniform vec4 material_ambient;                              \n"
    "uniform vec4 material_diffuse;                              \n"
    "void main(void) {                                           \n"
    "    vec4 vPosition = uscale * utranslate * aPosition;       \n"
    "    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
    "    vec3 N = normalize((mNormal * aNormal).xyz);            \n"
    "    vec3 v = light_position.xyz - vPosition.xyz;            \n"
    "    vec3 L = normalize(v);                                  \n"
    "    float d = dot(v, v);   /* 거리 */                       \n"
    "    float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n"
    "    vec4 ambient = light_ambient * material_ambient;        \n"
    "    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom; \n"
    "    vColor = ambient + diffuse;                             \n"
    "    gl_Position = vPosition;                                \n"
    "}                                                           \n";

const GLchar *fs_src =
    "#version 140                                                \n"
    "in vec4 vColor;                                             \n"
    "void main(void) {                                           \n"
    "    gl_FragColor = vColor;                                  \n"
    "}                                                           \n";

/* 모델 파일 읽기 */
int read_model(const char *path)
{
    FILE *fp = fopen(path, "r");
    int i;
    if (fp == NULL) return -1;
    fscanf(fp, "%d %d", &n_vertex, &n_face);
    model_v = (GLfloat *)malloc(sizeof(GLfloat) * n_vertex * 4);
    model_n = (GLfloat *)malloc(sizeof(GLfloat) * n_vertex * 4);
    model_f = (GLuint *)malloc(sizeof(GLuint) * n_face * 3);
    for (i = 0; i < n_vertex; i++) {
        fscanf(fp, "%f %f %f", model_v + i * 4, model_v + i * 4 + 1, model_v + i * 4 + 2);
        model_v[i * 4 + 3] = 1.0f;
    }
    for (i = 0; i < n_vertex; i++) {
        fscanf(fp, "%f %f %f", model_n + i * 4, model_n + i * 4 + 1, model_n + i * 4 + 2);
        model_n[i * 4 + 3] = 0.0f;
    }
    for (i = 0; i < n_face; i++)
        fscanf(fp, "%u %u %u", model_f + i * 3, model_f + i * 3 + 1, model_f + i * 3 + 2);
    fclose(fp);
    return 0;
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 1.0, 1.0, -1.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 1.0, 0.0, 1.0 };   /* 1/(1+d) */
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLuint loc;

    loc = glGetUniformLocation(h_prog, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(h_prog, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(h_prog, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(h_prog, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(h_prog, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(h_prog, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

void init(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0,  0, 0.01, 0, 0,  0, 0, 0.01, 0,  0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, -10, 0, 1 };

    glShaderSource(vs, 1, &vs_src, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fs_src, NULL);
    glCompileShader(fs);
    h_prog = glCreateProgram();
    glAttachShader(h_prog, vs);
    glAttachShader(h_prog, fs);
    glLinkProgram(h_prog);
    glUseProgram(h_prog);

    if (read_model("teapot.obj") < 0) {
        printf("teapot.obj 없음\n");
        exit(1);
    }
    glGenBuffers(3, h_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, h_vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * n_vertex * 4, model_v, GL_STATIC_DRAW);
    loc = glGetAttribLocation(h_prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, BUFFER_OFFSET(0));
    glBindBuffer(GL_ARRAY_BUFFER, h_vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * n_vertex * 4, model_n, GL_STATIC_DRAW);
    loc = glGetAttribLocation(h_prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, BUFFER_OFFSET(0));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, h_vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * n_face * 3, model_f, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(h_prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(h_prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, n_face * 3, GL_UNSIGNED_INT, BUFFER_OFFSET(0));
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutInitWindowPosition(100, 100);
    glutCreateWindow("HW22 - teapot");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
