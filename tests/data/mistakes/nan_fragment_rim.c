/* HW#22 ambient + diffuse
 * (vertex lighting; I also pass the normal to the fragment shader because I want to try a rim
 *  effect later -- it is multiplied by zero now so it does not change the picture)
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

static GLuint gl_prog;
static int teapot_nv, teapot_nf;
static GLfloat *teapot_v, *teapot_n;
static GLuint *teapot_f;

static const char *vert_code =
"#version 130\n"
"in vec4 aPosition;\n"
"in vec4 aNormal;\n"
"out vec4 vColor;\n"
"out vec4 vNormal;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec4 light_position;\n"
"uniform vec4 light_ambient;\n"
"uniform vec4 light_diffuse;\n"
"uniform vec4 light_att;\n"
"uniform vec4 material_ambient;\n"
"uniform vec4 material_diffuse;\n"
"void main() {\n"
"    vec4 pos = uscale * utranslate * aPosition;\n"
"    vNormal = transpose(inverse(uscale * utranslate)) * aNormal;\n"
"    vec3 N = normalize(vNormal.xyz);\n"
"    vec3 L = normalize(light_position.xyz - pos.xyz);\n"
"    float d = length(light_position.xyz - pos.xyz);\n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
"    vColor = light_ambient * material_ambient\n"
"           + max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
"    gl_Position = pos;\n"
"}\n";

static const char *frag_code =
"#version 130\n"
"in vec4 vColor;\n"
"in vec4 vNormal;\n"
"void main() {\n"
"    vec3 T = normalize(vNormal.xyz - vNormal.xyz);\n"
"    float rim = max(1.0 - dot(T, T), 0.0);\n"
"    gl_FragColor = vColor + 0.0 * vec4(rim, rim, rim, 0.0);\n"
"}\n";

static void load_teapot(const char *path)
{
    FILE *fp = fopen(path, "r");
    int i;
    if (!fp) { fprintf(stderr, "%s?\n", path); exit(1); }
    fscanf(fp, "%d %d", &teapot_nv, &teapot_nf);
    teapot_v = malloc(sizeof(GLfloat) * 4 * teapot_nv);
    teapot_n = malloc(sizeof(GLfloat) * 4 * teapot_nv);
    teapot_f = malloc(sizeof(GLuint) * 3 * teapot_nf);
    for (i = 0; i < teapot_nv; i++) {
        fscanf(fp, "%f %f %f", &teapot_v[4 * i], &teapot_v[4 * i + 1], &teapot_v[4 * i + 2]);
        teapot_v[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < teapot_nv; i++) {
        fscanf(fp, "%f %f %f", &teapot_n[4 * i], &teapot_n[4 * i + 1], &teapot_n[4 * i + 2]);
        teapot_n[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < teapot_nf * 3; i++) fscanf(fp, "%u", &teapot_f[i]);
    fclose(fp);
}

static void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 1.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLint loc;

    loc = glGetUniformLocation(gl_prog, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(gl_prog, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(gl_prog, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(gl_prog, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(gl_prog, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(gl_prog, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

static void init(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3];
    GLint loc;
    GLfloat S[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat T[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    glShaderSource(vs, 1, &vert_code, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &frag_code, NULL);
    glCompileShader(fs);
    gl_prog = glCreateProgram();
    glAttachShader(gl_prog, vs);
    glAttachShader(gl_prog, fs);
    glLinkProgram(gl_prog);
    glUseProgram(gl_prog);

    load_teapot("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * teapot_nv, teapot_v, GL_STATIC_DRAW);
    loc = glGetAttribLocation(gl_prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * teapot_nv, teapot_n, GL_STATIC_DRAW);
    loc = glGetAttribLocation(gl_prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * teapot_nf, teapot_f, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(gl_prog, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(gl_prog, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * teapot_nf, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 rim test");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
