/* 조명 homework, saved by an old editor */
static char* vsSource = "#version 140 \n\
in vec4 aPosition; // 조명\n\
out vec4 vColor; \n\
void main(void) { \n\
	vColor = aPosition; \n\
	gl_Position = aPosition; \n\
}";
static char* fsSource = "#version 140 \n in vec4 vColor; \n void main(void) { gl_FragColor = vColor; }";
