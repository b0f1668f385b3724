use serde_json::json;

use super::*;

/// A 2 × 2 PNG: red, green / blue, white (alpha 255, except the white texel: 0).
fn png_2x2() -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, 2, 2);
    enc.set_color(png::ColorType::Rgba);
    let mut w = enc.write_header().unwrap();
    w.write_image_data(&[
        255, 0, 0, 255, 0, 255, 0, 255, //
        0, 0, 255, 255, 255, 255, 255, 0,
    ])
    .unwrap();
    drop(w);
    out
}

fn read(doc: &Value) -> Result<MaterialTable, MaterialError> {
    let arr = |k: &str| {
        doc.get(k)
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default()
    };
    let (m, t, s, i) = (
        arr("materials"),
        arr("textures"),
        arr("samplers"),
        arr("images"),
    );
    let src = MaterialSource {
        materials: &m,
        textures: &t,
        samplers: &s,
        images: &i,
    };
    MaterialTable::read(src, |_, img| {
        assert_eq!(img.uri.as_deref(), Some("checker.png"));
        Ok(png_2x2())
    })
}

#[test]
fn factors_modes_and_extensions() {
    let doc = json!({
        "materials": [
            {},
            {
                "pbrMetallicRoughness": {
                    "baseColorFactor": [0.5, 0.25, 1.0, 0.75],
                    "metallicFactor": 0.0,
                    "roughnessFactor": 0.5
                },
                "emissiveFactor": [1.0, 0.5, 0.0],
                "alphaMode": "MASK",
                "alphaCutoff": 0.3,
                "doubleSided": true,
                "extensions": {
                    "KHR_materials_unlit": {},
                    "KHR_materials_emissive_strength": { "emissiveStrength": 2.0 }
                }
            },
            { "alphaMode": "BLEND" },
            { "alphaMode": "MASK" }
        ]
    });
    let t = read(&doc).unwrap();
    // The specification's defaults: white, metallic 1, roughness 1, opaque, single-sided.
    let d = t.materials[0];
    assert_eq!((d.color, d.alpha), (Vec3::ONE, 1.0));
    assert_eq!((d.kd, d.ks, d.shininess), (0.0, 0.0, 1.0));
    assert_eq!(d.alpha_mode, AlphaMode::Opaque);
    assert!(!t.double_sided[0] && !d.unlit);
    let m = t.materials[1];
    assert_eq!(m.color, Vec3::new(0.5, 0.25, 1.0));
    assert_eq!(m.alpha, 0.75);
    assert_eq!((m.kd, m.km, m.shininess), (1.0, 0.0, 30.0));
    assert_eq!(m.emissive, Vec3::new(2.0, 1.0, 0.0));
    assert_eq!(m.alpha_mode, AlphaMode::Mask(0.3));
    assert!(m.unlit && t.double_sided[1]);
    assert_eq!(t.materials[2].alpha_mode, AlphaMode::Blend);
    assert_eq!(t.materials[3].alpha_mode, AlphaMode::Mask(0.5));
    assert!(t.textures.is_empty());
}

#[test]
fn default_material_is_appended_once() {
    let doc = json!({ "materials": [ {} ] });
    let mut t = read(&doc).unwrap();
    assert_eq!(t.material_index(Some(0)), Some(0));
    assert_eq!(t.material_index(Some(1)), None);
    assert_eq!(t.material_index(None), Some(1));
    assert_eq!(t.material_index(None), Some(1));
    assert_eq!(t.materials.len(), 2);
}

