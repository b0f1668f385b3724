//! The options that pick what a scene file shows: glTF animations, scene and camera, and the
//! frame rate. Shared by `render`, `poses`, `plot` and `check`.

use flipbook::{SceneOptions, Selection};

/// `--animation`, `--gltf-scene`, `--camera`, `--fps`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SceneArgs {
    /// glTF: which animations play (names or indices, comma-separated, or `all`); all
    /// selected play together on one clock.
    #[arg(long, value_delimiter = ',', value_name = "NAME|INDEX|all")]
    pub animation: Vec<String>,
    /// glTF: which of the file's scenes (default: the file's `scene`, else 0).
    #[arg(long = "gltf-scene", value_name = "NAME|INDEX")]
    pub gltf_scene: Option<String>,
    /// glTF: the camera node (node name or camera index); default the first node with a
    /// camera, else an automatic camera.
    #[arg(long, value_name = "NAME|INDEX")]
    pub camera: Option<String>,
    /// Frames per second (glTF default 24; overrides a TOML scene's `[render] fps`).
    #[arg(long, value_name = "F")]
    pub fps: Option<f64>,
    /// glTF: re-interpolate LINEAR channels through the same keys (catmull-rom: vectors by
    /// Catmull-Rom, rotations by the quaternion Catmull-Rom of slerps and powers).
    #[arg(long, value_enum, value_name = "MODE")]
    pub resample: Option<Resample>,
}

/// `--resample`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Resample {
    CatmullRom,
}

impl SceneArgs {
    pub fn options(&self) -> SceneOptions {
        SceneOptions {
            gltf: Selection {
                animations: self.animation.clone(),
                scene: self.gltf_scene.clone(),
                camera: self.camera.clone(),
                resample: self.resample == Some(Resample::CatmullRom),
            },
            fps: self.fps,
        }
    }
}
