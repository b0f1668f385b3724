//! `KHR_lights_punctual`: the file's lights, placed by the nodes that hold them.
//!
//! A light shines from its node's world origin along the node's world `−z`. `color`
//! (linear, default white) times `intensity` (default 1; lux for directional lights, candela
//! for point and spot lights) is the light's strength, used as the number it is (see
//! [`crate::PunctualLight`] for the falloffs and the units). `range` (default infinite) and
//! the spot cone (`innerConeAngle` default 0, `outerConeAngle` default π/4) are the
//! extension's. The renderer places every light node of the selected scene at each frame
//! ([`crate::gltf::Model::lights_at`]); when there is at least one, the file's lights
//! replace the default light.

use glam::{DMat4, DVec3, DVec4, Vec3};
use serde::Deserialize;
use serde_json::Value;

use super::error::GltfErrorKind;
use crate::raster::PunctualLight;

/// One entry of the extension's `lights` array.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RawLight {
    /// The light's name.
    #[serde(default)]
    pub name: Option<String>,
    /// Linear RGB, default white.
    #[serde(default)]
    pub color: Option<[f32; 3]>,
    /// Lux or candela, default 1.
    #[serde(default)]
    pub intensity: Option<f32>,
    /// `directional`, `point` or `spot`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Distance of zero strength (point, spot), default infinite.
    #[serde(default)]
    pub range: Option<f32>,
    /// The cone of a spot light.
    #[serde(default)]
    pub spot: Option<RawSpot>,
}

/// A spot light's cone (half-angles, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(rename_all = "camelCase", default)]
pub struct RawSpot {
    /// Default 0.
    pub inner_cone_angle: Option<f32>,
    /// Default π/4.
    pub outer_cone_angle: Option<f32>,
}

fn prop(path: String, message: impl Into<String>) -> GltfErrorKind {
    GltfErrorKind::at(path, message)
}

/// The lights of the file-level `extensions` object (empty without the extension), each
/// checked: a known `type`, finite non-negative numbers, `0 ≤ inner < outer ≤ π/2`.
pub fn read_lights(root_extensions: Option<&Value>) -> Result<Vec<RawLight>, GltfErrorKind> {
    let Some(lights) = root_extensions
        .and_then(|e| e.get("KHR_lights_punctual"))
        .and_then(|e| e.get("lights"))
    else {
        return Ok(Vec::new());
    };
    let at = "extensions.KHR_lights_punctual.lights".to_string();
    let lights: Vec<RawLight> = Vec::deserialize(lights)
        .map_err(|e| prop(at.clone(), format!("{e} (see the extension's schema)")))?;
    for (i, l) in lights.iter().enumerate() {
        let at = |k: &str| format!("{at}[{i}]{k}");
        if !matches!(l.kind.as_str(), "directional" | "point" | "spot") {
            return Err(prop(
                at(".type"),
                format!("`{}` is not directional, point or spot", l.kind),
            ));
        }
        let c = l.color.unwrap_or([1.0; 3]);
        if !c.iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(prop(at(".color"), "must be three numbers ≥ 0"));
        }
        let intensity = l.intensity.unwrap_or(1.0);
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(prop(at(".intensity"), "must be a number ≥ 0"));
        }
        if let Some(r) = l.range {
            if !(r.is_finite() && r > 0.0) {
                return Err(prop(at(".range"), "must be a number > 0"));
            }
        }
        if l.kind == "spot" {
            let s = l.spot.unwrap_or_default();
            let (inner, outer) = (
                s.inner_cone_angle.unwrap_or(0.0),
                s.outer_cone_angle.unwrap_or(std::f32::consts::FRAC_PI_4),
            );
            if !(inner >= 0.0 && inner < outer && outer <= std::f32::consts::FRAC_PI_2 + 1e-6) {
                return Err(prop(
                    at(".spot"),
                    format!("innerConeAngle {inner} and outerConeAngle {outer}: need 0 ≤ inner < outer ≤ π/2"),
                ));
            }
        }
    }
    Ok(lights)
}

/// The light that node `node` holds (`extensions.KHR_lights_punctual.light`), if any,
/// checked against the `count` lights of the file.
pub fn node_light(
    node: usize,
    node_extensions: Option<&Value>,
    count: usize,
) -> Result<Option<usize>, GltfErrorKind> {
    let Some(ext) = node_extensions.and_then(|e| e.get("KHR_lights_punctual")) else {
        return Ok(None);
    };
    let at = format!("nodes[{node}].extensions.KHR_lights_punctual.light");
    match ext.get("light").and_then(Value::as_u64) {
        Some(i) if (i as usize) < count && i < u64::from(u32::MAX) => Ok(Some(i as usize)),
        Some(i) => Err(prop(
            at,
            format!("light {i} does not exist (the file has {count})"),
        )),
        None => Err(prop(at, "must be the index of a light (an integer ≥ 0)")),
    }
}

