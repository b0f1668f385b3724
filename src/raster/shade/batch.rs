//! The batch of edge-pixel shading requests of a tile.

use glam::Vec3;

use super::kernel::{shade_lanes, shade_lanes2, shade_lanes4};
use super::{Lanes, Shading, Surface};
use crate::raster::draw::DrawList;
use crate::raster::material::{AttributeLanes, Material};
use crate::simd::{Isa, LANES};

/// Pending shading requests of one tile: for each lane the target pixel (index into the
/// tile's accumulator), its weight (share of the pixel's samples), and the surface.
/// Up to [`SETS`] sets of [`LANES`], shaded side by side when full: [`Isa::GROUP`] sets,
/// four where the shading register holds two sets ([`shade_lanes4`], two 512-bit
/// registers), else two ([`shade_lanes2`]).
///
/// A surface whose material reads attributes (textures, vertex colours) can be queued
/// before its albedo and emission are known ([`Batch::push_textured`]): its attributes wait
/// in the batch, and [`Batch::flush`] computes the albedo and emission of all such lanes of
/// one material in a set side by side ([`Material::base_and_emit_lanes`], the run path's
/// lanes), instead of one point at a time.
pub(in crate::raster) struct Batch {
    n: usize,
    target: [usize; SETS * LANES],
    weight: [f32; SETS * LANES],
    pub(super) lanes: [Lanes; SETS],
    /// Bit `i`: lane `i` (of both sets, in order) waits for its albedo and emission, from
    /// material `material[i]` at its set's attributes.
    textured: u32,
    material: [u32; SETS * LANES],
    attributes: [AttributeLanes<LANES>; SETS],
}

/// Sets of lanes in a [`Batch`].
pub(super) const SETS: usize = 4;

// A full batch of any instruction set fits its sets.
const _: () = assert!(<crate::simd::Portable as Isa>::GROUP <= SETS);
#[cfg(target_arch = "x86_64")]
const _: () = assert!(
    <crate::simd::Avx2 as Isa>::GROUP <= SETS && <crate::simd::Avx512 as Isa>::GROUP <= SETS
);

impl Batch {
    pub(in crate::raster) fn new() -> Batch {
        Batch {
            n: 0,
            target: [0; SETS * LANES],
            weight: [0.0; SETS * LANES],
            lanes: [Lanes::new(); SETS],
            textured: 0,
            material: [0; SETS * LANES],
            attributes: [AttributeLanes::ZERO; SETS],
        }
    }

    /// Whether every lane of `group` sets ([`Isa::GROUP`]) is taken: [`flush`](Batch::flush)
    /// before the next push.
    #[inline]
    pub(in crate::raster) fn is_full(&self, group: usize) -> bool {
        self.n == group * LANES
    }

    /// Queues `s`, whose colour times `weight` is to be added to pixel `target` of the
    /// accumulator.
    #[inline]
    pub(in crate::raster) fn push(&mut self, s: &Surface, target: usize, weight: f32) {
        let terms = [s.kd, s.ks, s.km, s.shininess];
        let (k, i) = self.place(s.position, s.normal, terms, s.spec_cosine, s.unlit);
        let l = &mut self.lanes[k];
        for c in 0..3 {
            l.albedo[c][i] = s.albedo[c];
            l.emit[c][i] = s.emit[c];
        }
        self.target[self.n] = target;
        self.weight[self.n] = weight;
        self.n += 1;
    }

    /// Writes the next lane's position, normal and material terms: its set and its lane
    /// there.
    #[inline(always)]
    fn place(
        &mut self,
        position: Vec3,
        normal: Vec3,
        terms: [f32; 4],
        spec_cosine: bool,
        unlit: bool,
    ) -> (usize, usize) {
        let (k, i) = (self.n / LANES, self.n % LANES);
        let l = &mut self.lanes[k];
        for c in 0..3 {
            l.p[c][i] = position[c];
            l.nrm[c][i] = normal[c];
        }
        l.set_lane_terms(i, terms, spec_cosine, unlit);
        (k, i)
    }

