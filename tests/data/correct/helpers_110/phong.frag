// GLSL 1.10: the interpolated vertex colour.
varying vec4 vColor;

void main()
{
    gl_FragColor = vColor;
}
