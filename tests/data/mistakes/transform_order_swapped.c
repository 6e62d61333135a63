/* HW#22: ambient + diffuse with attenuation
 * model matrix = translate * scale (the usual T*S order from the textbook) */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
GLint vtxCount, triCount;
GLfloat *vtxBuf, *nrmBuf;
GLuint *triBuf;

const GLchar* vsSource =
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
    "    mat4 model = utranslate * uscale;\n"
    "    vec4 vPosition = model * aPosition;\n"
    "    vec3 N = normalize((transpose(inverse(model)) * aNormal).xyz);\n"
    "    vec3 L = normalize(light_position.xyz - vPosition.xyz);\n"
    "    float d = length(light_position.xyz - vPosition.xyz);\n"
    "    float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
    "    vec4 ambient = light_ambient * material_ambient;\n"
    "    vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
    "    vColor = ambient + diffuse;\n"
    "    gl_Position = vPosition;\n"
    "}\n";

const GLchar* fsSource =
    "#version 130\n"
    "in vec4 vColor;\n"
    "void main(void)\n"
    "{\n"
    "    gl_FragColor = vColor;\n"
    "}\n";

void readModel(const char* name)
{
    FILE* fp = fopen(name, "r");
    int i;
    if (!fp) { perror(name); exit(1); }
    fscanf(fp, "%d %d", &vtxCount, &triCount);
    vtxBuf = malloc(sizeof(GLfloat) * 4 * vtxCount);
    nrmBuf = malloc(sizeof(GLfloat) * 4 * vtxCount);
    triBuf = malloc(sizeof(GLuint) * 3 * triCount);
    for (i = 0; i < vtxCount; i++) {
        fscanf(fp, "%f %f %f", &vtxBuf[4 * i], &vtxBuf[4 * i + 1], &vtxBuf[4 * i + 2]);
        vtxBuf[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < vtxCount; i++) {
        fscanf(fp, "%f %f %f", &nrmBuf[4 * i], &nrmBuf[4 * i + 1], &nrmBuf[4 * i + 2]);
        nrmBuf[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < triCount; i++)
        fscanf(fp, "%u %u %u", &triBuf[3 * i], &triBuf[3 * i + 1], &triBuf[3 * i + 2]);
    fclose(fp);
}

void setLightAndMaterial(void)
{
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

void myinit(void)
{
    GLuint vs, fs, vbo[3], loc;
    /* translate by -0.1 in y (already in window units, since it is applied after the scale) */
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.1, 0, 1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, &vsSource, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, &fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vtxCount, vtxBuf, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vtxCount, nrmBuf, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * triCount, triBuf, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * triCount, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char** argv)
{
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
