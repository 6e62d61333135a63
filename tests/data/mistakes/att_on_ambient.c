/* HW#22 컴퓨터그래픽스
 * ambient, diffuse 반사 + 거리 감쇠
 * 감쇠 계수 f = 1/(a+bd+cd^2) 를 구해서 최종 색에 곱함
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
GLuint vao, vbo[3];
int vnum, fnum;
float *vertex, *normal;
int *index_arr;

static char* vsSource =
"#version 330\n"
"layout(location = 0) in vec4 aPosition;\n"
"layout(location = 1) in vec4 aNormal;\n"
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
"    mat4 mNormal = transpose(inverse(uscale * utranslate));\n"
"    vec3 N = normalize((mNormal * aNormal).xyz);\n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
"    float d = length(light_position.xyz - vPosition.xyz);\n"
"    float f = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);\n"
"    vec4 ambient = light_ambient * material_ambient;\n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse;\n"
"    vColor = f * (ambient + diffuse);\n"
"    gl_Position = vPosition;\n"
"}\n";

static char* fsSource =
"#version 330\n"
"in vec4 vColor;\n"
"out vec4 FragColor;\n"
"void main(void) {\n"
"    FragColor = vColor;\n"
"}\n";

void readModel(char* fname)
{
    FILE* fp = fopen(fname, "r");
    int i;
    fscanf(fp, "%d %d", &vnum, &fnum);
    vertex = (float*)malloc(sizeof(float) * vnum * 4);
    normal = (float*)malloc(sizeof(float) * vnum * 4);
    index_arr = (int*)malloc(sizeof(int) * fnum * 3);
    for (i = 0; i < vnum; i++) {
        fscanf(fp, "%f %f %f", &vertex[i * 4], &vertex[i * 4 + 1], &vertex[i * 4 + 2]);
        vertex[i * 4 + 3] = 1.0;
    }
    for (i = 0; i < vnum; i++) {
        fscanf(fp, "%f %f %f", &normal[i * 4], &normal[i * 4 + 1], &normal[i * 4 + 2]);
        normal[i * 4 + 3] = 0.0;
    }
    for (i = 0; i < fnum; i++)
        fscanf(fp, "%d %d %d", &index_arr[i * 3], &index_arr[i * 3 + 1], &index_arr[i * 3 + 2]);
    fclose(fp);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 1.0, 0.0, 1.0 };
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
    GLuint vs, fs;
    GLfloat s[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat t[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, (const GLchar**)&fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * vnum * 4, vertex, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * vnum * 4, normal, GL_STATIC_DRAW);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(int) * fnum * 3, index_arr, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, s);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, t);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, fnum * 3, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 감쇠");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
