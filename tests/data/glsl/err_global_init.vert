// global_init.vert with a typo in a global initializer: the error points at the student's
// line and column, not at the rewrite that runs the initializer in main.
attribute vec4 aPosition;
uniform vec4 light_ambient;
uniform vec4 material_ambient;
varying vec4 vColor;

float strength = 0.5;
vec4 ambient = light_ambient * materal_ambient, boosted = ambient * strength;

void main() {
    vColor = ambient + boosted;
    gl_Position = aPosition;
}
