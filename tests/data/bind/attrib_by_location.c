/* HW#22 — 2024 Computer Graphics
 * GLSL 3.30 core.  attribute 는 이름 대신 layout(location) 번호로 연결:
 *   location 0 = 정점 좌표 (vbo_positions),  location 1 = 법선 (vbo_normals)
 * 그래서 셰이더 안 이름은 그냥 inA, inB.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

GLuint prog, vao;
GLuint vbo_positions, vbo_normals, ebo;
int n_vertices, n_faces;
GLfloat *vertices, *normals;
GLuint *faces;

static const char *vsSource =
    "#version 330 core\n"
    "layout(location = 0) in vec4 inA;\n"
    "layout(location = 1) in vec4 inB;\n"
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
    "    vec4 vPosition = uscale * utranslate * inA;\n"
    "    vec4 vNormal = transpose(inverse(uscale * utranslate)) * inB;\n"
    "    vec3 N = normalize(vNormal.xyz);\n"
    "    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
    "    float d = length(light_position.xyz - vPosition.xyz);\n"
    "    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
    "    vec4 ambient = light_ambient * material_ambient;\n"
    "    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
    "    vColor = ambient + diffuse;\n"
    "    gl_Position = vPosition;\n"
    "}\n";

static const char *fsSource =
    "#version 330 core\n"
    "in vec4 vColor;\n"
    "out vec4 outColor;\n"
    "void main(void) {\n"
    "    outColor = vColor;\n"
    "}\n";

void setLightAndMaterial(void) {
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 1.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLint loc;

    loc = glGetUniformLocation(prog, "light_position");   glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "light_ambient");    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(prog, "light_diffuse");    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(prog, "light_att");        glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(prog, "material_ambient"); glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(prog, "material_diffuse"); glUniform4fv(loc, 1, mat_dif);
}

static void readModel(const char *name) {
    FILE *f = fopen(name, "r");
    int i;
    if (!f) { fprintf(stderr, "%s: 파일 없음\n", name); exit(1); }
    fscanf(f, "%d %d", &n_vertices, &n_faces);
    vertices = calloc(4 * n_vertices, sizeof(GLfloat));
    normals = calloc(4 * n_vertices, sizeof(GLfloat));
    faces = calloc(3 * n_faces, sizeof(GLuint));
    for (i = 0; i < n_vertices; i++) {
        fscanf(f, "%f %f %f", &vertices[4 * i], &vertices[4 * i + 1], &vertices[4 * i + 2]);
        vertices[4 * i + 3] = 1.0f;            /* 점: w = 1 */
    }
    for (i = 0; i < n_vertices; i++)           /* 벡터: w = 0 (calloc) */
        fscanf(f, "%f %f %f", &normals[4 * i], &normals[4 * i + 1], &normals[4 * i + 2]);
    for (i = 0; i < 3 * n_faces; i++)
        fscanf(f, "%u", &faces[i]);
    fclose(f);
}

static GLuint compile(GLenum type, const char *src) {
    GLuint s = glCreateShader(type);
    GLint ok;
    char log[1024];
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) { glGetShaderInfoLog(s, sizeof log, NULL, log); fprintf(stderr, "%s\n", log); }
    return s;
}

void myinit(void) {
    GLfloat scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };

    prog = glCreateProgram();
    glAttachShader(prog, compile(GL_VERTEX_SHADER, vsSource));
    glAttachShader(prog, compile(GL_FRAGMENT_SHADER, fsSource));
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);

    glGenBuffers(1, &vbo_positions);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_positions);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, vertices, GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, (void *)0);
    glEnableVertexAttribArray(0);

    glGenBuffers(1, &vbo_normals);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_normals);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * n_vertices, normals, GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, (void *)0);
    glEnableVertexAttribArray(1);

    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * n_faces, faces, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, 3 * n_faces, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char **argv) {
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 core 3.3");
    glewExperimental = GL_TRUE;
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
