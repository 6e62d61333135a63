//! shadegrade grades computer-graphics shader homework.
pub mod diag;
pub mod glsl;
pub mod intake;
pub mod model;
pub mod source;
