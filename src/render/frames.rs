//! Which frames a job renders or checks: ranges and lists as written on the command line,
//! shards, and the checked set.

use crate::limits::{MAX_CHECK_FRAMES, MAX_FRAMES};

/// Why a frame range, list or shard is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// Not a frame range.
    #[error(
        "`{text}` is not a frame range: use A..B (B excluded), A..=B (B included), A.. or a \
         single frame number, e.g. 0..24"
    )]
    RangeSyntax {
        /// The text given.
        text: String,
    },
    /// A range whose end is not after its start.
    #[error("`{text}` is an empty frame range: the end must come after the start")]
    EmptyRange {
        /// The text given.
        text: String,
    },
    /// Not a shard `I/N` with `1 ≤ I ≤ N`.
    #[error("`{text}` is not a shard: use I/N with 1 ≤ I ≤ N, e.g. 2/4 for the second of four")]
    ShardSyntax {
        /// The text given.
        text: String,
    },
    /// A range reaching past the scene's last frame.
    #[error("--frames {text}: the scene has {total} frames (0..{total})")]
    PastEnd {
        /// The range given.
        text: String,
        /// Frames in the scene.
        total: u64,
    },
    /// More than [`MAX_FRAMES`] frames to render.
    #[error(
        "{count} frames to render: more than {MAX_FRAMES}; pick a range with --frames or lower \
         the scene's fps"
    )]
    TooMany {
        /// Frames asked for.
        count: u64,
    },
    /// More than [`MAX_CHECK_FRAMES`] frames in one `check --frames` item.
    #[error("--frames {text}: {count} frames; check at most {MAX_CHECK_FRAMES} at a time")]
    TooManyToCheck {
        /// The item given.
        text: String,
        /// Frames it names.
        count: u64,
    },
    /// A frame list naming no frame.
    #[error("--frames `{text}` names no frame: use e.g. 0,12,23 or 0..24")]
    NoFrame {
        /// The text given.
        text: String,
    },
}

/// A frame range as written on the command line: `A..B` (B excluded), `A..=B` (B included),
/// `A..` (to the last frame), `..B`, `..=B`, or a single frame `A`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    /// The first frame.
    pub start: u64,
    /// Exclusive end; `None` = the scene's frame count.
    pub end: Option<u64>,
}

impl std::str::FromStr for FrameRange {
    type Err = FrameError;
    fn from_str(s: &str) -> Result<Self, FrameError> {
        let bad = || FrameError::RangeSyntax {
            text: s.to_string(),
        };
        let num = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
        let s = s.trim();
        let r = if let Some((a, b)) = s.split_once("..") {
            let start = if a.is_empty() { 0 } else { num(a)? };
            let end = if let Some(b) = b.strip_prefix('=') {
                Some(num(b)?.checked_add(1).ok_or_else(bad)?)
            } else if b.is_empty() {
                None
            } else {
                Some(num(b)?)
            };
            FrameRange { start, end }
        } else {
            let a = num(s)?;
            FrameRange {
                start: a,
                end: Some(a.checked_add(1).ok_or_else(bad)?),
            }
        };
        if let Some(e) = r.end {
            if e <= r.start {
                return Err(FrameError::EmptyRange {
                    text: s.to_string(),
                });
            }
        }
        Ok(r)
    }
}

impl FrameRange {
    /// The range's frames `start..end` in a scene of `total` frames; a range reaching past
    /// the last frame is refused, not clamped. `text` names the range in the error.
    fn within(&self, total: u64, text: impl FnOnce() -> String) -> Result<(u64, u64), FrameError> {
        let end = self.end.unwrap_or(total);
        if self.start >= total || end > total {
            return Err(FrameError::PastEnd {
                text: text(),
                total,
            });
        }
        Ok((self.start, end))
    }
}

/// A frame list, as `flipbook check --frames` takes it: `0,12,20..24` → the frames, sorted,
/// without repeats, all below `total`; each item a [`FrameRange`] of at most
/// [`MAX_CHECK_FRAMES`] frames.
pub fn parse_frame_list(list: &str, total: u64) -> Result<Vec<u64>, FrameError> {
    let mut frames = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let r: FrameRange = item.parse()?;
        let (start, end) = r.within(total, || item.to_string())?;
        if end - start > MAX_CHECK_FRAMES {
            return Err(FrameError::TooManyToCheck {
                text: item.to_string(),
                count: end - start,
            });
        }
        frames.extend(start..end);
    }
    if frames.is_empty() {
        return Err(FrameError::NoFrame {
            text: list.to_string(),
        });
    }
    frames.sort_unstable();
    frames.dedup();
    Ok(frames)
}

