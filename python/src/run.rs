//! `Scenario.run()` and its `RunResult`: the scenes runner's report as the `footwork` command's
//! own summary (footwork-output's `build_summary`), the trajectory as numpy columns of the
//! command's trajectory CSV, the full-body poses of every recorded frame, and `write(dir)`, the
//! command's output files.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use footwork_anim::{PoseStyle, Recorder, Recording, TrajectoryCsv};
use footwork_scenes::Observer;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyFileExistsError, PyIndexError, PyOSError, PyRuntimeError, PyValueError};

use footwork_output::character::CharacterRig;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use crate::errors::scenario_error;
use crate::scenario::Scenario;

/// What a pickled `RunResult` holds: scenario text, its source name, the summary JSON, the
/// trajectory CSV text and the user's rig file it ran on, if any (its bytes, extension and
/// bone map text).
type PickledResult<'py> = (
    String,
    String,
    String,
    String,
    Option<(Bound<'py, PyBytes>, String, Option<String>)>,
);

/// Summary fields that measure the machine, not the simulation: left out when two results
/// are compared.
const WALL_CLOCK_FIELDS: [&str; 2] = ["wall_time_s", "realtime_factor"];

/// Records every character of a scene as the `footwork` command does: the command's
/// trajectory CSV writer at every frame, and one recorder per character at the scene's output
/// stride (for the poses).
struct Recorders {
    stride: u32,
    ids: Vec<usize>,
    csv: TrajectoryCsv,
    recorders: Vec<Recorder>,
    error: Option<String>,
}

impl Observer for Recorders {
    fn on_frame(&mut self, world: &footwork_core::World) {
        if self.error.is_some() {
            return;
        }
        self.csv.push_frame(world, self.ids.iter().copied());
        if self.recorders.is_empty() && world.step_index() == 0 {
            for &id in &self.ids {
                match Recorder::new(world, id, self.stride) {
                    Ok(r) => self.recorders.push(r),
                    Err(e) => self.error = Some(e.to_string()),
                }
            }
            return;
        }
        for r in &mut self.recorders {
            if let Err(e) = r.observe(world) {
                self.error = Some(e.to_string());
            }
        }
    }
}

/// What a run of a scenario produced, in memory.
struct Simulated {
    summary_json: String,
    csv: String,
    recordings: Vec<Recording>,
}

/// Runs `scenario` to its end, recording every character.
fn simulate(
    scenario: &footwork_scenes::Scenario,
    character: Option<&Arc<CharacterRig>>,
) -> Result<Simulated, String> {
    let scene = scenario.build().map_err(|e| e.to_string())?;
    let mut recorders = Recorders {
        stride: scene.output_stride,
        ids: scene.characters.iter().map(|c| c.id).collect(),
        csv: TrajectoryCsv::new(),
        recorders: Vec::new(),
        error: None,
    };
    let started = Instant::now();
    let report = footwork_scenes::run_scene(scene, &mut recorders);
    let wall_time_s = started.elapsed().as_secs_f64();
    if let Some(e) = recorders.error {
        return Err(format!("recording failed: {e}"));
    }
    // The summary lists the files `write` makes: the rig's too when there is one.
    let mut options = footwork_output::RunOptions::default();
    options.character = character.cloned();
    let summary = footwork_output::build_summary(scenario, &report, wall_time_s, &options);
    let recordings: Vec<Recording> = recorders
        .recorders
        .into_iter()
        .map(Recorder::finish)
        .collect();
    Ok(Simulated {
        summary_json: footwork_output::summary_json(&summary),
        csv: recorders.csv.into_text(),
        recordings,
    })
}

