/* HW#22 2023xxxx Park
   Correct, but shaded per fragment instead of per vertex: the vertex shader passes the
   transformed position and normal, the fragment shader computes ambient + diffuse with
   attenuation. GLSL 1.40 in/out.
   Light and material: the lecture's "Diffuse + Ambient Example (3)". */
#define _CRT_SECURE_NO_WARNINGS
#include <GL/glew.h>
#include <GL/glut.h>
#include <stdio.h>
#include <stdlib.h>

static char* vertexShaderSrc =
"#version 140 \n"
"in vec4 aPosition; \n"
"in vec4 aNormal; \n"
"out vec3 fPosition; \n"
"out vec3 fNormal; \n"
"uniform mat4 uscale; \n"
"uniform mat4 utranslate; \n"
"void main(void) { \n"
"	vec4 vPosition = uscale * utranslate * aPosition; \n"
"	mat4 mNormal = transpose(inverse(uscale * utranslate)); \n"
"	fPosition = vPosition.xyz; \n"
"	fNormal = (mNormal * aNormal).xyz; \n"
"	gl_Position = vPosition; \n"
"}";

static char* fragmentShaderSrc =
"#version 140 \n"
"in vec3 fPosition; \n"
"in vec3 fNormal; \n"
"uniform vec4 light_position; \n"
"uniform vec4 light_ambient; \n"
"uniform vec4 light_diffuse; \n"
"uniform vec4 light_att; \n"
"uniform vec4 material_ambient; \n"
"uniform vec4 material_diffuse; \n"
"void main(void) { \n"
"	vec3 N = normalize(fNormal); \n"
"	vec3 L = normalize(light_position.xyz - fPosition); \n"
"	float d = length(light_position.xyz - fPosition); \n"
"	float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n"
"	vec4 ambient = light_ambient * material_ambient; \n"
"	vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom; \n"
"	gl_FragColor = ambient + diffuse; \n"
"}";

GLuint vs, fs, prog;
int num_vertices, num_faces;
GLfloat* vertices;
GLfloat* normals;
GLushort* indices;

void setLightAndMaterial(void) {
	/* 조명과 재질 (lecture example 3) */
	GLfloat lightPosition[4] = { 1.0, 1.0, -1.0, 1.0 };
	GLfloat lightAmbient[4] = { 0.3, 0.3, 0.3, 1.0 };
	GLfloat lightDiffuse[4] = { 1.0, 1.0, 1.0, 1.0 };
	GLfloat lightAtt[4] = { 1.0, 1.0, 0.0, 1.0 };
	GLfloat materialAmbient[4] = { 1.0, 1.0, 1.0, 1.0 };
	GLfloat materialDiffuse[4] = { 1.0, 1.0, 1.0, 1.0 };

	glUniform4fv(glGetUniformLocation(prog, "light_position"), 1, lightPosition);
	glUniform4fv(glGetUniformLocation(prog, "light_ambient"), 1, lightAmbient);
	glUniform4fv(glGetUniformLocation(prog, "light_diffuse"), 1, lightDiffuse);
	glUniform4fv(glGetUniformLocation(prog, "light_att"), 1, lightAtt);
	glUniform4fv(glGetUniformLocation(prog, "material_ambient"), 1, materialAmbient);
	glUniform4fv(glGetUniformLocation(prog, "material_diffuse"), 1, materialDiffuse);
}

void checkShader(GLuint shader, const char* name) {
	GLint status;
	char log[1024];
	glGetShaderiv(shader, GL_COMPILE_STATUS, &status);
	glGetShaderInfoLog(shader, sizeof(log), NULL, log);
	printf("%s compile: %s [%s]\n", name, status == GL_TRUE ? "ok" : "FAILED", log);
}

