//! Why a glTF file cannot be used. Every message names the file and the offending part.

use std::path::PathBuf;

/// A refused glTF file: `file` is the file named on the command line (or in a scene).
///
/// It prints as `FILE: KIND`; its `source` is the kind's own source (an I/O error, say), not
/// the kind, whose text it already holds, so that a printed chain says each thing once.
#[derive(Debug)]
pub struct GltfError {
    /// The glTF file.
    pub file: PathBuf,
    /// What is wrong.
    pub kind: GltfErrorKind,
}

impl std::fmt::Display for GltfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.kind)
    }
}

impl std::error::Error for GltfError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.kind)
    }
}

/// What is wrong with the file.
#[derive(Debug, thiserror::Error)]
pub enum GltfErrorKind {
    #[error("cannot read the file")]
    /// The file cannot be read.
    Io(#[source] std::io::Error),
    #[error("cannot read the buffer or image `{uri}` ({})", path.display())]
    /// An external buffer or image cannot be read.
    ExternalIo {
        /// The URI as written.
        uri: String,
        /// The path it resolved to.
        path: PathBuf,
        #[source]
        /// Why it cannot be read.
        source: std::io::Error,
    },
    /// JSON syntax or schema: line and column of the JSON text (in a GLB: of its JSON chunk).
    #[error(
        "{line}:{column}: invalid glTF JSON{}: {message} (the file must follow the glTF 2.0 schema)",
        if *in_glb { " in the GLB's JSON chunk" } else { "" }
    )]
    Json {
        /// True when the JSON is the JSON chunk of a GLB (line and column count in it).
        in_glb: bool,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde_json found.
        message: String,
    },
    /// A GLB container problem, at a byte offset of the file.
    #[error("GLB {chunk} at byte {offset}: {message}")]
    Glb {
        /// Which chunk (or the header).
        chunk: &'static str,
        /// Byte offset in the file.
        offset: u64,
        /// What is wrong there.
        message: String,
    },
    /// A `.glb` file, or one that starts like a GLB, whose first four bytes are not `glTF`.
    #[error("not a GLB file: its magic bytes are {found}, not `glTF` (67 6c 54 46){hint}")]
    NotGlb {
        /// The first bytes, in hex and as text.
        found: String,
        /// What the file looks like instead, if anything.
        hint: &'static str,
    },
    /// Bytes that are neither JSON nor a GLB.
    #[error("neither glTF JSON nor a GLB: the file starts with {found}; a `.gltf` file is a JSON object (`{{`), a `.glb` file starts with `glTF`")]
    NotGltf {
        /// The first bytes, in hex and as text.
        found: String,
    },
    #[error("the file is empty: a glTF file is JSON with an `asset` member, or a GLB")]
    /// An empty file.
    Empty,
    #[error("asset.version is `{0}`: only glTF 2.x is supported")]
    /// `asset.version` is not 2.x.
    Version(String),
    #[error("required extension `{0}` is not supported (supported: {list}); re-export the file without it", list = super::file::SUPPORTED_REQUIRED.join(", "))]
    /// A required extension flipbook does not read.
    UnsupportedExtension(String),
    /// An accessor problem: its index and what is out of range.
    #[error("accessors[{index}]: {message}")]
    Accessor {
        /// The accessor's index.
        index: usize,
        /// What is out of range.
        message: String,
    },
    /// A buffer view problem: its index and what is out of range.
    #[error("bufferViews[{index}]: {message}")]
    BufferView {
        /// The buffer view's index.
        index: usize,
        /// What is out of range.
        message: String,
    },
    /// A buffer problem.
    #[error("buffers[{index}]: {message}")]
    Buffer {
        /// The buffer's index.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// A refused or broken URI.
    #[error("URI `{uri}`: {message}")]
    Uri {
        /// The URI (shortened when long).
        uri: String,
        /// Why it is refused.
        message: String,
    },
    /// Any other property: a JSON-pointer-like path (`nodes[3].children[0]`) and the problem.
    #[error("{path}: {message}")]
    Property {
        /// Where, as `nodes[3].children[0]`.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An index that is not a whole number below the length of the array it points into.
    #[error("{path}: {}", index_message(value, array, *count))]
    Index {
        /// Where, as `meshes[0].primitives[0].material`.
        path: String,
        /// The value as written (JSON text).
        value: String,
        /// The indexed array, as `materials` or `animations[0].samplers`.
        array: String,
        /// How many entries that array has.
        count: usize,
    },
    /// Skin or morph target data that cannot deform the mesh, at a property path.
    #[error("{path}")]
    Deform {
        /// Where, as `skins[0].inverseBindMatrices`.
        path: String,
        /// What is wrong.
        #[source]
        source: crate::deform::DeformError,
    },
    /// A command-line selection that the file does not have.
    #[error("{0}")]
    Selection(String),
}

/// `3 is past the end of `materials` (2 entries, 0 to 1)`, or `-1 is not an index: …`.
fn index_message(value: &str, array: &str, count: usize) -> String {
    let entries = match count {
        0 => "it has none".to_string(),
        1 => "1 entry, index 0".to_string(),
        n => format!("{n} entries, 0 to {}", n - 1),
    };
    if value.parse::<u64>().is_ok() {
        format!("{value} is past the end of `{array}` ({entries})")
    } else if count == 0 {
        format!("{value} is not an index, and `{array}` has no entries")
    } else {
        format!(
            "{value} is not an index: a whole number from 0 to {} into `{array}` ({})",
            count - 1,
            if count == 1 {
                "1 entry".to_string()
            } else {
                format!("{count} entries")
            }
        )
    }
}

impl GltfErrorKind {
    /// A problem at a property path.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Self {
        GltfErrorKind::Property {
            path: path.into(),
            message: message.into(),
        }
    }

    /// A problem with accessor `index`.
    pub fn accessor(index: usize, message: impl Into<String>) -> Self {
        GltfErrorKind::Accessor {
            index,
            message: message.into(),
        }
    }
}

pub type Result<T, E = GltfErrorKind> = std::result::Result<T, E>;
