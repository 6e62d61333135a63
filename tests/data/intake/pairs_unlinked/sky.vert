attribute vec4 aPosition;
varying vec3 vTexCoord;
void main() { vTexCoord = aPosition.xyz; gl_Position = aPosition; }