void myinit(void) {
	GLuint vbo[2];
	GLuint loc;
	GLfloat m_scale[16] = { 0.01f, 0, 0, 0,  0, 0.01f, 0, 0,  0, 0, 0.01f, 0,  0, 0, 0, 1 };
	GLfloat m_trans[16] = { 1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1 };

	vs = glCreateShader(GL_VERTEX_SHADER);
	glShaderSource(vs, 1, (const GLchar**)&vertexShaderSrc, NULL);
	glCompileShader(vs);
	checkShader(vs, "vs");
	fs = glCreateShader(GL_FRAGMENT_SHADER);
	glShaderSource(fs, 1, (const GLchar**)&fragmentShaderSrc, NULL);
	glCompileShader(fs);
	checkShader(fs, "fs");
	prog = glCreateProgram();
	glAttachShader(prog, vs);
	glAttachShader(prog, fs);
	glLinkProgram(prog);
	glUseProgram(prog);

	glGenBuffers(2, vbo);
	glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
	glBufferData(GL_ARRAY_BUFFER, 2 * num_vertices * 4 * sizeof(GLfloat), NULL, GL_STATIC_DRAW);
	glBufferSubData(GL_ARRAY_BUFFER, 0, num_vertices * 4 * sizeof(GLfloat), vertices);
	glBufferSubData(GL_ARRAY_BUFFER, num_vertices * 4 * sizeof(GLfloat), num_vertices * 4 * sizeof(GLfloat), normals);
	loc = glGetAttribLocation(prog, "aPosition");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, (GLvoid*)0);
	loc = glGetAttribLocation(prog, "aNormal");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, (GLvoid*)(num_vertices * 4 * sizeof(GLfloat)));

	glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[1]);
	glBufferData(GL_ELEMENT_ARRAY_BUFFER, num_faces * 3 * sizeof(GLushort), indices, GL_STATIC_DRAW);

	glUniformMatrix4fv(glGetUniformLocation(prog, "uscale"), 1, GL_FALSE, m_scale);
	glUniformMatrix4fv(glGetUniformLocation(prog, "utranslate"), 1, GL_FALSE, m_trans);
	setLightAndMaterial();

	glClearColor(0.9f, 0.9f, 0.9f, 1.0f);
	glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
	glDrawElements(GL_TRIANGLES, num_faces * 3, GL_UNSIGNED_SHORT, 0);
	glutSwapBuffers();
}

void mykeyboard(unsigned char key, int x, int y) {
	if (key == 27) exit(0);
}

int main(int argc, char* argv[]) {
	int i, j;
	FILE* fp = fopen("teapot.obj", "r");
	if (fp == NULL) {
		printf("cannot open teapot.obj\n");
		return 1;
	}
	fscanf(fp, "%d %d", &num_vertices, &num_faces);
	vertices = (GLfloat*)malloc(sizeof(GLfloat) * num_vertices * 4);
	normals = (GLfloat*)malloc(sizeof(GLfloat) * num_vertices * 4);
	indices = (GLushort*)malloc(sizeof(GLushort) * num_faces * 3);
	for (i = 0, j = 0; i < num_vertices; i++, j += 4) {
		fscanf(fp, "%f %f %f", &vertices[j], &vertices[j + 1], &vertices[j + 2]);
		vertices[j + 3] = 1.0f;
	}
	for (i = 0, j = 0; i < num_vertices; i++, j += 4) {
		fscanf(fp, "%f %f %f", &normals[j], &normals[j + 1], &normals[j + 2]);
		normals[j + 3] = 0.0f;
	}
	for (i = 0, j = 0; i < num_faces; i++, j += 3) {
		int a, b, c;
		fscanf(fp, "%d %d %d", &a, &b, &c);
		indices[j] = (GLushort)a;
		indices[j + 1] = (GLushort)b;
		indices[j + 2] = (GLushort)c;
	}
	fclose(fp);

	glutInit(&argc, argv);
	glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGBA | GLUT_DEPTH);
	glutInitWindowSize(500, 500);
	glutCreateWindow("HW22 Park");
	glewInit();
	myinit();
	glutDisplayFunc(mydisplay);
	glutKeyboardFunc(mykeyboard);
	glutMainLoop();
	return 0;
}
