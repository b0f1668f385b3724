//! Reading a glTF file: `.gltf` JSON or `.glb` binary, its buffers from the GLB's BIN chunk,
//! `data:` URIs or files beside it.
//!
//! A URI must stay inside the asset's directory: absolute paths, `..` components and any
//! scheme other than `data:` (`http:`, `https:`, `file:` …) are refused, so that rendering a
//! file someone else wrote reads nothing outside its folder and nothing from the network.

use std::path::{Component, Path, PathBuf};

use base64::Engine as _;

use super::error::{GltfError, GltfErrorKind, Result};
use super::raw;
use super::validate::check_indices;
use crate::limits::binary_units;

pub use crate::limits::MAX_BYTES;

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// A parsed glTF file with its buffers loaded.
#[derive(Debug)]
pub struct Document {
    /// The file, as named.
    pub path: PathBuf,
    /// The JSON.
    pub root: raw::Root,
    /// `buffers[i]`'s bytes (exactly `byteLength` of them).
    pub buffers: Vec<Vec<u8>>,
}

/// True when `path` names a glTF file by the rule of the README: a `.gltf` or `.glb` name,
/// or contents that start with the GLB magic, or a JSON object with an `asset` member.
#[must_use]
pub fn is_gltf(path: &Path, bytes: &[u8]) -> bool {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        return true;
    }
    if bytes.starts_with(GLB_MAGIC) {
        return true;
    }
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if text.iter().find(|b| !b.is_ascii_whitespace()) != Some(&b'{') {
        return false;
    }
    #[derive(serde::Deserialize)]
    struct Probe {
        asset: Option<serde::de::IgnoredAny>,
    }
    matches!(
        serde_json::from_slice::<Probe>(text),
        Ok(Probe { asset: Some(_) })
    )
}

impl Document {
    /// Reads and parses `path` with every buffer it refers to.
    pub fn load(path: &Path) -> Result<Document, GltfError> {
        let wrap = |kind| GltfError {
            file: path.to_path_buf(),
            kind,
        };
        let meta = std::fs::metadata(path).map_err(|e| wrap(GltfErrorKind::Io(e)))?;
        if meta.len() > MAX_BYTES {
            return Err(wrap(GltfErrorKind::Glb {
                chunk: "header",
                offset: 0,
                message: format!(
                    "the file has {} bytes, more than the limit of {}B",
                    meta.len(),
                    binary_units(MAX_BYTES)
                ),
            }));
        }
        let bytes = std::fs::read(path).map_err(|e| wrap(GltfErrorKind::Io(e)))?;
        Document::from_bytes(path, &bytes).map_err(wrap)
    }

    /// Parses a file's bytes; `path` anchors relative URIs.
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Document> {
        if bytes.is_empty() {
            return Err(GltfErrorKind::Empty);
        }
        let glb = matches!(container(path, bytes)?, Container::Glb);
        let (json, bin) = if glb {
            split_glb(bytes)?
        } else {
            (bytes, None)
        };
        let root = parse_json(json, glb)?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let mut buffers = Vec::with_capacity(root.buffers.len());
        for (i, b) in root.buffers.iter().enumerate() {
            let err = |message: String| GltfErrorKind::Buffer { index: i, message };
            if b.byte_length > MAX_BYTES {
                return Err(err(format!(
                    "byteLength {} is more than the limit of {}B",
                    b.byte_length,
                    binary_units(MAX_BYTES)
                )));
            }
            if super::compressed::is_fallback(b) {
                // Only compressed views point into a fallback buffer, and they are decoded
                // from their own streams below: its data is never read.
                buffers.push(Vec::new());
                continue;
            }
            let data = match &b.uri {
                Some(uri) => read_uri(&dir, uri)?,
                None if i == 0 => match bin {
                    Some(bin) => bin.to_vec(),
                    None => return Err(err("has no uri and the file has no GLB BIN chunk".into())),
                },
                None => return Err(err("has no uri (only buffer 0 of a GLB may omit it)".into())),
            };
            if (data.len() as u64) < b.byte_length {
                return Err(err(format!(
                    "byteLength is {} but its data has only {} bytes",
                    b.byte_length,
                    data.len()
                )));
            }
            let mut data = data;
            data.truncate(b.byte_length as usize);
            buffers.push(data);
        }
        let mut root = root;
        super::compressed::decode_views(&mut root, &mut buffers)?;
        Ok(Document {
            path: path.to_path_buf(),
            root,
            buffers,
        })
    }

    /// The bytes of `uri` (a `data:` URI or a relative path inside the asset's directory),
    /// for images.
    pub fn read_uri(&self, uri: &str) -> Result<Vec<u8>> {
        read_uri(self.path.parent().unwrap_or(Path::new("")), uri)
    }

