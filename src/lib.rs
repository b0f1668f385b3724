//! flipbook: a headless software renderer that turns keyframed animations into PNG frames,
//! plots Bezier and Catmull-Rom curves, and diffs images against golden PNGs.
//!
//! The modules follow the data flow:
//!
//! ```text
//! scene/  TOML → validated `Scene` (file, line and column in every error)
//! spline/ keys → value at time t (one generic de Casteljau / Catmull-Rom for
//!         numbers, vectors and quaternions; `Interpolation` and `Ends` defined once)
//! gltf/   glTF 2.0 files → nodes, animation channels, meshes, cameras
//! anim    RBTs, channels, parent chains (`Hierarchy`) → world pose of every object at t
//! deform/ morph targets, then skins → deformed vertices of a frame
//! mesh/   built-in meshes and OBJ files → triangles
//! texture/ PNG / JPEG → mip chains → filtered, wrapped samples
//! raster/ triangles → pixels (our own half-space rasterizer)
//! render/ scene → frames on disk: farm frame lists, shards (`--shard auto`), threads,
//!         preview, contact sheet, stale temporary files, video while rendering
//! encode/ frames → one file: APNG and GIF in pure Rust, mp4/webm through ffmpeg
//! plot/   curves → tiny-skia
//! output/ PNG encoding and the crate's one PNG decoder (`read_png`), frame names, atomic writes
//! diff/   golden-image comparison
//! view/   a frame directory → the flipbook page, one HTML file that plays it
//! ```
//!
//! Beside the flow: `limits` (every limit refused up front), the colour grammar of scene
//! and plot files, and `SourceError` (file:line:column errors).
//!
//! # Example
//!
//! Load a scene, take the pose of its objects at a frame's time, render that frame, and
//! check it against its golden image (the same check `cargo test` and `flipbook check`
//! make):
//!
//! ```
//! use std::path::Path;
//! use flipbook::{assert_golden, RenderOptions, Renderer, Scene, Tolerance};
//!
//! let scene = Scene::load(Path::new("scenes/robot-arm.toml"))?;
//! let k = 36; // frame 36 shows t = 36/24 s
//! let t = scene.frame_time(k);
//! assert_eq!(t, 1.5);
//!
//! // World poses (RBTs), one per object in file order: the hand rides on its parents.
//! let mut poses = Vec::new();
//! scene.world_poses(t, &mut poses);
//! let hand = scene.objects().iter().position(|o| o.name == "hand").unwrap();
//! println!("the hand is at {} at t = {t} s", poses[hand].t);
//!
//! // The golden images of the repository are rendered at 160×90.
//! let options = RenderOptions { size: Some((160, 90)), ..RenderOptions::default() };
//! let image = Renderer::new(&scene, &options)?.render_frame(k);
//! assert_eq!((image.width, image.height), (160, 90));
//! assert_golden(
//!     &image,
//!     Path::new("golden/scenes/robot-arm/frame_0036.png"),
//!     &Tolerance::for_renders(),
//! );
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Conventions
//!
//! - World and object frames are right-handed, `+y` up. The camera looks along its local
//!   `−z`, local `+y` is up, local `+x` is right.
//! - Quaternions are written `[w; x, y, z]` in the docs (Gortler's `[cos φ; sin φ k]`);
//!   in code they are `glam::DQuat` (stored `x, y, z, w`). `q` and `−q` are one rotation.
//! - A pose (RBT) maps a point `p` to `t + r·p`; world = parent ∘ local.
//! - Time is in seconds, `f64`. Frame `k` shows `start + k / fps`, computed directly.
//! - Pixel `(px, py)` has its origin at the top-left, `py` grows downward; a pixel's single
//!   sample sits at its centre `(px + 0.5, py + 0.5)`.
//! - Colours are 8-bit sRGB values used as they are (0–1 after dividing by 255): no gamma step.
//!
//! Source of the interpolation method: S. Gortler, *Foundations of 3D Computer Graphics*
//! (MIT Press, 2012), chapter 9.

// One exception, `simd`: the intrinsics of the lane types and of the texture filter's AVX2
// kernel are allowed there, and only there.
#![deny(unsafe_code)]
#![warn(missing_docs)]

mod anim;
mod color;
mod deform;
mod diag;
mod diff;
mod encode;
pub mod gltf;
pub mod limits;
pub mod mesh;
mod output;
mod plot;
mod raster;
mod render;
mod scene;
mod simd;
mod spline;
mod texture;
mod view;

