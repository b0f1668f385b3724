//! Checking keys: times, translations, the rotation forms and Bezier controls, then the
//! channels (`Channel::new`), with each channel error mapped back to the key it is about.

use std::ops::Range;

use glam::{DMat3, DQuat, DVec3};
use toml::Spanned;

use super::load::{Loader, Result};
use super::raw;
use crate::anim::Animation;
use crate::diag::SourceError;
use crate::limits::MAX_TIME;
use crate::spline::{Channel, ChannelError, Ends, Interpolation, Key};

/// What the keys of one owner (an object or the camera) may use.
pub(super) struct KeyContext<'c> {
    /// The camera's keys: `fov` allowed, arcball drags refused.
    pub camera: bool,
    /// For objects: the frame arcball drags are expressed in.
    pub arcball: Option<ArcballFrame<'c>>,
}

/// What an arcball key needs: the render size in pixels, the camera's animation (its world
/// rotation at the key's time) and the parent's world rotation at a time.
pub(super) struct ArcballFrame<'c> {
    /// `[render]` width and height.
    pub size: (f64, f64),
    /// The camera (the eye's world pose).
    pub eye: &'c Animation,
    /// `R_parent(t)`; the identity without a parent.
    pub parent: &'c dyn Fn(f64) -> DQuat,
}

