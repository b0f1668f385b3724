//! Picking by name or index: `--animation`, `--gltf-scene`, `--camera`; and the cameras'
//! projections, checked.

use super::error::{GltfErrorKind, Result};
use super::file::Document;
use super::model::{Node, Projection};

/// Index of `s` among `names` (a name, or an index when it is a number and no name matches).
pub(super) fn pick<'a>(
    s: &str,
    names: impl Iterator<Item = Option<&'a str>>,
    option: &str,
    what: &str,
) -> Result<usize> {
    let names: Vec<Option<&str>> = names.collect();
    if let Some(i) = names.iter().position(|n| *n == Some(s)) {
        return Ok(i);
    }
    if let Ok(i) = s.parse::<usize>() {
        if i < names.len() {
            return Ok(i);
        }
    }
    let list: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, n)| match n {
            Some(n) => format!("{i} ({n})"),
            None => i.to_string(),
        })
        .collect();
    Err(GltfErrorKind::Selection(format!(
        "{option} {s}: the file has no {what} of that name or index; it has: {}",
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    )))
}

pub(super) fn select_animations(doc: &Document, wanted: &[String]) -> Result<Vec<usize>> {
    let anims = &doc.root.animations;
    if wanted.is_empty() || wanted.iter().any(|w| w == "all") {
        return Ok((0..anims.len()).collect());
    }
    let mut out = Vec::new();
    for w in wanted {
        out.push(pick(
            w,
            anims.iter().map(|a| a.name.as_deref()),
            "--animation",
            "animation",
        )?);
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

pub(super) fn select_camera(
    s: &str,
    objects: &[usize],
    nodes: &[Node],
    count: usize,
) -> Result<usize> {
    if let Some(&i) = objects
        .iter()
        .find(|&&i| nodes[i].name == s && nodes[i].camera.is_some())
    {
        return Ok(i);
    }
    if let Ok(c) = s.parse::<usize>() {
        if let Some(&i) = objects.iter().find(|&&i| nodes[i].camera == Some(c)) {
            return Ok(i);
        }
    }
    let list: Vec<String> = objects
        .iter()
        .filter_map(|&i| {
            nodes[i]
                .camera
                .map(|c| format!("{} (camera {c})", nodes[i].name))
        })
        .collect();
    Err(GltfErrorKind::Selection(format!(
        "--camera {s}: no node of the scene with a camera has that name, and no node uses camera index {s} (the file has {count} cameras); camera nodes: {}",
        if list.is_empty() { "none".to_string() } else { list.join(", ") }
    )))
}

pub(super) fn camera(i: usize, c: &super::raw::Camera) -> Result<Projection> {
    let at = |p: &str| format!("cameras[{i}].{p}");
    match c.kind.as_str() {
        "perspective" => {
            let p = c.perspective.as_ref().ok_or_else(|| {
                GltfErrorKind::at(at("perspective"), "is missing for a perspective camera")
            })?;
            if !(p.yfov > 0.0 && p.yfov < std::f64::consts::PI) {
                return Err(GltfErrorKind::at(
                    at("perspective.yfov"),
                    format!("{} must be between 0 and π radians", p.yfov),
                ));
            }
            if !(p.znear > 0.0 && p.znear.is_finite()) {
                return Err(GltfErrorKind::at(
                    at("perspective.znear"),
                    format!("{} must be a positive number", p.znear),
                ));
            }
            if let Some(f) = p.zfar {
                if !(f > p.znear && f.is_finite()) {
                    return Err(GltfErrorKind::at(
                        at("perspective.zfar"),
                        format!("{f} must be larger than znear ({})", p.znear),
                    ));
                }
            }
            Ok(Projection::Perspective {
                yfov: p.yfov,
                znear: p.znear,
                zfar: p.zfar,
            })
        }
        "orthographic" => {
            let o = c.orthographic.as_ref().ok_or_else(|| {
                GltfErrorKind::at(at("orthographic"), "is missing for an orthographic camera")
            })?;
            if !(o.xmag.is_finite() && o.ymag.is_finite() && o.xmag != 0.0 && o.ymag != 0.0) {
                return Err(GltfErrorKind::at(
                    at("orthographic"),
                    "xmag and ymag must be finite and not zero",
                ));
            }
            if !(o.znear >= 0.0 && o.zfar > o.znear && o.zfar.is_finite()) {
                return Err(GltfErrorKind::at(
                    at("orthographic"),
                    format!(
                        "znear = {} and zfar = {}: need 0 ≤ znear < zfar",
                        o.znear, o.zfar
                    ),
                ));
            }
            Ok(Projection::Orthographic {
                xmag: o.xmag,
                ymag: o.ymag,
                znear: o.znear,
                zfar: o.zfar,
            })
        }
        other => Err(GltfErrorKind::at(
            at("type"),
            format!("`{other}`: must be perspective or orthographic"),
        )),
    }
}