/// The lines of a trajectory text whose `character` column is `character`, with the header.
fn character_rows(text: &str, character: usize) -> String {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let column = header.split(',').position(|c| c == "character");
    let wanted = character.to_string();
    let mut out = String::from(header);
    out.push('\n');
    for line in lines {
        if column.and_then(|c| line.split(',').nth(c)) == Some(wanted.as_str()) {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// A summary's JSON without the wall-clock fields, for comparisons.
fn deterministic_summary(json: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap_or(serde_json::Value::Null);
    if let Some(map) = v.as_object_mut() {
        for k in WALL_CLOCK_FIELDS {
            map.remove(k);
        }
    }
    v
}

/// The result of `Scenario.run()`.
///
/// - `summary`: a dict with the content of the `footwork` command's `summary.json`.
/// - `trajectory`: a dict of numpy arrays, one per column of the command's `trajectory.csv`
///   (every character, a `character` column; `trajectories` splits it by character), numbers
///   as float64, words (phase, gait, contact, support) as str arrays.
/// - `poses(character=0)`: (positions (F, J, 3), rotations (F, J, 4) as w, x, y, z) of every
///   recorded frame.
/// - `write(dir)`: the command's output files into `dir`.
///
/// Results pickle (scenario, summary and trajectories, and the rig file of a run on a
/// character); a result that crossed a process boundary computes its poses by running the
/// scenario again, which gives the same bits.
#[pyclass(module = "footwork")]
pub struct RunResult {
    scenario: footwork_scenes::Scenario,
    summary_json: String,
    csv: String,
    recordings: Option<Arc<Vec<Recording>>>,
    /// The user's rig the run is sized from and `write` also writes the animation on.
    character: Option<Arc<CharacterRig>>,
    /// That rig's file as given (what pickles).
    character_file: Option<crate::rig::CharacterFile>,
}

impl RunResult {
    /// Runs `scenario` without the GIL.
    pub fn run(
        py: Python<'_>,
        scenario: &Scenario,
        character: Option<(Arc<CharacterRig>, crate::rig::CharacterFile)>,
    ) -> PyResult<Self> {
        let (character, character_file) = match character {
            Some((rig, file)) => (Some(rig), Some(file)),
            None => (None, None),
        };
        let inner = sized(&scenario.inner, character.as_deref());
        let sim = py
            .detach(|| simulate(&inner, character.as_ref()))
            .map_err(PyRuntimeError::new_err)?;
        Ok(Self {
            scenario: scenario.inner.clone(),
            summary_json: sim.summary_json,
            csv: sim.csv,
            recordings: Some(Arc::new(sim.recordings)),
            character,
            character_file,
        })
    }

    /// The recordings, running the scenario again if this result was unpickled (and checking
    /// the new run's trajectories are the stored ones).
    fn recordings(&mut self, py: Python<'_>) -> PyResult<Arc<Vec<Recording>>> {
        if let Some(r) = &self.recordings {
            return Ok(r.clone());
        }
        let inner = sized(&self.scenario, self.character.as_deref());
        let sim = py
            .detach(|| simulate(&inner, self.character.as_ref()))
            .map_err(PyRuntimeError::new_err)?;
        if sim.csv != self.csv {
            return Err(PyRuntimeError::new_err(
                "running the scenario again gave a different trajectory (not deterministic)",
            ));
        }
        let r = Arc::new(sim.recordings);
        self.recordings = Some(r.clone());
        Ok(r)
    }
}

/// The scenario the run simulates: `scenario` sized from the user's rig where it does not
/// set the sizes itself (as `footwork run --character` sizes it).
fn sized(
    scenario: &footwork_scenes::Scenario,
    character: Option<&CharacterRig>,
) -> footwork_scenes::Scenario {
    match character {
        Some(rig) => rig.sized(scenario),
        None => scenario.clone(),
    }
}

/// Numpy columns of a CSV text: numbers as float64, anything else as str.
fn csv_columns<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let mut cells: Vec<Vec<&str>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (column, value) in cells.iter_mut().zip(line.split(',')) {
            column.push(value);
        }
    }
    let numpy = py.import("numpy")?;
    let d = PyDict::new(py);
    for (name, column) in header.iter().zip(&cells) {
        let numbers: Result<Vec<f64>, _> = column.iter().map(|c| c.parse::<f64>()).collect();
        match numbers {
            Ok(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
            Err(_) => d.set_item(
                name,
                numpy.call_method1("array", (PyList::new(py, column)?, "U"))?,
            )?,
        }
    }
    Ok(d)
}

#[pymethods]
impl RunResult {
    /// The content of `summary.json` as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.summary_json.as_str(),))
    }

    /// True when the run finished and every expectation of the scenario held.
    #[getter]
    fn passed(&self) -> bool {
        deterministic_summary(&self.summary_json)
            .get("passed")
            .and_then(serde_json::Value::as_bool)
            .unwrap_or(false)
    }

    /// The scenario that was run.
    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario {
            inner: self.scenario.clone(),
        }
    }

    /// The trajectory: one numpy array per column of `trajectory.csv`, every character's rows
    /// (frame by frame, the `character` column telling whose).
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        csv_columns(py, &self.csv)
    }

    /// Each character's rows of `trajectory`, in character order.
    #[getter]
    fn trajectories<'py>(&mut self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let count = deterministic_summary(&self.summary_json)
            .get("characters")
            .and_then(serde_json::Value::as_array)
            .map_or(0, Vec::len);
        (0..count)
            .map(|i| csv_columns(py, &character_rows(&self.csv, i)))
            .collect()
    }

    /// The full-body pose of every recorded frame of character `character`: positions
    /// (frames, joints, 3), m, world, and rotations (frames, joints, 4), quaternions (w, x,
    /// y, z), joint to world. Joints in the order of `joint_names()`.
    #[pyo3(signature = (character = 0))]
    fn poses<'py>(
        &mut self,
        py: Python<'py>,
        character: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let recordings = self.recordings(py)?;
        let rec = recordings.get(character).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "no character {character} (the run has {})",
                recordings.len()
            ))
        })?;
        let poses = py
            .detach(|| rec.poses(&PoseStyle::default()))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        let joints = rec.skeleton.joint_count();
        let mut pos = Array3::<f64>::zeros((poses.len(), joints, 3));
        let mut rot = Array3::<f64>::zeros((poses.len(), joints, 4));
        for (f, pose) in poses.iter().enumerate() {
            for (j, t) in pose.world.iter().enumerate() {
                for k in 0..3 {
                    pos[[f, j, k]] = t.translation_m[k];
                }
                let q = t.rotation;
                for (k, c) in [q.w, q.x, q.y, q.z].into_iter().enumerate() {
                    rot[[f, j, k]] = c;
                }
            }
        }
        Ok((
            pos.into_pyarray(py).into_any(),
            rot.into_pyarray(py).into_any(),
        ))
    }

    /// The joint names of character `character`'s skeleton (the J axis of `poses()`).
    #[pyo3(signature = (character = 0))]
    fn joint_names(&mut self, py: Python<'_>, character: usize) -> PyResult<Vec<String>> {
        let recordings = self.recordings(py)?;
        recordings
            .get(character)
            .map(|r| r.skeleton.names().to_vec())
            .ok_or_else(|| PyIndexError::new_err(format!("no character {character}")))
    }

    /// Writes the `footwork` command's output files (summary.json, trajectory.csv,
    /// animation.glb, report.html, plots/, as `footwork run` with its defaults) into `dir` by running the scenario through the command's own
    /// writer; returns the folder. The folder rules are the command's: an existing folder
    /// that is neither empty nor an earlier footwork output is refused with
    /// `FileExistsError`, and nothing in it is touched. The run is checked
    /// to measure what this result holds.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<String> {
        let scenario = self.scenario.clone();
        let mut options = footwork_output::RunOptions::default();
        options.character = self.character.clone();
        let outcome = py
            .detach(|| footwork_output::write_run_outputs(&scenario, &dir, &options))
            .map_err(|e| match e {
                footwork_output::OutputError::Scenario(s) => scenario_error(py, &s),
                footwork_output::OutputError::Io { .. } => PyOSError::new_err(e.to_string()),
                footwork_output::OutputError::OutputInTheWay(_) => {
                    PyFileExistsError::new_err(e.to_string())
                }
                footwork_output::OutputError::Usage(_) => PyValueError::new_err(e.to_string()),
                footwork_output::OutputError::Failed(_) => PyRuntimeError::new_err(e.to_string()),
            })?;
        let written = footwork_output::summary_json(&outcome.summary);
        if deterministic_summary(&written) != deterministic_summary(&self.summary_json) {
            return Err(PyRuntimeError::new_err(format!(
                "the files in `{}` measure a different run than this result (not deterministic)",
                outcome.dir.display()
            )));
        }
        Ok(outcome.dir.to_string_lossy().into_owned())
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, PickledResult<'py>)> {
        let character = self.character_file.as_ref().map(|f| {
            (
                PyBytes::new(py, &f.bytes),
                f.ext.clone(),
                f.bone_map.clone(),
            )
        });
        let rebuild = py.import("footwork._footwork")?.getattr("_run_result")?;
        Ok((
            rebuild,
            (
                self.scenario.text.clone(),
                self.scenario.source_name.clone(),
                self.summary_json.clone(),
                self.csv.clone(),
                character,
            ),
        ))
    }

    /// Equal when the same scenario measured the same (wall-clock time aside) with the same
    /// trajectories.
    fn __eq__(&self, other: &Self) -> bool {
        self.scenario.text == other.scenario.text
            && self.csv == other.csv
            && deterministic_summary(&self.summary_json)
                == deterministic_summary(&other.summary_json)
    }

    fn __repr__(&self) -> String {
        let s = deterministic_summary(&self.summary_json);
        format!(
            "RunResult(scenario={:?}, passed={}, steps={}, fell={})",
            self.scenario.name,
            self.passed(),
            s.get("steps").unwrap_or(&serde_json::Value::Null),
            s.get("fell").unwrap_or(&serde_json::Value::Null),
        )
    }
}

/// Rebuilds an unpickled `RunResult` (its poses are computed again on demand; a rig file is
/// read again).
#[pyfunction]
#[pyo3(signature = (text, source, summary_json, csv, character = None))]
pub fn _run_result(
    py: Python<'_>,
    text: &str,
    source: &str,
    summary_json: String,
    csv: String,
    character: Option<(Vec<u8>, String, Option<String>)>,
) -> PyResult<RunResult> {
    let character_file = character.map(|(bytes, ext, bone_map)| crate::rig::CharacterFile {
        bytes,
        ext,
        bone_map,
    });
    let rig = character_file
        .as_ref()
        .map(|f| f.rig().map(Arc::new))
        .transpose()?;
    let scenario = footwork_scenes::parse(text, source).map_err(|e| scenario_error(py, &e))?;
    if serde_json::from_str::<serde_json::Value>(&summary_json).is_err() {
        return Err(PyValueError::new_err(
            "a pickled RunResult with a broken summary",
        ));
    }
    Ok(RunResult {
        scenario,
        summary_json,
        csv,
        recordings: None,
        character: rig,
        character_file,
    })
}
