//! Every index of a glTF file checked against the array it points into, before anything is
//! read from the file, drawn or printed.
//!
//! The check runs on the parsed JSON, before the typed read, so that an index that is
//! negative, fractional or not a number is named by its path too (serde would only say
//! "invalid value at line 12 column 7"). [`INDEX_FIELDS`] lists every index field as a
//! pattern and the array it indexes; a reader of a new extension adds its index fields there.

use serde_json::Value;

use super::error::{GltfErrorKind, Result};

/// Every index field of glTF 2.0 and of the extensions flipbook reads, as
/// `(field pattern, indexed array)`.
///
/// Pattern steps, separated by `.`: `name` is a member, `name[]` each element of an array
/// member, `*` every member of an object. In the array's path, the `j`-th `name[]` stands for
/// the field's own index at its `j`-th `[]` (`animations[].samplers`: the samplers of the
/// channel's own animation).
pub const INDEX_FIELDS: &[(&str, &str)] = &[
    ("scene", "scenes"),
    ("scenes[].nodes[]", "nodes"),
    ("nodes[].children[]", "nodes"),
    ("nodes[].camera", "cameras"),
    ("nodes[].mesh", "meshes"),
    ("nodes[].skin", "skins"),
    (
        "nodes[].extensions.KHR_lights_punctual.light",
        "extensions.KHR_lights_punctual.lights",
    ),
    ("meshes[].primitives[].attributes.*", "accessors"),
    ("meshes[].primitives[].indices", "accessors"),
    ("meshes[].primitives[].material", "materials"),
    ("meshes[].primitives[].targets[].*", "accessors"),
    ("accessors[].bufferView", "bufferViews"),
    ("accessors[].sparse.indices.bufferView", "bufferViews"),
    ("accessors[].sparse.values.bufferView", "bufferViews"),
    ("bufferViews[].buffer", "buffers"),
    ("animations[].channels[].sampler", "animations[].samplers"),
    ("animations[].channels[].target.node", "nodes"),
    ("animations[].samplers[].input", "accessors"),
    ("animations[].samplers[].output", "accessors"),
    ("skins[].inverseBindMatrices", "accessors"),
    ("skins[].skeleton", "nodes"),
    ("skins[].joints[]", "nodes"),
    (
        "materials[].pbrMetallicRoughness.baseColorTexture.index",
        "textures",
    ),
    (
        "materials[].pbrMetallicRoughness.metallicRoughnessTexture.index",
        "textures",
    ),
    ("materials[].normalTexture.index", "textures"),
    ("materials[].occlusionTexture.index", "textures"),
    ("materials[].emissiveTexture.index", "textures"),
    // The texture infos of material extensions (`KHR_materials_clearcoat.clearcoatTexture`).
    ("materials[].extensions.*.*.index", "textures"),
    ("textures[].sampler", "samplers"),
    ("textures[].source", "images"),
    // Image sources of texture extensions (`EXT_texture_webp`, `KHR_texture_basisu`).
    ("textures[].extensions.*.source", "images"),
    ("images[].bufferView", "bufferViews"),
];

/// Checks every field of [`INDEX_FIELDS`] in `root`: each must be a whole number from 0 to
/// the length of its array minus one. The first bad one is returned.
pub fn check_indices(root: &Value) -> Result<()> {
    for (field, array) in INDEX_FIELDS {
        let steps: Vec<&str> = field.split('.').collect();
        let mut path = String::new();
        let mut at = Vec::new();
        walk(root, &steps, &mut path, &mut at, &mut |path, at, value| {
            let count = array_len(root, array, at);
            match value.as_u64() {
                Some(i) if i < count as u64 => Ok(()),
                _ => Err(GltfErrorKind::Index {
                    path: path.to_string(),
                    value: shorten(value),
                    array: resolve(array, at),
                    count,
                }),
            }
        })?;
    }
    Ok(())
}

/// What [`walk`] calls for each value reached: its path, its indices, the value.
type Visit<'a> = dyn FnMut(&str, &[usize], &Value) -> Result<()> + 'a;

