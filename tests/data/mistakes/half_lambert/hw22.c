/* HW#22  ambient + diffuse reflection
 * The shaders are in gouraud.vs and gouraud.fs (loaded at run time).
 * Model: teapot.obj (course format).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <GL/glew.h>
#include <GL/glut.h>

static GLuint program;
static int nverts, ntris;
static GLfloat *pos, *nor;
static GLuint *tri;

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    char *text;
    size_t len = 0, cap = 4096;
    int ch;
    if (!f) {
        fprintf(stderr, "can't open %s\n", path);
        exit(1);
    }
    text = malloc(cap);
    while ((ch = fgetc(f)) != EOF) {
        if (len + 1 >= cap) text = realloc(text, cap *= 2);
        text[len++] = (char)ch;
    }
    text[len] = 0;
    fclose(f);
    return text;
}

static GLuint shaderFromFile(GLenum stage, const char *path)
{
    const char *src = slurp(path);
    GLuint s = glCreateShader(stage);
    GLint ok;
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char buf[1024];
        glGetShaderInfoLog(s, sizeof buf, NULL, buf);
        fprintf(stderr, "%s\n%s\n", path, buf);
    }
    free((void *)src);
    return s;
}

static void readModel(const char *path)
{
    FILE *f = fopen(path, "r");
    int i;
    fscanf(f, "%d %d", &nverts, &ntris);
    pos = malloc(4 * nverts * sizeof(GLfloat));
    nor = malloc(4 * nverts * sizeof(GLfloat));
    tri = malloc(3 * ntris * sizeof(GLuint));
    for (i = 0; i < nverts; i++) {
        fscanf(f, "%f %f %f", &pos[4 * i], &pos[4 * i + 1], &pos[4 * i + 2]);
        pos[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < nverts; i++) {
        fscanf(f, "%f %f %f", &nor[4 * i], &nor[4 * i + 1], &nor[4 * i + 2]);
        nor[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < ntris * 3; i++) fscanf(f, "%u", &tri[i]);
    fclose(f);
}

static void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.1, 0.1, 0.1, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 0.2, 0.6, 1.0, 1.0 };
    GLint loc;

    loc = glGetUniformLocation(program, "light_position");   glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(program, "light_ambient");    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(program, "light_diffuse");    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(program, "light_att");        glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(program, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(program, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

static void init(void)
{
    GLuint vbo[3];
    GLint a;
    GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    program = glCreateProgram();
    glAttachShader(program, shaderFromFile(GL_VERTEX_SHADER, "gouraud.vs"));
    glAttachShader(program, shaderFromFile(GL_FRAGMENT_SHADER, "gouraud.fs"));
    glLinkProgram(program);
    glUseProgram(program);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, 4 * nverts * sizeof(GLfloat), pos, GL_STATIC_DRAW);
    a = glGetAttribLocation(program, "aPosition");
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, 4 * nverts * sizeof(GLfloat), nor, GL_STATIC_DRAW);
    a = glGetAttribLocation(program, "aNormal");
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, 3 * ntris * sizeof(GLuint), tri, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

static void draw(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * ntris, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 teapot");
    glewInit();
    init();
    glutDisplayFunc(draw);
    glutMainLoop();
    return 0;
}
