/* HW#22 ambient + diffuse + attenuation (per vertex), GLSL 1.20.
 * Everything in vec3, and the colour is clamped to [0,1] before it leaves the vertex shader.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int nVtx, nTri;
GLfloat *mPos, *mNor;
GLuint *mTri;

const char *vsSource =
"#version 120\n"
"attribute vec4 aPosition;\n"
"attribute vec4 aNormal;\n"
"varying vec3 vColor;\n"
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
"    mat4 M = uscale * utranslate;\n"
"    vec3 P = (M * aPosition).xyz;\n"
"    vec3 N = normalize(mat3(transpose(inverse(M))) * aNormal.xyz);\n"
"    vec3 toLight = light_position.xyz - P;\n"
"    vec3 L = normalize(toLight);\n"
"    float d = length(toLight);\n"
"    float fatt = 1.0 / (light_att.x + (light_att.y + light_att.z * d) * d);\n"
"    vec3 amb = light_ambient.rgb * material_ambient.rgb;\n"
"    vec3 dif = fatt * max(dot(N, L), 0.0) * light_diffuse.rgb * material_diffuse.rgb;\n"
"    vColor = clamp(amb + dif, 0.0, 1.0);\n"
"    gl_Position = M * aPosition;\n"
"}\n";

const char *fsSource =
"#version 120\n"
"varying vec3 vColor;\n"
"void main()\n"
"{\n"
"    gl_FragColor = vec4(vColor, 1.0);\n"
"}\n";

void readModel(const char *name)
{
    FILE *fp = fopen(name, "r");
    int i;
    if (!fp) { printf("cannot open %s\n", name); exit(1); }
    fscanf(fp, "%d %d", &nVtx, &nTri);
    mPos = malloc(sizeof(GLfloat) * 4 * nVtx);
    mNor = malloc(sizeof(GLfloat) * 4 * nVtx);
    mTri = malloc(sizeof(GLuint) * 3 * nTri);
    for (i = 0; i < nVtx; i++) {
        fscanf(fp, "%f %f %f", &mPos[4 * i], &mPos[4 * i + 1], &mPos[4 * i + 2]);
        mPos[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < nVtx; i++) {
        fscanf(fp, "%f %f %f", &mNor[4 * i], &mNor[4 * i + 1], &mNor[4 * i + 2]);
        mNor[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < nTri; i++)
        fscanf(fp, "%u %u %u", &mTri[3 * i], &mTri[3 * i + 1], &mTri[3 * i + 2]);
    fclose(fp);
}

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

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    glShaderSource(vs, 1, &vsSource, NULL);
    glCompileShader(vs);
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
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVtx, mPos, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nVtx, mNor, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * nTri, mTri, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * nTri, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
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
