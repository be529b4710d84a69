//! A user's character in Python: a rig (a `.glb`, `.gltf` or `.bvh` file, by path or as
//! bytes) bound to a `World`'s character and posed as numpy arrays in the rig's own bones
//! (`footwork_embed::Simulation::bind_rig`, `rig_pose`, `rig_local_pose`), and the sample
//! rigs made in code (`footwork.sample_rig`) for tests and demos.

use std::path::PathBuf;

use footwork_anim::rig::sample::{Naming, SampleRig};
use footwork_embed::{retargeter_from_bytes, Retargeter, RigFormat};
use footwork_output::character::CharacterRig;
use numpy::ndarray::{Array1, Array2};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

/// The rig file `character` (a path, `str` or `os.PathLike`, or the file's `bytes`) with
/// the bone map `bone_map` (a path to a TOML file, a `dict` of footwork joint -> rig bone,
/// or None: found by name).
pub fn load(
    character: &Bound<'_, PyAny>,
    bone_map: Option<&Bound<'_, PyAny>>,
) -> PyResult<Retargeter> {
    let (bytes, format, label) = if let Ok(b) = character.cast::<PyBytes>() {
        (b.as_bytes().to_vec(), None, "<bytes>".to_string())
    } else if let Ok(path) = character.extract::<PathBuf>() {
        let label = path.display().to_string();
        let bytes = std::fs::read(&path)
            .map_err(|e| PyOSError::new_err(format!("character `{label}`: cannot read it: {e}")))?;
        let format = RigFormat::from_extension(&label).ok_or_else(|| {
            PyValueError::new_err(format!(
                "character `{label}`: allowed a .glb, .gltf or .bvh file"
            ))
        })?;
        (bytes, Some(format), label)
    } else {
        return Err(PyTypeError::new_err(format!(
            "`character` = {}: allowed a path (str or os.PathLike) or the file's bytes",
            type_name(character)
        )));
    };
    let map_text = match bone_map {
        None => None,
        Some(m) if m.is_none() => None,
        Some(m) => Some(bone_map_text(m)?),
    };
    retargeter_from_bytes(&bytes, format, map_text.as_deref())
        .map_err(|e| PyValueError::new_err(format!("character `{label}`: {e}")))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// A bone map's TOML text from a path or a `dict`.
fn bone_map_text(m: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(d) = m.cast::<PyDict>() {
        let mut table = toml::map::Map::new();
        for (k, v) in d.iter() {
            let (Ok(k), Ok(v)) = (k.extract::<String>(), v.extract::<String>()) else {
                return Err(PyTypeError::new_err(
                    "`bone_map`: a dict of footwork joint name (str) -> rig bone name (str)",
                ));
            };
            table.insert(k, toml::Value::String(v));
        }
        let mut doc = toml::map::Map::new();
        doc.insert("bones".to_string(), toml::Value::Table(table));
        return toml::to_string(&toml::Value::Table(doc))
            .map_err(|e| PyValueError::new_err(format!("`bone_map`: {e}")));
    }
    if let Ok(path) = m.extract::<PathBuf>() {
        return std::fs::read_to_string(&path).map_err(|e| {
            PyOSError::new_err(format!(
                "bone map `{}`: cannot read it: {e}",
                path.display()
            ))
        });
    }
    Err(PyTypeError::new_err(format!(
        "`bone_map` = {}: allowed a path to a TOML file, a dict, or None",
        type_name(m)
    )))
}

/// What a bound rig is: its bones and the character parameters its size implies.
pub fn describe<'py>(py: Python<'py>, target: &Retargeter) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rig = target.rig();
    let names: Vec<&str> = rig.bones().iter().map(|b| b.name.as_str()).collect();
    let parents: Vec<i64> = rig
        .bones()
        .iter()
        .map(|b| b.parent.map_or(-1, |p| p as i64))
        .collect();
    d.set_item("bone_names", names)?;
    d.set_item("bone_parents", parents)?;
    d.set_item("hips_bone", target.hips_bone())?;
    d.set_item("metres_per_unit", target.measure().metres_per_unit)?;
    let m = target.measure();
    let params = PyDict::new(py);
    params.set_item("leg_rest_length_m", m.leg_rest_length_m())?;
    params.set_item("hip_half_width_m", m.hip_half_width_m())?;
    params.set_item("foot_length_m", m.foot_length_m())?;
    d.set_item("params", params)?;
    Ok(d)
}

