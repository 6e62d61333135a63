// The position as given: the fragment shader does the work.
attribute vec4 aPosition;

void main() {
    gl_Position = aPosition;
}
