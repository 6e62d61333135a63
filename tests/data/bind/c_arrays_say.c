/* HW#22 ambient & diffuse reflection
 * uniform 이름은 짧게 u0 ~ u5 로 씀 (아래 setLightAndMaterial 에 어떤 값인지 적어 둠).
 *   u0 : 광원 ambient     u1 : 재질 ambient
 *   u2 : 광원 위치        u3 : 광원 diffuse     u4 : 재질 diffuse
 *   u5 : 감쇠 계수 (a, b, c)
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int num_vertices, num_faces;
GLfloat *vertices, *normals;
GLuint *indices;

static char* vsSource = "#version 140 \n"
"in vec4 aPosition; \n"
"in vec4 aNormal; \n"
"out vec4 vColor; \n"
"uniform mat4 uscale; \n"
"uniform mat4 utranslate; \n"
"uniform vec4 u0, u1; \n"
"uniform vec4 u2, u3, u4; \n"
"uniform vec4 u5; \n"
"void main(void) { \n"
"    vec4 vPosition = uscale * utranslate * aPosition; \n"
"    vec4 ambient = u0 * u1; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec3 N = normalize((mNormal * aNormal).xyz); \n"
"    vec3 L = normalize(u2.xyz - vPosition.xyz); \n"
"    float d = length(u2.xyz - vPosition.xyz); \n"
"    float denom = u5.x + u5.y * d + u5.z * d * d; \n"
"    vec4 diffuse = max(dot(L, N), 0.0) * u3 * u4 / denom; \n"
"    vColor = ambient + diffuse; \n"
"    gl_Position = vPosition; \n"
"}";

static char* fsSource = "#version 140 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    gl_FragColor = vColor; \n"
"}";

/* 오렌지색 주전자, 빛은 오른쪽 위 앞에서 */
void setLightAndMaterial(void) {
    GLfloat light_pos[4] = { 1.5, 2.0, -2.5, 1.0 };
    GLfloat light_amb[4] = { 0.2, 0.2, 0.2, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.3, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 0.6, 0.2, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 0.6, 0.2, 1.0 };
    GLuint loc;

    loc = glGetUniformLocation(prog, "u2");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "u0");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "u3");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "u5");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "u1");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "u4");
    glUniform4fv(loc, 1, mat_dif);
}

void readModel(const char* name) {
    FILE* f = fopen(name, "r");
    int i;
    fscanf(f, "%d %d", &num_vertices, &num_faces);
    vertices = malloc(sizeof(GLfloat) * 4 * num_vertices);
    normals = malloc(sizeof(GLfloat) * 4 * num_vertices);
    indices = malloc(sizeof(GLuint) * 3 * num_faces);
    for (i = 0; i < num_vertices; i++) {
        fscanf(f, "%f %f %f", &vertices[4 * i], &vertices[4 * i + 1], &vertices[4 * i + 2]);
        vertices[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < num_vertices; i++) {
        fscanf(f, "%f %f %f", &normals[4 * i], &normals[4 * i + 1], &normals[4 * i + 2]);
        normals[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < num_faces; i++)
        fscanf(f, "%u %u %u", &indices[3 * i], &indices[3 * i + 1], &indices[3 * i + 2]);
    fclose(f);
}

void myinit(void) {
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0, 0, 1 };
    glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, (const GLchar**)&fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * num_vertices, vertices, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * num_vertices, normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * num_faces, indices, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * num_faces, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv) {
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
