#version 330 core
out vec4 FragColor;
in vec3 Normal;
in vec3 FragPos;
uniform vec3 lightPos;
uniform vec3 lightColor;
uniform vec3 objectColor;
uniform bool useAmbient = true;
void main()
{
    vec3 ambient = useAmbient ? 0.1 * lightColor : vec3(0.0);
    vec3 norm = normalize(Normal);
    vec3 lightDir = normalize(lightPos - FragPos);
    vec3 diffuse = max(dot(norm, lightDir), 0.0) * lightColor;
    FragColor = vec4((ambient + diffuse) * objectColor, 1.0);
}
