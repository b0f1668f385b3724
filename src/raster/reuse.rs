//! A frame's large buffers, kept by the thread that rendered it for its next frame.
//!
//! A 1280×720 frame allocates a few megabytes: its draw list, its triangle set-ups, its tile
//! bins and its pixels. Allocated afresh, every frame pays for the kernel's zeroed pages
//! (a page fault every 4 KiB) and for `calloc`'s clearing. Kept, the next frame on the same
//! thread finds them with their capacity: [`take`] lends a thread's buffers and [`keep`]
//! gives them back, emptied. A thread keeps at most one set (memory stays one frame per
//! thread, whatever the number of frames), and contents never carry over: every buffer is
//! cleared before it is kept (the tile bins when they are taken, [`bins`]), except the
//! pixels, which a frame overwrites whole (each tile is either filled with the background
//! or resolved, and tiles cover the image).

use std::cell::Cell;

use super::draw::{Triangle, Vertex};
use super::setup::{Projected, Setup};

/// The buffers of one frame, with their capacity.
#[derive(Default)]
pub(super) struct Scratch {
    pub(super) vertices: Vec<Vertex>,
    pub(super) triangles: Vec<Triangle>,
    pub(super) setups: Vec<Setup>,
    pub(super) proj: Vec<Projected>,
    /// Per tile: bins of opaque and of blended triangles.
    pub(super) bins: Vec<Vec<u32>>,
    pub(super) blend_bins: Vec<Vec<u32>>,
    /// The last frame's pixels (not cleared: see the module docs).
    pub(super) pixels: Vec<u8>,
}

thread_local! {
    static SCRATCH: Cell<Option<Box<Scratch>>> = const { Cell::new(None) };
}

/// Runs `f` on this thread's buffers (empty ones if it has none). A nested call (a frame
/// rendered while another waits on the same thread) sees empty buffers, and the set kept
/// last wins.
pub(super) fn with<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    let mut s = SCRATCH.take().unwrap_or_default();
    let r = f(&mut s);
    SCRATCH.set(Some(s));
    r
}

/// `v`, emptied, to keep (its capacity is what is kept).
pub(super) fn emptied<T>(mut v: Vec<T>) -> Vec<T> {
    v.clear();
    v
}

/// Tile bins for `tiles` tiles, from `bins` (each emptied, their capacity kept).
pub(super) fn bins(mut bins: Vec<Vec<u32>>, tiles: usize) -> Vec<Vec<u32>> {
    bins.truncate(tiles);
    for b in &mut bins {
        b.clear();
    }
    bins.resize_with(tiles, Vec::new);
    bins
}

/// A pixel buffer of `len` bytes: this thread's last frame's if it has that size (its
/// contents are stale and must all be overwritten), else a new one.
pub(super) fn pixels(len: usize) -> Vec<u8> {
    let kept = with(|s| std::mem::take(&mut s.pixels));
    if kept.len() == len {
        kept
    } else {
        vec![0u8; len]
    }
}

/// The triangle and vertex buffers for a draw list, with room for `vertices` and
/// `triangles` (see [`super::DrawList::reusing`]).
pub(super) fn take(vertices: usize, triangles: usize) -> (Vec<Vertex>, Vec<Triangle>) {
    let (mut v, mut t) = with(|s| {
        (
            std::mem::take(&mut s.vertices),
            std::mem::take(&mut s.triangles),
        )
    });
    v.reserve(vertices);
    t.reserve(triangles);
    (v, t)
}

/// Keeps a draw list's vertex and triangle buffers for this thread's next frame.
pub(super) fn keep(vertices: Vec<Vertex>, triangles: Vec<Triangle>) {
    with(|s| {
        s.vertices = emptied(vertices);
        s.triangles = emptied(triangles);
    });
}