    /// The bytes of buffer view `index` (for images stored in a buffer view).
    pub fn buffer_view_bytes(&self, index: usize) -> Result<&[u8]> {
        let (buf, start, len, _) = super::accessor::view_range(self, index)?;
        Ok(&self.buffers[buf][start..start + len])
    }
}

/// How a glTF file's bytes are held.
enum Container {
    /// The binary container: a header, a JSON chunk, a BIN chunk.
    Glb,
    /// A JSON text.
    Json,
}

/// Which container `bytes` are: a GLB when they start with its magic; an error when the name
/// says `.glb` but the magic is not there; JSON when they start (after a byte order mark and
/// white space) with `{`; otherwise an error that shows the first bytes.
fn container(path: &Path, bytes: &[u8]) -> Result<Container> {
    if bytes.starts_with(GLB_MAGIC) {
        return Ok(Container::Glb);
    }
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let json = text.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    let glb_name = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    if glb_name {
        return Err(GltfErrorKind::NotGlb {
            found: first_bytes(bytes),
            hint: if json {
                "; it looks like glTF JSON: name it .gltf"
            } else {
                ""
            },
        });
    }
    if json {
        Ok(Container::Json)
    } else {
        Err(GltfErrorKind::NotGltf {
            found: first_bytes(bytes),
        })
    }
}

/// The first four bytes in hex and as text: `7b 0a 20 20 ("{\n  ")`.
fn first_bytes(bytes: &[u8]) -> String {
    let head = &bytes[..bytes.len().min(4)];
    let hex: Vec<String> = head.iter().map(|b| format!("{b:02x}")).collect();
    format!("{} ({:?})", hex.join(" "), String::from_utf8_lossy(head))
}

/// The JSON text (a `.gltf` file, or a GLB's JSON chunk when `in_glb`), checked in this
/// order: syntax, `asset.version`, `extensionsRequired`, every index ([`check_indices`]),
/// then the typed read.
fn parse_json(json: &[u8], in_glb: bool) -> Result<raw::Root> {
    let json = json.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(json);
    let syntax = |e: serde_json::Error| {
        // serde_json's text ends with " at line L column C", which the message already leads with.
        let text = e.to_string();
        let at = format!(" at line {} column {}", e.line(), e.column());
        GltfErrorKind::Json {
            in_glb,
            line: e.line(),
            column: e.column(),
            message: text.strip_suffix(&at).unwrap_or(&text).to_string(),
        }
    };
    let value: serde_json::Value = serde_json::from_slice(json).map_err(syntax)?;
    if let Some(v) = value.pointer("/asset/version").and_then(|v| v.as_str()) {
        if !v.starts_with("2.") {
            return Err(GltfErrorKind::Version(v.to_string()));
        }
    }
    let required = value.get("extensionsRequired").and_then(|v| v.as_array());
    for ext in required.into_iter().flatten().filter_map(|e| e.as_str()) {
        if !SUPPORTED_REQUIRED.contains(&ext) {
            return Err(GltfErrorKind::UnsupportedExtension(ext.to_string()));
        }
    }
    check_indices(&value)?;
    // Read again from the text (not from `value`) so that schema errors keep their line.
    let root: raw::Root = serde_json::from_slice(json).map_err(syntax)?;
    if !root.asset.version.starts_with("2.") {
        return Err(GltfErrorKind::Version(root.asset.version.clone()));
    }
    Ok(root)
}

/// Required extensions that flipbook reads (the shading ones are read by the shading stage).
/// The refusal message and the README's list are this list.
pub const SUPPORTED_REQUIRED: &[&str] = &[
    "KHR_mesh_quantization",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
    "KHR_draco_mesh_compression",
    "EXT_texture_webp",
    "KHR_materials_unlit",
    "KHR_texture_transform",
    "KHR_lights_punctual",
];

fn u32_at(b: &[u8], off: usize) -> u32 {
    u32::from_le_bytes([b[off], b[off + 1], b[off + 2], b[off + 3]])
}

