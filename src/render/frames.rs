//! Frame lists as render farms and CI systems write them, and the part of a list one job
//! renders (`--shard I/N`, interleaved or contiguous).
//!
//! A list is comma-separated items; each item is one of
//!
//! | item | frames | written by |
//! | --- | --- | --- |
//! | `7` | 7 | everyone |
//! | `1-10` | 1, 2, …, 10 (both ends included) | Blender `-s/-e`, Flamenco chunks, Deadline, OpenJD |
//! | `1-20:2` | 1, 3, …, 19 (every 2nd, from the start) | OpenJD `RANGE_EXPR` |
//! | `1-20x2` | 1, 3, …, 19 | OpenCue |
//! | `A..B` | A, …, B−1 (B excluded) | flipbook's Rust-style ranges |
//! | `A..=B` | A, …, B | flipbook |
//! | `A..`, `..B`, `..=B` | to the last frame, from frame 0 | flipbook |
//!
//! A step may follow any range (`0..24:3`). The frames of the list are the union of its
//! items: overlaps are merged and the result is sorted. A frame at or past the scene's frame
//! count is an error, or, with `clamp`, dropped (OpenCue-style chunking hands the last chunk a
//! range that runs past the end).

use std::fmt;

use crate::limits::MAX_FRAMES as MAX_LIST_FRAMES;

/// A bad frame list or shard.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// An item that is no frame or range.
    #[error("--frames `{list}`: `{token}` is not a frame or range: use N, A-B (both included), A-B:STEP, A-BxSTEP, A..B (B excluded) or A..=B, separated by commas, e.g. 1-3,5,7-20:2")]
    Token {
        /// The whole list.
        list: String,
        /// The item.
        token: String,
    },
    /// A range whose end comes before its start.
    #[error("--frames `{list}`: `{token}` is empty: the end comes before the start")]
    Empty {
        /// The whole list.
        list: String,
        /// The item.
        token: String,
    },
    /// A step of 0.
    #[error("--frames `{list}`: `{token}` has step 0: a step is 1 or more")]
    ZeroStep {
        /// The whole list.
        list: String,
        /// The item.
        token: String,
    },
    /// A list of nothing but commas and spaces.
    #[error("--frames `{list}` names no frame: give at least one frame or range, e.g. 0-23")]
    Nothing {
        /// The whole list.
        list: String,
    },
    /// An item reaching past the scene's last frame (without clamping).
    #[error("--frames `{list}`: `{token}` reaches frame {frame}, but the scene has {total} frames (0 to {last}); shorten the range or pass --clamp to drop the frames past the end", last = total.saturating_sub(1))]
    PastEnd {
        /// The whole list.
        list: String,
        /// The item.
        token: String,
        /// The farthest frame it names.
        frame: u64,
        /// Frames in the scene.
        total: u64,
    },
    /// More frames than [`crate::limits::MAX_FRAMES`].
    #[error(
        "--frames `{list}` names {count} frames: more than {MAX_LIST_FRAMES}; pick a shorter range"
    )]
    TooMany {
        /// The whole list.
        list: String,
        /// Frames named (at least).
        count: u64,
    },
    /// A clamped list with no frame left.
    #[error("--frames `{list}` with --clamp keeps no frame: the scene has {total} frames (0 to {last})", last = total.saturating_sub(1))]
    NothingLeft {
        /// The whole list.
        list: String,
        /// Frames in the scene.
        total: u64,
    },
}

/// One item of a list: `start, start + step, …` up to `end` (inclusive), where `None` means
/// the scene's last frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameItem {
    /// The first frame.
    pub start: u64,
    /// Inclusive end; `None` = to the last frame.
    pub end: Option<u64>,
    /// Distance between two frames of the item (1 = every frame).
    pub step: u64,
}

/// A parsed frame list (not yet checked against a scene).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameList {
    text: String,
    items: Vec<(String, FrameItem)>,
}

impl fmt::Display for FrameList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::str::FromStr for FrameList {
    type Err = FrameError;
    fn from_str(s: &str) -> Result<Self, FrameError> {
        let list = s.trim().to_string();
        let mut items = Vec::new();
        for token in list.split(',').map(str::trim) {
            if token.is_empty() {
                continue;
            }
            let item = parse_item(token).map_err(|kind| kind.into_error(&list, token))?;
            items.push((token.to_string(), item));
        }
        if items.is_empty() {
            return Err(FrameError::Nothing { list });
        }
        Ok(FrameList { text: list, items })
    }
}

enum ItemError {
    Token,
    Empty,
    ZeroStep,
}

impl ItemError {
    fn into_error(self, list: &str, token: &str) -> FrameError {
        let (list, token) = (list.to_string(), token.to_string());
        match self {
            ItemError::Token => FrameError::Token { list, token },
            ItemError::Empty => FrameError::Empty { list, token },
            ItemError::ZeroStep => FrameError::ZeroStep { list, token },
        }
    }
}