/// A rig pose as numpy arrays (see `World.rig_pose`).
pub fn pose_dict<'py>(
    py: Python<'py>,
    pose: &footwork_embed::RigPose,
    local: &footwork_embed::RigLocalPose,
) -> PyResult<Bound<'py, PyDict>> {
    let n = pose.world.len();
    let mut rot = Array2::<f64>::zeros((n, 4));
    for (i, q) in local.local_rotations.iter().enumerate() {
        for (k, c) in [q.w, q.x, q.y, q.z].into_iter().enumerate() {
            rot[[i, k]] = c;
        }
    }
    let mut pos = Array2::<f64>::zeros((n, 3));
    for (i, t) in pose.world.iter().enumerate() {
        for k in 0..3 {
            pos[[i, k]] = t.translation[k];
        }
    }
    let mut soles = Array2::<f64>::zeros((2, 3));
    for s in 0..2 {
        for k in 0..3 {
            soles[[s, k]] = pose.soles_world_m[s][k];
        }
    }
    let d = PyDict::new(py);
    d.set_item("local_rotations", rot.into_pyarray(py))?;
    d.set_item(
        "hips_translation",
        Array1::from(local.hips_translation.to_array().to_vec()).into_pyarray(py),
    )?;
    d.set_item("hips_bone", local.hips_bone)?;
    d.set_item("positions", pos.into_pyarray(py))?;
    d.set_item("soles_m", soles.into_pyarray(py))?;
    Ok(d)
}

/// A humanoid character made in code, as the bytes of a file: `naming` one of "mixamo",
/// "rigify", "unreal", "vrm", "cmu", "footwork"; `format` "glb", "gltf" or "bvh";
/// `leg_length_m` its leg's rest length (in (0.2, 5]); `without_left_foot` leaves the left
/// foot out (a rig footwork refuses). For tests and demos: the rigs footwork's own tests use.
#[pyfunction]
#[pyo3(signature = (naming = "mixamo", format = "glb", leg_length_m = 1.0, without_left_foot = false))]
pub fn sample_rig<'py>(
    py: Python<'py>,
    naming: &str,
    format: &str,
    leg_length_m: f64,
    without_left_foot: bool,
) -> PyResult<Bound<'py, PyBytes>> {
    let naming = match naming {
        "mixamo" => Naming::Mixamo,
        "rigify" => Naming::Rigify,
        "unreal" => Naming::Unreal,
        "vrm" => Naming::Vrm,
        "cmu" => Naming::Cmu,
        "footwork" => Naming::Footwork,
        other => {
            return Err(PyValueError::new_err(format!(
                "`naming` = {other:?}: allowed \"mixamo\", \"rigify\", \"unreal\", \"vrm\", \"cmu\", \"footwork\""
            )))
        }
    };
    if !(leg_length_m.is_finite()
        && leg_length_m > MIN_SAMPLE_LEG_M
        && leg_length_m <= MAX_SAMPLE_LEG_M)
    {
        return Err(PyValueError::new_err(format!(
            "`leg_length_m` = {leg_length_m}: allowed ({MIN_SAMPLE_LEG_M}, {MAX_SAMPLE_LEG_M}] m"
        )));
    }
    let sample = SampleRig {
        naming,
        leg_length_m,
        without_left_foot,
        ..SampleRig::default()
    };
    let bytes = match format {
        "glb" => sample.to_glb(),
        "gltf" => sample.to_gltf(),
        "bvh" => sample.to_bvh().into_bytes(),
        other => {
            return Err(PyValueError::new_err(format!(
                "`format` = {other:?}: allowed \"glb\", \"gltf\", \"bvh\""
            )))
        }
    };
    Ok(PyBytes::new(py, &bytes))
}

/// The sample rigs' leg length range, m (a child's to a giant's).
const MIN_SAMPLE_LEG_M: f64 = 0.2;
const MAX_SAMPLE_LEG_M: f64 = 5.0;

/// A user's rig file as it was given (its bytes, its kind and its bone map's text): what a
/// `RunResult` on it pickles, and reads again with [`CharacterFile::rig`].
#[derive(Debug, Clone)]
pub struct CharacterFile {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// Its extension: `glb`, `gltf` or `bvh`.
    pub ext: String,
    /// The bone map's TOML text, if one was given.
    pub bone_map: Option<String>,
}

