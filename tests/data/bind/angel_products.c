/* HW#22: ambient + diffuse with distance attenuation
 * Written after Angel & Shreiner (6E) chapter 5 "shaded teapot" example: the application
 * multiplies light and material colours and sends only the products to the shader
 * (AmbientProduct, DiffuseProduct), and the attenuation as three floats.
 * uscale / utranslate kept from the lecture so the teapot fits the window.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

typedef GLfloat point4[4];
typedef GLfloat color4[4];

GLuint program;
int NumVertices, NumTriangles;
point4 *points;
GLfloat *normals;            /* 3 per vertex */
GLuint *triangles;

const char *vshader =
    "#version 150\n"
    "in vec4 vPosition;\n"
    "in vec3 vNormal;\n"
    "out vec4 color;\n"
    "uniform vec4 AmbientProduct, DiffuseProduct;\n"
    "uniform vec4 LightPosition;\n"
    "uniform float ConstAtt, LinearAtt, QuadAtt;\n"
    "uniform mat4 uscale;\n"
    "uniform mat4 utranslate;\n"
    "void main()\n"
    "{\n"
    "    mat4 ModelView = uscale * utranslate;\n"
    "    vec3 pos = (ModelView * vPosition).xyz;\n"
    "    vec3 L = normalize(LightPosition.xyz - pos);\n"
    "    vec3 N = normalize((transpose(inverse(ModelView)) * vec4(vNormal, 0.0)).xyz);\n"
    "    float dist = length(LightPosition.xyz - pos);\n"
    "    float attenuation = 1.0 / (ConstAtt + LinearAtt * dist + QuadAtt * dist * dist);\n"
    "    vec4 ambient = AmbientProduct;\n"
    "    float Kd = max(dot(L, N), 0.0);\n"
    "    vec4 diffuse = attenuation * Kd * DiffuseProduct;\n"
    "    gl_Position = ModelView * vPosition;\n"
    "    color = ambient + diffuse;\n"
    "    color.a = 1.0;\n"
    "}\n";

const char *fshader =
    "#version 150\n"
    "in vec4 color;\n"
    "out vec4 fColor;\n"
    "void main()\n"
    "{\n"
    "    fColor = color;\n"
    "}\n";

/* component-wise product, as Angel's color4 operator* */
void product(color4 out, const color4 a, const color4 b)
{
    int i;
    for (i = 0; i < 4; i++) out[i] = a[i] * b[i];
}

void setLightAndMaterial(void)
{
    point4 light_position = { 2.0, 2.0, -2.0, 1.0 };
    color4 light_ambient = { 0.3, 0.3, 0.3, 1.0 };
    color4 light_diffuse = { 1.0, 1.0, 1.0, 1.0 };
    color4 material_ambient = { 1.0, 1.0, 1.0, 1.0 };
    color4 material_diffuse = { 1.0, 0.8, 0.0, 1.0 };
    color4 ambient_product, diffuse_product;

    product(ambient_product, light_ambient, material_ambient);
    product(diffuse_product, light_diffuse, material_diffuse);

    glUniform4fv(glGetUniformLocation(program, "AmbientProduct"), 1, ambient_product);
    glUniform4fv(glGetUniformLocation(program, "DiffuseProduct"), 1, diffuse_product);
    glUniform4fv(glGetUniformLocation(program, "LightPosition"), 1, light_position);
    glUniform1f(glGetUniformLocation(program, "ConstAtt"), 1.0);
    glUniform1f(glGetUniformLocation(program, "LinearAtt"), 0.0);
    glUniform1f(glGetUniformLocation(program, "QuadAtt"), 0.0);
}

void readTeapot(const char *file)
{
    FILE *in = fopen(file, "r");
    int i;
    if (in == NULL) { fprintf(stderr, "can't open %s\n", file); exit(EXIT_FAILURE); }
    fscanf(in, "%d %d", &NumVertices, &NumTriangles);
    points = malloc(sizeof(point4) * NumVertices);
    normals = malloc(sizeof(GLfloat) * 3 * NumVertices);
    triangles = malloc(sizeof(GLuint) * 3 * NumTriangles);
    for (i = 0; i < NumVertices; i++) {
        fscanf(in, "%f %f %f", &points[i][0], &points[i][1], &points[i][2]);
        points[i][3] = 1.0;
    }
    for (i = 0; i < 3 * NumVertices; i++) fscanf(in, "%f", &normals[i]);
    for (i = 0; i < 3 * NumTriangles; i++) fscanf(in, "%u", &triangles[i]);
    fclose(in);
}

GLuint InitShader(void)
{
    GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint p = glCreateProgram();
    glShaderSource(v, 1, &vshader, NULL);
    glCompileShader(v);
    glShaderSource(f, 1, &fshader, NULL);
    glCompileShader(f);
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    return p;
}

void init(void)
{
    GLuint buffer[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0, 0, 1 };

    program = InitShader();
    glUseProgram(program);
    readTeapot("teapot.obj");

    glGenBuffers(3, buffer);
    glBindBuffer(GL_ARRAY_BUFFER, buffer[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(point4) * NumVertices, points, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "vPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, (void *)0);
    glBindBuffer(GL_ARRAY_BUFFER, buffer[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 3 * NumVertices, normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(program, "vNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 3, GL_FLOAT, GL_FALSE, 0, (void *)0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * NumTriangles, triangles,
                 GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(program, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(program, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glEnable(GL_DEPTH_TEST);
    glClearColor(1.0, 1.0, 1.0, 1.0);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * NumTriangles, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(512, 512);
    glutCreateWindow("Shaded teapot (HW#22)");
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
