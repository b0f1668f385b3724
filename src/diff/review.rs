//! The review step: a failing check leaves `NAME.new.png` (the proposed golden) beside
//! `NAME.png` or in an artifact folder; review lists the pending changes with their
//! metrics, and accepts (the new image becomes the golden) or rejects (it is deleted) each.
//!
//! - Pending changes are the `*.new.png` files under the golden root (recursively), or
//!   under `--from DIR`, where `DIR/REL.new.png` proposes the golden `ROOT/REL.png` (the
//!   layout `flipbook check --out DIR` writes, relative to the golden directory it checked).
//! - Patterns are globs (`*`, `?`, `[…]`, `**`) matched against the golden's path relative
//!   to the root, e.g. `scenes/robot-arm/*` or `**/frame_0000.png`.
//! - Pruning: a golden is *referenced* when a scene or plot file under the scenes root has
//!   the stem of its directory (`golden/scenes/NAME/frame_k.png` ← `NAME.toml`) or its own
//!   stem (`golden/plots/NAME.png` ← `NAME.toml`). The others are left over from renamed or
//!   deleted scenes.

use std::fs;
use std::path::{Path, PathBuf};

use super::compare::{compare_images, PixelDiff, Tolerance};
use super::load::DiffError;
use crate::output::read_png;
use crate::write_atomic;

/// One proposed change.
#[derive(Debug, Clone, PartialEq)]
pub struct Pending {
    /// The golden's path relative to the root, with `/` separators.
    pub rel: String,
    /// The golden it would replace (it may not exist yet).
    pub golden: PathBuf,
    /// The proposed image, `NAME.new.png`.
    pub new: PathBuf,
}

/// What a pending image changes, compared with flipbook's render tolerance.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// No golden yet.
    Added,
    /// Sizes differ.
    Resized((u32, u32), (u32, u32)),
    /// Both exist with the same size.
    Changed(PixelDiff),
}

impl Change {
    /// One line for the listing.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Change::Added => "new golden".to_string(),
            Change::Resized(a, b) => format!("size {}×{} → {}×{}", a.0, a.1, b.0, b.1),
            Change::Changed(d) => format!(
                "{} pixels differ ({:.3} %), largest distance {:.3}, largest channel difference {}",
                d.different,
                100.0 * d.ratio(),
                d.max_distance,
                d.max_channel_delta
            ),
        }
    }
}

fn rel_of(root: &Path, p: &Path) -> String {
    let r = p.strip_prefix(root).unwrap_or(p);
    r.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), DiffError> {
    let err = |source| DiffError::Read {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .map_err(err)?
        .map(|e| e.map(|e| e.path()).map_err(err))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out)?;
        } else {
            out.push(p);
        }
    }
    Ok(())
}

/// Compiles glob patterns (a bad one is an error naming it).
pub fn patterns(globs: &[String]) -> Result<Vec<glob::Pattern>, DiffError> {
    globs
        .iter()
        .map(|g| {
            glob::Pattern::new(g).map_err(|source| DiffError::Pattern {
                pattern: g.clone(),
                source,
            })
        })
        .collect()
}

fn selected(rel: &str, pats: &[glob::Pattern]) -> bool {
    pats.is_empty() || pats.iter().any(|p| p.matches(rel))
}

/// The pending changes for the golden root `root`, from `from` (or the root itself),
/// restricted to `pats` (all when empty), sorted by path.
pub fn pending(
    root: &Path,
    from: Option<&Path>,
    pats: &[glob::Pattern],
) -> Result<Vec<Pending>, DiffError> {
    let scan = from.unwrap_or(root);
    if !scan.is_dir() {
        return Err(DiffError::Missing {
            path: scan.to_path_buf(),
        });
    }
    let mut files = Vec::new();
    walk(scan, &mut files)?;
    let mut out = Vec::new();
    for new in files {
        let rel_new = rel_of(scan, &new);
        let Some(stem) = rel_new.strip_suffix(".new.png") else {
            continue;
        };
        let rel = format!("{stem}.png");
        if selected(&rel, pats) {
            out.push(Pending {
                golden: root.join(&rel),
                rel,
                new,
            });
        }
    }
    Ok(out)
}

impl Pending {
    /// Compares the proposal with the current golden.
    pub fn change(&self) -> Result<Change, DiffError> {
        let new = read_png(&self.new)?.image;
        if !self.golden.exists() {
            return Ok(Change::Added);
        }
        let old = read_png(&self.golden)?.image;
        Ok(
            match compare_images(&old, &new, &Tolerance::for_renders(), false) {
                Ok((d, _)) => Change::Changed(d),
                Err(m) => Change::Resized(m.expected, m.actual),
            },
        )
    }

    /// Makes the proposal the golden (written atomically), then removes the proposal and
    /// the diff image beside the golden. A proposal from an artifact folder is copied and
    /// left where it is.
    pub fn accept(&self, from_artifact: bool) -> Result<(), DiffError> {
        let bytes = fs::read(&self.new).map_err(|source| DiffError::Read {
            path: self.new.clone(),
            source,
        })?;
        // Only a real PNG becomes a golden.
        crate::output::decode_png(&self.new, &bytes)?;
        let werr = |path: &Path| {
            let path = path.to_path_buf();
            move |source| DiffError::Write { path, source }
        };
        if let Some(parent) = self.golden.parent() {
            fs::create_dir_all(parent).map_err(werr(parent))?;
        }
        write_atomic(&self.golden, |w| std::io::Write::write_all(w, &bytes))
            .map_err(werr(&self.golden))?;
        if !from_artifact {
            fs::remove_file(&self.new).map_err(werr(&self.new))?;
        }
        let _ = fs::remove_file(super::golden::artifact_path(&self.golden, "diff"));
        Ok(())
    }

    /// Deletes the proposal (and the diff image beside the golden); the golden stays.
    pub fn reject(&self) -> Result<(), DiffError> {
        fs::remove_file(&self.new).map_err(|source| DiffError::Write {
            path: self.new.clone(),
            source,
        })?;
        let _ = fs::remove_file(super::golden::artifact_path(&self.golden, "diff"));
        Ok(())
    }
}

/// The stems of the `*.toml` files under `scenes` (recursively).
fn stems(scenes: &Path) -> Result<Vec<String>, DiffError> {
    let mut files = Vec::new();
    walk(scenes, &mut files)?;
    let mut s: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    s.sort();
    s.dedup();
    Ok(s)
}

/// Goldens under `root` that no scene or plot file under `scenes` produces (see the
/// module docs), restricted to `pats`; failure artifacts are not goldens.
pub fn unreferenced(
    root: &Path,
    scenes: &Path,
    pats: &[glob::Pattern],
) -> Result<Vec<PathBuf>, DiffError> {
    if !scenes.is_dir() {
        return Err(DiffError::Missing {
            path: scenes.to_path_buf(),
        });
    }
    let known = stems(scenes)?;
    let mut files = Vec::new();
    walk(root, &mut files)?;
    let is_known = |s: Option<&std::ffi::OsStr>| {
        s.is_some_and(|s| {
            known
                .binary_search(&s.to_string_lossy().into_owned())
                .is_ok()
        })
    };
    Ok(files
        .into_iter()
        .filter(|p| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().to_ascii_lowercase());
            name.is_some_and(|n| {
                n.ends_with(".png") && !n.ends_with(".new.png") && !n.ends_with(".diff.png")
            })
        })
        .filter(|p| selected(&rel_of(root, p), pats))
        .filter(|p| !is_known(p.file_stem()) && !is_known(p.parent().and_then(Path::file_name)))
        .collect())
}
