/* Backslash-newline continuation, with \n (KNU style) and without it (the whole
   shader on one logical line). CRLF line endings. */
static char* vsSource = "#version 140 \n\
in vec4 aPosition; \n\
out vec4 vColor; \n\
void main(void) { \n\
  vColor = aPosition; \n\
//vColor = vec4(1.0);\n\
  gl_Position = aPosition; \n\
}";

const char* FRAGMENT_SHADER_SOURCE="\
	in vec4 vColor;\
	void main()\
	{\
		gl_FragColor = vColor;\
	}";