    /// Queues the surface of material `m` (number `material` in the draw list) at
    /// `position` with `normal` and attributes `a` (of the UV sets `sets`, `m`'s
    /// [`Material::uv_sets`]), whose albedo and emission ([`Material::base_and_emit`]) are
    /// computed at the flush; as [`Batch::push`] of that surface otherwise.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::raster) fn push_textured(
        &mut self,
        position: Vec3,
        normal: Vec3,
        m: &Material,
        material: u32,
        a: &AttributeLanes<1>,
        sets: u8,
        target: usize,
        weight: f32,
    ) {
        let terms = [m.kd, m.ks, m.km, m.shininess];
        let (k, i) = self.place(position, normal, terms, m.spec_cosine, m.unlit);
        self.attributes[k].copy_used(i, a, 0, sets, m.vertex_color);
        self.material[self.n] = material;
        self.textured |= 1 << self.n;
        self.target[self.n] = target;
        self.weight[self.n] = weight;
        self.n += 1;
    }

    /// The albedo and emission of the lanes that [`Batch::push_textured`] queued: per set,
    /// per material among them (nearly always one), its lanes side by side, gathered to the
    /// front when other lanes are in between.
    #[inline(always)]
    fn texture<I: Isa>(&mut self, isa: I, draw: &DrawList) {
        for set in 0..SETS {
            let n = self.n.saturating_sub(set * LANES).min(LANES);
            let mut left = (self.textured >> (set * LANES)) & ((1u32 << LANES) - 1);
            let material = &self.material[set * LANES..][..LANES];
            while left != 0 {
                let id = material[left.trailing_zeros() as usize];
                let m = &draw.materials[id as usize];
                let mut same = 0u32;
                for i in 0..LANES {
                    same |= u32::from(material[i] == id) << i;
                }
                same &= left;
                left &= !same;
                // Lanes 0 … n−1 all of this material: in place, the albedo and emission
                // written straight into the set's lanes (those past n are not shaded);
                // else gathered to the front, and the results scattered back.
                let lanes = &mut self.lanes[set];
                if same == (1u32 << n) - 1 {
                    let (albedo, emit) = (&mut lanes.albedo, &mut lanes.emit);
                    m.base_and_emit_lanes(
                        isa,
                        &self.attributes[set],
                        &draw.textures,
                        n,
                        albedo,
                        emit,
                    );
                    continue;
                }
                let mut from: [usize; LANES] = [0; LANES];
                let mut gathered = AttributeLanes::ZERO;
                let mut k = 0;
                let mut bits = same;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    gathered.copy_lane(k, &self.attributes[set], i);
                    from[k] = i;
                    k += 1;
                }
                let (mut albedo, mut emit) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
                m.base_and_emit_lanes(isa, &gathered, &draw.textures, k, &mut albedo, &mut emit);
                for (j, &i) in from[..k].iter().enumerate() {
                    for c in 0..3 {
                        lanes.albedo[c][i] = albedo[c][j];
                        lanes.emit[c][i] = emit[c][j];
                    }
                }
            }
        }
        self.textured = 0;
    }

    /// Shades the queued lanes ([`shade_lanes`], [`shade_lanes2`] past the first [`LANES`],
    /// [`shade_lanes4`] past the first two sets where the group is four) and adds
    /// `weight · colour` to their pixels in `acc`. Inlined into the tile loop, so that each
    /// instruction set's instance shades with its registers. Lanes queued by
    /// [`Batch::push_textured`] get their albedo and emission first, from `draw`'s materials
    /// and textures.
    #[inline(always)]
    pub(in crate::raster) fn flush<I: Isa>(
        &mut self,
        isa: I,
        sh: &Shading,
        acc: &mut [[f32; 3]],
        draw: &DrawList,
    ) {
        if self.n == 0 {
            return;
        }
        if self.textured != 0 {
            self.texture(isa, draw);
        }
        debug_assert!(
            self.n <= I::GROUP * LANES,
            "a batch of {} sets holds {} lanes",
            I::GROUP,
            self.n
        );
        let none = [[0.0; LANES]; 3];
        let cols = if self.n > 2 * LANES {
            let used = std::array::from_fn(|k| self.n.saturating_sub(k * LANES).min(LANES));
            shade_lanes4(isa, self.lanes.each_ref(), used, sh)
        } else if self.n > LANES {
            let [a, b] = shade_lanes2(
                isa,
                [&self.lanes[0], &self.lanes[1]],
                [LANES, self.n - LANES],
                sh,
            );
            [a, b, none, none]
        } else {
            [
                shade_lanes(isa, &self.lanes[0], self.n, sh),
                none,
                none,
                none,
            ]
        };
        for i in 0..self.n {
            let (col, j) = (&cols[i / LANES], i % LANES);
            let t = &mut acc[self.target[i]];
            for c in 0..3 {
                t[c] += col[c][j] * self.weight[i];
            }
        }
        self.n = 0;
    }
}