#[test]
fn textures_samplers_and_transforms() {
    let doc = json!({
        "materials": [{
            "pbrMetallicRoughness": {
                "baseColorTexture": {
                    "index": 0,
                    "texCoord": 0,
                    "extensions": { "KHR_texture_transform": {
                        "offset": [0.5, 0.0], "scale": [2.0, 2.0], "texCoord": 1
                    } }
                },
                "metallicRoughnessTexture": { "index": 0 }
            },
            "emissiveFactor": [1.0, 1.0, 1.0],
            "emissiveTexture": { "index": 1 }
        }, {
            "pbrMetallicRoughness": { "baseColorTexture": { "index": 1 } }
        }],
        "textures": [ { "source": 0, "sampler": 0 }, { "source": 0 } ],
        "samplers": [ { "magFilter": 9728, "minFilter": 9986, "wrapS": 33071, "wrapT": 33648 } ],
        "images": [ { "uri": "checker.png" } ]
    });
    let t = read(&doc).unwrap();
    // One image, used three times in one colour space: decoded once.
    assert_eq!(t.textures.len(), 1);
    let b = t.materials[0].base_texture.unwrap();
    assert_eq!(b.texture, 0);
    // The extension's texCoord overrides the texture info's.
    assert_eq!(b.tex_coord, 1);
    assert_eq!(
        b.sampler,
        Sampler {
            wrap_s: Wrap::ClampToEdge,
            wrap_t: Wrap::MirroredRepeat,
            mag: Filter::Nearest,
            min: Filter::Nearest,
            mip: Some(Filter::Linear),
        }
    );
    assert_eq!(
        b.transform.apply(glam::Vec2::new(0.25, 0.25)),
        glam::Vec2::new(1.0, 0.5)
    );
    // A texture without a sampler: repeat, bilinear, trilinear.
    let e = t.materials[0].emissive_texture.unwrap();
    assert_eq!(e.sampler, Sampler::default());
    assert_eq!(e.transform, UvTransform::IDENTITY);
    // The base colour texture is decoded from sRGB: red texel (0, 0) is linear 1, 0, 0.
    let texel = t.textures[0].sample(
        &Sampler {
            mip: None,
            ..b.sampler
        },
        glam::Vec2::new(0.25, 0.25),
        0.0,
    );
    for (got, want) in texel.iter().zip([1.0, 0.0, 0.0, 1.0]) {
        assert!((got - want).abs() < 1e-6, "{texel:?}");
    }
    assert!(t.ignored.iter().any(|w| w.contains("metallic-roughness")));
}

#[test]
fn refusals_name_the_property() {
    let msg = |doc: Value| read(&doc).unwrap_err().to_string();
    assert!(msg(json!({ "materials": [ { "alphaMode": "CUTOUT" } ] }))
        .starts_with("materials[0].alphaMode: `CUTOUT`"));
    assert!(msg(json!({ "materials": [ { "pbrMetallicRoughness": { "baseColorTexture": { "index": 4 } } } ] }))
        .contains("materials[0].pbrMetallicRoughness.baseColorTexture.index: texture 4 does not exist"));
    assert!(msg(json!({
        "materials": [ { "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } } ],
        "textures": [ { "source": 0, "sampler": 0 } ],
        "samplers": [ { "wrapS": 1 } ],
        "images": [ { "uri": "checker.png" } ]
    }))
    .starts_with("samplers[0].wrapS: 1 is not"));
    assert!(msg(
        json!({ "materials": [ { "pbrMetallicRoughness": { "baseColorFactor": [1, 1] } } ] })
    )
    .starts_with("materials[0]:"));
    // An image that is not PNG or JPEG names the image, and the cause is chained.
    let doc = json!({
        "materials": [ { "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } } ],
        "textures": [ { "source": 0 } ],
        "images": [ { "uri": "checker.png" } ]
    });
    let arr = |k: &str| doc[k].as_array().unwrap().clone();
    let (m, t, i) = (arr("materials"), arr("textures"), arr("images"));
    let src = MaterialSource {
        materials: &m,
        textures: &t,
        samplers: &[],
        images: &i,
    };
    let e = MaterialTable::read(src, |_, _| Ok(b"not an image".to_vec())).unwrap_err();
    assert_eq!(e.to_string(), "images[0]");
    let cause = std::error::Error::source(&e).unwrap().to_string();
    assert!(cause.contains("neither PNG nor JPEG"), "{cause}");
}
