/* HW#22 (ambient + diffuse + attenuation)
 * 조명과 재질을 GLSL struct 로 묶어 봤습니다.  uniform 위치는 "light.position" 처럼
 * 멤버 이름으로 가져옵니다.  나머지는 수업 코드와 같습니다. */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

GLuint prog;
int vertexCount, faceCount;
GLfloat *vertices, *normals;
GLuint *indices;

static char *vsSource =
    "#version 150 \n"
    "struct Light { vec4 position; vec4 ambient; vec4 diffuse; vec4 attenuation; }; \n"
    "struct Material { vec4 ambient; vec4 diffuse; }; \n"
    "uniform Light light; \n"
    "uniform Material material; \n"
    "uniform mat4 uscale; \n"
    "uniform mat4 utranslate; \n"
    "in vec4 aPosition; \n"
    "in vec4 aNormal; \n"
    "out vec4 vColor; \n"
    "void main(void) { \n"
    "    vec4 vPosition = uscale * utranslate * aPosition; \n"
    "    mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
    "    vec3 N = normalize((mNormal * aNormal).xyz); \n"
    "    vec3 L = normalize(light.position.xyz - vPosition.xyz); \n"
    "    float d = length(light.position.xyz - vPosition.xyz); \n"
    "    vec4 k = light.attenuation; \n"
    "    float denom = k.x + k.y * d + k.z * d * d; \n"
    "    vec4 ambient = light.ambient * material.ambient; \n"
    "    vec4 diffuse = max(dot(L, N), 0.0) * light.diffuse * material.diffuse / denom; \n"
    "    vColor = ambient + diffuse; \n"
    "    gl_Position = vPosition; \n"
    "}";

static char *fsSource =
    "#version 150 \n"
    "in vec4 vColor; \n"
    "out vec4 fragColor; \n"
    "void main(void) { \n"
    "    fragColor = vColor; \n"
    "}";

void setLightAndMaterial(void) {
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
    GLfloat light_dif[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
    GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
    GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };

    /* struct 멤버 하나하나가 별도의 uniform */
    glUniform4fv(glGetUniformLocation(prog, "light.position"), 1, light_pos);
    glUniform4fv(glGetUniformLocation(prog, "light.ambient"), 1, light_amb);
    glUniform4fv(glGetUniformLocation(prog, "light.diffuse"), 1, light_dif);
    glUniform4fv(glGetUniformLocation(prog, "light.attenuation"), 1, light_att);
    glUniform4fv(glGetUniformLocation(prog, "material.ambient"), 1, mat_amb);
    glUniform4fv(glGetUniformLocation(prog, "material.diffuse"), 1, mat_dif);
}

/* 한 줄씩 읽기: 첫 줄 "정점수 면수", 그 다음 정점, 법선, 면 */
void readTeapot(const char *filename) {
    char buf[256];
    int i = 0;
    float x, y, z;
    FILE *fp = fopen(filename, "r");
    if (fp == NULL) { fprintf(stderr, "cannot open %s\n", filename); exit(1); }
    fgets(buf, sizeof(buf), fp);
    sscanf(buf, "%d %d", &vertexCount, &faceCount);
    vertices = (GLfloat *)malloc(sizeof(GLfloat) * 4 * vertexCount);
    normals = (GLfloat *)malloc(sizeof(GLfloat) * 4 * vertexCount);
    indices = (GLuint *)malloc(sizeof(GLuint) * 3 * faceCount);
    for (i = 0; i < 2 * vertexCount && fgets(buf, sizeof(buf), fp); i++) {
        GLfloat *dst = i < vertexCount ? &vertices[4 * i] : &normals[4 * (i - vertexCount)];
        sscanf(buf, "%f %f %f", &x, &y, &z);
        dst[0] = x; dst[1] = y; dst[2] = z;
        dst[3] = i < vertexCount ? 1.0f : 0.0f;
    }
    for (i = 0; i < faceCount && fgets(buf, sizeof(buf), fp); i++)
        sscanf(buf, "%u %u %u", &indices[3 * i], &indices[3 * i + 1], &indices[3 * i + 2]);
    fclose(fp);
}

void myinit(void) {
    GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    GLuint vbo[3], loc;
    GLfloat scale[16] = { 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 1 };
    GLfloat translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.1, 0, 1 };

    glShaderSource(vs, 1, (const GLchar **)&vsSource, NULL);
    glCompileShader(vs);
    glShaderSource(fs, 1, (const GLchar **)&fsSource, NULL);
    glCompileShader(fs);
    prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glUseProgram(prog);

    readTeapot("teapot.obj");
    glGenBuffers(3, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexCount, vertices, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aPosition");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(GLfloat) * 4 * vertexCount, normals, GL_STATIC_DRAW);
    loc = glGetAttribLocation(prog, "aNormal");
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * 3 * faceCount, indices, GL_STATIC_DRAW);

    glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, scale);
    glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, translate);
    setLightAndMaterial();
    glClearColor(1.0, 1.0, 1.0, 1.0);
    glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, 3 * faceCount, GL_UNSIGNED_INT, 0);
    glFlush();
}

int main(int argc, char **argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(500, 500);
    glutCreateWindow("HW#22 struct");
    glewInit();
    myinit();
    glutDisplayFunc(mydisplay);
    glutMainLoop();
    return 0;
}
