//! `footwork.World`: a live simulation (`footwork_embed::Simulation`) that Python commands,
//! steps with the GIL released, and reads as numpy arrays of every character at once.

use footwork_embed::glam::{DVec2, DVec3};
use footwork_embed::{
    codes, EmbedError, FootContact, FootstepKind, Gait, Simulation, SupportBody, WorldParams,
};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{scenario_error, SimulationError};
use crate::scenario::Scenario;

/// Maps an embedding-API error to the Python exception of its kind.
pub fn embed_error(py: Python<'_>, e: &EmbedError) -> PyErr {
    match e {
        EmbedError::Scenario(s) => scenario_error(py, s),
        EmbedError::Param(p) => crate::params::param_error(py, p, &[]),
        EmbedError::UnknownId { .. } | EmbedError::Removed { .. } => {
            PyIndexError::new_err(e.to_string())
        }
        EmbedError::Diverged { .. } => SimulationError::new_err(e.to_string()),
        EmbedError::Skeleton { .. } | EmbedError::Pose { .. } => {
            PyRuntimeError::new_err(e.to_string())
        }
        EmbedError::Rig { .. } => PyValueError::new_err(e.to_string()),
        EmbedError::NoRig { .. } => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A three-vector from a Python sequence of three numbers, each finite.
fn vec3(v: [f64; 3], what: &str) -> PyResult<DVec3> {
    finite(&v, what)?;
    Ok(DVec3::from_array(v))
}

fn finite(values: &[f64], what: &str) -> PyResult<()> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "`{what}` = {values:?}: allowed finite numbers"
        )))
    }
}

/// The gaits in the order of their codes in `state()["gait"]`: `footwork.GAITS`.
pub const GAITS: [Gait; 3] = [Gait::Standing, Gait::Walking, Gait::Running];

/// A code of `footwork_embed::codes` that is never negative (phase, gait, contact, foot,
/// event kind) in a `uint8` numpy column.
fn small(code: i32) -> u8 {
    u8::try_from(code).unwrap_or(u8::MAX)
}

/// A live world: terrain, bridge, boxes and characters, stepped at a fixed time step.
///
/// `World()` is an empty world on flat ground; `Scenario.world()` (or
/// `World.from_scenario(s)`) is a scenario's world with its characters and their timed
/// commands. Commands given here replace a character's scheduled ones from then on.
/// `step(n)` runs without the GIL. `state()` returns numpy arrays over every character
/// (row = character id).
#[pyclass(module = "footwork")]
pub struct World {
    sim: Simulation,
}

impl World {
    /// Wraps a simulation.
    pub fn from_simulation(sim: Simulation) -> Self {
        Self { sim }
    }

    /// The ids a call is about: `id` alone (refused if it was never handed out or was
    /// removed), or every live character in increasing id order when `id` is None.
    fn ids(&self, py: Python<'_>, id: Option<usize>) -> PyResult<Vec<usize>> {
        let live = self.sim.character_ids();
        match id {
            Some(i) if live.binary_search(&i).is_ok() => Ok(vec![i]),
            Some(i) if i < self.sim.next_character_id() => {
                Err(embed_error(py, &EmbedError::Removed { id: i }))
            }
            Some(i) => Err(embed_error(
                py,
                &EmbedError::UnknownId {
                    kind: "character",
                    id: i,
                    count: self.sim.next_character_id(),
                },
            )),
            None => Ok(live.to_vec()),
        }
    }

    /// Applies `f` to character `id`, or to every character when `id` is None.
    fn each(
        &mut self,
        py: Python<'_>,
        id: Option<usize>,
        mut f: impl FnMut(&mut Simulation, usize) -> Result<(), EmbedError>,
    ) -> PyResult<()> {
        for i in self.ids(py, id)? {
            f(&mut self.sim, i).map_err(|e| embed_error(py, &e))?;
        }
        Ok(())
    }
}

