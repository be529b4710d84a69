//! The native module `footwork._footwork` of the Python package `footwork`: scenarios, runs
//! and live worlds, with numpy arrays for everything that is numbers. The pure-Python parts
//! (`sweep`, `ray_map`) are in `python/footwork/`.

mod edit;
mod errors;
mod params;
mod rig;
mod run;
mod scenario;
mod world;

use pyo3::prelude::*;

/// The extension module: every class, function and exception of the package.
#[pymodule]
fn _footwork(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<world::World>()?;
    m.add_class::<run::RunResult>()?;
    m.add_function(wrap_pyfunction!(run::_run_result, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::builtins, m)?)?;
    m.add_function(wrap_pyfunction!(rig::sample_rig, m)?)?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("ParameterError", py.get_type::<params::ParameterError>())?;
    // The codes of the state's enumerations (`footwork_embed::codes`, the C library's and the
    // viewer's): {"phase": {"standing": 0, ...}, "gait": {...}, ...}.
    let tables = pyo3::types::PyDict::new(py);
    for t in footwork_embed::codes::TABLES {
        let values = pyo3::types::PyDict::new(py);
        for (name, code) in t.values {
            values.set_item(name, code)?;
        }
        tables.set_item(t.name, values)?;
    }
    m.add("CODES", tables)?;
    // The gait names by code (`World.state()["gait"]`), as `trajectory.csv` writes them.
    let gaits: Vec<&str> = world::GAITS.iter().map(|g| g.name()).collect();
    m.add("GAITS", pyo3::types::PyTuple::new(py, gaits)?)?;
    Ok(())
}
