/* The student's own light and material values, in every form the course writes them. */
GLfloat light_att[4] = { 1.0, 0.0, 0.0, 1.0 };   /* used from another function below */

void setLightAndMaterial(void) {
    GLuint loc;
    GLfloat light_pos[4] = { 2.0, 2.0, -2.0, 1.0 };
    GLfloat light_amb[] =
    { 0.3f, 0.3f, .3, 1 };
    float mat_dif[4] = { 1.0, 0.5, 0.25, 1.0 };
    GLfloat shininess = 32.0f;
    GLfloat computed[4];

    loc = glGetUniformLocation(prog, "light_position");
    glUniform4fv(loc, 1, light_pos);
    loc = glGetUniformLocation(prog, "light_ambient");
    glUniform4fv(loc, 1, light_amb);
    glUniform4fv(glGetUniformLocation(prog, "material_diffuse"), 1, &mat_dif[0]);
    GLint diffuse_location = glGetUniformLocation(prog, "light_diffuse");
    glUniform4f(diffuse_location, 0.1, .2f, -3, 1e-3);
    glUniform3f(glGetUniformLocation(prog, "eye"), 0.0f, 0.0f, +5.0f);
    glUniform1f(glGetUniformLocation(prog, "shininess"), shininess);
    glUniform4fv(glGetUniformLocation(prog, "computed"), 1, computed);
    loc = glGetAttribLocation(prog, "aPosition");
    glUniform4fv(loc, 1, light_pos);
#if 0
    glUniform4f(glGetUniformLocation(prog, "light_ambient"), 9.0, 9.0, 9.0, 9.0);
#endif
}

void setAttenuation(void) {
    GLint loc = glGetUniformLocation(prog, "light_att");
    glUniform4fv(loc, 1, light_att);
    glUniform4f(glGetUniformLocation(prog, "light_position"), 1.5, 1.5, -1.0, 1.0);
}