impl Loader<'_> {
    /// Both channels of an object or the camera from its keys. `ctx` says what the keys may
    /// use: `fov` (the camera) and arcball drags (objects, with the frame they need).
    pub(super) fn animation(
        &self,
        owner: &str,
        interpolation: Option<Spanned<Interpolation>>,
        ends: Option<Spanned<Ends>>,
        keys: &[Spanned<raw::Key>],
        ctx: &KeyContext,
    ) -> Result<Animation> {
        let mode = interpolation
            .as_ref()
            .map_or_else(Interpolation::default, |v| *v.get_ref());
        let end_rule = ends.as_ref().map_or_else(Ends::default, |v| *v.get_ref());
        let mode_name = mode.name();
        // Per channel: the keys, and for each the index in `keys` and the value's span.
        let mut tk: Vec<Key<DVec3>> = Vec::new();
        let mut tk_src: Vec<(usize, Range<usize>)> = Vec::new();
        let mut rk: Vec<Key<DQuat>> = Vec::new();
        let mut rk_src: Vec<(usize, Range<usize>)> = Vec::new();
        let mut sk: Vec<Key<DVec3>> = Vec::new();
        let mut sk_src: Vec<(usize, Range<usize>)> = Vec::new();
        for (i, key) in keys.iter().enumerate() {
            let k = key.get_ref();
            let t = self.number(
                &k.t,
                "t",
                |x| x.abs() <= MAX_TIME,
                "at most 1e9 seconds in size",
            )?;
            if let (Some(f), false) = (&k.fov, ctx.camera) {
                return Err(self.err(
                    f.span(),
                    format!("{owner}: `fov` is a camera key"),
                    "only [camera] keys set the field of view: remove `fov`",
                ));
            }
            if k.translation.is_none()
                && k.rotation.is_none()
                && k.scale.is_none()
                && k.fov.is_none()
            {
                return Err(self.err(
                    key.span(),
                    format!("{owner}: keys[{i}] sets neither translation, rotation nor scale"),
                    if ctx.camera {
                        "a camera key sets translation = [x, y, z], rotation = { … }, fov = degrees, or several"
                    } else {
                        "a key sets translation = [x, y, z], rotation = { … }, scale = [x, y, z] (or a number), or several of them"
                    },
                ));
            }
            if let Some(s) = &k.scale {
                let [x, y, z] = s.get_ref().0;
                let v = self.vec3(&Spanned::new(s.span(), raw::V3([x, y, z])), "scale")?;
                sk.push(Key {
                    t,
                    value: v,
                    inn: None,
                    out: None,
                });
                sk_src.push((i, s.span()));
            }
            for (which, c) in [("in", &k.inn), ("out", &k.out)] {
                if let Some(c) = c {
                    if mode != Interpolation::Bezier {
                        return Err(self.err(
                            c.span(),
                            format!(
                                "`{which}` controls are used only by interpolation = \"bezier\", and {owner} uses \"{mode_name}\""
                            ),
                            format!("set interpolation = \"bezier\", or remove `{which}`"),
                        ));
                    }
                    let c = c.get_ref();
                    if let (Some(ct), None) = (&c.translation, &k.translation) {
                        return Err(self.err(
                            ct.span(),
                            format!("{owner}: keys[{i}] has `{which}.translation` but sets no translation"),
                            "a control belongs to a key's value: set the key's translation too, or remove the control",
                        ));
                    }
                    if let (Some(cr), None) = (&c.rotation, &k.rotation) {
                        return Err(self.err(
                            cr.span(),
                            format!("{owner}: keys[{i}] has `{which}.rotation` but sets no rotation"),
                            "a control belongs to a key's value: set the key's rotation too, or remove the control",
                        ));
                    }
                }
            }
            let position = k
                .translation
                .as_ref()
                .map(|v| self.vec3(v, "translation"))
                .transpose()?;
            if let Some(v) = &k.translation {
                let ctl = |c: Option<&raw::Controls>, what: &str| {
                    c.and_then(|c| c.translation.as_ref())
                        .map(|v| self.vec3(v, what))
                        .transpose()
                };
                tk.push(Key {
                    t,
                    value: position.unwrap_or_default(),
                    inn: ctl(k.inn.as_ref().map(Spanned::get_ref), "in.translation")?,
                    out: ctl(k.out.as_ref().map(Spanned::get_ref), "out.translation")?,
                });
                tk_src.push((i, v.span()));
            }
            if let Some(r) = &k.rotation {
                let ctl = |c: Option<&raw::Controls>| {
                    c.and_then(|c| c.rotation.as_ref())
                        .map(|r| self.rotation(r, position, owner, i))
                        .transpose()
                };
                let value = match &r.get_ref().0.arcball {
                    Some(a) => {
                        let prev = rk.last().map_or(DQuat::IDENTITY, |k| k.value);
                        self.arcball(a, ctx, t, prev, owner)?
                    }
                    None => self.rotation(r, position, owner, i)?,
                };
                rk.push(Key {
                    t,
                    value,
                    inn: ctl(k.inn.as_ref().map(Spanned::get_ref))?,
                    out: ctl(k.out.as_ref().map(Spanned::get_ref))?,
                });
                rk_src.push((i, r.span()));
            }
        }
        let ends_span = ends.as_ref().map(|e| e.span());
        let translation = Channel::new(tk, mode, end_rule).map_err(|e| {
            self.channel_error(
                e,
                owner,
                "translation",
                keys,
                &tk_src,
                ends_span.clone(),
                mode_name,
            )
        })?;
        let rotation = Channel::new(rk, mode, end_rule).map_err(|e| {
            self.channel_error(
                e,
                owner,
                "rotation",
                keys,
                &rk_src,
                ends_span.clone(),
                mode_name,
            )
        })?;
        let scale = Channel::new(sk, mode, end_rule).map_err(|e| {
            self.channel_error(
                e,
                owner,
                "scale",
                keys,
                &sk_src,
                ends_span.clone(),
                mode_name,
            )
        })?;
        Ok(Animation {
            translation,
            rotation,
            scale,
        })
    }

    /// The camera's `fov` channel (degrees, each key above 0 and below 180), interpolated in
    /// the camera's mode and ends like its other channels; `None` without `fov` keys.
    pub(super) fn fov_channel(
        &self,
        interpolation: Option<&Spanned<Interpolation>>,
        ends: Option<&Spanned<Ends>>,
        keys: &[Spanned<raw::Key>],
    ) -> Result<Option<Channel<f64>>> {
        let mode = interpolation.map_or_else(Interpolation::default, |v| *v.get_ref());
        let end_rule = ends.map_or_else(Ends::default, |v| *v.get_ref());
        let mut fk: Vec<Key<f64>> = Vec::new();
        let mut src: Vec<(usize, Range<usize>)> = Vec::new();
        for (i, key) in keys.iter().enumerate() {
            let k = key.get_ref();
            if let Some(f) = &k.fov {
                let deg = self.number(
                    f,
                    "fov",
                    |x| x > 0.0 && x < 180.0,
                    "above 0 and below 180 (degrees)",
                )?;
                fk.push(Key {
                    t: *k.t.get_ref(),
                    value: deg,
                    inn: None,
                    out: None,
                });
                src.push((i, f.span()));
            }
        }
        if fk.is_empty() {
            return Ok(None);
        }
        let ends_span = ends.map(|e| e.span());
        Channel::new(fk, mode, end_rule).map(Some).map_err(|e| {
            self.channel_error(e, "the camera", "fov", keys, &src, ends_span, mode.name())
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn channel_error(
        &self,
        e: ChannelError,
        owner: &str,
        channel: &str,
        keys: &[Spanned<raw::Key>],
        src: &[(usize, Range<usize>)],
        ends_span: Option<Range<usize>>,
        mode_name: &str,
    ) -> SourceError {
        let ends_at = || ends_span.clone().unwrap_or(0..0);
        match e {
            ChannelError::NotIncreasing { key, t, prev } => {
                let (i, _) = src[key];
                let (p, _) = src[key - 1];
                self.err(
                    keys[i].get_ref().t.span(),
                    format!(
                        "key times must increase: {owner} keys[{i}] has t = {t}, not after the previous {channel} key (keys[{p}], t = {prev})"
                    ),
                    "the keys of a channel need strictly increasing times: sort the keys by time, or remove the duplicate",
                )
            }
            ChannelError::NonFiniteTime { key } => {
                let (i, _) = src[key];
                self.err(
                    keys[i].get_ref().t.span(),
                    "key time must be a finite number",
                    "write t in seconds as a finite number",
                )
            }
            ChannelError::TooFewForPhantom { count } => self.err(
                ends_at(),
                format!(
                    "phantom ends need at least 4 keys per channel, and the {channel} channel of {owner} has {count}"
                ),
                "the first and last keys are only neighbours: add keys, or use ends = \"reflect\"",
            ),
            ChannelError::PhantomNeedsCubic => self.err(
                ends_at(),
                format!("phantom ends work only with catmull-rom and bezier, and {owner} uses \"{mode_name}\""),
                "use interpolation = \"catmull-rom\" or \"bezier\", or ends = \"reflect\"",
            ),
            ChannelError::CyclicNotClosed => {
                let (i, span) = src[src.len() - 1].clone();
                let (f, _) = src[0];
                self.err(
                    span,
                    format!(
                        "cyclic ends: the last {channel} key (keys[{i}]) of {owner} must equal the first (keys[{f}]) to close the loop"
                    ),
                    format!(
                        "repeat the first key's {channel} at the last key (within 1e-5; rotations up to sign), or use ends = \"reflect\""
                    ),
                )
            }
        }
    }

    /// A rotation in any of its forms → a unit quaternion. `position` is the key's
    /// translation (for `look_at`).
    fn rotation(
        &self,
        r: &Spanned<raw::Rotation>,
        position: Option<DVec3>,
        owner: &str,
        key: usize,
    ) -> Result<DQuat> {
        let f = &r.get_ref().0;
        const FORMS: &str = "a rotation is { w, x, y, z }, { axis = [x, y, z], degrees }, { look_at = [x, y, z], up = [x, y, z] }, { euler = [x, y, z], order = \"xyz\" } or, as an object key's value, { arcball = { from = [x, y], to = [x, y] } }";
        if let Some(a) = &f.arcball {
            return Err(self.err(
                a.span(),
                "an arcball drag is allowed only as the rotation of an object's key",
                "the camera's keys and in/out controls take the other rotation forms",
            ));
        }
        let quat = f.w.is_some() || f.x.is_some() || f.y.is_some() || f.z.is_some();
        let axis = f.axis.is_some() || f.degrees.is_some();
        let look = f.look_at.is_some() || f.up.is_some();
        let euler = f.euler.is_some() || f.order.is_some();
        let forms = [quat, axis, look, euler].iter().filter(|b| **b).count();
        if forms != 1 {
            let msg = if forms == 0 {
                "empty rotation table"
            } else {
                "this rotation mixes fields of different forms"
            };
            return Err(self.err(r.span(), msg, FORMS));
        }
        let missing = |what: &str, form: &str| {
            self.err(
                r.span(),
                format!("this rotation lacks `{what}`"),
                format!("the {form} form needs all of its fields; {FORMS}"),
            )
        };
        if quat {
            let mut c = [0.0; 4];
            for (slot, (v, name)) in
                c.iter_mut()
                    .zip([(&f.w, "w"), (&f.x, "x"), (&f.y, "y"), (&f.z, "z")])
            {
                // A missing component is 0: `{ w = 0, y = 1 }` is 180° about y.
                if let Some(v) = v {
                    *slot = self.finite(v, name)?;
                }
            }
            let q = DQuat::from_xyzw(c[1], c[2], c[3], c[0]);
            let len = q.length();
            if !(len > 1e-12 && len.is_finite()) {
                return Err(self.err(
                    r.span(),
                    "the zero quaternion is not a rotation",
                    "give a non-zero { w, x, y, z } (it is normalised on load); { w = 1, x = 0, y = 0, z = 0 } is no rotation",
                ));
            }
            return Ok(q / len);
        }
        if axis {
            let a = f
                .axis
                .as_ref()
                .ok_or_else(|| missing("axis", "{ axis, degrees }"))?;
            let d = f
                .degrees
                .as_ref()
                .ok_or_else(|| missing("degrees", "{ axis, degrees }"))?;
            let a = self.nonzero_dir(a, "axis")?;
            let deg = self.finite(d, "degrees")?;
            return Ok(DQuat::from_axis_angle(a, deg.to_radians()));
        }
        if look {
            let target = f
                .look_at
                .as_ref()
                .ok_or_else(|| missing("look_at", "{ look_at, up }"))?;
            let Some(eye) = position else {
                return Err(self.err(
                    r.span(),
                    format!("{owner}: keys[{key}] uses look_at but sets no translation"),
                    "look_at aims from the key's translation: add translation = [x, y, z] to this key",
                ));
            };
            let target_v = self.vec3(target, "look_at")?;
            let up = match &f.up {
                Some(u) => self.nonzero_dir(u, "up")?,
                None => DVec3::Y,
            };
            let dir = target_v - eye;
            if !dir.length().is_finite() || dir.length() <= 1e-9 {
                return Err(self.err(
                    target.span(),
                    "look_at target is at the key's translation: no direction to look",
                    "aim at a point away from the key's translation",
                ));
            }
            let fwd = dir.normalize();
            let side = fwd.cross(up);
            if side.is_nan() || side.length() <= 1e-6 {
                let at = f.up.as_ref().map_or(target.span(), |u| u.span());
                return Err(self.err(
                    at,
                    "`up` is parallel to the view direction, so the roll is undefined",
                    "give an up = [x, y, z] that is not parallel to the direction to the target",
                ));
            }
            return Ok(look_rotation(fwd, up));
        }
        let e = f
            .euler
            .as_ref()
            .ok_or_else(|| missing("euler", "{ euler, order }"))?;
        let angles = self.vec3(e, "euler")?;
        let order = match &f.order {
            None => "xyz".to_string(),
            Some(o) => {
                let s = o.get_ref().clone();
                let mut sorted: Vec<char> = s.chars().collect();
                sorted.sort_unstable();
                if sorted != ['x', 'y', 'z'] {
                    return Err(self.err(
                        o.span(),
                        format!("unknown Euler order `{s}`"),
                        "order is one of \"xyz\", \"xzy\", \"yxz\", \"yzx\", \"zxy\", \"zyx\" (lower case, extrinsic: the first letter's rotation is applied first)",
                    ));
                }
                s
            }
        };
        Ok(euler_rotation(angles, &order))
    }
}

/// The rotation whose local `−z` points along `fwd` (unit) and whose local `+y` leans toward
/// `up` (not parallel to `fwd`): columns `x = normalize(fwd × up)`, `y = x × fwd`, `z = −fwd`.
#[must_use]
pub fn look_rotation(fwd: DVec3, up: DVec3) -> DQuat {
    let x = fwd.cross(up).normalize();
    let y = x.cross(fwd);
    DQuat::from_mat3(&DMat3::from_cols(x, y, -fwd)).normalize()
}

/// Euler angles in degrees about x, y and z (`angles.x` about x, …), applied about the fixed
/// (world) axes in `order`, first letter first: `"xyz"` is `R_z R_y R_x`, like scipy's
/// lower-case (extrinsic) `"xyz"` and Blender's `XYZ Euler`.
#[must_use]
pub fn euler_rotation(angles: DVec3, order: &str) -> DQuat {
    let mut q = DQuat::IDENTITY;
    for c in order.chars() {
        let (axis, a) = match c {
            'x' => (DVec3::X, angles.x),
            'y' => (DVec3::Y, angles.y),
            _ => (DVec3::Z, angles.z),
        };
        q = DQuat::from_axis_angle(axis, a.to_radians()) * q;
    }
    q
}
