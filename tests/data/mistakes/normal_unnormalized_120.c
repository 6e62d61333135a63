/*
 * HW#22 Gouraud shading: ambient + diffuse, distance attenuation
 * GLSL 1.20 (attribute / varying). The normals in teapot.obj are already unit length,
 * so I do not normalize them again in the shader.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint program;
int NumVertices, NumFaces;
GLfloat *Vertices, *Normals;
GLuint *Indices;

char *vsSource =
"#version 120\n"
"attribute vec4 aPosition;\n"
"attribute vec4 aNormal;\n"
"varying vec4 vColor;\n"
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
"    mat4 M = uscale * utranslate;\n"
"    vec4 P = M * aPosition;\n"
"    vec3 N = (transpose(inverse(M)) * aNormal).xyz;\n"
"    vec3 L = normalize(light_position.xyz - P.xyz);\n"
"    float d = length(light_position.xyz - P.xyz);\n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
"    vec4 ambient = light_ambient * material_ambient;\n"
"    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
"    vColor = ambient + diffuse;\n"
"    gl_Position = P;\n"
"}\n";

char *fsSource =
"#version 120\n"
"varying vec4 vColor;\n"
"void main()\n"
"{\n"
"    gl_FragColor = vColor;\n"
"}\n";

void ReadModel(const char *fileName)
{
    FILE *fp = fopen(fileName, "r");
    int i;
    if (fp == NULL) {
        printf("Cannot open %s\n", fileName);
        exit(1);
    }
    fscanf(fp, "%d %d", &NumVertices, &NumFaces);
    Vertices = (GLfloat *)malloc(NumVertices * 4 * sizeof(GLfloat));
    Normals = (GLfloat *)malloc(NumVertices * 4 * sizeof(GLfloat));
    Indices = (GLuint *)malloc(NumFaces * 3 * sizeof(GLuint));
    for (i = 0; i < NumVertices; i++) {
        fscanf(fp, "%f %f %f", &Vertices[i * 4], &Vertices[i * 4 + 1], &Vertices[i * 4 + 2]);
        Vertices[i * 4 + 3] = 1.0f;
    }
    for (i = 0; i < NumVertices; i++) {
        fscanf(fp, "%f %f %f", &Normals[i * 4], &Normals[i * 4 + 1], &Normals[i * 4 + 2]);
        Normals[i * 4 + 3] = 0.0f;
    }
    for (i = 0; i < NumFaces; i++)
        fscanf(fp, "%u %u %u", &Indices[i * 3], &Indices[i * 3 + 1], &Indices[i * 3 + 2]);
    fclose(fp);
}

void SetLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLint loc;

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

void Init(void)
{
    GLuint vs = glCreateShader(GL_VERTEX_SHADER);
    GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3];
    GLint loc;
    GLfloat Scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    GLfloat Translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    glShaderSource(vs, 1, (const GLchar **)&vsSource, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, (const GLchar **)&fsSource, NULL);
    glCompileShader(fs);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glUseProgram(program);

    ReadModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, NumVertices * 4 * sizeof(GLfloat), Vertices, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, NumVertices * 4 * sizeof(GLfloat), Normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, NumFaces * 3 * sizeof(GLuint), Indices, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, Scale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, Translate);
    SetLightAndMaterial();
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void Display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, NumFaces * 3, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewInit();
    Init();
    glutDisplayFunc(Display);
    glutMainLoop();
    return 0;
}