impl CharacterFile {
    /// The rig for a run's files (`footwork_output::character::CharacterRig`, the command's
    /// own), read through a file of ours in a private temporary folder (removed after
    /// reading). A `.gltf` whose buffers were files beside it cannot be read so.
    pub fn rig(&self) -> PyResult<CharacterRig> {
        let output_error = |e: footwork_output::OutputError| match e {
            footwork_output::OutputError::Io { .. } => PyOSError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        };
        let dir = private_temp_dir()?;
        let path = dir.join(format!("character.{}", self.ext));
        let map = dir.join("bone-map.toml");
        let write = |p: &std::path::Path, b: &[u8]| {
            std::fs::write(p, b)
                .map_err(|e| PyOSError::new_err(format!("cannot write `{}`: {e}", p.display())))
        };
        let loaded = write(&path, &self.bytes)
            .and_then(|()| match &self.bone_map {
                Some(text) => write(&map, text.as_bytes()).map(|()| Some(map.as_path())),
                None => Ok(None),
            })
            .and_then(|map| CharacterRig::load(&path, map).map_err(output_error));
        // The folder is ours alone (created above); removing it cannot touch a user's file.
        let _ = std::fs::remove_dir_all(&dir);
        loaded
    }
}

/// A user's rig for a run's files (`footwork_output::character::CharacterRig`, the
/// command's own), from a path or from a file's bytes (a `.glb`, `.gltf` or `.bvh`, told
/// apart by their content), and the file as given (for pickling).
pub fn character_rig(
    character: &Bound<'_, PyAny>,
    bone_map: Option<&std::path::Path>,
) -> PyResult<(CharacterRig, CharacterFile)> {
    let output_error = |e: footwork_output::OutputError| match e {
        footwork_output::OutputError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    };
    let map_text = bone_map
        .map(|p| {
            std::fs::read_to_string(p).map_err(|e| {
                PyOSError::new_err(format!("bone map `{}`: cannot read it: {e}", p.display()))
            })
        })
        .transpose()?;
    if let Ok(b) = character.cast::<PyBytes>() {
        let bytes = b.as_bytes();
        let ext = match RigFormat::sniff(bytes) {
            Some(RigFormat::Glb) => "glb",
            Some(RigFormat::Gltf) => "gltf",
            Some(RigFormat::Bvh) => "bvh",
            None => {
                return Err(PyValueError::new_err(
                    "character <bytes>: allowed a .glb, .gltf (its buffers embedded) or .bvh file's bytes",
                ))
            }
        };
        let file = CharacterFile {
            bytes: bytes.to_vec(),
            ext: ext.to_string(),
            bone_map: map_text,
        };
        return Ok((file.rig()?, file));
    }
    if let Ok(path) = character.extract::<PathBuf>() {
        let rig = CharacterRig::load(&path, bone_map).map_err(output_error)?;
        let bytes = std::fs::read(&path).map_err(|e| {
            PyOSError::new_err(format!(
                "character `{}`: cannot read it: {e}",
                path.display()
            ))
        })?;
        let ext = match RigFormat::from_extension(&path.to_string_lossy()) {
            Some(RigFormat::Gltf) => "gltf",
            Some(RigFormat::Bvh) => "bvh",
            _ => "glb",
        };
        let file = CharacterFile {
            bytes,
            ext: ext.to_string(),
            bone_map: map_text,
        };
        return Ok((rig, file));
    }
    Err(PyTypeError::new_err(format!(
        "`character` = {}: allowed a path (str or os.PathLike) or the file's bytes",
        type_name(character)
    )))
}

/// A new folder under the system's temporary folder that nothing else uses.
fn private_temp_dir() -> PyResult<PathBuf> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let base = std::env::temp_dir();
    for _ in 0..TEMP_DIR_ATTEMPTS {
        let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = base.join(format!("footwork-rig-{}-{n}", std::process::id()));
        // `create_dir` fails on an existing folder: the folder is new, so ours.
        if std::fs::create_dir(&dir).is_ok() {
            return Ok(dir);
        }
    }
    Err(PyOSError::new_err(format!(
        "cannot create a temporary folder in `{}`",
        base.display()
    )))
}

/// Names tried for a private temporary folder before giving up.
const TEMP_DIR_ATTEMPTS: u32 = 100;
