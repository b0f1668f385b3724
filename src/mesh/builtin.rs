//! The built-in meshes: one table of names, parameters, limits and defaults, read by the
//! scene loader (which names and values it accepts) and by [`Mesh::builtin`] (what it draws).

use super::Mesh;
use crate::limits::MAX_TESSELLATION;

/// Built-in meshes and their tessellation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuiltinMesh {
    /// Side 1, flat faces.
    Cube,
    /// Radius 0.5, UV sphere (W1 uses 32 segments × 16 rings), smooth normals.
    Sphere {
        /// Divisions around the y axis.
        segments: u32,
        /// Divisions from pole to pole.
        rings: u32,
    },
    /// 1 × 1 in the xz plane, normal +y.
    Plane,
    /// Radius 0.5, height 1 along y.
    Cylinder {
        /// Divisions around the y axis.
        segments: u32,
    },
    /// Base radius 0.5 at y = −0.5, apex at y = +0.5.
    Cone {
        /// Divisions around the y axis.
        segments: u32,
    },
    /// In the xz plane: ring radius `major`, tube radius `minor`.
    Torus {
        /// Ring radius.
        major: f32,
        /// Tube radius.
        minor: f32,
        /// Divisions around the ring.
        segments: u32,
        /// Divisions around the tube.
        rings: u32,
    },
    /// Three arrows along +x (red), +y (green), +z (blue), length 1.
    Axes,
}

/// What values a mesh-table parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamKind {
    /// A whole number from `min` to [`MAX_TESSELLATION`].
    Count {
        /// The smallest value allowed.
        min: u32,
    },
    /// A number above 0.
    Radius,
}

/// One parameter of a shape's mesh table (`{ shape = "torus", rings = 12 }`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// The table key.
    pub key: &'static str,
    /// What values it takes.
    pub kind: ParamKind,
    /// The value when the key is absent (and for the bare name, `mesh = "torus"`).
    pub default: f64,
}

impl Param {
    /// Whether `x` is allowed.
    #[must_use]
    pub fn allows(&self, x: f64) -> bool {
        match self.kind {
            ParamKind::Count { min } => {
                x.fract() == 0.0 && (f64::from(min)..=f64::from(MAX_TESSELLATION)).contains(&x)
            }
            ParamKind::Radius => x > 0.0,
        }
    }
}

/// A built-in shape: its name in scenes, its parameters, and how they make a [`BuiltinMesh`].
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    /// The name in scenes: `mesh = "torus"`, `{ shape = "torus" }`.
    pub name: &'static str,
    /// The table keys it takes, in the order [`Shape::make`] reads them.
    pub params: &'static [Param],
    /// Builds the mesh from one value per parameter, in `params` order.
    make: fn(&[f64]) -> BuiltinMesh,
}

const fn count(key: &'static str, min: u32, default: u32) -> Param {
    Param {
        key,
        kind: ParamKind::Count { min },
        default: default as f64,
    }
}

const fn radius(key: &'static str, default: f64) -> Param {
    Param {
        key,
        kind: ParamKind::Radius,
        default,
    }
}

/// Every built-in shape, in the order the docs and error messages list them.
///
/// A torus needs at least 3 rings around its tube (2 would be flat); a sphere's 2 rings are
/// the two poles' caps meeting at the equator.
pub const SHAPES: &[Shape] = &[
    Shape {
        name: "cube",
        params: &[],
        make: |_| BuiltinMesh::Cube,
    },
    Shape {
        name: "sphere",
        params: &[count("segments", 3, 32), count("rings", 2, 16)],
        make: |v| BuiltinMesh::Sphere {
            segments: v[0] as u32,
            rings: v[1] as u32,
        },
    },
    Shape {
        name: "plane",
        params: &[],
        make: |_| BuiltinMesh::Plane,
    },
    Shape {
        name: "cylinder",
        params: &[count("segments", 3, 32)],
        make: |v| BuiltinMesh::Cylinder {
            segments: v[0] as u32,
        },
    },
    Shape {
        name: "cone",
        params: &[count("segments", 3, 32)],
        make: |v| BuiltinMesh::Cone {
            segments: v[0] as u32,
        },
    },
    Shape {
        name: "torus",
        params: &[
            count("segments", 3, 48),
            count("rings", 3, 24),
            radius("major", 0.35),
            radius("minor", 0.15),
        ],
        make: |v| BuiltinMesh::Torus {
            segments: v[0] as u32,
            rings: v[1] as u32,
            major: v[2] as f32,
            minor: v[3] as f32,
        },
    },
    Shape {
        name: "axes",
        params: &[],
        make: |_| BuiltinMesh::Axes,
    },
];

impl Shape {
    /// The shape called `name`.
    #[must_use]
    pub fn find(name: &str) -> Option<&'static Shape> {
        SHAPES.iter().find(|s| s.name == name)
    }

    /// The names of all shapes, comma-separated, for messages.
    #[must_use]
    pub fn names() -> String {
        SHAPES.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
    }

    /// The mesh with `values` (one per parameter, in `params` order, each
    /// [allowed](Param::allows)).
    #[must_use]
    pub fn make(&self, values: &[f64]) -> BuiltinMesh {
        assert_eq!(values.len(), self.params.len(), "one value per parameter");
        (self.make)(values)
    }

    /// The mesh with every parameter at its default.
    #[must_use]
    pub fn default_mesh(&self) -> BuiltinMesh {
        let values: Vec<f64> = self.params.iter().map(|p| p.default).collect();
        self.make(&values)
    }
}

impl Mesh {
    /// The built-in mesh `b`.
    #[must_use]
    pub fn builtin(b: BuiltinMesh) -> Mesh {
        match b {
            BuiltinMesh::Cube => Mesh::cube(),
            BuiltinMesh::Sphere { segments, rings } => Mesh::sphere(segments, rings),
            BuiltinMesh::Plane => Mesh::plane(),
            BuiltinMesh::Cylinder { segments } => Mesh::cylinder(segments),
            BuiltinMesh::Cone { segments } => Mesh::cone(segments),
            BuiltinMesh::Torus {
                major,
                minor,
                segments,
                rings,
            } => Mesh::torus(major, minor, segments, rings),
            BuiltinMesh::Axes => Mesh::axes(),
        }
    }
}
