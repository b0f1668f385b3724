//! Frame file names: `--name 'shot_####.png'` (Blender's `#` placeholders) and the scan of
//! a directory of frames.

use std::path::{Path, PathBuf};

use super::EncodeError;

/// A frame file name pattern: one run of `#` stands for the frame number, zero-padded to the
/// count of `#` (a longer number is written in full: `frame_####.png` names frame 12345
/// `frame_12345.png`). It ends in `.png` and holds no path separator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamePattern {
    prefix: String,
    digits: usize,
    suffix: String,
}

impl Default for NamePattern {
    /// `frame_####.png`.
    fn default() -> Self {
        NamePattern {
            prefix: "frame_".into(),
            digits: 4,
            suffix: ".png".into(),
        }
    }
}

impl std::fmt::Display for NamePattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}{}{}",
            self.prefix,
            "#".repeat(self.digits),
            self.suffix
        )
    }
}

impl std::str::FromStr for NamePattern {
    type Err = EncodeError;
    fn from_str(s: &str) -> Result<Self, EncodeError> {
        let bad = |why| EncodeError::Pattern(s.to_string(), why);
        if s.contains(['/', '\\']) {
            return Err(bad("a name holds no directory: put the directory in -o"));
        }
        let start = s.find('#').ok_or_else(|| {
            bad("it has no `#`: write one `#` a digit where the frame number goes, e.g. shot_####.png")
        })?;
        let digits = s[start..].bytes().take_while(|&b| b == b'#').count();
        let (prefix, suffix) = (&s[..start], &s[start + digits..]);
        if suffix.contains('#') {
            return Err(bad("it has two runs of `#`: use one, e.g. shot_####.png"));
        }
        if !suffix.to_ascii_lowercase().ends_with(".png") {
            return Err(bad("frames are PNG files: end the name in .png"));
        }
        if digits > 20 {
            return Err(bad(
                "more than 20 `#`: a frame number has at most 20 digits",
            ));
        }
        Ok(NamePattern {
            prefix: prefix.into(),
            digits,
            suffix: suffix.into(),
        })
    }
}

impl NamePattern {
    /// The file name of frame `k`.
    #[must_use]
    pub fn name(&self, k: u64) -> String {
        format!(
            "{}{k:0width$}{}",
            self.prefix,
            self.suffix,
            width = self.digits
        )
    }

    /// The frame number of `name`, when `name` is exactly `self.name(k)`.
    #[must_use]
    pub fn frame_of(&self, name: &str) -> Option<u64> {
        let num = name
            .strip_prefix(&self.prefix)?
            .strip_suffix(&self.suffix)?;
        if num.is_empty() || !num.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        let k: u64 = num.parse().ok()?;
        (self.name(k) == name).then_some(k)
    }

    /// True when `name` is a temporary file of this pattern (`.NAME.tmp-…`, see
    /// [`crate::temp_owner`]).
    #[must_use]
    pub fn is_temp_of(&self, name: &str) -> bool {
        crate::temp_owner(name).is_some_and(|(target, _)| self.frame_of(target).is_some())
    }
}

/// One frame file found in a directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameFile {
    /// Its frame number.
    pub frame: u64,
    /// Its path.
    pub path: PathBuf,
}

/// The frames in `dir` named by `pattern`, sorted by frame number. With `allow_gaps` false a
/// break in the numbering is an error that names the missing frames.
pub fn scan_frames(
    dir: &Path,
    pattern: &NamePattern,
    allow_gaps: bool,
) -> Result<Vec<FrameFile>, EncodeError> {
    let io = |source| EncodeError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut frames = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        let name = entry.file_name();
        let Some(k) = name.to_str().and_then(|n| pattern.frame_of(n)) else {
            continue;
        };
        frames.push(FrameFile {
            frame: k,
            path: entry.path(),
        });
    }
    frames.sort_by_key(|f| f.frame);
    if frames.is_empty() {
        return Err(EncodeError::NoFrames {
            dir: dir.to_path_buf(),
            pattern: pattern.to_string(),
        });
    }
    if !allow_gaps {
        let mut missing = Vec::new();
        let mut count = 0u64;
        for w in frames.windows(2) {
            let (a, b) = (w[0].frame, w[1].frame);
            if b > a + 1 {
                count += b - a - 1;
                if missing.len() < 8 {
                    missing.push(if b == a + 2 {
                        pattern.name(a + 1)
                    } else {
                        format!("{} to {}", pattern.name(a + 1), pattern.name(b - 1))
                    });
                }
            }
        }
        if count > 0 {
            let mut text = missing.join(", ");
            if missing.len() == 8 {
                text.push_str(", …");
            }
            return Err(EncodeError::Gaps {
                dir: dir.to_path_buf(),
                missing: format!("{text} ({count} frames)"),
            });
        }
    }
    Ok(frames)
}

/// The size of the PNG at `path`, from its header alone.
pub fn frame_size(path: &Path) -> Result<(u32, u32), EncodeError> {
    crate::output::png_size(path).map_err(|source| EncodeError::Header {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_pad_to_the_count_of_hashes_and_round_trip() {
        let p: NamePattern = "shot_###.png".parse().unwrap();
        assert_eq!(p.name(7), "shot_007.png");
        assert_eq!(p.name(12345), "shot_12345.png");
        assert_eq!(p.frame_of("shot_007.png"), Some(7));
        assert_eq!(p.frame_of("shot_12345.png"), Some(12345));
        // Not what name(k) writes: wrong padding, other prefix, a sign.
        for n in [
            "shot_07.png",
            "shot_0007.png",
            "take_007.png",
            "shot_+07.png",
            "shot_.png",
        ] {
            assert_eq!(p.frame_of(n), None, "{n}");
        }
        let d = NamePattern::default();
        assert_eq!(d.to_string(), "frame_####.png");
        assert_eq!(d.name(42), crate::frame_file_name(42));
        assert_eq!("#.png".parse::<NamePattern>().unwrap().name(3), "3.png");
        for bad in ["shot.png", "a/##.png", "##_##.png", "shot_##.exr"] {
            assert!(bad.parse::<NamePattern>().is_err(), "{bad}");
        }
        let e = "shot.png".parse::<NamePattern>().unwrap_err().to_string();
        assert!(e.contains("no `#`"), "{e}");
    }

    #[test]
    fn scans_name_the_missing_frames() {
        let dir = tempfile::tempdir().unwrap();
        let p: NamePattern = "f##.png".parse().unwrap();
        for k in [0, 1, 2, 5, 7] {
            std::fs::write(dir.path().join(p.name(k)), b"x").unwrap();
        }
        std::fs::write(dir.path().join("notes.txt"), b"x").unwrap();
        std::fs::write(dir.path().join("f3.png.bak"), b"x").unwrap();
        let e = scan_frames(dir.path(), &p, false).unwrap_err().to_string();
        assert!(e.contains("f03.png to f04.png, f06.png (3 frames)"), "{e}");
        let all = scan_frames(dir.path(), &p, true).unwrap();
        let ks: Vec<u64> = all.iter().map(|f| f.frame).collect();
        assert_eq!(ks, vec![0, 1, 2, 5, 7]);
        let other: NamePattern = "g#.png".parse().unwrap();
        assert!(matches!(
            scan_frames(dir.path(), &other, true),
            Err(EncodeError::NoFrames { .. })
        ));
    }
}