/// The JSON chunk and the BIN chunk (if any) of a GLB.
fn split_glb(b: &[u8]) -> Result<(&[u8], Option<&[u8]>)> {
    let glb = |chunk, offset: usize, message: String| GltfErrorKind::Glb {
        chunk,
        offset: offset as u64,
        message,
    };
    if b.len() < 12 {
        return Err(glb(
            "header",
            0,
            format!("the file has {} bytes, a GLB header needs 12", b.len()),
        ));
    }
    let version = u32_at(b, 4);
    if version != 2 {
        return Err(glb(
            "header",
            4,
            format!("version {version}: only GLB version 2 is supported"),
        ));
    }
    let length = u32_at(b, 8) as usize;
    if length > b.len() {
        return Err(glb(
            "header",
            8,
            format!(
                "the header says {length} bytes but the file has {}",
                b.len()
            ),
        ));
    }
    let mut off = 12;
    let mut json = None;
    let mut bin = None;
    let mut index = 0;
    while off < length {
        let name = if index == 0 {
            "chunk 0 (JSON)"
        } else {
            "chunk"
        };
        if off + 8 > length {
            return Err(glb(
                name,
                off,
                "a chunk header needs 8 bytes, the file ends first".into(),
            ));
        }
        let len = u32_at(b, off) as usize;
        let kind = u32_at(b, off + 4);
        let data_start = off + 8;
        if len > length - data_start {
            return Err(glb(
                name,
                off,
                format!("chunk length {len} runs past the end of the file ({length} bytes)"),
            ));
        }
        let data = &b[data_start..data_start + len];
        match (index, kind) {
            (0, CHUNK_JSON) => json = Some(data),
            (0, _) => {
                return Err(glb(
                    name,
                    off + 4,
                    format!("type 0x{kind:08x}: the first chunk must be JSON"),
                ));
            }
            (_, CHUNK_BIN) if bin.is_none() && index == 1 => bin = Some(data),
            (_, CHUNK_BIN) => {
                return Err(glb(
                    "BIN chunk",
                    off + 4,
                    "only the second chunk may be BIN".into(),
                ));
            }
            // Unknown chunk types are skipped, as the specification says.
            _ => {}
        }
        off = data_start + len;
        index += 1;
    }
    match json {
        Some(j) => Ok((j, bin)),
        None => Err(glb(
            "chunk 0 (JSON)",
            12,
            "the GLB has no JSON chunk".into(),
        )),
    }
}

/// Reads a buffer or image URI relative to `dir`.
fn read_uri(dir: &Path, uri: &str) -> Result<Vec<u8>> {
    let err = |message: &str| GltfErrorKind::Uri {
        uri: shorten(uri),
        message: message.to_string(),
    };
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((meta, data)) = rest.split_once(',') else {
            return Err(err("a data: URI needs a comma before its data"));
        };
        if meta.ends_with(";base64") {
            if (data.len() as u64) / 4 * 3 > MAX_BYTES {
                return Err(err(&format!(
                    "the data is larger than the limit of {}B",
                    binary_units(MAX_BYTES)
                )));
            }
            return base64::engine::general_purpose::STANDARD
                .decode(data.trim_end())
                .map_err(|e| err(&format!("invalid base64 data: {e}")));
        }
        return percent_decode(data).ok_or_else(|| err("invalid percent-encoding"));
    }
    let decoded = percent_decode(uri).ok_or_else(|| err("invalid percent-encoding"))?;
    let rel = String::from_utf8(decoded).map_err(|_| err("the decoded path is not UTF-8"))?;
    if let Some(colon) = rel.find(':') {
        let scheme = &rel[..colon];
        if !scheme.is_empty()
            && scheme
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
        {
            return Err(err(
                "only data: URIs and relative paths are read (no http, https, file or other schemes); put the file beside the asset",
            ));
        }
    }
    let rel_path = Path::new(&rel);
    if rel.starts_with('/') || rel.starts_with('\\') || rel_path.is_absolute() {
        return Err(err(
            "absolute paths are refused; use a path relative to the asset's directory",
        ));
    }
    let escapes = rel.split(['/', '\\']).any(|part| part == "..")
        || rel_path
            .components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
    if escapes {
        return Err(err(
            "a path may not leave the asset's directory (`..` is refused)",
        ));
    }
    let path = dir.join(rel_path);
    let io = |source| GltfErrorKind::ExternalIo {
        uri: shorten(uri),
        path: path.clone(),
        source,
    };
    let meta = std::fs::metadata(&path).map_err(io)?;
    if meta.len() > MAX_BYTES {
        return Err(err(&format!(
            "the file is larger than the limit of {}B",
            binary_units(MAX_BYTES)
        )));
    }
    std::fs::read(&path).map_err(io)
}

/// A long URI (a data: URI) cut for messages.
fn shorten(uri: &str) -> String {
    if uri.len() <= 60 {
        uri.to_string()
    } else {
        let cut = (0..=50)
            .rev()
            .find(|&i| uri.is_char_boundary(i))
            .unwrap_or(0);
        format!("{}…", &uri[..cut])
    }
}

/// `%XX` decoding; `None` for a malformed escape.
fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}