#[pymethods]
impl World {
    /// An empty world on flat ground at y = 0 with this fixed step (s, in [1/1000, 1/30]) and
    /// gravity (m/s^2).
    #[new]
    #[pyo3(signature = (dt_s = footwork_embed::WorldParams::default().dt_s, gravity_mps2 = 9.8))]
    fn new(py: Python<'_>, dt_s: f64, gravity_mps2: f64) -> PyResult<Self> {
        finite(&[dt_s, gravity_mps2], "dt_s, gravity_mps2")?;
        let params = WorldParams {
            dt_s,
            gravity_mps2,
            ..WorldParams::default()
        };
        Simulation::new(params)
            .map(Self::from_simulation)
            .map_err(|e| embed_error(py, &e))
    }

    /// The live world of a scenario at time 0 (the same as `scenario.world()`).
    #[staticmethod]
    fn from_scenario(py: Python<'_>, scenario: &Scenario) -> PyResult<Self> {
        Simulation::from_scenario(&scenario.inner)
            .map(Self::from_simulation)
            .map_err(|e| embed_error(py, &e))
    }

    /// Adds a character standing at ground point `position_xz_m` = (x, z) facing
    /// `heading_rad` (0 = +Z) and returns its id. `params` are character parameters by the
    /// names of the scenario format (`{"mass_kg": 80.0, "friction_coefficient": 0.5}`; a leg
    /// model's dotted, `"leg.impulse.restitution"`, or nested as a file writes it); the rest
    /// keep their defaults, which follow a given `leg_rest_length_m`, and a
    /// `leg.spring_damper` parameter selects the spring-damper leg. A value that is not a
    /// number raises `TypeError`; an unknown name or a value out of range `ParameterError`
    /// (a `ValueError` whose `field`, `value` and `allowed` are the caller's key, its value and
    /// the range). Nothing is added on error.
    #[pyo3(signature = (position_xz_m = (0.0, 0.0), heading_rad = 0.0, velocity_mps = (0.0, 0.0, 0.0), params = None))]
    fn add_character(
        &mut self,
        py: Python<'_>,
        position_xz_m: (f64, f64),
        heading_rad: f64,
        velocity_mps: (f64, f64, f64),
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<usize> {
        finite(&[position_xz_m.0, position_xz_m.1], "position_xz_m")?;
        finite(&[heading_rad], "heading_rad")?;
        let velocity = vec3(velocity_mps.into(), "velocity_mps")?;
        let (params, pairs) = crate::params::character_params(py, params)?;
        let init = footwork_embed::CharacterInit {
            position_xz: DVec2::new(position_xz_m.0, position_xz_m.1),
            heading_rad,
            velocity_mps: velocity,
            ..footwork_embed::CharacterInit::default()
        };
        self.sim
            .add_character(params, init)
            .map_err(|e| crate::params::add_error(py, &e, &pairs))
    }

    /// Sets one parameter of a live character by its table name (`friction_coefficient`,
    /// `leg.impulse.restitution`, a flag as 0 or 1; `footwork_embed::Simulation::set_param`,
    /// the C library's path). Checked against its range (`ParameterError`, a `ValueError`); mass
    /// and body kind stay as built. On error nothing changes.
    #[pyo3(signature = (name, value, id = None))]
    fn set_param(
        &mut self,
        py: Python<'_>,
        name: &str,
        value: f64,
        id: Option<usize>,
    ) -> PyResult<()> {
        finite(&[value], name)?;
        let pairs = [(name.to_string(), value)];
        for i in self.ids(py, id)? {
            self.sim
                .set_param(i, name, value)
                .map_err(|e| crate::params::add_error(py, &e, &pairs))?;
        }
        Ok(())
    }

    /// One parameter of character `id` by its table name (a flag as 0 or 1).
    fn param(&self, py: Python<'_>, id: usize, name: &str) -> PyResult<f64> {
        self.sim.param(id, name).map_err(|e| embed_error(py, &e))
    }

    /// Stand balanced (character `id`, or every character when `id` is None).
    #[pyo3(signature = (id = None))]
    fn stand(&mut self, py: Python<'_>, id: Option<usize>) -> PyResult<()> {
        self.each(py, id, |s, i| s.stand(i))
    }

    /// Walk at the horizontal velocity `velocity_xz_mps` = (vx, vz), m/s (world).
    #[pyo3(signature = (velocity_xz_mps, id = None))]
    fn walk(
        &mut self,
        py: Python<'_>,
        velocity_xz_mps: (f64, f64),
        id: Option<usize>,
    ) -> PyResult<()> {
        let v = DVec2::new(velocity_xz_mps.0, velocity_xz_mps.1);
        finite(&[v.x, v.y], "velocity_xz_mps")?;
        self.each(py, id, |s, i| s.walk_velocity(i, v))
    }

    /// Walk through the ground points `waypoints_xz_m` [(x, z), ...] at `speed_mps` and stand
    /// at the last.
    #[pyo3(signature = (waypoints_xz_m, speed_mps = 1.0, id = None))]
    fn walk_path(
        &mut self,
        py: Python<'_>,
        waypoints_xz_m: Vec<(f64, f64)>,
        speed_mps: f64,
        id: Option<usize>,
    ) -> PyResult<()> {
        let points: Vec<DVec2> = waypoints_xz_m
            .iter()
            .map(|&(x, z)| DVec2::new(x, z))
            .collect();
        for p in &points {
            finite(&[p.x, p.y], "waypoints_xz_m")?;
        }
        finite(&[speed_mps], "speed_mps")?;
        self.each(py, id, |s, i| s.walk_path(i, &points, speed_mps))
    }

    /// Turn on the spot to `heading_rad` (0 = +Z, pi/2 = +X) and stand.
    #[pyo3(signature = (heading_rad, id = None))]
    fn face(&mut self, py: Python<'_>, heading_rad: f64, id: Option<usize>) -> PyResult<()> {
        finite(&[heading_rad], "heading_rad")?;
        self.each(py, id, |s, i| s.face(i, heading_rad))
    }

    /// Pushes from now: `force_n` (N, world) for `duration_s` at `point_body_m` (m, body frame,
    /// from the CoM). The impulse is `force_n * duration_s`.
    #[pyo3(signature = (force_n, duration_s, id = None, point_body_m = (0.0, 0.0, 0.0)))]
    fn push(
        &mut self,
        py: Python<'_>,
        force_n: (f64, f64, f64),
        duration_s: f64,
        id: Option<usize>,
        point_body_m: (f64, f64, f64),
    ) -> PyResult<()> {
        let f = vec3(force_n.into(), "force_n")?;
        let p = vec3(point_body_m.into(), "point_body_m")?;
        finite(&[duration_s], "duration_s")?;
        self.each(py, id, |s, i| s.push(i, f, duration_s, p))
    }

    /// A constant pull `force_n` (N, world) from now on, replacing earlier pulls; (0, 0, 0)
    /// removes them.
    #[pyo3(signature = (force_n, id = None))]
    fn pull(
        &mut self,
        py: Python<'_>,
        force_n: (f64, f64, f64),
        id: Option<usize>,
    ) -> PyResult<()> {
        let f = vec3(force_n.into(), "force_n")?;
        self.each(py, id, |s, i| s.set_pull(i, f))
    }

    /// Steps `n` times (the scenario's timed commands applied as they fall due) without
    /// holding the GIL. A divergence raises `SimulationError` and stops the world.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let sim = &mut self.sim;
        py.detach(|| sim.step(n)).map_err(|e| embed_error(py, &e))
    }

