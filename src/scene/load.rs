//! TOML → [`Scene`], with file, line and column in every error.
//!
//! OWNER: issue 2.

use std::path::Path;

use super::Scene;
use crate::diag::SourceError;

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: cannot read the scene file: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    /// The file was read but is not a valid scene.
    #[error(transparent)]
    Invalid(#[from] SourceError),
}

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: &Path) -> Result<Scene, LoadError> {
        let src = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Scene::parse(&src, path)?)
    }

    /// Validates scene text; `path` names the file in errors and anchors relative mesh paths.
    pub fn parse(src: &str, path: &Path) -> Result<Scene, SourceError> {
        let _ = (src, path);
        todo!("issue 2")
    }
}
