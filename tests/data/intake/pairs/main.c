/* Three shader pairs; #define picks the one the program draws with. */
#define USE_PHONG

void myinit(void) {
    GLuint sky = InitShader("skybox.vert", "skybox.frag");
#ifdef USE_PHONG
    GLuint prog = InitShader("phong.vert", "phong.frag");
#else
    GLuint prog = InitShader("gouraud.vert", "gouraud.frag");
#endif
}
