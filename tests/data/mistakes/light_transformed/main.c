/* HW#22 - shaders are in phong.vert / phong.frag next to this file.
 * Minh Tran, CG class */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

GLuint prog;
GLuint vao;
int numV, numF;
float *positions, *normals;
unsigned int *faces;

char *readShaderSource(const char *fileName)
{
    FILE *fp = fopen(fileName, "rb");
    long size;
    char *buf;
    if (fp == NULL) {
        printf("cannot open shader %s\n", fileName);
        return NULL;
    }
    fseek(fp, 0, SEEK_END);
    size = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    buf = (char *)malloc(size + 1);
    fread(buf, 1, size, fp);
    buf[size] = '\0';
    fclose(fp);
    return buf;
}

GLuint makeShader(GLenum kind, const char *file)
{
    char *src = readShaderSource(file);
    GLuint sh = glCreateShader(kind);
    GLint status;
    glShaderSource(sh, 1, (const GLchar **)&src, NULL);
    glCompileShader(sh);
    glGetShaderiv(sh, GL_COMPILE_STATUS, &status);
    if (status != GL_TRUE) {
        char msg[512];
        glGetShaderInfoLog(sh, 512, NULL, msg);
        printf("%s: %s\n", file, msg);
    }
    free(src);
    return sh;
}

void readModel(const char *name)
{
    FILE *f = fopen(name, "r");
    int i;
    fscanf(f, "%d %d", &numV, &numF);
    positions = malloc(sizeof(float) * 4 * numV);
    normals = malloc(sizeof(float) * 4 * numV);
    faces = malloc(sizeof(unsigned int) * 3 * numF);
    for (i = 0; i < numV; i++) {
        fscanf(f, "%f %f %f", positions + 4 * i, positions + 4 * i + 1, positions + 4 * i + 2);
        positions[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < numV; i++) {
        fscanf(f, "%f %f %f", normals + 4 * i, normals + 4 * i + 1, normals + 4 * i + 2);
        normals[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < 3 * numF; i++) fscanf(f, "%u", faces + i);
    fclose(f);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 1.5, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.25, 0.25, 0.25, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.5, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };

    glUniform4fv(glGetUniformLocation(prog, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(prog, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(prog, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(prog, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(prog, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(prog, "material_diffuse"), 1, mat_dif);
}

void init(void)
{
    GLuint vbo[3];
    GLint loc;
    GLfloat scale[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    prog = glCreateProgram();
    glAttachShader(prog, makeShader(GL_VERTEX_SHADER, "phong.vert"));
    glAttachShader(prog, makeShader(GL_FRAGMENT_SHADER, "phong.frag"));
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * numV, positions, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, NULL);
    glEnableVertexAttribArray(loc);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * numV, normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, NULL);
    glEnableVertexAttribArray(loc);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(unsigned int) * 3 * numF, faces, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, 3 * numF, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(4, 1);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
