/*
 * HW#22  Ambient + Diffuse (per-vertex Gouraud), GLSL 1.20
 * Model: Wavefront teapot (v / vn / f v//vn), expanded into flat arrays and drawn with
 * glDrawArrays.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <GL/glew.h>
#include <GL/glut.h>

static const char *vertSrc =
    "#version 120\n"
    "attribute vec3 aPosition;\n"
    "attribute vec3 aNormal;\n"
    "varying vec4 vColor;\n"
    "uniform mat4 uscale;\n"
    "uniform mat4 utranslate;\n"
    "uniform vec4 light_position;\n"
    "uniform vec4 light_ambient;\n"
    "uniform vec4 light_diffuse;\n"
    "uniform vec4 light_att;\n"
    "uniform vec4 material_ambient;\n"
    "uniform vec4 material_diffuse;\n"
    "void main() {\n"
    "    vec4 pos = uscale * utranslate * vec4(aPosition, 1.0);\n"
    "    vec3 N = normalize(aNormal);\n"
    "    vec3 toL = light_position.xyz - pos.xyz;\n"
    "    float d = length(toL);\n"
    "    vec3 L = toL / d;\n"
    "    float k = light_att.x + light_att.y * d + light_att.z * d * d;\n"
    "    float lambert = max(dot(N, L), 0.0);\n"
    "    vColor = light_ambient * material_ambient + light_diffuse * material_diffuse * lambert / k;\n"
    "    gl_Position = pos;\n"
    "}\n";

static const char *fragSrc =
    "#version 120\n"
    "varying vec4 vColor;\n"
    "void main() {\n"
    "    gl_FragColor = vColor;\n"
    "}\n";

static GLuint shaderProgram;
static float *drawPos, *drawNor;
static int drawCount;

static int loadObj(const char *filename)
{
    FILE *fp = fopen(filename, "r");
    char line[256];
    float *v = malloc(sizeof(float) * 3 * 20000), *vn = malloc(sizeof(float) * 3 * 20000);
    int nv = 0, nn = 0, cap = 3 * 40000;
    if (!fp) return 0;
    drawPos = malloc(sizeof(float) * 3 * cap);
    drawNor = malloc(sizeof(float) * 3 * cap);
    drawCount = 0;
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "vn ", 3) == 0) {
            sscanf(line + 3, "%f %f %f", &vn[3 * nn], &vn[3 * nn + 1], &vn[3 * nn + 2]);
            nn++;
        } else if (strncmp(line, "v ", 2) == 0) {
            sscanf(line + 2, "%f %f %f", &v[3 * nv], &v[3 * nv + 1], &v[3 * nv + 2]);
            nv++;
        } else if (strncmp(line, "f ", 2) == 0) {
            int a[3], b[3], i;
            sscanf(line + 2, "%d//%d %d//%d %d//%d", &a[0], &b[0], &a[1], &b[1], &a[2], &b[2]);
            for (i = 0; i < 3; i++) {
                memcpy(&drawPos[3 * drawCount], &v[3 * (a[i] - 1)], sizeof(float) * 3);
                memcpy(&drawNor[3 * drawCount], &vn[3 * (b[i] - 1)], sizeof(float) * 3);
                drawCount++;
            }
        }
    }
    fclose(fp);
    free(v);
    free(vn);
    return 1;
}

static void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 0.6, 0.6, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 0.6, 0.6, 1.0, 1.0 };
    GLint loc;

    loc = glGetUniformLocation(shaderProgram, "light_position"); glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(shaderProgram, "light_ambient");  glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(shaderProgram, "light_diffuse");  glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(shaderProgram, "light_att");      glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(shaderProgram, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(shaderProgram, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

static void initGL(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[2];
    GLint aPos, aNor;
    GLfloat S[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat T[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-15.0f,0,1 };

    glShaderSource(vs, 1, &vertSrc, NULL); glCompileShader(vs);
    glShaderSource(fs, 1, &fragSrc, NULL); glCompileShader(fs);
    shaderProgram = glCreateProgram();
    glAttachShader(shaderProgram, vs);
    glAttachShader(shaderProgram, fs);
    glLinkProgram(shaderProgram);
    glUseProgram(shaderProgram);

    if (!loadObj("teapot.obj")) { fprintf(stderr, "no teapot.obj\n"); exit(1); }
    glGenBuffers(2, vbo);
    aPos = glGetAttribLocation(shaderProgram, "aPosition");
    aNor = glGetAttribLocation(shaderProgram, "aNormal");
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 3 * drawCount, drawPos, GL_STATIC_DRAW);
    glVertexAttribPointer(aPos, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(aPos);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 3 * drawCount, drawNor, GL_STATIC_DRAW);
    glVertexAttribPointer(aNor, 3, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(aNor);

    glUniformMatrix4fv(glGetUniformLocation(shaderProgram, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(shaderProgram, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void onDisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLES, 0, drawCount);
    glFlush();
}

int main(int argc, char *argv[])
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 teapot");
    glewInit();
    initGL();
    glutDisplayFunc(onDisplay);
    glutMainLoop();
    return 0;
}
