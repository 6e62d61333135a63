// The position as given: the fragment shader decides the colour.
attribute vec4 aPosition;

void main() {
    gl_Position = aPosition;
}
