attribute vec4 aPosition;
attribute vec4 aNormal;
varying vec3 vNormal;
varying vec3 vPosition;
void main() {
  vNormal = aNormal.xyz;
  vPosition = aPosition.xyz;
  gl_Position = aPosition;
}
