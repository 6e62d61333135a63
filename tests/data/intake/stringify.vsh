#define STRINGIFY(A) #A

const char *TextureVertexShader = STRINGIFY
(
attribute vec4 Position;
varying vec4 vColor;   /* a block comment */
void main()
{
    vColor = Position;
//    vColor = vec4(1.0);
    gl_Position = Position;
}
);
