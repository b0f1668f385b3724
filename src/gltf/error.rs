//! Why a glTF file cannot be used. Every message names the file and the offending part.

use std::path::PathBuf;

/// A refused glTF file: `file` is the file named on the command line (or in a scene).
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", file.display())]
pub struct GltfError {
    pub file: PathBuf,
    #[source]
    pub kind: GltfErrorKind,
}

/// What is wrong with the file.
#[derive(Debug, thiserror::Error)]
pub enum GltfErrorKind {
    #[error("cannot read the file")]
    Io(#[source] std::io::Error),
    #[error("cannot read the buffer or image `{uri}` ({})", path.display())]
    ExternalIo {
        uri: String,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// JSON syntax or schema: line and column of the JSON text (in a GLB: of its JSON chunk).
    #[error(
        "{line}:{column}: invalid glTF JSON: {message} (the file must follow the glTF 2.0 schema)"
    )]
    Json {
        line: usize,
        column: usize,
        message: String,
    },
    /// A GLB container problem, at a byte offset of the file.
    #[error("GLB {chunk} at byte {offset}: {message}")]
    Glb {
        chunk: &'static str,
        offset: u64,
        message: String,
    },
    #[error("the file is empty: a glTF file is JSON with an `asset` member, or a GLB")]
    Empty,
    #[error("asset.version is `{0}`: only glTF 2.x is supported")]
    Version(String),
    #[error("required extension `{0}` is not supported (supported: KHR_mesh_quantization, KHR_materials_unlit, KHR_texture_transform, KHR_lights_punctual); re-export the file without it")]
    UnsupportedExtension(String),
    /// An accessor problem: its index and what is out of range.
    #[error("accessors[{index}]: {message}")]
    Accessor { index: usize, message: String },
    #[error("bufferViews[{index}]: {message}")]
    BufferView { index: usize, message: String },
    #[error("buffers[{index}]: {message}")]
    Buffer { index: usize, message: String },
    #[error("URI `{uri}`: {message}")]
    Uri { uri: String, message: String },
    /// Any other property: a JSON-pointer-like path (`nodes[3].children[0]`) and the problem.
    #[error("{path}: {message}")]
    Property { path: String, message: String },
    /// Skin or morph target data that cannot deform the mesh, at a property path.
    #[error("{path}")]
    Deform {
        path: String,
        #[source]
        source: crate::deform::DeformError,
    },
    /// A command-line selection that the file does not have.
    #[error("{0}")]
    Selection(String),
}

impl GltfErrorKind {
    /// A problem at a property path.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Self {
        GltfErrorKind::Property {
            path: path.into(),
            message: message.into(),
        }
    }

    pub fn accessor(index: usize, message: impl Into<String>) -> Self {
        GltfErrorKind::Accessor {
            index,
            message: message.into(),
        }
    }
}

pub type Result<T, E = GltfErrorKind> = std::result::Result<T, E>;
