#version 140
// Not the course's program: Angel's textbook example (ambientProduct, diffuseProduct,
// lightPosition, modelView, projection), handed in unchanged. It declares none of the names the
// course program sets, so none of its values reach these shaders: graded, no mistake named,
// and the first failing check says which names are missing (tests/thresholds.rs).
in vec4 vPosition;
in vec4 vNormal;
out vec4 color;
uniform vec4 ambientProduct, diffuseProduct;
uniform mat4 modelView;
uniform mat4 projection;
uniform vec4 lightPosition;
void main()
{
    vec3 pos = (modelView * vPosition).xyz;
    vec3 L = normalize(lightPosition.xyz - pos);
    vec3 N = normalize(modelView * vec4(vNormal.xyz, 0.0)).xyz;
    vec4 ambient = ambientProduct;
    float Kd = max(dot(L, N), 0.0);
    vec4 diffuse = Kd * diffuseProduct;
    gl_Position = projection * modelView * vPosition;
    color = ambient + diffuse;
    color.a = 1.0;
}
