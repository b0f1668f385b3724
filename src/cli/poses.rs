//! `flipbook poses`.
//!
//! Streams one row per frame per object (then the camera) to a buffered stdout: memory stays
//! flat however many frames there are, and `flipbook poses … | head` stops early (a broken
//! pipe is success).

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::{PoseRow, PoseSpace, Scene};

use super::scene_args::SceneArgs;

/// Arguments of `flipbook poses`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scene file (TOML, or glTF: `.gltf`, `.glb`).
    scene: PathBuf,
    /// World poses (parent chains applied) or local, parent-relative ones.
    #[arg(long, value_enum, default_value_t = Space::World)]
    space: Space,
    /// CSV with a header row, or a JSON array of row objects with the same fields.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// Print the 4 × 4 matrix (column-major, `m0 … m15`) instead of T, R, S.
    #[arg(long)]
    matrix: bool,
    #[command(flatten)]
    select: SceneArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Space {
    World,
    Local,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Csv,
    Json,
}

pub fn run(args: Args) -> Result<ExitCode, super::Error> {
    // Load and validate everything before the first byte is written.
    let scene = Scene::load_with(&args.scene, &args.select.options())?;
    super::warn(&scene);
    let stdout = io::stdout();
    let mut out = BufWriter::with_capacity(1 << 16, stdout.lock());
    let space = match args.space {
        Space::World => PoseSpace::World,
        Space::Local => PoseSpace::Local,
    };
    write_poses(&scene, space, args.format, args.matrix, &mut out)?;
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

const TRS: [&str; 10] = ["tx", "ty", "tz", "qw", "qx", "qy", "qz", "sx", "sy", "sz"];
const MATRIX: [&str; 16] = [
    "m0", "m1", "m2", "m3", "m4", "m5", "m6", "m7", "m8", "m9", "m10", "m11", "m12", "m13", "m14",
    "m15",
];

/// Writes every row; names are quoted (CSV) or escaped (JSON) as needed.
fn write_poses(
    scene: &Scene,
    space: PoseSpace,
    format: Format,
    matrix: bool,
    out: &mut impl Write,
) -> io::Result<()> {
    let names: Vec<String> = scene
        .pose_names()
        .iter()
        .map(|n| match format {
            Format::Csv => csv_field(n),
            Format::Json => n.clone(),
        })
        .collect();
    let fields: &[&str] = if matrix { &MATRIX } else { &TRS };
    match format {
        Format::Csv => writeln!(out, "frame,time,object,{}", fields.join(","))?,
        Format::Json => out.write_all(b"[")?,
    }
    let mut rows: Vec<PoseRow> = Vec::with_capacity(names.len());
    let mut values: Vec<f32> = Vec::with_capacity(16);
    let mut first = true;
    for k in 0..scene.frame_count() {
        let t = scene.frame_time(k);
        scene.pose_rows(t, space, &mut rows);
        for (name, row) in names.iter().zip(&rows) {
            numbers(row, matrix, &mut values);
            match format {
                Format::Csv => {
                    write!(out, "{k},{t},{name}")?;
                    for v in &values {
                        write!(out, ",{v}")?;
                    }
                    writeln!(out)?;
                }
                Format::Json => {
                    out.write_all(if first { b"\n" } else { b",\n" })?;
                    first = false;
                    let row = JsonRow {
                        frame: k,
                        time: t,
                        object: name,
                        fields,
                        values: &values,
                    };
                    serde_json::to_writer(&mut *out, &row)?;
                }
            }
        }
    }
    if format == Format::Json {
        out.write_all(b"\n]\n")?;
    }
    Ok(())
}

/// `tx … sz` or `m0 … m15` as `f32` (printed shortest round-trip by `{}`), with `−0`
/// written as `0`.
fn numbers(p: &PoseRow, matrix: bool, out: &mut Vec<f32>) {
    out.clear();
    if matrix {
        out.extend(p.matrix.to_cols_array().iter().map(|&x| x as f32 + 0.0));
    } else {
        out.extend(
            [
                p.t.x, p.t.y, p.t.z, p.r.w, p.r.x, p.r.y, p.r.z, p.s.x, p.s.y, p.s.z,
            ]
            .iter()
            .map(|&x| x as f32 + 0.0),
        );
    }
}

/// RFC 4180: quote a field that holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One row of `--format json`: `{"frame": k, "time": t, "object": name, "tx": …}`, the
/// fields in the order of the CSV header.
struct JsonRow<'a> {
    frame: u64,
    time: f64,
    object: &'a str,
    fields: &'a [&'a str],
    values: &'a [f32],
}

impl serde::Serialize for JsonRow<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        let mut m = s.serialize_map(Some(3 + self.fields.len()))?;
        m.serialize_entry("frame", &self.frame)?;
        m.serialize_entry("time", &self.time)?;
        m.serialize_entry("object", self.object)?;
        for (f, v) in self.fields.iter().zip(self.values) {
            m.serialize_entry(f, v)?;
        }
        m.end()
    }
}
