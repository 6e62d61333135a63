// HW#22 - ambient & diffuse reflection with attenuation
// I rename everything to snake_case (u_ for uniforms, a_ for attributes, v_ for varyings),
// the way our lab's style guide says. The math is the lecture's per-vertex shader.
// teapot: read from a Wavefront teapot.obj (v / vn / f a//a b//b c//c), drawn with glDrawArrays.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

static const char *vertex_src =
    "#version 150\n"
    "in vec4 a_position;\n"
    "in vec4 a_normal;\n"
    "out vec4 v_color;\n"
    "uniform mat4 u_scale;\n"
    "uniform mat4 u_translate;\n"
    "uniform vec4 u_light_position;\n"
    "uniform vec4 u_light_ambient;\n"
    "uniform vec4 u_light_diffuse;\n"
    "uniform vec4 u_light_attenuation;\n"
    "uniform vec4 u_material_ambient;\n"
    "uniform vec4 u_material_diffuse;\n"
    "void main()\n"
    "{\n"
    "    mat4 model = u_scale * u_translate;\n"
    "    vec4 p = model * a_position;\n"
    "    vec3 n = normalize((transpose(inverse(model)) * a_normal).xyz);\n"
    "    vec3 l = normalize(u_light_position.xyz - p.xyz);\n"
    "    float d = distance(u_light_position.xyz, p.xyz);\n"
    "    float att = 1.0 / (u_light_attenuation.x + u_light_attenuation.y * d\n"
    "                       + u_light_attenuation.z * d * d);\n"
    "    vec4 ambient = u_light_ambient * u_material_ambient;\n"
    "    vec4 diffuse = att * max(dot(l, n), 0.0) * u_light_diffuse * u_material_diffuse;\n"
    "    v_color = ambient + diffuse;\n"
    "    gl_Position = p;\n"
    "}\n";

static const char *fragment_src =
    "#version 150\n"
    "in vec4 v_color;\n"
    "out vec4 frag_color;\n"
    "void main()\n"
    "{\n"
    "    frag_color = v_color;\n"
    "}\n";

static GLuint program;
static int vertex_count;

/* v, vn and f lines only; faces are triangles that use the same index for v and vn */
#define MAX_VERTS 20000
static float v[MAX_VERTS][3], vn[MAX_VERTS][3];
static float positions[3 * MAX_VERTS][4], normals[3 * MAX_VERTS][4];

static void load_obj(const char *path)
{
    int nv = 0, nn = 0, a[3], i;
    char line[256];
    FILE *fp = fopen(path, "r");
    if (!fp) { perror(path); exit(1); }
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "vn ", 3) == 0) {
            sscanf(line + 3, "%f %f %f", &vn[nn][0], &vn[nn][1], &vn[nn][2]); nn++;
        } else if (strncmp(line, "v ", 2) == 0) {
            sscanf(line + 2, "%f %f %f", &v[nv][0], &v[nv][1], &v[nv][2]); nv++;
        } else if (strncmp(line, "f ", 2) == 0 &&
                   sscanf(line + 2, "%d//%*d %d//%*d %d//%*d", &a[0], &a[1], &a[2]) == 3) {
            for (i = 0; i < 3; i++, vertex_count++) {
                memcpy(positions[vertex_count], v[a[i] - 1], sizeof(float) * 3);
                positions[vertex_count][3] = 1.0f;
                memcpy(normals[vertex_count], vn[a[i] - 1], sizeof(float) * 3);
                normals[vertex_count][3] = 0.0f;
            }
        }
    }
    fclose(fp);
}

static void set_light_and_material(void)
{
    GLfloat light_position[] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_ambient[] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_diffuse[] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_attenuation[] = { 1.0f, 1.0f, 0.0f, 1.0f };   /* 1 / (1 + d) */
    GLfloat material_ambient[] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat material_diffuse[] = { 1.0f, 1.0f, 1.0f, 1.0f };

    GLint light_position_loc = glGetUniformLocation(program, "u_light_position");
    GLint light_ambient_loc = glGetUniformLocation(program, "u_light_ambient");
    GLint light_diffuse_loc = glGetUniformLocation(program, "u_light_diffuse");
    GLint light_attenuation_loc = glGetUniformLocation(program, "u_light_attenuation");
    GLint material_ambient_loc = glGetUniformLocation(program, "u_material_ambient");
    GLint material_diffuse_loc = glGetUniformLocation(program, "u_material_diffuse");

    glUniform4fv(light_position_loc, 1, light_position);
    glUniform4fv(light_ambient_loc, 1, light_ambient);
    glUniform4fv(light_diffuse_loc, 1, light_diffuse);
    glUniform4fv(light_attenuation_loc, 1, light_attenuation);
    glUniform4fv(material_ambient_loc, 1, material_ambient);
    glUniform4fv(material_diffuse_loc, 1, material_diffuse);
}

static void init(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint position_buffer, normal_buffer;
    GLint a_position_loc, a_normal_loc;
    GLfloat scale_matrix[16] = { 0.01f, 0, 0, 0,  0, 0.01f, 0, 0,  0, 0, 0.01f, 0,  0, 0, 0, 1 };
    GLfloat translate_matrix[16] = { 1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, -5.0f, 0, 1 };

    glShaderSource(vs, 1, &vertex_src, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, &fragment_src, NULL);
    glCompileShader(fs);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glUseProgram(program);

    load_obj("teapot.obj");
    a_position_loc = glGetAttribLocation(program, "a_position");
    a_normal_loc = glGetAttribLocation(program, "a_normal");
    glGenBuffers(1, &position_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, position_buffer);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * vertex_count, positions, GL_STATIC_DRAW);
    glVertexAttribPointer(a_position_loc, 4, GL_FLOAT, GL_FALSE, 0, NULL);
    glEnableVertexAttribArray(a_position_loc);
    glGenBuffers(1, &normal_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, normal_buffer);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * vertex_count, normals, GL_STATIC_DRAW);
    glVertexAttribPointer(a_normal_loc, 4, GL_FLOAT, GL_FALSE, 0, NULL);
    glEnableVertexAttribArray(a_normal_loc);

    glUniformMatrix4fv(glGetUniformLocation(program, "u_scale"), 1, GL_FALSE, scale_matrix);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_translate"), 1, GL_FALSE,
                       translate_matrix);
    set_light_and_material();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

static void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLES, 0, vertex_count);
    glutSwapBuffers();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(512, 512);
    glutCreateWindow("hw22");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