/// Calls `f(path, indices, value)` for every value that `steps` reach from `v`.
fn walk(
    v: &Value,
    steps: &[&str],
    path: &mut String,
    at: &mut Vec<usize>,
    f: &mut Visit<'_>,
) -> Result<()> {
    let Some((step, rest)) = steps.split_first() else {
        return f(path, at, v);
    };
    let len = path.len();
    let sep = if path.is_empty() { "" } else { "." };
    if *step == "*" {
        for (k, child) in v.as_object().into_iter().flatten() {
            path.push_str(sep);
            path.push_str(k);
            walk(child, rest, path, at, f)?;
            path.truncate(len);
        }
    } else if let Some(name) = step.strip_suffix("[]") {
        let Some(items) = v.get(name).and_then(Value::as_array) else {
            return Ok(());
        };
        for (i, child) in items.iter().enumerate() {
            path.push_str(&format!("{sep}{name}[{i}]"));
            at.push(i);
            walk(child, rest, path, at, f)?;
            at.pop();
            path.truncate(len);
        }
    } else if let Some(child) = v.get(step) {
        path.push_str(sep);
        path.push_str(step);
        walk(child, rest, path, at, f)?;
        path.truncate(len);
    }
    Ok(())
}

/// The path of the indexed array with the field's own indices filled in
/// (`animations[].samplers` at `[2, 0]` → `animations[2].samplers`).
fn resolve(array: &str, at: &[usize]) -> String {
    let mut out = String::new();
    let mut next = at.iter();
    for (n, step) in array.split('.').enumerate() {
        if n > 0 {
            out.push('.');
        }
        match step.strip_suffix("[]") {
            Some(name) => out.push_str(&format!("{name}[{}]", next.next().unwrap_or(&0))),
            None => out.push_str(step),
        }
    }
    out
}

/// The length of the array at `array` (0 when it is absent or not an array).
fn array_len(root: &Value, array: &str, at: &[usize]) -> usize {
    let mut v = root;
    let mut next = at.iter();
    for step in array.split('.') {
        let found = match step.strip_suffix("[]") {
            Some(name) => v.get(name).and_then(|a| a.get(*next.next().unwrap_or(&0))),
            None => v.get(step),
        };
        match found {
            Some(x) => v = x,
            None => return 0,
        }
    }
    v.as_array().map_or(0, Vec::len)
}

/// A bad value as JSON text, cut when long.
fn shorten(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() <= 40 {
        s
    } else {
        format!("{}…", s.chars().take(32).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn refused(root: Value) -> String {
        check_indices(&root).unwrap_err().to_string()
    }

    #[test]
    fn a_valid_file_passes_and_every_kind_of_bad_index_is_named() {
        let ok = json!({
            "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"children": [1]}, {"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "accessors": [{"bufferView": 0}], "bufferViews": [{"buffer": 0}], "buffers": [{}],
            "animations": [{"samplers": [{"input": 0, "output": 0}],
                "channels": [{"sampler": 0, "target": {"node": 1}}]}]
        });
        check_indices(&ok).unwrap();
        let mut past = ok.clone();
        past["meshes"][0]["primitives"][0]["material"] = json!(3);
        assert_eq!(
            refused(past),
            "meshes[0].primitives[0].material: 3 is past the end of `materials` (it has none)"
        );
        let mut neg = ok.clone();
        neg["animations"][0]["channels"][0]["sampler"] = json!(-1);
        assert_eq!(
            refused(neg),
            "animations[0].channels[0].sampler: -1 is not an index: a whole number from 0 to 0 \
             into `animations[0].samplers` (1 entry)"
        );
        let mut float = ok.clone();
        float["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(0.5);
        assert!(refused(float)
            .starts_with("meshes[0].primitives[0].attributes.POSITION: 0.5 is not an index"));
        let mut child = ok;
        child["nodes"][0]["children"][0] = json!(2);
        assert_eq!(
            refused(child),
            "nodes[0].children[0]: 2 is past the end of `nodes` (2 entries, 0 to 1)"
        );
    }

    #[test]
    fn resolve_fills_in_the_fields_own_indices() {
        assert_eq!(
            resolve("animations[].samplers", &[4, 1]),
            "animations[4].samplers"
        );
        let root = json!({"animations": [{}, {"samplers": [{}, {}, {}]}]});
        assert_eq!(array_len(&root, "animations[].samplers", &[1]), 3);
        assert_eq!(array_len(&root, "animations[].samplers", &[0]), 0);
        assert_eq!(
            array_len(&root, "extensions.KHR_lights_punctual.lights", &[]),
            0
        );
    }
}
