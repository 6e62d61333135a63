attribute vec4 aPosition;
varying vec2 vPosition;

void main() {
    vPosition = aPosition.xy;
    gl_Position = aPosition;
}
