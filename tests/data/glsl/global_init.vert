// A GLSL 1.10 student's ambient term, set up at global scope (GLSL 1.10 and Mesa take a global
// initialized from uniforms and other globals): GL runs the initializers, in order, before main.
attribute vec4 aPosition;
uniform vec4 light_ambient;
uniform vec4 material_ambient;
varying vec4 vColor;

float strength = 0.5;
vec4 ambient = light_ambient * material_ambient, boosted = ambient * strength;

void main() {
    vColor = ambient + boosted;
    gl_Position = aPosition;
}
