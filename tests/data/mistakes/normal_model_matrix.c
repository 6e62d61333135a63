/* HW#22 -- ambient and diffuse reflection, distance attenuation
 * The normal is transformed with the same matrix as the vertex
 * (I think the inverse transpose is only needed for rotations?).
 * Shader text in one string, continued with backslashes.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <GL/glew.h>
#include <GL/glut.h>

#define MAXV 4000
#define MAXF 8000

GLuint program_id;
GLfloat verts[MAXV][4], norms[MAXV][4];
GLuint tris[MAXF][3];
int vcount, fcount;

const char *vshader = "#version 140\n\
in vec4 aPosition;\n\
in vec4 aNormal;\n\
out vec4 vColor;\n\
uniform mat4 uscale;\n\
uniform mat4 utranslate;\n\
uniform vec4 light_position;\n\
uniform vec4 light_ambient;\n\
uniform vec4 light_diffuse;\n\
uniform vec4 light_att;\n\
uniform vec4 material_ambient;\n\
uniform vec4 material_diffuse;\n\
void main(void)\n\
{\n\
    mat4 model = uscale * utranslate;\n\
    vec4 P = model * aPosition;\n\
    vec3 N = normalize((model * aNormal).xyz);\n\
    vec3 L = normalize(light_position.xyz - P.xyz);\n\
    float d = length(light_position.xyz - P.xyz);\n\
    float f = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);\n\
    vColor = light_ambient * material_ambient\n\
           + f * max(dot(N, L), 0.0) * light_diffuse * material_diffuse;\n\
    gl_Position = P;\n\
}\n";

const char *fshader = "#version 140\n\
in vec4 vColor;\n\
out vec4 color;\n\
void main(void)\n\
{\n\
    color = vColor;\n\
}\n";

void load_model(const char *path)
{
    FILE *in = fopen(path, "r");
    int i;
    if (in == NULL) {
        perror(path);
        exit(EXIT_FAILURE);
    }
    fscanf(in, "%d%d", &vcount, &fcount);
    for (i = 0; i < vcount; i++) {
        fscanf(in, "%f%f%f", &verts[i][0], &verts[i][1], &verts[i][2]);
        verts[i][3] = 1.0f;
    }
    for (i = 0; i < vcount; i++) {
        fscanf(in, "%f%f%f", &norms[i][0], &norms[i][1], &norms[i][2]);
        norms[i][3] = 0.0f;
    }
    for (i = 0; i < fcount; i++)
        fscanf(in, "%u%u%u", &tris[i][0], &tris[i][1], &tris[i][2]);
    fclose(in);
}

void set_uniforms(void)
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 1.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat scale[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat translate[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    glUniformMatrix4fv(glGetUniformLocation(program_id, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(program_id, "utranslate"), 1, GL_FALSE, translate);
    glUniform4fv(glGetUniformLocation(program_id, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(program_id, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(program_id, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(program_id, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(program_id, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(program_id, "material_diffuse"), 1, mat_dif);
}

void init(void)
{
    GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint bufs[3];
    GLint pos_loc, nor_loc;

    glShaderSource(v, 1, &vshader, NULL);
    glShaderSource(f, 1, &fshader, NULL);
    glCompileShader(v);
    glCompileShader(f);
    program_id = glCreateProgram();
    glAttachShader(program_id, v);
    glAttachShader(program_id, f);
    glLinkProgram(program_id);
    glUseProgram(program_id);

    load_model("teapot.obj");
    glGenBuffers(3, bufs);
    pos_loc = glGetAttribLocation(program_id, "aPosition");
    nor_loc = glGetAttribLocation(program_id, "aNormal");
    glBindBuffer(GL_ARRAY_BUFFER, bufs[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vcount, verts, GL_STATIC_DRAW);
    glVertexAttribPointer(pos_loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(pos_loc);
    glBindBuffer(GL_ARRAY_BUFFER, bufs[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vcount, norms, GL_STATIC_DRAW);
    glVertexAttribPointer(nor_loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glEnableVertexAttribArray(nor_loc);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, bufs[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * fcount, tris, GL_STATIC_DRAW);

    set_uniforms();
    glEnable(GL_DEPTH_TEST);
    glClearColor(1, 1, 1, 1);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * fcount, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("hw22 teapot");
    if (glewInit() != GLEW_OK) return 1;
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