/// One of `count` interleaved parts of the frames: `--shard I/N`, `I` from 1 to `N`.
/// Shard `I` takes frames `A + (I−1)`, `A + (I−1) + N`, … of the range `A..B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: u64,
    /// How many parts.
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = FrameError;
    fn from_str(s: &str) -> Result<Self, FrameError> {
        let bad = || FrameError::ShardSyntax {
            text: s.to_string(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// The frames a job renders, already checked against the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameSet {
    /// The first frame.
    pub first: u64,
    /// Frames between two of the set (the shard count).
    pub step: u64,
    /// Frames in the set.
    pub count: u64,
}

impl FrameSet {
    /// Frames of `range` (default: all) in shard `shard` (default: all) of a scene with
    /// `total` frames.
    pub fn new(
        range: Option<FrameRange>,
        shard: Option<Shard>,
        total: u64,
    ) -> Result<FrameSet, FrameError> {
        let r = range.unwrap_or(FrameRange {
            start: 0,
            end: None,
        });
        let (start, end) =
            r.within(total, || format!("{}..{}", r.start, r.end.unwrap_or(total)))?;
        let sh = shard.unwrap_or(Shard { index: 1, count: 1 });
        let first = start + (sh.index - 1);
        let count = if first >= end {
            0
        } else {
            (end - first).div_ceil(sh.count)
        };
        if count > MAX_FRAMES {
            return Err(FrameError::TooMany { count });
        }
        Ok(FrameSet {
            first,
            step: sh.count,
            count,
        })
    }

    /// The `j`-th frame of the set.
    #[must_use]
    pub fn frame(&self, j: u64) -> u64 {
        self.first + j * self.step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges_parse_like_rust_ranges() {
        let r = |s: &str| s.parse::<FrameRange>();
        assert_eq!(
            r("2..5"),
            Ok(FrameRange {
                start: 2,
                end: Some(5)
            })
        );
        assert_eq!(
            r("2..=5"),
            Ok(FrameRange {
                start: 2,
                end: Some(6)
            })
        );
        assert_eq!(
            r("7"),
            Ok(FrameRange {
                start: 7,
                end: Some(8)
            })
        );
        assert_eq!(
            r("3.."),
            Ok(FrameRange {
                start: 3,
                end: None
            })
        );
        assert_eq!(
            r("..4"),
            Ok(FrameRange {
                start: 0,
                end: Some(4)
            })
        );
        for bad in ["5..5", "5..2", "a..b", "", "1..=x", "-1..3"] {
            assert!(r(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shards_partition_the_range_exactly() {
        for total in [1u64, 7, 24, 25] {
            for n in 1..=5u64 {
                let mut seen = vec![0u32; total as usize];
                for i in 1..=n {
                    let s = FrameSet::new(None, Some(Shard { index: i, count: n }), total).unwrap();
                    for j in 0..s.count {
                        seen[s.frame(j) as usize] += 1;
                    }
                }
                assert!(
                    seen.iter().all(|&c| c == 1),
                    "total {total}, {n} shards: {seen:?}"
                );
            }
        }
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        // A range past the scene's end is refused, not clamped.
        assert!(FrameSet::new(
            Some(FrameRange {
                start: 0,
                end: Some(30)
            }),
            None,
            24
        )
        .is_err());
    }

    #[test]
    fn frame_lists_merge_sort_and_stay_in_range() {
        let list = |s: &str| parse_frame_list(s, 24);
        assert_eq!(list("12,0,3..5").unwrap(), vec![0, 3, 4, 12]);
        assert_eq!(list("20..").unwrap(), vec![20, 21, 22, 23]);
        assert_eq!(list("1..=2, 2").unwrap(), vec![1, 2]);
        assert!(list("24").unwrap_err().to_string().contains("24 frames"));
        assert!(list("3..30").is_err());
        assert!(matches!(list(","), Err(FrameError::NoFrame { .. })));
        assert!(matches!(list("x"), Err(FrameError::RangeSyntax { .. })));
        assert!(matches!(
            parse_frame_list("0..200000", 1_000_000),
            Err(FrameError::TooManyToCheck { count: 200_000, .. })
        ));
    }
}
