//! Checking `mesh = { patches = …, subdivisions = …, degree = … }`: a `.bpt` file (its errors
//! name its own line and column) or inline control points, and the tessellation limits.

use std::ops::Range;
use std::path::Path;

use glam::DVec3;
use toml::Spanned;

use super::load::{Loader, Result};
use super::raw;
use super::MeshSpec;
use crate::mesh::{parse_bpt, DEFAULT_SUBDIVISIONS, MAX_PATCHES, MAX_SUBDIVISIONS};
use crate::spline::{BezierPatch, MAX_PATCH_DEGREE};

/// A patch mesh may have at most this many grid samples (patches × (subdivisions + 1)²)
/// before welding: about 16 million, refused at load rather than run out of memory.
pub const MAX_PATCH_SAMPLES: u64 = 1 << 24;

impl Loader<'_> {
    /// `mesh = { patches = … }` (the caller has checked that there is no `shape` or `obj`).
    pub(super) fn patch_mesh(
        &self,
        t: &raw::MeshTable,
        patches: &Spanned<raw::Patches>,
    ) -> Result<MeshSpec> {
        for (name, v) in [
            ("segments", t.segments.as_ref().map(|v| v.span())),
            ("rings", t.rings.as_ref().map(|v| v.span())),
            ("major", t.major.as_ref().map(|v| v.span())),
            ("minor", t.minor.as_ref().map(|v| v.span())),
        ] {
            if let Some(span) = v {
                return Err(self.err(
                    span,
                    format!("`{name}` does not apply to a patch mesh"),
                    "a patch mesh takes patches, subdivisions and (for inline patches) degree",
                ));
            }
        }
        let subdivisions = match &t.subdivisions {
            None => DEFAULT_SUBDIVISIONS,
            Some(v) => self.int_in(v, "subdivisions", 1, i64::from(MAX_SUBDIVISIONS))? as u32,
        };
        let list = match patches.get_ref() {
            raw::Patches::File(name) => {
                if let Some(d) = &t.degree {
                    return Err(self.err(
                        d.span(),
                        "`degree` applies to inline patches, not to a .bpt file",
                        "a .bpt file gives each patch's degrees itself: remove `degree`",
                    ));
                }
                self.bpt_file(name, patches.span())?
            }
            raw::Patches::Inline(list) => {
                self.inline_patches(list, t.degree.as_ref(), patches.span())?
            }
        };
        let n = (list.len() as u64) * u64::from(subdivisions + 1).pow(2);
        if n > MAX_PATCH_SAMPLES {
            let at = t.subdivisions.as_ref().map_or(patches.span(), |v| v.span());
            return Err(self.err(
                at,
                format!(
                    "{} patches at {subdivisions} subdivisions are {n} samples, too many",
                    list.len()
                ),
                format!("patches × (subdivisions + 1)² may be at most {MAX_PATCH_SAMPLES}: lower subdivisions"),
            ));
        }
        Ok(MeshSpec::Patches {
            patches: list,
            subdivisions,
        })
    }

    fn bpt_file(&self, name: &str, span: Range<usize>) -> Result<Vec<BezierPatch>> {
        let dir = self.file.parent().unwrap_or(Path::new(""));
        let path = dir.join(name);
        let src = std::fs::read_to_string(&path).map_err(|e| {
            self.err(
                span,
                format!(
                    "cannot read the patch file `{name}` ({}): {e}",
                    path.display()
                ),
                "patch files are relative to the scene file's directory",
            )
        })?;
        parse_bpt(&src, &path)
    }

    fn inline_patches(
        &self,
        list: &[Spanned<Vec<Spanned<raw::V3>>>],
        degree: Option<&Spanned<Vec<i64>>>,
        span: Range<usize>,
    ) -> Result<Vec<BezierPatch>> {
        let (m, n) = match degree {
            None => (3, 3),
            Some(d) => match d.get_ref()[..] {
                [m, n]
                    if (1..=MAX_PATCH_DEGREE as i64).contains(&m)
                        && (1..=MAX_PATCH_DEGREE as i64).contains(&n) =>
                {
                    (m as usize, n as usize)
                }
                _ => {
                    return Err(self.err(
                        d.span(),
                        "degree must be [m, n], each from 1 to 16",
                        "a bicubic patch is degree = [3, 3] (the default): 16 points",
                    ))
                }
            },
        };
        if list.is_empty() || list.len() > MAX_PATCHES {
            return Err(self.err(
                span,
                format!("{} patches", list.len()),
                format!("give 1 to {MAX_PATCHES} patches, each a list of control points [x, y, z]"),
            ));
        }
        let want = (m + 1) * (n + 1);
        let mut out = Vec::with_capacity(list.len());
        for (k, p) in list.iter().enumerate() {
            let got = p.get_ref().len();
            if got != want {
                return Err(self.err(
                    p.span(),
                    format!("patch {k} has {got} control points, and a {m}×{n} patch needs {want}"),
                    format!(
                        "give {} rows of {} points [x, y, z], row by row (set degree = [m, n] for other degrees)",
                        m + 1,
                        n + 1
                    ),
                ));
            }
            let pts: Vec<DVec3> = p
                .get_ref()
                .iter()
                .map(|v| self.vec3(v, "a control point"))
                .collect::<Result<_>>()?;
            out.push(BezierPatch::new(m, n, pts).expect("degrees, count and values checked"));
        }
        Ok(out)
    }
}
