//! Applying a feature set's override constants with naga, as the driver would:
//! used to validate every specialisation and to ask what a specialised module still does.

use super::features::FeatureSet;
use super::shader;
use crate::error::{Error, Result};

/// The forward shader with `features`' override constants applied and validated.
pub fn specialized_module(features: &FeatureSet, gouraud: bool) -> Result<(naga::Module, naga::valid::ModuleInfo)> {
    let (module, info) = shader::validate(&shader::forward_source())?;
    let constants: naga::back::PipelineConstants =
        features.constants(gouraud).into_iter().map(|(k, v)| (k.to_owned(), v)).collect();
    let (module, info) = naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants)
        .map_err(|e| Error::Gpu(format!("specialising for {features}: {e}")))?;
    Ok((module.into_owned(), info.into_owned()))
}
