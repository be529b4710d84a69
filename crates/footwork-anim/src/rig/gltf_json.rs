//! A glTF document's JSON as the rig readers see it ([`GltfJson`]): its top-level members
//! kept as their JSON text (the writer changes nothing of the user's file but what it adds),
//! parsed once, and the typed view of the members the readers use (the node tree, skins,
//! meshes, accessors, buffer views and buffers), each member's text deserialized once and
//! the view passed on to each reader.

use std::collections::BTreeMap;

use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde_json::value::RawValue;

use super::RigError;

/// A glTF document's JSON: its members as text, and their typed view.
pub(super) struct GltfJson {
    /// Each top-level member as its JSON text.
    pub(super) raw: BTreeMap<String, Box<RawValue>>,
    /// The members the readers use.
    pub(super) doc: DocJson,
}

impl GltfJson {
    /// Parses the document `json` (the GLB's JSON chunk or a `.gltf` file): a syntax error
    /// is a [`RigError::Malformed`] that says `glTF JSON`, a member of the wrong shape one that
    /// names the member.
    pub(super) fn parse(json: &[u8]) -> Result<Self, RigError> {
        let raw: BTreeMap<String, Box<RawValue>> =
            serde_json::from_slice(json).map_err(|e| malformed(format!("glTF JSON: {e}")))?;
        let doc = DocJson {
            asset: match raw.get("asset") {
                Some(text) => member_from(text, "asset")?,
                None => return Err(malformed("glTF JSON: missing field `asset`")),
            },
            nodes: member(&raw, "nodes")?,
            meshes: member(&raw, "meshes")?,
            skins: member(&raw, "skins")?,
            accessors: member(&raw, "accessors")?,
            buffer_views: member(&raw, "bufferViews")?,
            buffers: member(&raw, "buffers")?,
            extensions: member(&raw, "extensions")?,
        };
        Ok(Self { raw, doc })
    }

    /// Replaces member `name` by `value` (JSON text), and the typed view's buffers with it if
    /// it is `buffers` (external files embedded as data URIs).
    pub(super) fn set_member(&mut self, name: &str, value: Box<RawValue>) -> Result<(), RigError> {
        if name == "buffers" {
            self.doc.buffers = member_from(&value, name)?;
        }
        self.raw.insert(name.to_string(), value);
        Ok(())
    }
}

/// Member `name` of `raw` deserialized, or its default when the document has none.
fn member<T: DeserializeOwned + Default>(
    raw: &BTreeMap<String, Box<RawValue>>,
    name: &str,
) -> Result<T, RigError> {
    raw.get(name)
        .map_or(Ok(T::default()), |text| member_from(text, name))
}

/// The JSON text `text` of member `name` deserialized.
fn member_from<T: DeserializeOwned>(text: &RawValue, name: &str) -> Result<T, RigError> {
    serde_json::from_str(text.get()).map_err(|e| malformed(format!("glTF `{name}`: {e}")))
}

fn malformed(m: impl Into<String>) -> RigError {
    RigError::Malformed(m.into())
}

/// The members of a glTF document the rig readers use.
pub(super) struct DocJson {
    pub(super) asset: AssetJson,
    pub(super) nodes: Vec<NodeJson>,
    pub(super) meshes: Vec<MeshJson>,
    pub(super) skins: Vec<SkinJson>,
    pub(super) accessors: Vec<Accessor>,
    pub(super) buffer_views: Vec<BufferView>,
    pub(super) buffers: Vec<Buffer>,
    pub(super) extensions: Option<serde_json::Map<String, serde_json::Value>>,
}

/// The document's `asset`.
#[derive(Deserialize)]
pub(super) struct AssetJson {
    pub(super) version: String,
}

/// A glTF node: its name, children, transform (TRS or matrix), and the mesh and skin it
/// carries.
#[derive(Deserialize)]
pub(super) struct NodeJson {
    pub(super) name: Option<String>,
    #[serde(default)]
    pub(super) children: Vec<usize>,
    pub(super) translation: Option<[f64; 3]>,
    pub(super) rotation: Option<[f64; 4]>,
    pub(super) scale: Option<[f64; 3]>,
    pub(super) matrix: Option<[f64; 16]>,
    pub(super) mesh: Option<usize>,
    pub(super) skin: Option<usize>,
}

/// A glTF mesh: its primitives.
#[derive(Deserialize)]
pub(super) struct MeshJson {
    #[serde(default)]
    pub(super) primitives: Vec<PrimitiveJson>,
}

/// A mesh primitive: its attributes' accessors by name (`POSITION`, `JOINTS_0`, ...).
#[derive(Deserialize)]
pub(super) struct PrimitiveJson {
    #[serde(default)]
    pub(super) attributes: BTreeMap<String, usize>,
}

/// A glTF skin: its joint nodes and the accessor of their inverse bind matrices.
#[derive(Deserialize)]
pub(super) struct SkinJson {
    pub(super) joints: Vec<usize>,
    #[serde(rename = "inverseBindMatrices")]
    pub(super) inverse_bind_matrices: Option<usize>,
}

/// A glTF accessor, as far as the rig readers use it.
#[derive(Deserialize)]
pub(super) struct Accessor {
    #[serde(rename = "bufferView")]
    pub(super) buffer_view: Option<usize>,
    #[serde(default, rename = "byteOffset")]
    pub(super) byte_offset: usize,
    #[serde(rename = "componentType")]
    pub(super) component_type: u32,
    #[serde(default)]
    pub(super) normalized: bool,
    pub(super) count: usize,
    #[serde(rename = "type")]
    pub(super) kind: String,
    /// Present when the accessor has sparse substitutions.
    pub(super) sparse: Option<serde_json::Value>,
}

/// A glTF buffer view.
#[derive(Deserialize)]
pub(super) struct BufferView {
    pub(super) buffer: usize,
    #[serde(default, rename = "byteOffset")]
    pub(super) byte_offset: usize,
    #[serde(rename = "byteLength")]
    pub(super) byte_length: usize,
    #[serde(rename = "byteStride")]
    pub(super) byte_stride: Option<usize>,
}

/// A glTF buffer (no uri: the GLB's binary chunk).
#[derive(Deserialize)]
pub(super) struct Buffer {
    pub(super) uri: Option<String>,
}
