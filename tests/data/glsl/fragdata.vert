#version 120
attribute vec4 aPosition;
varying vec4 vColor;
void main() { vColor = aPosition * 0.5 + 0.5; gl_Position = aPosition; }
