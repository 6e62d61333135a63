/*
 * HW#22  Han
 * What is wrong: the shaders are correct, but the student's own values are far too bright
 * (light_ambient 0.9, light_diffuse 3.0): almost the whole teapot is saturated white, so the
 * shading effect does not show ("Adjust the coefficients ... to clearly show the shading
 * effect").
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glew.h>
#include <GL/glut.h>

const char *vShaderText =
	"#version 140\n"
	"in vec4 aPosition;  in vec4 aNormal;\n"
	"out vec4 vColor;\n"
	"uniform mat4 uscale, utranslate;\n"
	"uniform vec4 light_position, light_ambient, light_diffuse, light_att;\n"
	"uniform vec4 material_ambient, material_diffuse;\n"
	"void main(void) {\n"
	"  vec4 p = uscale * utranslate * aPosition;\n"
	"  vec3 N = normalize((transpose(inverse(uscale * utranslate)) * aNormal).xyz);\n"
	"  vec3 L = normalize(light_position.xyz - p.xyz);\n"
	"  float d = length(light_position.xyz - p.xyz);\n"
	"  float denom = light_att.x + light_att.y * d + light_att.z * d * d;\n"
	"  vColor = light_ambient * material_ambient\n"
	"         + max(dot(L, N), 0.0) * light_diffuse * material_diffuse / denom;\n"
	"  gl_Position = p;\n"
	"}\n";

const char *fShaderText =
	"#version 140\n"
	"in vec4 vColor;\n"
	"void main(void) { gl_FragColor = vColor; }\n";

GLuint prog;
int nv, nf;
GLfloat *vtx, *nrm;
GLuint *idx;

void readModel(char *fname)
{
	FILE *f;
	int i;

	f = fopen(fname, "r");
	if (f == NULL) { fprintf(stderr, "no %s\n", fname); exit(1); }
	fscanf(f, "%d%d", &nv, &nf);
	vtx = (GLfloat *)calloc(4 * nv, sizeof(GLfloat));
	nrm = (GLfloat *)calloc(4 * nv, sizeof(GLfloat));
	idx = (GLuint *)calloc(3 * nf, sizeof(GLuint));
	for (i = 0; i < nv; i++) { fscanf(f, "%f%f%f", vtx + 4*i, vtx + 4*i + 1, vtx + 4*i + 2); vtx[4*i + 3] = 1.0f; }
	for (i = 0; i < nv; i++) { fscanf(f, "%f%f%f", nrm + 4*i, nrm + 4*i + 1, nrm + 4*i + 2); nrm[4*i + 3] = 0.0f; }
	for (i = 0; i < 3 * nf; i++) fscanf(f, "%u", idx + i);
	fclose(f);
}

void setLightAndMaterial(void)
{
	GLfloat lightPos[4] = { 2.0f, 2.0f, -2.0f, 1.0f };
	GLfloat lightAmb[4] = { 0.9f, 0.9f, 0.9f, 1.0f };
	GLfloat lightDif[4] = { 3.0f, 3.0f, 3.0f, 1.0f };
	GLfloat lightAtt[4] = { 1.0f, 0.0f, 0.0f, 1.0f };
	GLfloat matAmb[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
	GLfloat matDif[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
	GLint loc;

	loc = glGetUniformLocation(prog, "light_position");    glUniform4fv(loc, 1, &lightPos[0]);
	loc = glGetUniformLocation(prog, "light_ambient");     glUniform4fv(loc, 1, &lightAmb[0]);
	loc = glGetUniformLocation(prog, "light_diffuse");     glUniform4fv(loc, 1, &lightDif[0]);
	loc = glGetUniformLocation(prog, "light_att");         glUniform4fv(loc, 1, &lightAtt[0]);
	loc = glGetUniformLocation(prog, "material_ambient");  glUniform4fv(loc, 1, &matAmb[0]);
	loc = glGetUniformLocation(prog, "material_diffuse");  glUniform4fv(loc, 1, &matDif[0]);
}

void myinit(void)
{
	GLuint vs, fs, buf[3];
	GLint loc;
	GLfloat scaleMat[16] = { 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 0.01f, 0, 0, 0, 0, 1 };
	GLfloat transMat[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };

	vs = glCreateShader(GL_VERTEX_SHADER);
	glShaderSource(vs, 1, &vShaderText, NULL);
	glCompileShader(vs);
	fs = glCreateShader(GL_FRAGMENT_SHADER);
	glShaderSource(fs, 1, &fShaderText, NULL);
	glCompileShader(fs);
	prog = glCreateProgram();
	glAttachShader(prog, vs);
	glAttachShader(prog, fs);
	glLinkProgram(prog);
	glUseProgram(prog);

	readModel("teapot.obj");
	glGenBuffers(3, buf);
	glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
	glBufferData(GL_ARRAY_BUFFER, 4 * nv * sizeof(GLfloat), vtx, GL_STATIC_DRAW);
	loc = glGetAttribLocation(prog, "aPosition");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
	glBindBuffer(GL_ARRAY_BUFFER, buf[1]);
	glBufferData(GL_ARRAY_BUFFER, 4 * nv * sizeof(GLfloat), nrm, GL_STATIC_DRAW);
	loc = glGetAttribLocation(prog, "aNormal");
	glEnableVertexAttribArray(loc);
	glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, 0, 0);
	glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[2]);
	glBufferData(GL_ELEMENT_ARRAY_BUFFER, 3 * nf * sizeof(GLuint), idx, GL_STATIC_DRAW);

	loc = glGetUniformLocation(prog, "uscale");
	glUniformMatrix4fv(loc, 1, GL_FALSE, scaleMat);
	loc = glGetUniformLocation(prog, "utranslate");
	glUniformMatrix4fv(loc, 1, GL_FALSE, transMat);
	setLightAndMaterial();

	glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
	glEnable(GL_DEPTH_TEST);
}

void mydisplay(void)
{
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
	glDrawElements(GL_TRIANGLES, 3 * nf, GL_UNSIGNED_INT, 0);
	glFlush();
}

int main(int argc, char **argv)
{
	glutInit(&argc, argv);
	glutInitDisplayMode(GLUT_SINGLE | GLUT_RGBA | GLUT_DEPTH);
	glutInitWindowSize(500, 500);
	glutCreateWindow("HW22");
	glewInit();
	myinit();
	glutDisplayFunc(mydisplay);
	glutMainLoop();
	return 0;
}
