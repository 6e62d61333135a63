/* HW22 - Gouraud shading (diffuse with attenuation).
 * Note: I first did the ambient example, then replaced it with the diffuse part. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint shader_program;
GLuint n_vertices, n_triangles;
GLfloat *vbuf, *nbuf;
GLuint *ibuf;

const char *vs_source =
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
"    vec4 vPosition = uscale * utranslate * aPosition;\n"
"    vec3 N = normalize((transpose(inverse(uscale * utranslate)) * aNormal).xyz);\n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
"    float d = length(light_position.xyz - vPosition.xyz);\n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
"    vColor = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
"    gl_Position = vPosition;\n"
"}\n";

const char *fs_source =
"#version 130\n"
"in vec4 vColor;\n"
"void main(void) {\n"
"    gl_FragColor = vColor;\n"
"}\n";

void read_teapot(const char *filename)
{
    FILE *fp = fopen(filename, "r");
    GLuint i;
    fscanf(fp, "%u %u", &n_vertices, &n_triangles);
    vbuf = malloc(sizeof(GLfloat) * 4 * n_vertices);
    nbuf = malloc(sizeof(GLfloat) * 4 * n_vertices);
    ibuf = malloc(sizeof(GLuint) * 3 * n_triangles);
    for (i = 0; i < n_vertices; i++) {
        fscanf(fp, "%f %f %f", vbuf + 4 * i, vbuf + 4 * i + 1, vbuf + 4 * i + 2);
        vbuf[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < n_vertices; i++) {
        fscanf(fp, "%f %f %f", nbuf + 4 * i, nbuf + 4 * i + 1, nbuf + 4 * i + 2);
        nbuf[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < 3 * n_triangles; i++) fscanf(fp, "%u", ibuf + i);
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

    loc = glGetUniformLocation(shader_program, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(shader_program, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(shader_program, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(shader_program, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(shader_program, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(shader_program, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint buffers[3], loc;
    GLfloat scale[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    glShaderSource(vs, 1, &vs_source, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fs_source, NULL);
    glCompileShader(fs);
    shader_program = glCreateProgram();
    glAttachShader(shader_program, vs);
    glAttachShader(shader_program, fs);
    glLinkProgram(shader_program);
    glUseProgram(shader_program);

    read_teapot("teapot.obj");
    glGenBuffers(3, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, vbuf, GL_STATIC_DRAW);
    loc = glGetAttribLocation(shader_program, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, nbuf, GL_STATIC_DRAW);
    loc = glGetAttribLocation(shader_program, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * n_triangles, ibuf, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(shader_program, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(shader_program, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * n_triangles, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
