// HW#22 ambient + diffuse (Gouraud, per vertex)
// 구조는 LearnOpenGL 식으로 model / view / projection 세 행렬을 따로 둠.
// 조명 계산은 view space (view * model) 에서. 숙제에는 카메라가 없으므로 view, projection 은
// 단위행렬 -> 수업 코드(uscale * utranslate)와 같은 결과.
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/freeglut.h>

const char *vertexShaderSource = "#version 330 core\n"
    "layout (location = 0) in vec3 aPos;\n"
    "layout (location = 1) in vec3 aNormal;\n"
    "out vec3 Color;\n"
    "uniform mat4 model;\n"
    "uniform mat4 view;\n"
    "uniform mat4 projection;\n"
    "uniform vec3 lightPos;\n"        // already in view space
    "uniform vec3 lightAmbient;\n"
    "uniform vec3 lightColor;\n"
    "uniform vec3 materialAmbient;\n"
    "uniform vec3 objectColor;\n"
    "uniform float attConstant;\n"
    "uniform float attLinear;\n"
    "uniform float attQuadratic;\n"
    "void main()\n"
    "{\n"
    "    vec3 FragPos = vec3(view * model * vec4(aPos, 1.0));\n"
    "    vec3 Normal = normalize(mat3(transpose(inverse(view * model))) * aNormal);\n"
    "    vec3 lightDir = normalize(lightPos - FragPos);\n"
    "    float distance = length(lightPos - FragPos);\n"
    "    float attenuation = 1.0 / (attConstant + attLinear * distance +\n"
    "                               attQuadratic * (distance * distance));\n"
    "    vec3 ambient = lightAmbient * materialAmbient;\n"
    "    float diff = max(dot(Normal, lightDir), 0.0);\n"
    "    vec3 diffuse = attenuation * diff * lightColor * objectColor;\n"
    "    Color = ambient + diffuse;\n"
    "    gl_Position = projection * view * model * vec4(aPos, 1.0);\n"
    "}\0";

const char *fragmentShaderSource = "#version 330 core\n"
    "in vec3 Color;\n"
    "out vec4 FragColor;\n"
    "void main()\n"
    "{\n"
    "    FragColor = vec4(Color, 1.0);\n"
    "}\n\0";

unsigned int shaderProgram, VAO, VBO[3];
int vertexNum, triangleNum;

// shader.setVec3(...) 처럼 쓰려고 만든 함수들
void setVec3(const char *name, float x, float y, float z)
{
    glUniform3f(glGetUniformLocation(shaderProgram, name), x, y, z);
}
void setFloat(const char *name, float value)
{
    glUniform1f(glGetUniformLocation(shaderProgram, name), value);
}
void setMat4(const char *name, const float *m)
{
    glUniformMatrix4fv(glGetUniformLocation(shaderProgram, name), 1, GL_FALSE, m);
}

// out = a * b (column major)
void multiply(float *out, const float *a, const float *b)
{
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            float s = 0.0f;
            for (int k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
            out[c * 4 + r] = s;
        }
}

void loadTeapot(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp) { printf("Failed to load %s\n", path); exit(-1); }
    fscanf(fp, "%d %d", &vertexNum, &triangleNum);
    float *positions = (float *)malloc(sizeof(float) * 3 * vertexNum);
    float *normals = (float *)malloc(sizeof(float) * 3 * vertexNum);
    unsigned int *indices = (unsigned int *)malloc(sizeof(unsigned int) * 3 * triangleNum);
    for (int i = 0; i < 3 * vertexNum; i++) fscanf(fp, "%f", &positions[i]);
    for (int i = 0; i < 3 * vertexNum; i++) fscanf(fp, "%f", &normals[i]);
    for (int i = 0; i < 3 * triangleNum; i++) fscanf(fp, "%u", &indices[i]);
    fclose(fp);

    glGenVertexArrays(1, &VAO);
    glBindVertexArray(VAO);
    glGenBuffers(3, VBO);
    glBindBuffer(GL_ARRAY_BUFFER, VBO[0]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 3 * vertexNum, positions, GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), (void *)0);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, VBO[1]);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 3 * vertexNum, normals, GL_STATIC_DRAW);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), (void *)0);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, VBO[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(unsigned int) * 3 * triangleNum, indices,
                 GL_STATIC_DRAW);
}

void init(void)
{
    unsigned int vertexShader = glCreateShader(GL_VERTEX_SHADER);
    glShaderSource(vertexShader, 1, &vertexShaderSource, NULL);
    glCompileShader(vertexShader);
    unsigned int fragmentShader = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(fragmentShader, 1, &fragmentShaderSource, NULL);
    glCompileShader(fragmentShader);
    shaderProgram = glCreateProgram();
    glAttachShader(shaderProgram, vertexShader);
    glAttachShader(shaderProgram, fragmentShader);
    glLinkProgram(shaderProgram);
    glDeleteShader(vertexShader);
    glDeleteShader(fragmentShader);
    glUseProgram(shaderProgram);

    loadTeapot("teapot.obj");

    float scale[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
    float translate[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5.0f, 0, 1 };
    float identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    float model[16];
    multiply(model, scale, translate);
    setMat4("model", model);
    setMat4("view", identity);
    setMat4("projection", identity);

    setVec3("lightPos", 2.0f, 2.0f, -2.0f);
    setVec3("lightAmbient", 0.3f, 0.3f, 0.3f);
    setVec3("lightColor", 1.0f, 1.0f, 1.0f);
    setVec3("materialAmbient", 1.0f, 1.0f, 1.0f);
    setVec3("objectColor", 1.0f, 1.0f, 1.0f);
    setFloat("attConstant", 1.0f);
    setFloat("attLinear", 1.0f);
    setFloat("attQuadratic", 0.0f);

    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glEnable(GL_DEPTH_TEST);
}

void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(VAO);
    glDrawElements(GL_TRIANGLES, 3 * triangleNum, GL_UNSIGNED_INT, 0);
    glutSwapBuffers();
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitContextVersion(3, 3);
    glutInitContextProfile(GLUT_CORE_PROFILE);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(800, 800);
    glutCreateWindow("HW22 - model/view/projection");
    glewExperimental = GL_TRUE;
    glewInit();
    init();
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
