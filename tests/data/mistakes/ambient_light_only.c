/* HW#22 ambient & diffuse
 * u_ 붙인 이름으로 uniform 선언 (u_light_position 등). 값은 setLightAndMaterial 에서 설정.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int nv, nf;
GLfloat *vertices, *normals;
GLuint *indices;

static const char *vertex_src =
"#version 130\n"
"in vec4 aPosition;\n"
"in vec4 aNormal;\n"
"out vec4 v_color;\n"
"uniform mat4 uscale;\n"
"uniform mat4 utranslate;\n"
"uniform vec4 u_light_position;\n"
"uniform vec4 u_light_ambient;\n"
"uniform vec4 u_light_diffuse;\n"
"uniform vec4 u_light_attenuation;\n"
"uniform vec4 u_material_ambient;\n"
"uniform vec4 u_material_diffuse;\n"
"void main() {\n"
"    mat4 model = uscale * utranslate;\n"
"    vec4 p = model * aPosition;\n"
"    vec3 n = normalize((transpose(inverse(model)) * aNormal).xyz);\n"
"    vec3 l = normalize(u_light_position.xyz - p.xyz);\n"
"    float d = length(u_light_position.xyz - p.xyz);\n"
"    float att = 1.0 / (u_light_attenuation.x + u_light_attenuation.y * d + u_light_attenuation.z * d * d);\n"
"    vec4 ambient = u_light_ambient;\n"
"    vec4 diffuse = att * max(dot(n, l), 0.0) * u_light_diffuse * u_material_diffuse;\n"
"    v_color = ambient + diffuse;\n"
"    gl_Position = p;\n"
"}\n";

static const char *fragment_src =
"#version 130\n"
"in vec4 v_color;\n"
"void main() {\n"
"    gl_FragColor = v_color;\n"
"}\n";

void readModel(const char *name)
{
    FILE *f = fopen(name, "r");
    int i;
    if (!f) { printf("파일 없음\n"); exit(1); }
    fscanf(f, "%d %d", &nv, &nf);
    vertices = malloc(sizeof(GLfloat) * 4 * nv);
    normals = malloc(sizeof(GLfloat) * 4 * nv);
    indices = malloc(sizeof(GLuint) * 3 * nf);
    for (i = 0; i < nv; i++) {
        fscanf(f, "%f %f %f", &vertices[4 * i], &vertices[4 * i + 1], &vertices[4 * i + 2]);
        vertices[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < nv; i++) {
        fscanf(f, "%f %f %f", &normals[4 * i], &normals[4 * i + 1], &normals[4 * i + 2]);
        normals[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < nf; i++)
        fscanf(f, "%u %u %u", &indices[3 * i], &indices[3 * i + 1], &indices[3 * i + 2]);
    fclose(f);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLint loc;

    loc = glGetUniformLocation(prog, "u_light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "u_light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "u_light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "u_light_attenuation");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "u_material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "u_material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

void myinit(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    glShaderSource(vs, 1, &vertex_src, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fragment_src, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nv, vertices, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * nv, normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * nf, indices, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * nf, GL_UNSIGNED_INT, 0);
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