fn number(t: &str) -> Result<u64, ItemError> {
    let t = t.trim();
    if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
        return Err(ItemError::Token);
    }
    t.parse().map_err(|_| ItemError::Token)
}

fn parse_item(token: &str) -> Result<FrameItem, ItemError> {
    // The step: `:S` (OpenJD) or `xS` (OpenCue) after a range.
    let (range, step) = match token.rsplit_once([':', 'x']) {
        Some((r, s)) => (r, Some(number(s)?)),
        None => (token, None),
    };
    if step == Some(0) {
        return Err(ItemError::ZeroStep);
    }
    let (start, end) = if let Some((a, b)) = range.split_once("..") {
        let start = if a.trim().is_empty() { 0 } else { number(a)? };
        let end = if let Some(b) = b.strip_prefix('=') {
            Some(number(b)?)
        } else if b.trim().is_empty() {
            None
        } else {
            let b = number(b)?;
            if b <= start {
                return Err(ItemError::Empty);
            }
            Some(b - 1)
        };
        (start, end)
    } else if let Some((a, b)) = range.split_once('-') {
        (number(a)?, Some(number(b)?))
    } else {
        if step.is_some() {
            return Err(ItemError::Token);
        }
        let a = number(range)?;
        (a, Some(a))
    };
    if end.is_some_and(|e| e < start) {
        return Err(ItemError::Empty);
    }
    Ok(FrameItem {
        start,
        end,
        step: step.unwrap_or(1),
    })
}

impl FrameList {
    /// Every frame of the scene (`0..`).
    #[must_use]
    pub fn all() -> FrameList {
        FrameList {
            text: "0..".to_string(),
            items: vec![(
                "0..".to_string(),
                FrameItem {
                    start: 0,
                    end: None,
                    step: 1,
                },
            )],
        }
    }

    /// The items as parsed, each with its text.
    #[must_use]
    pub fn items(&self) -> &[(String, FrameItem)] {
        &self.items
    }

    /// The frames of the list in a scene of `total` frames: sorted, each once.
    pub fn resolve(&self, total: u64, clamp: bool) -> Result<Vec<u64>, FrameError> {
        let list = || self.text.clone();
        let last = total.checked_sub(1);
        let mut count = 0u64;
        let mut runs = Vec::with_capacity(self.items.len());
        for (token, item) in &self.items {
            let Some(l) = last else {
                return Err(FrameError::NothingLeft {
                    list: list(),
                    total,
                });
            };
            let wanted = item.end.unwrap_or(l);
            let end = if item.start > l || wanted > l {
                if !clamp {
                    return Err(FrameError::PastEnd {
                        list: list(),
                        token: token.clone(),
                        frame: wanted.max(item.start),
                        total,
                    });
                }
                if item.start > l {
                    continue;
                }
                l
            } else {
                wanted
            };
            let n = (end - item.start) / item.step + 1;
            count = count.saturating_add(n);
            if count > MAX_LIST_FRAMES {
                return Err(FrameError::TooMany {
                    list: list(),
                    count,
                });
            }
            runs.push((item.start, end, item.step));
        }
        let mut frames: Vec<u64> = Vec::with_capacity(count as usize);
        for (start, end, step) in runs {
            frames.extend((start..=end).step_by(step as usize));
        }
        frames.sort_unstable();
        frames.dedup();
        if frames.is_empty() {
            return Err(FrameError::NothingLeft {
                list: list(),
                total,
            });
        }
        Ok(frames)
    }
}

/// Part `index` (1-based) of `count` of a job: `--shard I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardPart {
    /// 1-based.
    pub index: u64,
    /// How many parts.
    pub count: u64,
}

/// How a list is split among shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShardLayout {
    /// Shard I takes the list's frames at positions I−1, I−1+N, …: every shard gets early
    /// and late frames, so shards of a scene that gets heavier take about the same time.
    #[default]
    Interleaved,
    /// Shard I takes one contiguous run of the list; run lengths differ by at most one, the
    /// longer runs first. For encode-each-chunk-then-concatenate pipelines.
    Contiguous,
}

impl ShardPart {
    /// The frames of `frames` (the whole job's list, sorted) that this shard renders.
    #[must_use]
    pub fn select(&self, frames: &[u64], layout: ShardLayout) -> Vec<u64> {
        let n = self.count as usize;
        let i = (self.index - 1) as usize;
        match layout {
            ShardLayout::Interleaved => frames.iter().skip(i).step_by(n).copied().collect(),
            ShardLayout::Contiguous => {
                let (base, extra) = (frames.len() / n, frames.len() % n);
                let start = i * base + i.min(extra);
                let len = base + usize::from(i < extra);
                frames[start..start + len].to_vec()
            }
        }
    }
}

#[cfg(test)]
#[path = "frames_tests.rs"]
mod tests;
