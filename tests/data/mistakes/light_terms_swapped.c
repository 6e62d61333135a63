/* HW#22  (Phong ambient + diffuse, LEC23)
 * Ka*La + Kd*Ld*max(l.n,0)/(a+bd+cd^2)
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int numVertices, numFaces;
GLfloat *vertexArr, *normalArr;
GLuint *faceArr;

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
"    vec4 Ia = light_diffuse * material_ambient; \n"
"    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"    vec3 N = normalize((mNormal * aNormal).xyz); \n"
"    vec3 L = normalize(light_position.xyz - vPosition.xyz); \n"
"    float d = length(light_position.xyz - vPosition.xyz); \n"
"    float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n"
"    vec4 Id = max(dot(L, N), 0.0) * light_ambient * material_diffuse / denom; \n"
"    vColor = Ia + Id; \n"
"    gl_Position = vPosition; \n"
"}";

static char* fsSource = "#version 140 \n"
"in vec4 vColor; \n"
"void main(void) { \n"
"    gl_FragColor = vColor; \n"
"}";

void setLightAndMaterial(void)
{
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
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

void readModel(void)
{
    FILE* fp;
    int i;
    fopen_s(&fp, "teapot.obj", "r");
    fscanf_s(fp, "%d %d", &numVertices, &numFaces);
    vertexArr = (GLfloat*)malloc(sizeof(GLfloat) * 4 * numVertices);
    normalArr = (GLfloat*)malloc(sizeof(GLfloat) * 4 * numVertices);
    faceArr = (GLuint*)malloc(sizeof(GLuint) * 3 * numFaces);
    for (i = 0; i < numVertices; i++) {
        fscanf_s(fp, "%f %f %f", &vertexArr[4 * i], &vertexArr[4 * i + 1], &vertexArr[4 * i + 2]);
        vertexArr[4 * i + 3] = 1.0f;
    }
    for (i = 0; i < numVertices; i++) {
        fscanf_s(fp, "%f %f %f", &normalArr[4 * i], &normalArr[4 * i + 1], &normalArr[4 * i + 2]);
        normalArr[4 * i + 3] = 0.0f;
    }
    for (i = 0; i < numFaces; i++)
        fscanf_s(fp, "%u %u %u", &faceArr[3 * i], &faceArr[3 * i + 1], &faceArr[3 * i + 2]);
    fclose(fp);
}

void myinit(void)
{
    GLuint vs, fs, vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -10, 0, 1 };

    vs = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
    glCompileShader(vs);
    fs = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fs, 1, (const GLchar**)&fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readModel();
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * numVertices, vertexArr, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * numVertices, normalArr, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * numFaces, faceArr, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, numFaces * 3, GL_UNSIGNED_INT, 0);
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
