//! `flipbook poses`.
//!
//! Streams one row per frame per object (then the camera) to a buffered stdout: memory stays
//! flat however many frames there are, and `flipbook poses … | head` stops early (a broken
//! pipe is success).

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use flipbook::{Rbt, Scene};

/// Arguments of `flipbook poses`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scene file (TOML).
    scene: PathBuf,
    /// World poses (parent chains applied) or local, parent-relative ones.
    #[arg(long, value_enum, default_value_t = Space::World)]
    space: Space,
    /// CSV with a header row, or a JSON array of row objects with the same fields.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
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
    let scene = Scene::load(&args.scene)?;
    let stdout = io::stdout();
    let mut out = BufWriter::with_capacity(1 << 16, stdout.lock());
    write_poses(&scene, args.space, args.format, &mut out)?;
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// Writes every row; names are quoted (CSV) or escaped (JSON) as needed.
fn write_poses(
    scene: &Scene,
    space: Space,
    format: Format,
    out: &mut impl Write,
) -> io::Result<()> {
    let csv_names: Vec<String> = scene.objects().iter().map(|o| csv_field(&o.name)).collect();
    let json_names: Vec<String> = scene
        .objects()
        .iter()
        .map(|o| json_string(&o.name))
        .collect();
    let (names, camera) = match format {
        Format::Csv => {
            writeln!(out, "frame,time,object,tx,ty,tz,qw,qx,qy,qz")?;
            (&csv_names, "camera".to_string())
        }
        Format::Json => {
            out.write_all(b"[")?;
            (&json_names, json_string("camera"))
        }
    };
    let mut poses: Vec<Rbt> = Vec::with_capacity(scene.objects().len());
    let mut first = true;
    for k in 0..scene.frame_count() {
        let t = scene.frame_time(k);
        match space {
            Space::World => scene.world_poses(t, &mut poses),
            Space::Local => scene.local_poses(t, &mut poses),
        }
        let cam = scene.camera_pose(t);
        for (name, pose) in names
            .iter()
            .map(String::as_str)
            .zip(&poses)
            .chain([(camera.as_str(), &cam)])
        {
            let v = pose_numbers(pose);
            match format {
                Format::Csv => writeln!(
                    out,
                    "{k},{t},{name},{},{},{},{},{},{},{}",
                    v[0], v[1], v[2], v[3], v[4], v[5], v[6]
                )?,
                Format::Json => {
                    let sep = if first { "\n" } else { ",\n" };
                    first = false;
                    write!(
                        out,
                        "{sep}{{\"frame\":{k},\"time\":{t},\"object\":{name},\"tx\":{},\"ty\":{},\"tz\":{},\"qw\":{},\"qx\":{},\"qy\":{},\"qz\":{}}}",
                        v[0], v[1], v[2], v[3], v[4], v[5], v[6]
                    )?
                }
            }
        }
    }
    if format == Format::Json {
        out.write_all(b"\n]\n")?;
    }
    Ok(())
}

/// `tx, ty, tz, qw, qx, qy, qz` as `f32` (printed shortest round-trip by `{}`), with `−0`
/// written as `0`.
fn pose_numbers(p: &Rbt) -> [f32; 7] {
    [p.t.x, p.t.y, p.t.z, p.r.w, p.r.x, p.r.y, p.r.z].map(|x| x as f32 + 0.0)
}

/// RFC 4180: quote a field that holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}
