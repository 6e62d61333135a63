// HW#22 - Jung
// Correct. GLSL 3.30 core: layout(location) attributes, a VAO, and a user output
// `fragColor` instead of gl_FragColor. The light and material are set with glUniform4f.
// Light and material: the lecture's "Diffuse + Ambient Example (2)" (linear attenuation).
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

const char* vertex_shader =
    "#version 330 core\n"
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
    "void main()\n"
    "{\n"
    "    mat4 model = uscale * utranslate;\n"
    "    vec4 vPosition = model * aPosition;\n"
    "    vec3 N = normalize((transpose(inverse(model)) * aNormal).xyz);\n"
    "    vec3 toLight = light_position.xyz - vPosition.xyz;\n"
    "    vec3 L = normalize(toLight);\n"
    "    float d = length(toLight);\n"
    "    float att = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);\n"
    "    vec4 ambient = light_ambient * material_ambient;\n"
    "    vec4 diffuse = att * max(dot(L, N), 0.0) * light_diffuse * material_diffuse;\n"
    "    vColor = ambient + diffuse;\n"
    "    gl_Position = vPosition;\n"
    "}\n";

const char* fragment_shader =
    "#version 330 core\n"
    "in vec4 vColor;\n"
    "out vec4 fragColor;\n"
    "void main()\n"
    "{\n"
    "    fragColor = vColor;\n"
    "}\n";

GLuint program;
GLuint vao;
int nVerts, nFaces;
float* pos;
float* nor;
unsigned int* tri;

static int loadTeapot(const char* path)
{
    FILE* in = fopen(path, "r");
    if (!in) return 0;
    if (fscanf(in, "%d %d", &nVerts, &nFaces) != 2) { fclose(in); return 0; }
    pos = (float*)malloc(sizeof(float) * 4 * nVerts);
    nor = (float*)malloc(sizeof(float) * 4 * nVerts);
    tri = (unsigned int*)malloc(sizeof(unsigned int) * 3 * nFaces);
    for (int i = 0; i < nVerts; ++i) {
        fscanf(in, "%f %f %f", pos + 4 * i, pos + 4 * i + 1, pos + 4 * i + 2);
        pos[4 * i + 3] = 1.0f;
    }
    for (int i = 0; i < nVerts; ++i) {
        fscanf(in, "%f %f %f", nor + 4 * i, nor + 4 * i + 1, nor + 4 * i + 2);
        nor[4 * i + 3] = 0.0f;
    }
    for (int i = 0; i < 3 * nFaces; ++i)
        fscanf(in, "%u", tri + i);
    fclose(in);
    return 1;
}

static GLuint compile(GLenum type, const char* src)
{
    GLuint s = glCreateShader(type);
    GLint ok = 0;
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char msg[2048];
        glGetShaderInfoLog(s, sizeof msg, NULL, msg);
        fprintf(stderr, "shader error: %s\n", msg);
    }
    return s;
}

void setLightAndMaterial(void)
{
    glUniform4f(glGetUniformLocation(program, "light_position"), 2.0f, 2.0f, -2.0f, 1.0f);
    glUniform4f(glGetUniformLocation(program, "light_ambient"), 0.3f, 0.3f, 0.3f, 1.0f);
    glUniform4f(glGetUniformLocation(program, "light_diffuse"), 1.0f, 1.0f, 1.0f, 1.0f);
    glUniform4f(glGetUniformLocation(program, "light_att"), 1.0f, 1.0f, 0.0f, 1.0f);
    glUniform4f(glGetUniformLocation(program, "material_ambient"), 1.0f, 1.0f, 1.0f, 1.0f);
    glUniform4f(glGetUniformLocation(program, "material_diffuse"), 1.0f, 1.0f, 1.0f, 1.0f);
}

void init(void)
{
    GLuint buffers[3];
    GLfloat S[16] = { 0.01f, 0.0f, 0.0f, 0.0f,
                      0.0f, 0.01f, 0.0f, 0.0f,
                      0.0f, 0.0f, 0.01f, 0.0f,
                      0.0f, 0.0f, 0.0f, 1.0f };
    GLfloat T[16] = { 1.0f, 0.0f, 0.0f, 0.0f,
                      0.0f, 1.0f, 0.0f, 0.0f,
                      0.0f, 0.0f, 1.0f, 0.0f,
                      0.0f, 0.0f, 0.0f, 1.0f };

    program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, vertex_shader));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, fragment_shader));
    glLinkProgram(program);
    glUseProgram(program);

    if (!loadTeapot("teapot.obj")) {
        fprintf(stderr, "teapot.obj not found\n");
        exit(1);
    }
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * nVerts, pos, GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, (void*)0);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 4 * nVerts, nor, GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, (void*)0);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(unsigned int) * 3 * nFaces, tri, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();

    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, 3 * nFaces, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 ambient + diffuse");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
