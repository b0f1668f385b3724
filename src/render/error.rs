//! Why a render cannot start, or a job failed.

use std::path::PathBuf;

use super::frames::FrameError;
use crate::limits::SizeError;
use crate::mesh::MeshError;

/// Why a scene cannot be rendered (before any frame is drawn), or a job failed. Causes are
/// chained as sources, not pasted into the message.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The image size is out of range.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// The samples a pixel are out of range.
    #[error(
        "antialias = {samples}: the number of samples a pixel must be 1 to 16 (1 = one sample \
         at the pixel centre; 4 is a good default)"
    )]
    Samples {
        /// Samples asked for.
        samples: u32,
    },
    /// The camera's clip distances are unusable.
    #[error("camera near = {near} and far = {far}: need 0 < near < far")]
    ClipDistances {
        /// The camera's `near`.
        near: f64,
        /// The camera's `far`.
        far: f64,
    },
    /// The camera's field of view is unusable.
    #[error("camera fov_degrees = {fov}: must be between 0 and 180")]
    FieldOfView {
        /// The camera's `fov_degrees`.
        fov: f64,
    },
    /// A mesh file named by the scene is missing or broken. `line` and `column` locate the
    /// object's `mesh =` value in the scene file.
    #[error("{}:{line}:{column}: error: the mesh of object `{object}` cannot be used", scene.display())]
    Mesh {
        /// The scene file.
        scene: PathBuf,
        /// 1-based line of the `mesh =` value.
        line: usize,
        /// 1-based column of the `mesh =` value.
        column: usize,
        /// The object's name.
        object: String,
        /// What is wrong with the mesh file.
        #[source]
        source: MeshError,
    },
    /// An object has a `texture` and its mesh (an OBJ file without `vt` coordinates) has no
    /// texture coordinates. `line` and `column` locate the `texture =` value.
    #[error(
        "{}:{line}:{column}: error: object `{object}` has a texture, and its mesh {mesh} has no \
         texture coordinates: give every vertex of every face a `vt` coordinate (f v/vt or \
         v/vt/vn), or remove `texture`",
        scene.display()
    )]
    NoTexCoords {
        /// The scene file.
        scene: PathBuf,
        /// 1-based line of the `texture =` value.
        line: usize,
        /// 1-based column of the `texture =` value.
        column: usize,
        /// The object's name.
        object: String,
        /// The mesh, for the message: the OBJ file's path in backquotes.
        mesh: String,
    },
    /// A glTF file's material, texture, sampler or image cannot be used.
    #[error("{}: a material cannot be used", path.display())]
    Material {
        /// The glTF file.
        path: PathBuf,
        /// The material, texture or image at fault.
        #[source]
        source: crate::gltf::MaterialError,
    },
    /// The frame range or shard does not fit the scene.
    #[error(transparent)]
    Frames(#[from] FrameError),
    /// The output directory cannot be created.
    #[error("{}: cannot create the output directory", path.display())]
    CreateDir {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The output directory exists but cannot be written into.
    #[error("{}: cannot write into the output directory", path.display())]
    Unwritable {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A frame kept by `--resume` cannot be read back for the preview or contact sheet.
    #[error("{}: cannot read the existing frame back", path.display())]
    Resume {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: crate::output::PngError,
    },
    /// Encoding the video (`--video`) failed.
    #[error(transparent)]
    Encode(#[from] crate::encode::EncodeError),
    /// The worker threads cannot be started.
    #[error("cannot start worker threads")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// Writing a frame, the preview or the contact sheet failed.
    #[error("{}: cannot write the file", path.display())]
    Write {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
}