    /// Steps `n` times like `step` and returns (wall-clock ns, on-CPU ns of the process, every
    /// thread, the core's worker threads included) that the Rust stepping took, timed inside Rust: the benchmark's reference for the cost of the
    /// Python call around it (`python/bench/step_overhead.py`).
    fn _step_timed(&mut self, py: Python<'_>, n: u64) -> PyResult<(u64, u64)> {
        let sim = &mut self.sim;
        let (result, wall_ns, cpu_ns) = py.detach(|| {
            let cpu_start = process_cpu_ns();
            let start = std::time::Instant::now();
            let result = sim.step(n);
            let wall_ns = start.elapsed().as_nanos() as u64;
            (result, wall_ns, process_cpu_ns().saturating_sub(cpu_start))
        });
        result.map_err(|e| embed_error(py, &e))?;
        Ok((wall_ns, cpu_ns))
    }

    /// Simulated time, s.
    #[getter]
    fn time_s(&self) -> f64 {
        self.sim.world().time_s()
    }

    /// Steps taken since the start.
    #[getter]
    fn step_index(&self) -> u64 {
        self.sim.world().step_index()
    }

    /// The fixed time step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.sim.world().dt_s()
    }

    /// Number of characters (ids 0..n until one is removed: `character_ids`).
    #[getter]
    fn character_count(&self) -> usize {
        self.sim.character_count()
    }

    /// The live characters' ids in increasing order: the rows of `state()` and `poses()`.
    /// Ids are handed out once, so after `remove_character` they are no longer 0..n.
    #[getter]
    fn character_ids(&self) -> Vec<usize> {
        self.sim.character_ids().to_vec()
    }

    /// Removes character `id` (its state, commands, pushes, pulls and rig); the others keep
    /// their ids and step as in a world that never held it. Its id is not handed out again:
    /// a later call with it raises `IndexError` ("was removed"), as an id never handed out
    /// does.
    fn remove_character(&mut self, py: Python<'_>, id: usize) -> PyResult<()> {
        self.sim
            .remove_character(id)
            .map_err(|e| embed_error(py, &e))
    }

    /// The state digest (an integer): equal across machines and thread counts for the same
    /// scenario and step, and equal to the `footwork` command's and the C library's.
    fn digest(&self) -> u64 {
        self.sim.digest()
    }

    /// Every character's state as numpy arrays, row i = the character `character_ids[i]`
    /// (its id in the column `id`, (N,) int64; ids are 0..N until one is removed): `com_m` (N, 3),
    /// `velocity_mps` (N, 3), `orientation_wxyz` (N, 4, body to world), `angular_velocity_rps`
    /// (N, 3), `feet_m` (N, 2, 3, left then right), `hips_m` (N, 2, 3), `contact` (N, 2 bool,
    /// in stance), `foot_state` (N, 2: the `footwork.CODES["contact"]` codes, 0 stance, 1
    /// swing, 2 flight), `slipping` (N, 2 bool), `leg_length_m` (N, 2), `phase` (N:
    /// `CODES["phase"]`, 0 standing, 1 stepping, 2 flight), `swing_foot` (N: the stepping
    /// foot, `CODES["foot"]`, 0 left, 1 right; -1 when not stepping), `gait` (N:
    /// `CODES["gait"]`, 0 standing, 1 walking, 2 running, the index in `footwork.GAITS`),
    /// `fallen` (N bool), `steps` (N), `slips` (N), `heading_rad` (N), `state` (N: the gait
    /// controller's `CODES["state"]`, 0 walking, 1 running, 2 falling, 3 lying, 4 getting
    /// up), `state_detail` (N: falling its `CODES["fall_kind"]`, lying its
    /// `CODES["lying_pose"]`, getting up its `CODES["get_up_stage"]`; -1 otherwise),
    /// `state_phase` (N: progress through that state or stage, 0 to 1), the command
    /// governor's `governed_speed_mps` (N: the speed asked of the gait), `speed_limit_mps` (N:
    /// the fastest it allows now) and `limited_by` (N: why the speed is below the command,
    /// `CODES["limit"]`, 0 none; `governed(id)` gives it by name), and `time_s`.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let n = self.sim.character_count();
        let mut com = Array2::<f64>::zeros((n, 3));
        let mut vel = Array2::<f64>::zeros((n, 3));
        let mut ang = Array2::<f64>::zeros((n, 3));
        let mut quat = Array2::<f64>::zeros((n, 4));
        let mut feet = Array3::<f64>::zeros((n, 2, 3));
        let mut hips = Array3::<f64>::zeros((n, 2, 3));
        let mut contact = Array2::<bool>::from_elem((n, 2), false);
        let mut foot_state = Array2::<u8>::zeros((n, 2));
        let mut slipping = Array2::<bool>::from_elem((n, 2), false);
        let mut legs = Array2::<f64>::zeros((n, 2));
        let mut on_plank = Array2::<bool>::from_elem((n, 2), false);
        let mut phase = Array1::<u8>::zeros(n);
        let mut swing_foot = Array1::<i8>::zeros(n);
        let mut gait = Array1::<u8>::zeros(n);
        let mut fallen = Array1::<bool>::from_elem(n, false);
        let mut steps = Array1::<u32>::zeros(n);
        let mut slips = Array1::<u32>::zeros(n);
        let mut heading = Array1::<f64>::zeros(n);
        let mut state = Array1::<u8>::zeros(n);
        let mut state_detail = Array1::<i8>::zeros(n);
        let mut state_phase = Array1::<f64>::zeros(n);
        let mut governed_speed = Array1::<f64>::zeros(n);
        let mut speed_limit = Array1::<f64>::zeros(n);
        let mut limited_by = Array1::<u8>::zeros(n);
        let ids = Array1::from_iter(self.sim.character_ids().iter().map(|&id| id as i64));
        for (i, f) in self.sim.frames().enumerate() {
            for k in 0..3 {
                com[[i, k]] = f.com_pos_world[k];
                vel[[i, k]] = f.com_vel_world[k];
                ang[[i, k]] = f.ang_vel_world[k];
            }
            let q = f.orientation;
            for (k, c) in [q.w, q.x, q.y, q.z].into_iter().enumerate() {
                quat[[i, k]] = c;
            }
            for (s, foot) in f.feet.iter().enumerate() {
                for k in 0..3 {
                    feet[[i, s, k]] = foot.pos_world[k];
                    hips[[i, s, k]] = foot.hip_pos_world[k];
                }
                contact[[i, s]] = foot.contact == FootContact::Stance;
                foot_state[[i, s]] = small(codes::contact(foot.contact));
                slipping[[i, s]] = foot.slipping;
                legs[[i, s]] = foot.leg_length_m;
                on_plank[[i, s]] = foot.support != SupportBody::Ground;
            }
            phase[i] = small(codes::phase(f.phase));
            // -1 (no foot) or a foot's code.
            swing_foot[i] = i8::try_from(codes::swing_foot(f.phase)).unwrap_or(i8::MAX);
            gait[i] = small(codes::gait(f.gait));
            fallen[i] = f.fall_time_s.is_some();
            steps[i] = f.steps;
            slips[i] = f.slips;
            heading[i] = f.heading_rad;
            state[i] = small(codes::state(f.controller.state));
            state_detail[i] =
                i8::try_from(codes::state_detail(f.controller.state)).unwrap_or(i8::MAX);
            state_phase[i] = f.controller.phase;
            governed_speed[i] = f.governed.speed_mps;
            speed_limit[i] = f.governed.speed_limit_mps;
            limited_by[i] = small(codes::limit(f.governed.limited_by));
        }
        let d = PyDict::new(py);
        d.set_item("time_s", self.sim.world().time_s())?;
        d.set_item("id", ids.into_pyarray(py))?;
        d.set_item("com_m", com.into_pyarray(py))?;
        d.set_item("velocity_mps", vel.into_pyarray(py))?;
        d.set_item("orientation_wxyz", quat.into_pyarray(py))?;
        d.set_item("angular_velocity_rps", ang.into_pyarray(py))?;
        d.set_item("feet_m", feet.into_pyarray(py))?;
        d.set_item("hips_m", hips.into_pyarray(py))?;
        d.set_item("contact", contact.into_pyarray(py))?;
        d.set_item("foot_state", foot_state.into_pyarray(py))?;
        d.set_item("slipping", slipping.into_pyarray(py))?;
        d.set_item("on_plank", on_plank.into_pyarray(py))?;
        d.set_item("leg_length_m", legs.into_pyarray(py))?;
        d.set_item("phase", phase.into_pyarray(py))?;
        d.set_item("swing_foot", swing_foot.into_pyarray(py))?;
        d.set_item("gait", gait.into_pyarray(py))?;
        d.set_item("fallen", fallen.into_pyarray(py))?;
        d.set_item("steps", steps.into_pyarray(py))?;
        d.set_item("slips", slips.into_pyarray(py))?;
        d.set_item("heading_rad", heading.into_pyarray(py))?;
        d.set_item("state", state.into_pyarray(py))?;
        d.set_item("state_detail", state_detail.into_pyarray(py))?;
        d.set_item("state_phase", state_phase.into_pyarray(py))?;
        d.set_item("governed_speed_mps", governed_speed.into_pyarray(py))?;
        d.set_item("speed_limit_mps", speed_limit.into_pyarray(py))?;
        d.set_item("limited_by", limited_by.into_pyarray(py))?;
        Ok(d)
    }

    /// What the command governor made of character `id`'s command in the last step, a dict:
    /// `speed_mps` (the speed the gait was asked for along the heading, m/s: the command's,
    /// or less when limited), `speed_limit_mps` (the fastest the governor allows now, m/s:
    /// the least of the leg's top speed and the footholds', the stairs' and the slope's
    /// limits) and `limited_by` (why the speed is below the command, a str of
    /// `CODES["limit"]`: "leg_speed", "footholds", "stairs", "slope", "turn",
    /// "acceleration", "deceleration"; None when it is the command's). An unknown or
    /// removed id: `IndexError`.
    #[pyo3(signature = (id = 0))]
    fn governed<'py>(&self, py: Python<'py>, id: usize) -> PyResult<Bound<'py, PyDict>> {
        let g = self.sim.governed(id).map_err(|e| embed_error(py, &e))?;
        let d = PyDict::new(py);
        d.set_item("speed_mps", g.speed_mps)?;
        d.set_item("speed_limit_mps", g.speed_limit_mps)?;
        d.set_item("limited_by", g.limited_by.map(|l| l.name()))?;
        Ok(d)
    }

    /// Every character's full-body pose now: `(positions, rotations)` of shapes (N, J, 3), m,
    /// world, and (N, J, 4) quaternions (w, x, y, z), joint to world; row i is the character
    /// `character_ids[i]`. Joints in the order of `joint_names()`.
    fn poses<'py>(&mut self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let ids = self.sim.character_ids().to_vec();
        let n = ids.len();
        let joints = match ids.first() {
            None => 0,
            Some(&first) => self
                .sim
                .skeleton(first)
                .map_err(|e| embed_error(py, &e))?
                .joint_count(),
        };
        let mut pos = Array3::<f64>::zeros((n, joints, 3));
        let mut rot = Array3::<f64>::zeros((n, joints, 4));
        let mut pose = None;
        for (i, &id) in ids.iter().enumerate() {
            let p = match pose.as_mut() {
                None => pose.insert(self.sim.pose(id).map_err(|e| embed_error(py, &e))?),
                Some(p) => {
                    self.sim.pose_into(id, p).map_err(|e| embed_error(py, &e))?;
                    p
                }
            };
            if p.world.len() != joints {
                return Err(PyRuntimeError::new_err(format!(
                    "character {id} has {} joints, character {} has {joints}",
                    p.world.len(),
                    ids[0]
                )));
            }
            for (j, t) in p.world.iter().enumerate() {
                for k in 0..3 {
                    pos[[i, j, k]] = t.translation_m[k];
                }
                let q = t.rotation;
                for (k, c) in [q.w, q.x, q.y, q.z].into_iter().enumerate() {
                    rot[[i, j, k]] = c;
                }
            }
        }
        Ok((
            pos.into_pyarray(py).into_any(),
            rot.into_pyarray(py).into_any(),
        ))
    }

    /// Binds a user's character to character `id`: `character` a `.glb`, `.gltf` (buffers
    /// embedded) or `.bvh` file, by path or as its bytes; `bone_map` a path to a TOML bone map,
    /// a dict of footwork joint -> rig bone, or None (the bones found by their names). From
    /// now on `rig_pose(id)` poses it. Returns the rig's `bone_names`, `bone_parents`,
    /// `hips_bone`, `metres_per_unit` and the character `params` its size implies
    /// (`leg_rest_length_m`, `hip_half_width_m`, `foot_length_m`: give them to
    /// `add_character` for the soles to land on the contacts; the bound character keeps its
    /// own). A bad file or map raises `ValueError` naming what is wrong (nothing is bound), a
    /// wrong type `TypeError`.
    #[pyo3(signature = (character, bone_map = None, id = 0))]
    fn bind_rig<'py>(
        &mut self,
        py: Python<'py>,
        character: &Bound<'py, PyAny>,
        bone_map: Option<&Bound<'py, PyAny>>,
        id: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.ids(py, Some(id))?;
        let target = crate::rig::load(character, bone_map)?;
        let info = crate::rig::describe(py, &target)?;
        self.sim
            .bind_rig(id, target)
            .map_err(|e| embed_error(py, &e))?;
        Ok(info)
    }

    /// Character `id`'s bound rig posed now, in the rig's bone order: `local_rotations`
    /// (B, 4) quaternions (w, x, y, z), each bone relative to its parent (roots: the scene),
    /// as an engine or Blender sets them; `hips_translation` (3,) the hips bone's translation
    /// relative to its parent, the rig's unit (the other bones keep their rest
    /// translations); `hips_bone`; `positions` (B, 3) every bone's origin in footwork's
    /// world axes, the rig's unit; `soles_m` (2, 3) the left and right soles, m. No rig
    /// bound: `RuntimeError`.
    #[pyo3(signature = (id = 0))]
    fn rig_pose<'py>(&mut self, py: Python<'py>, id: usize) -> PyResult<Bound<'py, PyDict>> {
        let pose = self.sim.rig_pose(id).map_err(|e| embed_error(py, &e))?;
        let local = self
            .sim
            .rig_local_pose(id)
            .map_err(|e| embed_error(py, &e))?;
        crate::rig::pose_dict(py, &pose, &local)
    }

    /// Names of the skeleton's joints (the J axis of `poses()`), parents before children.
    fn joint_names(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        skeleton_of(py, &self.sim).map(|s| s.names().to_vec())
    }

    /// Parent index of each joint (-1 for the root).
    fn joint_parents(&self, py: Python<'_>) -> PyResult<Vec<i64>> {
        skeleton_of(py, &self.sim).map(|s| {
            s.parents()
                .iter()
                .map(|p| p.map_or(-1, |p| p as i64))
                .collect()
        })
    }

    /// Removes and returns the footstep events since the last call, as arrays: `time_s`,
    /// `character`, `foot` (`CODES["foot"]`: 0 left, 1 right), `kind` (`CODES["event_kind"]`:
    /// 0 touchdown, 1 lift-off), `touchdown` (bool; false = lift-off), `pos_m` (E, 3),
    /// `support` (`CODES["support"]`: -1 the ground, k plank k), `on_plank` (bool).
    fn events<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let events = self.sim.drain_events(usize::MAX);
        let e = events.len();
        let mut pos = Array2::<f64>::zeros((e, 3));
        for (i, ev) in events.iter().enumerate() {
            for k in 0..3 {
                pos[[i, k]] = ev.pos_world[k];
            }
        }
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&footwork_embed::FootstepEvent) -> f64| -> Bound<'py, PyArray1<f64>> {
            PyArray1::from_iter(py, events.iter().map(f))
        };
        d.set_item("time_s", col(&|ev| ev.time_s))?;
        d.set_item(
            "character",
            PyArray1::from_iter(py, events.iter().map(|ev| ev.character as u64)),
        )?;
        d.set_item(
            "foot",
            PyArray1::from_iter(py, events.iter().map(|ev| small(codes::foot(ev.foot)))),
        )?;
        d.set_item(
            "kind",
            PyArray1::from_iter(
                py,
                events.iter().map(|ev| small(codes::event_kind(ev.kind))),
            ),
        )?;
        d.set_item(
            "support",
            PyArray1::from_iter(py, events.iter().map(|ev| codes::support(ev.support))),
        )?;
        d.set_item(
            "touchdown",
            PyArray1::from_iter(
                py,
                events.iter().map(|ev| ev.kind == FootstepKind::Touchdown),
            ),
        )?;
        d.set_item("pos_m", pos.into_pyarray(py))?;
        d.set_item(
            "on_plank",
            PyArray1::from_iter(
                py,
                events.iter().map(|ev| ev.support != SupportBody::Ground),
            ),
        )?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "World(characters={}, time_s={}, dt_s={})",
            self.sim.character_count(),
            self.sim.world().time_s(),
            self.sim.world().dt_s()
        )
    }
}

fn skeleton_of<'a>(py: Python<'_>, sim: &'a Simulation) -> PyResult<&'a footwork_embed::Skeleton> {
    let Some(&first) = sim.character_ids().first() else {
        return Err(PyIndexError::new_err("the world has no characters"));
    };
    sim.skeleton(first).map_err(|e| embed_error(py, &e))
}

/// On-CPU time of the process, every thread, ns (`CLOCK_PROCESS_CPUTIME_ID`, the clock of
/// Python's `time.process_time_ns`), so that time spent descheduled on a shared machine is not
/// counted; 0 if the clock cannot be read.
#[allow(unsafe_code)]
fn process_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer to a local.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return 0;
    }
    (ts.tv_sec as u64) * 1_000_000_000 + ts.tv_nsec as u64
}