// Scene files → the validated model.
pub use scene::{
    arcball_drag, arcball_key, arcball_point, BuiltinMesh, Camera, CameraProjection, Color, Light,
    LoadError, MeshSpec, ModelInstance, Object, ObjectTexture, PoseRow, PoseSpace, RenderSettings,
    Scene, SceneOptions,
};

// glTF files → nodes, channels, meshes, cameras.
pub use gltf::Selection;

// Keys → values at time t.
pub use spline::{
    bernstein, de_casteljau, de_casteljau_levels, hermite_keys, qpow, short, slerp, BezierPatch,
    Channel, ChannelError, CubicBezier, DeCasteljau, Ends, HermiteKey, Interpolation, Key,
    PatchSample, PreparedBezier, QuatArc, Segment, SplineValue, MAX_PATCH_DEGREE,
};

// Channels and parent chains → poses.
pub use anim::{Animation, Hierarchy, HierarchyError, Rbt};

// Morph targets, then skins → deformed vertices.
pub use deform::{
    deform, normal_matrix, resolve_weights, DeformError, InfluenceSet, Influences, MorphTarget,
    MorphTargets, Skin,
};

// Triangles → pixels.
pub use raster::{
    blinn_phong, blinn_phong_terms, rasterize, rasterize_with_depth, AlphaMode, Attributes,
    DrawList, LightKind, Material, PunctualLight, SamplePattern, Shading, Surface, TextureRef,
    Triangle, Vertex, Viewport, BACKGROUND, SUB_BITS, TILE,
};

// Images → textures → samples.
pub use texture::{
    check_texture_size, encode_srgb8, linear_to_srgb, srgb_to_linear, ColorSpace, Filter, Sampler,
    Texture, TextureError, UvTransform, Wrap,
};

// Scenes → frames on disk: `flipbook render`'s jobs.
pub use render::{
    resolve_shard, FrameError, FrameItem, FrameList, FrameOutcome, JobReport, RenderError,
    RenderJob, RenderOptions, Renderer, ResolvedShard, ShardArg, ShardError, ShardLayout,
    ShardPart, SHARD_SYSTEMS,
};

// Frames → one file (mp4, webm, GIF, APNG).
pub use encode::{
    check_video_size, concat_videos, frame_size, rational, run_in_order, scan_frames,
    spread_delays, EncodeError, FrameFile, NamePattern, Prepared, Preparer, VideoFormat,
    VideoSettings, VideoWriter,
};

// Curves → plots.
pub use plot::{
    available_channels, format_tick, nice_step, subscript, tick_values, ChannelComponent,
    ChannelSpec, Construction, Curve, Insets, LegendPos, Marker, MarkerKind, Plot, PlotError,
    Rgba8, Series, Spines, TextMetrics, View, TAB10,
};

// Images → PNG files.
pub use output::{
    decode_png, encode_png, frame_file_name, is_lfs_pointer, png_size, read_png,
    remove_stale_temps, sync_dir, temp_owner, temp_path, write_atomic, write_atomic_with,
    write_png_atomic, Image, LoadedPng, PixelFormat, PngError, PngLevel,
};

// Golden-image comparison.
pub use diff::{
    artifact_path, assert_golden, brightness_delta, brightness_delta_on, channel_gap, color_delta,
    color_delta_on, compare_images, faded_grey, pair_line, run_diff, summary_line,
    update_requested, write_golden_report, Blend, DiffError, DiffJob, DiffMode, DiffSummary,
    GoldenCheck, GoldenOutcome, GoldenStatus, PairOutcome, PairResult, PixelDiff, SizeMismatch,
    Tolerance, ToleranceError, Unwritable, AA_YELLOW, DIFF_RED, EDGE_CONTRAST, MAX_YIQ_DELTA,
    UPDATE_ENV,
};

// FLIP (NVIDIA's perceptual metric, LDR).
pub use diff::{
    flip_ldr, run_flip, FlipJob, FlipLimitError, FlipLimits, FlipMap, FlipPair, FlipStats,
    DEFAULT_PPD, MAGMA, MAX_PPD,
};

// Golden settings (golden.toml) and the review step.
pub use diff::review;
pub use diff::{hatch, masked, GoldenSettings, Resolved, HATCH, SETTINGS_FILE};

// CI reporters: JUnit XML, JSON, GitHub Actions.
pub use diff::{
    annotations, check_writable, github_actions, junit_xml, merge_flip, step_summary, to_json,
    write_json, write_junit, write_step_summary, Case, Suite, SUMMARY_ENV,
};

// Errors located in a source file.
pub use diag::{line_col, SourceError};

// A frame directory → the flipbook page (one HTML file that plays it).
pub use view::{write_view_page, ViewError, ViewJob, MAX_EMBED_BYTES};
