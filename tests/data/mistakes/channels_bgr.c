/* HW#22 ambient + diffuse, per vertex lighting.
 * Fragment shader writes the colour; I packed it as BGR like in my image-processing class. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint p;
int nV, nF;
float *pv, *pn;
unsigned *pf;

const char *vs =
    "#version 130\n"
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
    "    vec4 P = uscale * utranslate * aPosition;\n"
    "    vec3 N = normalize((transpose(inverse(uscale * utranslate)) * aNormal).xyz);\n"
    "    vec3 L = normalize(light_position.xyz - P.xyz);\n"
    "    float d = length(light_position.xyz - P.xyz);\n"
    "    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
    "    vColor = light_ambient * material_ambient\n"
    "           + max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
    "    gl_Position = P;\n"
    "}\n";

const char *fs =
    "#version 130\n"
    "in vec4 vColor;\n"
    "void main(void) {\n"
    "    gl_FragColor = vec4(vColor.bgr, 1.0);\n"
    "}\n";

void readModel(const char *fn)
{
    FILE *f = fopen(fn, "r");
    int i;
    fscanf(f, "%d %d", &nV, &nF);
    pv = malloc(16 * nV);
    pn = malloc(16 * nV);
    pf = malloc(12 * nF);
    for (i = 0; i < nV; i++) { fscanf(f, "%f %f %f", pv + 4*i, pv + 4*i + 1, pv + 4*i + 2); pv[4*i + 3] = 1; }
    for (i = 0; i < nV; i++) { fscanf(f, "%f %f %f", pn + 4*i, pn + 4*i + 1, pn + 4*i + 2); pn[4*i + 3] = 0; }
    for (i = 0; i < 3 * nF; i++) fscanf(f, "%u", pf + i);
    fclose(f);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 0.5, 0.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 0.5, 0.0, 1.0 };
    GLuint loc;
    loc = glGetUniformLocation(p, "light_position");   glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(p, "light_ambient");    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(p, "light_diffuse");    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(p, "light_att");        glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(p, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(p, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

void myinit(void)
{
    GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint b[3], loc;
    GLfloat S[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat T[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glShaderSource(v, 1, &vs, NULL); glCompileShader(v);
    glShaderSource(f, 1, &fs, NULL); glCompileShader(f);
    p = glCreateProgram();
    glAttachShader(p, v); glAttachShader(p, f);
    glLinkProgram(p); glUseProgram(p);

    readModel("teapot.obj");
    glGenBuffers(3, b);
    glBindBuffer(GL_ARRAY_BUFFER, b[0]);
    glBufferData(GL_ARRAY_BUFFER, 16 * nV, pv, GL_STATIC_DRAW);
    loc = glGetAttribLocation(p, "aPosition");
    glEnableVertexAttribArray(loc); glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, b[1]);
    glBufferData(GL_ARRAY_BUFFER, 16 * nV, pn, GL_STATIC_DRAW);
    loc = glGetAttribLocation(p, "aNormal");
    glEnableVertexAttribArray(loc); glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, 12 * nF, pf, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(p, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(p, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * nF, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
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
