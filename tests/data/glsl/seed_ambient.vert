#version 130 

in vec4 aPosition; 
in vec4 aNormal; 
out vec4 vColor; 
uniform mat4 uscale; 
uniform mat4 utranslate; 
uniform vec4 light_ambient; 
uniform vec4 material_ambient; 
void main(void) { 
    vec4 ambient = light_ambient * material_ambient; 
    vColor = ambient; 
    gl_Position = uscale * utranslate * aPosition; 
};
