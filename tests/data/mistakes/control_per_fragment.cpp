// HW#22 -- ambient + diffuse with attenuation, computed per FRAGMENT (Phong shading)
// instead of per vertex: smoother highlights on the coarse teapot. GLSL 4.10 core.
#include <GL/glew.h>
#include <GL/freeglut.h>
#include <cstdio>
#include <cstdlib>
#include <vector>

static const char* vsSrc = R"(#version 410 core
layout(location = 0) in vec4 aPosition;
layout(location = 1) in vec4 aNormal;
uniform mat4 uscale;
uniform mat4 utranslate;
out vec3 fragPos;
out vec3 fragNormal;
void main()
{
    mat4 model = uscale * utranslate;
    vec4 p = model * aPosition;
    fragPos = p.xyz;
    fragNormal = (transpose(inverse(model)) * aNormal).xyz;
    gl_Position = p;
}
)";

static const char* fsSrc = R"(#version 410 core
in vec3 fragPos;
in vec3 fragNormal;
uniform vec4 light_position;
uniform vec4 light_ambient;
uniform vec4 light_diffuse;
uniform vec4 light_att;
uniform vec4 material_ambient;
uniform vec4 material_diffuse;
out vec4 fragColor;
void main()
{
    vec3 N = normalize(fragNormal);
    vec3 toLight = light_position.xyz - fragPos;
    float d = length(toLight);
    vec3 L = toLight / d;
    float att = 1.0 / (light_att.x + light_att.y * d + light_att.z * d * d);
    vec4 ambient = light_ambient * material_ambient;
    vec4 diffuse = att * max(dot(N, L), 0.0) * light_diffuse * material_diffuse;
    fragColor = ambient + diffuse;
}
)";

static GLuint prog, vao;
static GLsizei count;

static GLuint shader(GLenum t, const char* s)
{
    GLuint h = glCreateShader(t);
    glShaderSource(h, 1, &s, nullptr);
    glCompileShader(h);
    GLint ok;
    glGetShaderiv(h, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[800];
        glGetShaderInfoLog(h, 800, nullptr, log);
        std::fprintf(stderr, "%s\n", log);
    }
    return h;
}

static void readModel(const char* name, std::vector<float>& v, std::vector<float>& n, std::vector<unsigned>& f)
{
    FILE* fp = std::fopen(name, "r");
    if (!fp) std::exit(1);
    int nv, nf;
    std::fscanf(fp, "%d %d", &nv, &nf);
    v.resize(4 * nv); n.resize(4 * nv); f.resize(3 * nf);
    for (int i = 0; i < nv; i++) { std::fscanf(fp, "%f %f %f", &v[4*i], &v[4*i+1], &v[4*i+2]); v[4*i+3] = 1; }
    for (int i = 0; i < nv; i++) { std::fscanf(fp, "%f %f %f", &n[4*i], &n[4*i+1], &n[4*i+2]); n[4*i+3] = 0; }
    for (int i = 0; i < 3 * nf; i++) std::fscanf(fp, "%u", &f[i]);
    std::fclose(fp);
}

static void setLightAndMaterial()
{
    GLfloat light_pos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
    GLfloat light_amb[4] = { 0.3f, 0.3f, 0.3f, 1.0f };
    GLfloat light_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat light_att[4] = { 1.0f, 1.0f, 0.0f, 1.0f };
    GLfloat mat_amb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    GLfloat mat_dif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    glUniform4fv(glGetUniformLocation(prog, "light_position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(prog, "light_ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(prog, "light_diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(prog, "light_att"), 1, light_att);
    glUniform4fv(glGetUniformLocation(prog, "material_ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(prog, "material_diffuse"), 1, mat_dif);
}

static void init()
{
    prog = glCreateProgram();
    glAttachShader(prog, shader(GL_VERTEX_SHADER, vsSrc));
    glAttachShader(prog, shader(GL_FRAGMENT_SHADER, fsSrc));
    glLinkProgram(prog);
    glUseProgram(prog);

    std::vector<float> v, n;
    std::vector<unsigned> f;
    readModel("teapot.obj", v, n, f);
    count = (GLsizei)f.size();
    GLuint vbo[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, v.size() * sizeof(float), v.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, n.size() * sizeof(float), n.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, f.size() * sizeof(unsigned), f.data(), GL_STATIC_DRAW);

    GLfloat S[16] = { 0.01f,0,0,0, 0,0.01f,0,0, 0,0,0.01f,0, 0,0,0,1 };
    GLfloat T[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };
    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, S);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, T);
    setLightAndMaterial();
    glClearColor(1, 1, 1, 1);
    glEnable(GL_DEPTH_TEST);
}

static void display()
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    glutSwapBuffers();
}

int main(int argc, char** argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(4, 1);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22 per-fragment");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
