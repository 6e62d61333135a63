varying vec4 vColor;
uniform sampler2D tex;
void main() { gl_FragColor = vColor * texture2D(tex, vec2(0.5)); }
