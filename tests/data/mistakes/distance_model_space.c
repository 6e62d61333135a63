// HW#22 (LEC23) ambient + diffuse + attenuation
// Uniform names shortened: uLightPos, uLightAmb, ... (set below from light_pos, light_amb, ...)
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint gProg;
GLint  gNumVerts, gNumTris;
GLfloat *gVerts, *gNorms;
GLuint  *gTris;

const char *vsText =
"#version 150\n"
"in vec4 aPosition;\n"
"in vec4 aNormal;\n"
"out vec4 vColor;\n"
"uniform mat4 uscale, utranslate;\n"
"uniform vec4 uLightPos;\n"
"uniform vec4 uLightAmb;\n"
"uniform vec4 uLightDif;\n"
"uniform vec4 uLightAtt;\n"
"uniform vec4 uMatAmb;\n"
"uniform vec4 uMatDif;\n"
"void main()\n"
"{\n"
"    mat4 M = uscale * utranslate;\n"
"    vec4 eyePos = M * aPosition;\n"
"    vec3 nrm = normalize((transpose(inverse(M)) * aNormal).xyz);\n"
"    vec3 lightDir = normalize(uLightPos.xyz - eyePos.xyz);\n"
"    float dist = distance(uLightPos.xyz, aPosition.xyz);\n"
"    float atten = 1.0 / (uLightAtt.x + uLightAtt.y * dist + uLightAtt.z * dist * dist);\n"
"    vec4 amb = uLightAmb * uMatAmb;\n"
"    vec4 dif = uLightDif * uMatDif * max(dot(nrm, lightDir), 0.0) * atten;\n"
"    vColor = amb + dif;\n"
"    gl_Position = eyePos;\n"
"}\n";

const char *fsText =
"#version 150\n"
"in vec4 vColor;\n"
"out vec4 fragColor;\n"
"void main()\n"
"{\n"
"    fragColor = vColor;\n"
"}\n";

void readModel(const char *fn)
{
    FILE *fp;
    int i;
    if ((fp = fopen(fn, "r")) == NULL) {
        printf("Error: %s\n", fn);
        exit(-1);
    }
    fscanf(fp, "%d %d", &gNumVerts, &gNumTris);
    gVerts = (GLfloat *)calloc(4 * gNumVerts, sizeof(GLfloat));
    gNorms = (GLfloat *)calloc(4 * gNumVerts, sizeof(GLfloat));
    gTris = (GLuint *)calloc(3 * gNumTris, sizeof(GLuint));
    for (i = 0; i < gNumVerts; i++) {
        fscanf(fp, "%f %f %f", &gVerts[4 * i + 0], &gVerts[4 * i + 1], &gVerts[4 * i + 2]);
        gVerts[4 * i + 3] = 1.0;
    }
    for (i = 0; i < gNumVerts; i++)
        fscanf(fp, "%f %f %f", &gNorms[4 * i + 0], &gNorms[4 * i + 1], &gNorms[4 * i + 2]);
    for (i = 0; i < gNumTris; i++)
        fscanf(fp, "%d %d %d", &gTris[3 * i + 0], &gTris[3 * i + 1], &gTris[3 * i + 2]);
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

    loc = glGetUniformLocation(gProg, "uLightPos"); glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(gProg, "uLightAmb"); glUniform4fv(loc, 1, light_amb);
    loc = glGetUniformLocation(gProg, "uLightDif"); glUniform4fv(loc, 1, light_dif);
    loc = glGetUniformLocation(gProg, "uLightAtt"); glUniform4fv(loc, 1, light_att);
    loc = glGetUniformLocation(gProg, "uMatAmb");   glUniform4fv(loc, 1, mat_amb);
    loc = glGetUniformLocation(gProg, "uMatDif");   glUniform4fv(loc, 1, mat_dif);
}

void myinit(void)
{
    GLuint vs, fs, vbo[3], loc;
    GLfloat scale[16] = { 0.01,0,0,0, 0,0.01,0,0, 0,0,0.01,0, 0,0,0,1 };
    GLfloat trans[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-10,0,1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, &vsText, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, &fsText, NULL);
    glCompileShader(fs);
    gProg = glCreateProgram();
    glAttachShader(gProg, vs);
    glAttachShader(gProg, fs);
    glLinkProgram(gProg);
    glUseProgram(gProg);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, 4 * sizeof(GLfloat) * gNumVerts, gVerts, GL_STATIC_DRAW);
    loc = glGetAttribLocation(gProg, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, 4 * sizeof(GLfloat) * gNumVerts, gNorms, GL_STATIC_DRAW);
    loc = glGetAttribLocation(gProg, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, 3 * sizeof(GLuint) * gNumTris, gTris, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(gProg, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(gProg, "utranslate"), 1, GL_FALSE, trans);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, gNumTris * 3, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW22");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
