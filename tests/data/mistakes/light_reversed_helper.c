/* HW#22: Phong ambient + diffuse (no specular yet), per-vertex.
 * I split the lighting into small GLSL functions to keep main() short. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int g_nv, g_nf;
GLfloat *g_v, *g_n;
GLuint *g_f;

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
"\n"
"vec3 lightDirection(vec3 p) {\n"
"    return normalize(p - light_position.xyz);\n"
"}\n"
"\n"
"float attenuation(vec3 p) {\n"
"    float d = length(light_position.xyz - p);\n"
"    return 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);\n"
"}\n"
"\n"
"void main(void) {\n"
"    mat4 M = uscale * utranslate;\n"
"    vec4 p = M * aPosition;\n"
"    vec3 N = normalize((transpose(inverse(M)) * aNormal).xyz);\n"
"    vec3 L = lightDirection(p.xyz);\n"
"    vec4 ambient = light_ambient * material_ambient;\n"
"    vec4 diffuse = attenuation(p.xyz) * max(dot(L, N), 0.0) * light_diffuse * material_diffuse;\n"
"    vColor = ambient + diffuse;\n"
"    gl_Position = p;\n"
"}\n";

static char* fsSource =
"#version 140\n"
"in vec4 vColor;\n"
"out vec4 fColor;\n"
"void main(void) {\n"
"    fColor = vColor;\n"
"}\n";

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

void readModel(const char* name)
{
    FILE* fp = fopen(name, "r");
    int i;
    if (fp == NULL) exit(1);
    fscanf(fp, "%d %d", &g_nv, &g_nf);
    g_v = malloc(sizeof(GLfloat) * 4 * g_nv);
    g_n = malloc(sizeof(GLfloat) * 4 * g_nv);
    g_f = malloc(sizeof(GLuint) * 3 * g_nf);
    for (i = 0; i < g_nv; i++) {
        fscanf(fp, "%f %f %f", &g_v[4 * i], &g_v[4 * i + 1], &g_v[4 * i + 2]);
        g_v[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < g_nv; i++) {
        fscanf(fp, "%f %f %f", &g_n[4 * i], &g_n[4 * i + 1], &g_n[4 * i + 2]);
        g_n[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < g_nf; i++)
        fscanf(fp, "%u %u %u", &g_f[3 * i], &g_f[3 * i + 1], &g_f[3 * i + 2]);
    fclose(fp);
}

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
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
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * g_nv, g_v, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * g_nv, g_n, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * g_nf, g_f, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * g_nf, GL_UNSIGNED_INT, 0);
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
