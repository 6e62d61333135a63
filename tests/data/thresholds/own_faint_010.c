/* The lecture's shaders, with the student's own values: the lecture's ambient 0.3 and a
 * faint diffuse light 0.1: the brightness spans little, too faint to show the shading clearly.
 * (tests/thresholds.rs: naturalness' own-values part, its contrast test.) */
#define _CRT_SECURE_NO_WARNINGS
#include <GL/glew.h>
#include <GL/glut.h>
#include <stdio.h>
#include <stdlib.h>

static char* vsSource = "#version 140 \n\
in vec4 aPosition; \n\
in vec4 aNormal; \n\
out vec4 vColor; \n\
uniform mat4 uscale; \n\
uniform mat4 utranslate; \n\
uniform vec4 light_position; \n\
uniform vec4 light_ambient; \n\
uniform vec4 light_diffuse; \n\
uniform vec4 light_att; \n\
uniform vec4 material_ambient; \n\
uniform vec4 material_diffuse; \n\
void main(void) { \n\
  vec4 vPosition = uscale * utranslate * aPosition; \n\
  vec4 ambient = light_ambient * material_ambient; \n\
  mat4 mNormal = transpose(inverse(uscale*utranslate)); \n\
  vec4 vNormal = mNormal * aNormal; \n\
  vec3 N = normalize(vNormal.xyz); \n\
  vec3 L = normalize(light_position.xyz - vPosition.xyz); \n\
  float d = length(light_position.xyz - vPosition.xyz); \n\
  float denom = light_att.x + light_att.y * d + light_att.z * d * d; \n\
  vec4 diffuse = max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom; \n\
  vColor = ambient + diffuse; \n\
  gl_Position = vPosition; \n\
}";

static char* fsSource = "#version 140 \n\
in vec4 vColor; \n\
void main(void) { \n\
  gl_FragColor = vColor; \n\
}";

GLuint vs = 0;
GLuint fs = 0;
GLuint prog = 0;
char buf[1024];

int num_vertices, num_faces;
GLfloat* vertices;
GLfloat* normal;
GLuint* indices;
GLfloat m_scale[16] = {
	0.01, 0.0, 0.0, 0.0,
	0.0, 0.01, 0.0, 0.0,
	0.0, 0.0, 0.01, 0.0,
	0.0, 0.0, 0.0, 1.0 };
GLfloat m_translate[16] = {
	1.0, 0.0, 0.0, 0.0,
	0.0, 1.0, 0.0, 0.0,
	0.0, 0.0, 1.0, 0.0,
	0.0, 0.0, 0.0, 1.0 };

void readModel(const char* name) {
	int i;
	FILE* fp = fopen(name, "r");
	fscanf(fp, "%d %d", &num_vertices, &num_faces);
	vertices = malloc(sizeof(GLfloat) * num_vertices * 4);
	normal = malloc(sizeof(GLfloat) * num_vertices * 4);
	indices = malloc(sizeof(GLuint) * num_faces * 3);
	for (i = 0; i < num_vertices; i++) {
		fscanf(fp, "%f %f %f", &vertices[4 * i], &vertices[4 * i + 1], &vertices[4 * i + 2]);
		vertices[4 * i + 3] = 1.0;
	}
	for (i = 0; i < num_vertices; i++) {
		fscanf(fp, "%f %f %f", &normal[4 * i], &normal[4 * i + 1], &normal[4 * i + 2]);
		normal[4 * i + 3] = 0.0;
	}
	for (i = 0; i < num_faces; i++)
		fscanf(fp, "%u %u %u", &indices[3 * i], &indices[3 * i + 1], &indices[3 * i + 2]);
	fclose(fp);
}

void setLightAndMaterial(void) {
	GLuint loc;
	GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
	GLfloat light_amb[4] = { 0.3, 0.3, 0.3, 1.0 };
	GLfloat light_dif[4] = { 0.1, 0.1, 0.1, 1.0 };
	GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };
	GLfloat mat_amb[4] = { 1.0, 1.0, 1.0, 1.0 };
	GLfloat mat_dif[4] = { 1.0, 1.0, 1.0, 1.0 };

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

void myinit(void) {
	GLint status;
	GLuint loc;
	GLuint vbo[2];

	vs = glCreateShader(GL_VERTEX_SHADER);
	glShaderSource(vs, 1, (const GLchar**)&vsSource, NULL);
	glCompileShader(vs);
	glGetShaderiv(vs, GL_COMPILE_STATUS, &status);
	glGetShaderInfoLog(vs, sizeof(buf), NULL, buf);
	printf("vs compile status = %s [%s]\n", status == GL_TRUE ? "true" : "false", buf);

	fs = glCreateShader(GL_FRAGMENT_SHADER);
	glShaderSource(fs, 1, (const GLchar**)&fsSource, NULL);
	glCompileShader(fs);
	glGetShaderiv(fs, GL_COMPILE_STATUS, &status);
	glGetShaderInfoLog(fs, sizeof(buf), NULL, buf);
	printf("fs compile status = %s [%s]\n", status == GL_TRUE ? "true" : "false", buf);

	prog = glCreateProgram();
	glAttachShader(prog, vs);
	glAttachShader(prog, fs);
	glLinkProgram(prog);
	glUseProgram(prog);

	readModel("teapot.obj");
	glGenBuffers(2, vbo);
	glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
	glBufferData(GL_ARRAY_BUFFER, 2 * num_vertices * 4 * sizeof(GLfloat), NULL, GL_STATIC_DRAW);
	glBufferSubData(GL_ARRAY_BUFFER, 0, num_vertices * 4 * sizeof(GLfloat), vertices);
	glBufferSubData(GL_ARRAY_BUFFER, num_vertices * 4 * sizeof(GLfloat), num_vertices * 4 * sizeof(GLfloat), normal);
	loc = glGetAttribLocation(prog, "aPosition");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, (GLvoid*)0);
	loc = glGetAttribLocation(prog, "aNormal");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, (GLvoid*)(num_vertices * 4 * sizeof(GLfloat)));
	glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, vbo[1]);
	glBufferData(GL_ELEMENT_ARRAY_BUFFER, num_faces * 3 * sizeof(GLuint), indices, GL_STATIC_DRAW);

	glEnable(GL_DEPTH_TEST);
}

void mydisplay(void) {
	GLuint loc;
	glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

	loc = glGetUniformLocation(prog, "uscale");
	glUniformMatrix4fv(loc, 1, GL_FALSE, m_scale);

	loc = glGetUniformLocation(prog, "utranslate");
	glUniformMatrix4fv(loc, 1, GL_FALSE, m_translate);

	setLightAndMaterial();

	glDrawElements(GL_TRIANGLES, num_faces * 3, GL_UNSIGNED_INT, 0);
	glFlush();
	glutSwapBuffers();
}

int main(int argc, char* argv[]) {
	glutInit(&argc, argv);
	glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
	glutInitWindowSize(500, 500);
	glutInitWindowPosition(300, 300);
	glutCreateWindow("window");
	glutDisplayFunc(mydisplay);
	glewInit();
	myinit();
	glutMainLoop();
	return 0;
}