/// Light `l` held by a node whose world matrix is `world`.
#[must_use]
pub fn place(l: &RawLight, world: &DMat4) -> PunctualLight {
    let color = Vec3::from(l.color.unwrap_or([1.0; 3])) * l.intensity.unwrap_or(1.0);
    let position = world.transform_point3(DVec3::ZERO).as_vec3();
    let direction = (*world * DVec4::new(0.0, 0.0, -1.0, 0.0))
        .truncate()
        .normalize_or_zero()
        .as_vec3();
    match l.kind.as_str() {
        "directional" => PunctualLight::directional(direction, color),
        "point" => PunctualLight::point(position, color, l.range),
        _ => {
            let s = l.spot.unwrap_or_default();
            PunctualLight::spot(
                position,
                direction,
                color,
                l.range,
                s.inner_cone_angle.unwrap_or(0.0),
                s.outer_cone_angle.unwrap_or(std::f32::consts::FRAC_PI_4),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;
    use crate::raster::LightKind;

    #[test]
    fn lights_are_read_checked_and_placed() {
        let ext = json!({ "KHR_lights_punctual": { "lights": [
            { "type": "directional", "color": [1.0, 0.5, 0.25], "intensity": 2.0 },
            { "type": "point", "range": 10.0 },
            { "type": "spot", "spot": { "innerConeAngle": 0.1, "outerConeAngle": 0.5 } }
        ] } });
        let lights = read_lights(Some(&ext)).unwrap();
        assert_eq!(lights.len(), 3);
        // A node turned by a quarter turn about +x: its −z points down (−y).
        let world = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
            * DMat4::from_rotation_x(-std::f64::consts::FRAC_PI_2);
        let d = place(&lights[0], &world);
        assert_eq!(d.kind, LightKind::Directional);
        assert_eq!(d.color, Vec3::new(2.0, 1.0, 0.5));
        assert!((d.direction - Vec3::NEG_Y).length() < 1e-6);
        let p = place(&lights[1], &world);
        assert_eq!(
            (p.kind, p.range, p.color),
            (LightKind::Point, Some(10.0), Vec3::ONE)
        );
        assert!((p.position - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
        let s = place(&lights[2], &world);
        assert_eq!(
            s.kind,
            LightKind::Spot {
                inner_cone: 0.1,
                outer_cone: 0.5
            }
        );
        // The spot lights the point straight below it at full strength / r².
        let (l, e) = s.incident(Vec3::new(1.0, 0.0, 3.0));
        assert!((l - Vec3::Y).length() < 1e-6);
        assert!((e - Vec3::splat(0.25)).length() < 1e-6);
        assert_eq!(read_lights(None).unwrap(), Vec::new());
        let ext = |v: Value| json!({ "KHR_lights_punctual": { "light": v } });
        assert_eq!(node_light(4, Some(&ext(json!(2))), 3).unwrap(), Some(2));
        assert_eq!(node_light(4, None, 3).unwrap(), None);
        assert_eq!(
            node_light(4, Some(&json!({ "other": 1 })), 3).unwrap(),
            None
        );
        let e = node_light(4, Some(&ext(json!(3))), 3)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("nodes[4].extensions.KHR_lights_punctual.light: light 3 does not exist"),
            "{e}"
        );
        for bad in [json!(-1), json!(1.5), json!("0"), json!(null)] {
            assert!(node_light(0, Some(&ext(bad)), 3).is_err());
        }
    }

    #[test]
    fn bad_lights_are_refused_by_path() {
        let bad = |l: Value| {
            read_lights(Some(&json!({ "KHR_lights_punctual": { "lights": [l] } })))
                .unwrap_err()
                .to_string()
        };
        assert!(bad(json!({ "type": "area" })).contains("lights[0].type: `area`"));
        assert!(bad(json!({ "type": "point", "intensity": -1.0 })).contains("lights[0].intensity"));
        assert!(bad(json!({ "type": "point", "range": 0.0 })).contains("lights[0].range"));
        assert!(bad(
            json!({ "type": "spot", "spot": { "innerConeAngle": 0.6, "outerConeAngle": 0.5 } })
        )
        .contains("lights[0].spot"));
        assert!(bad(json!({ "color": [1, 1, 1] })).contains("lights"));
    }
}
