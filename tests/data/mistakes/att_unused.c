/* HW#22 - ambient/diffuse reflection
 * GLSL 1.20 (my laptop's Intel driver only gives me 2.1 in compatibility mode) */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int NV, NF;
float (*P)[4], (*Nrm)[4];
unsigned int (*T)[3];

const char* vsSource =
"#version 120\n"
"attribute vec4 aPosition;\n"
"attribute vec4 aNormal;\n"
"varying vec4 vColor;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec4 light_position;\n"
"uniform vec4 light_ambient;\n"
"uniform vec4 light_diffuse;\n"
"uniform vec4 light_att;\n"
"uniform vec4 material_ambient;\n"
"uniform vec4 material_diffuse;\n"
"void main()\n"
"{\n"
"    vec4 vPosition = uscale * utranslate * aPosition;\n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate));\n"
"    vec3 N = normalize((mNormal * aNormal).xyz);\n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
"    float d = length(light_position.xyz - vPosition.xyz);\n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
"    vec4 ambient = light_ambient * material_ambient;\n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse;\n"
"    vColor = ambient + diffuse;\n"
"    gl_Position = vPosition;\n"
"}\n";

const char* fsSource =
"#version 120\n"
"varying vec4 vColor;\n"
"void main()\n"
"{\n"
"    gl_FragColor = vColor;\n"
"}\n";

void readModel(const char* path)
{
    FILE* f = fopen(path, "r");
    int i;
    if (!f) { printf("no %s\n", path); exit(1); }
    fscanf(f, "%d %d", &NV, &NF);
    P = malloc(sizeof(float[4]) * NV);
    Nrm = malloc(sizeof(float[4]) * NV);
    T = malloc(sizeof(unsigned int[3]) * NF);
    for (i = 0; i < NV; i++) { fscanf(f, "%f %f %f", &P[i][0], &P[i][1], &P[i][2]); P[i][3] = 1; }
    for (i = 0; i < NV; i++) { fscanf(f, "%f %f %f", &Nrm[i][0], &Nrm[i][1], &Nrm[i][2]); Nrm[i][3] = 0; }
    for (i = 0; i < NF; i++) fscanf(f, "%u %u %u", &T[i][0], &T[i][1], &T[i][2]);
    fclose(f);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 1.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 0.5, 0.5, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 0.5, 0.5, 1.0 };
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
    GLfloat sc[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat tr[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, &vsSource, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, &fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float[4]) * NV, P, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float[4]) * NV, Nrm, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(unsigned int[3]) * NF, T, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, sc);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, tr);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, NF * 3, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
