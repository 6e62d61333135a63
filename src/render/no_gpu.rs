//! The GPU backend's types in a build without the `gpu` feature (`cargo build
//! --no-default-features`): none of them can be made ([`GpuRenderer::new`] says why), so every
//! method is unreachable and `--backend gpu` is an error that names the build, not a missing
//! driver. `render/mod.rs` uses this file in place of `gpu.rs`, unchanged.

use super::attributes::AttributeBinding;
use super::{Frame, PipelineOptions, RenderError, RenderInput};
use crate::glsl::Program;

/// Never made in this build.
#[derive(Debug)]
pub enum GpuRenderer {}

/// Never made in this build.
#[derive(Debug)]
pub enum GpuPipeline {}

impl GpuRenderer {
    pub fn new() -> Result<GpuRenderer, RenderError> {
        Err(RenderError::NoGpuBackend)
    }

    pub fn description(&self) -> String {
        match *self {}
    }

    pub fn float_bits(&self) -> u32 {
        match *self {}
    }

    pub fn pipeline(
        &self,
        _program: &Program,
        _options: &PipelineOptions,
    ) -> Result<GpuPipeline, RenderError> {
        match *self {}
    }

    pub fn render_all(
        &self,
        _pipeline: &GpuPipeline,
        _inputs: &[RenderInput<'_>],
    ) -> Result<Vec<Frame>, RenderError> {
        match *self {}
    }

    pub fn lose_next_copies(&self) {
        match *self {}
    }
}

impl GpuPipeline {
    pub fn program(&self) -> &Program {
        match *self {}
    }

    pub fn attributes(&self) -> &[AttributeBinding] {
        match *self {}
    }

    pub fn samples(&self) -> u32 {
        match *self {}
    }
}
