// The position as given: the fragment shader works in window coordinates.
attribute vec4 aPosition;

void main() {
    gl_Position = aPosition;
}
