//! The one integration-test binary; one module per area.

/// The GLSL rewrite, naga compile, reflection and link checks.
mod glsl;

/// Model loading (course format, Wavefront OBJ), vertex normals and the built-in teapot.
mod model;
