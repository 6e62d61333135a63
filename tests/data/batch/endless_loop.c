/* A student's HW#22 whose fragment shader loops for ever: `i += 0` never reaches 4, nor
   `j += 0`. tests/batch.rs expects it to time out on any machine: a real GPU hangs in the
   draw, and llvmpipe, which cuts each loop off after 65535 iterations, still runs 65535^2
   iterations a fragment (one loop alone took about 6 s a 500x500 draw on two cores, so the
   test passed only because that was longer than its time limit). */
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
"uniform vec4 light_position; \n"
"uniform vec4 light_ambient; \n"
"uniform vec4 light_diffuse; \n"
"uniform vec4 light_att; \n"
"uniform vec4 material_ambient; \n"
"uniform vec4 material_diffuse; \n"
"void main(void) { \n"
"    vec4 vPosition = uscale * utranslate * aPosition; \n"
"    vec4 ambient = light_ambient * material_ambient; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec4 vNormal = mNormal * aNormal; \n"
"    vec3 N = normalize(vNormal.xyz); \n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz); \n"
"    float d = length(light_position.xyz - vPosition.xyz); \n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom; \n"
"    vColor = ambient + diffuse; \n"
"    gl_Position = vPosition; \n"
"}";

static char* fsSource = "#version 140 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    vec4 color = vColor; \n"
"    for (int j = 0; j < 4; j += 0) { \n"
"        for (int i = 0; i < 4; i += 0) { \n"
"            color = 0.5 * color + 0.5 * vColor; \n"
"        } \n"
"    } \n"
"    gl_FragColor = color; \n"
"}";

void setLightAndMaterial(void) {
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
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.1, 0, 1 };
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
