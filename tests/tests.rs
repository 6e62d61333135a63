//! The one integration-test binary; one module per area.

/// The GLSL rewrite, naga compile, reflection and link checks.
mod glsl;
