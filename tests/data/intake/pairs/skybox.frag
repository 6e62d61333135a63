uniform samplerCube sky;
varying vec3 vTexCoord;
void main() { gl_FragColor = textureCube(sky, vTexCoord); }
