/*
 * Computer Graphics HW#22
 * Gouraud shading with ambient and diffuse terms and a distance term.
 * Based on LEC23 code. GLSL 1.30.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint program;
int vertexCount, faceCount;
GLfloat *vertexData, *normalData;
GLuint *indexData;

const char *vertexShaderSource =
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
    "void main(void)\n"
    "{\n"
    "    vec4 position = uscale * utranslate * aPosition;\n"
    "    vec4 normal = transpose(inverse(uscale * utranslate)) * aNormal;\n"
    "    vec3 N = normalize(normal.xyz);\n"
    "    vec3 L = normalize(light_position.xyz - position.xyz);\n"
    "    float d = length(light_position.xyz - position.xyz);\n"
    "    float attenuation = light_att.x + light_att.y * d + light_att.z * d * d;\n"
    "    vec4 ambient = light_ambient * material_ambient;\n"
    "    vec4 diffuse = light_diffuse * material_diffuse * max(dot(N, L), 0.0) * attenuation;\n"
    "    vColor = ambient + diffuse;\n"
    "    gl_Position = position;\n"
    "}\n";

const char *fragmentShaderSource =
    "#version 130\n"
    "in vec4 vColor;\n"
    "void main(void)\n"
    "{\n"
    "    gl_FragColor = vColor;\n"
    "}\n";

void checkShader(GLuint shader, const char *what)
{
    GLint ok;
    char log[512];
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        glGetShaderInfoLog(shader, 512, NULL, log);
        fprintf(stderr, "%s shader error:\n%s\n", what, log);
    }
}

void readModel(const char *file)
{
    int i;
    FILE *fp = fopen(file, "r");
    if (!fp) {
        fprintf(stderr, "Cannot read %s\n", file);
        exit(1);
    }
    fscanf(fp, "%d %d", &vertexCount, &faceCount);
    vertexData = malloc(sizeof(GLfloat) * 4 * vertexCount);
    normalData = malloc(sizeof(GLfloat) * 4 * vertexCount);
    indexData = malloc(sizeof(GLuint) * 3 * faceCount);
    for (i = 0; i < vertexCount; i++) {
        fscanf(fp, "%f %f %f", &vertexData[4*i], &vertexData[4*i+1], &vertexData[4*i+2]);
        vertexData[4*i+3] = 1.0f;
    }
    for (i = 0; i < vertexCount; i++) {
        fscanf(fp, "%f %f %f", &normalData[4*i], &normalData[4*i+1], &normalData[4*i+2]);
        normalData[4*i+3] = 0.0f;
    }
    for (i = 0; i < faceCount; i++)
        fscanf(fp, "%u %u %u", &indexData[3*i], &indexData[3*i+1], &indexData[3*i+2]);
    fclose(fp);
}

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 0.4, 0.4, 0.4, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLuint loc;

    loc = glGetUniformLocation(program, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(program, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(program, "light_diffuse");
    glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(program, "light_att");
    glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(program, "material_ambient");
    glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(program, "material_diffuse");
    glUniform4fv(loc, 1, mat_dif);
}

void init(void)
{
    GLuint vs, fs, vbo[3], loc;
    GLfloat uscale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat utranslate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, &vertexShaderSource, NULL);
    glCompileShader(vs);
    checkShader(vs, "vertex");
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, &fragmentShaderSource, NULL);
    glCompileShader(fs);
    checkShader(fs, "fragment");
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glUseProgram(program);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexCount, vertexData, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexCount, normalData, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * faceCount, indexData, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, uscale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, utranslate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, faceCount * 3, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
