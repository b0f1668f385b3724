//! Local transforms as translation, rotation, scale, and matrices split into them.

use glam::{DMat3, DMat4, DQuat, DVec3};

/// A local transform at one time: translation, rotation, scale, or a matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trs {
    /// Translation.
    pub t: DVec3,
    /// Rotation (unit).
    pub r: DQuat,
    /// Scale.
    pub s: DVec3,
}

impl Trs {
    #[must_use]
    /// `T · R · S`.
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_scale_rotation_translation(self.s, self.r, self.t)
    }
}

/// `M = T·R·S` split into translation, rotation and scale: `s_i = |column i|`, with `s_x`
/// negated when the determinant is negative; the rotation is that of the columns divided by
/// their scales (exact when `M` has no shear). A zero column keeps the rotation of the
/// others (the identity when fewer than two remain).
#[must_use]
pub fn decompose(m: &DMat4) -> Trs {
    let t = m.w_axis.truncate();
    let cols = [
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    ];
    let mut s = DVec3::new(cols[0].length(), cols[1].length(), cols[2].length());
    let det = DMat3::from_cols(cols[0], cols[1], cols[2]).determinant();
    if det < 0.0 {
        s.x = -s.x;
    }
    let tiny = 1e-300;
    let unit = |c: DVec3, l: f64| if l.abs() > tiny { Some(c / l) } else { None };
    let (x, y, z) = (unit(cols[0], s.x), unit(cols[1], s.y), unit(cols[2], s.z));
    let r = match (x, y, z) {
        (Some(x), Some(y), Some(z)) => DQuat::from_mat3(&DMat3::from_cols(x, y, z)),
        (None, Some(y), Some(z)) => DQuat::from_mat3(&DMat3::from_cols(y.cross(z), y, z)),
        (Some(x), None, Some(z)) => DQuat::from_mat3(&DMat3::from_cols(x, z.cross(x), z)),
        (Some(x), Some(y), None) => DQuat::from_mat3(&DMat3::from_cols(x, y, x.cross(y))),
        _ => DQuat::IDENTITY,
    };
    Trs {
        t,
        r: r.normalize(),
        s,
    }
}
