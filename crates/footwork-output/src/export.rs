//! The animation and trajectory files of a run, written while it runs, in memory that grows
//! with the number of characters and not with their frames:
//!
//! - `trajectory.csv`: every character's frames as they come (a `character` column).
//! - `animation.glb`: the first `--animate N` characters and the bridge, resampled to `--fps`.
//!   glTF keeps each animated value's frames together and needs every length before the
//!   data, so the resampled frames go to a scratch file, channel after channel (a block of
//!   frames at a time), and the GLB is assembled from it at the end.
//! - `animation-NAME.bvh` (with `--bvh`): one per animated character, from the same scratch
//!   file.

use std::fs::File;
use std::io::{self, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use footwork_anim::{
    bvh_header, bvh_motion_line, EmitFrame, ExportRig, FrameLayout, GlbChannel, GlbCharacter,
    GlbOptions, GlbScene, LengthUnit, PathArea, PlankPose, Pose, PoseHistory, PoseStyle, Resampler,
    RestPose, Segment, Skeleton, TrajectoryCsv, WorldGeometry,
};
use footwork_core::World;
use footwork_scenes::Observer;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::output::StagedDir;
use crate::OutputError;

/// Default of `--fps`, frames per second: the rate of video and of most game engines' clips.
pub const DEFAULT_FPS: f64 = 30.0;

/// Default of `--animate`: how many characters (the first ones) the GLB animates. Enough for
/// every built-in and a small group; a crowd's GLB would otherwise be too large to open.
pub const DEFAULT_ANIMATE: usize = 32;

/// How long a command runs before it shows a progress bar (the environment variable
/// `FOOTWORK_PROGRESS_DELAY_S`, seconds, overrides it: the tests set 0).
pub const PROGRESS_DELAY: Duration = Duration::from_secs(1);

/// [`PROGRESS_DELAY`], or `FOOTWORK_PROGRESS_DELAY_S` when it holds a number of seconds.
fn progress_delay() -> Duration {
    std::env::var("FOOTWORK_PROGRESS_DELAY_S")
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0 && *s < 1.0e6)
        .map_or(PROGRESS_DELAY, Duration::from_secs_f64)
}

/// Bytes of resampled frames held in memory before they go to the scratch file.
const BLOCK_BYTES: usize = 8 << 20;

/// Bytes of CSV text held in memory before they are written.
const CSV_BUFFER_BYTES: usize = 1 << 20;

/// What a run exports, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportSettings {
    /// Frame rate of the BVH and GLB, frames per second.
    pub fps: f64,
    /// Number of characters (the first ones) animated in the GLB and written as BVH.
    pub animate: usize,
    /// Write one BVH per animated character.
    pub bvh: bool,
    /// Length unit of the BVH.
    pub bvh_units: LengthUnit,
    /// Rest pose of the skeleton in the BVH and GLB.
    pub rest_pose: RestPose,
}

impl Default for ExportSettings {
    fn default() -> Self {
        Self {
            fps: DEFAULT_FPS,
            animate: DEFAULT_ANIMATE,
            bvh: false,
            bvh_units: LengthUnit::Metres,
            rest_pose: RestPose::TPose,
        }
    }
}

impl ExportSettings {
    /// Checks the settings; the error names the option and its allowed values.
    pub fn check(&self) -> Result<(), OutputError> {
        footwork_anim::check_fps(self.fps).map_err(|_| {
            OutputError::usage(format!(
                "--fps = {}: allowed a number in (0, {}]",
                self.fps,
                footwork_anim::MAX_FPS
            ))
        })?;
        Ok(())
    }
}

/// The file name of each character's BVH: `animation-NAME.bvh` with the name made file-safe,
/// and when an earlier character has that file, `animation-NAME-I.bvh` with the character's
/// index `I` (then `animation-NAME-I-K.bvh`, K = 2, 3, ..., until the name is free): every
/// character has a file of its own.
pub fn bvh_file_names(names: &[&str]) -> Vec<String> {
    let mut taken = std::collections::HashSet::with_capacity(names.len());
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        let safe = crate::file_safe(name);
        let mut file = format!("animation-{safe}.bvh");
        let mut k = 1;
        while taken.contains(&file) {
            file = if k == 1 {
                format!("animation-{safe}-{i}.bvh")
            } else {
                format!("animation-{safe}-{i}-{k}.bvh")
            };
            k += 1;
        }
        taken.insert(file.clone());
        out.push(file);
    }
    out
}

/// Frames stored value group by value group ("channel-major"): each segment of the record
/// has its region of the scratch file holding all its frames one after the other, which is
/// the order a GLB wants them in.
struct ChannelStore {
    path: PathBuf,
    file: File,
    layout: FrameLayout,
    /// Frames each segment's region has room for.
    capacity: u64,
    /// Records not yet written, one after the other.
    block: Vec<f64>,
    block_frames: usize,
    block_first: u64,
    frames: u64,
}

impl ChannelStore {
    fn create(path: PathBuf, layout: FrameLayout, capacity: u64) -> Result<Self, OutputError> {
        let file = File::options()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| OutputError::io(&path, "cannot create scratch file", e))?;
        let record_bytes = layout.len().max(1) * 8;
        Ok(Self {
            path,
            file,
            block_frames: (BLOCK_BYTES / record_bytes).max(1),
            layout,
            capacity,
            block: Vec::new(),
            block_first: 0,
            frames: 0,
        })
    }

    fn push(&mut self, record: &[f64]) -> io::Result<()> {
        if self.frames >= self.capacity {
            return Err(io::Error::other(
                "more animation frames than the run's length allows",
            ));
        }
        self.block.extend_from_slice(record);
        self.frames += 1;
        if self.block.len() >= self.block_frames * self.layout.len() {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the block's frames into each segment's region.
    fn flush(&mut self) -> io::Result<()> {
        let len = self.layout.len();
        if len == 0 || self.block.is_empty() {
            self.block.clear();
            return Ok(());
        }
        let frames = self.block.len() / len;
        let mut bytes = Vec::with_capacity(frames * 32);
        for (offset, segment) in self.layout.segments() {
            let width = segment.width();
            bytes.clear();
            for f in 0..frames {
                for v in &self.block[f * len + offset..f * len + offset + width] {
                    bytes.extend_from_slice(&v.to_le_bytes());
                }
            }
            let at = (offset as u64 * self.capacity + self.block_first * width as u64) * 8;
            self.file.seek(SeekFrom::Start(at))?;
            self.file.write_all(&bytes)?;
        }
        self.block_first += frames as u64;
        self.block.clear();
        Ok(())
    }

    /// Every frame of the segment at value `offset` (of `width` values), into `out`.
    fn read_segment(&mut self, offset: usize, width: usize, out: &mut Vec<f64>) -> io::Result<()> {
        let count = self.frames as usize * width;
        let mut bytes = vec![0u8; count * 8];
        self.file
            .seek(SeekFrom::Start(offset as u64 * self.capacity * 8))?;
        self.file.read_exact(&mut bytes)?;
        out.extend(
            bytes
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])),
        );
        Ok(())
    }
}

/// Sends resampled frames to the store.
struct ToStore<'a>(&'a mut ChannelStore);

impl EmitFrame for ToStore<'_> {
    type Error = io::Error;
    fn emit(&mut self, _frame: u64, record: &[f64]) -> io::Result<()> {
        self.0.push(record)
    }
}

/// One animated character.
struct Animated {
    id: usize,
    name: String,
    /// The skeleton the pose is computed on.
    skeleton: Skeleton,
    rig: ExportRig,
    /// Offset of its record in the whole frame record.
    offset: usize,
    /// What its pose carries from frame to frame (the frames come in order).
    history: PoseHistory,
}

/// The progress bar of a command: hidden until the command has run for [`PROGRESS_DELAY`],
/// and never drawn when stderr is not a terminal. Clones share the bar (for threads).
#[derive(Debug, Clone)]
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    delay: Duration,
    shown: Arc<AtomicBool>,
}

impl Progress {
    /// A bar over `total_s` simulated seconds.
    pub fn new(total_s: f64) -> Self {
        let bar = ProgressBar::with_draw_target(
            Some((total_s * 1000.0).round().max(1.0) as u64),
            ProgressDrawTarget::hidden(),
        );
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {msg} simulated, {elapsed} elapsed (eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self {
            bar,
            started: Instant::now(),
            delay: progress_delay(),
            shown: Arc::new(AtomicBool::new(false)),
        }
    }

    /// Adds `simulated_s` seconds of simulated time.
    pub fn advance(&self, simulated_s: f64) {
        if self.started.elapsed() >= self.delay && !self.shown.swap(true, Ordering::Relaxed) {
            // Hidden by indicatif when stderr is not a terminal.
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.inc((simulated_s * 1000.0).round() as u64);
        let total = self.bar.length().unwrap_or(0) as f64 / 1000.0;
        self.bar.set_message(format!(
            "{:.1} / {total:.1} s",
            self.bar.position() as f64 / 1000.0
        ));
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Writes a run's trajectory, GLB and BVH files while it runs (see the module documentation).
pub struct Exporter<'a> {
    staged: &'a StagedDir,
    /// Prepended to every file name (`""`, or `NAME/` in a demo).
    prefix: String,
    settings: ExportSettings,
    /// Character ids and names in scenario order.
    characters: Vec<(usize, String)>,
    geometry: WorldGeometry,
    style: PoseStyle,
    /// Simulated time of the whole run, s (sizes the scratch file).
    duration_s: f64,
    started: bool,
    error: Option<OutputError>,
    csv: Option<BufWriter<File>>,
    csv_rows: TrajectoryCsv,
    animated: Vec<Animated>,
    plank_offset: usize,
    planks_at_start: Vec<PlankPose>,
    area: PathArea,
    pose: Option<Pose>,
    record: Vec<f64>,
    resampler: Option<Resampler>,
    store: Option<ChannelStore>,
    progress: Option<Progress>,
    last_time_s: f64,
}

impl<'a> Exporter<'a> {
    /// An exporter into `staged` (file names after `prefix`) of the characters `characters` (id, name) of a world with
    /// `geometry`, over `duration_s` simulated seconds.
    pub fn new(
        staged: &'a StagedDir,
        prefix: &str,
        settings: ExportSettings,
        characters: Vec<(usize, String)>,
        geometry: WorldGeometry,
        duration_s: f64,
        progress: Option<Progress>,
    ) -> Self {
        Self {
            staged,
            prefix: prefix.to_string(),
            settings,
            characters,
            geometry,
            style: PoseStyle::default(),
            duration_s,
            started: false,
            error: None,
            csv: None,
            csv_rows: TrajectoryCsv::new(),
            animated: Vec::new(),
            plank_offset: 0,
            planks_at_start: Vec::new(),
            area: PathArea::default(),
            pose: None,
            record: Vec::new(),
            resampler: None,
            store: None,
            progress,
            last_time_s: 0.0,
        }
    }

    /// Opens the files and sizes the records from the world at time 0.
    fn start(&mut self, world: &World) -> Result<(), OutputError> {
        self.csv = Some(BufWriter::new(
            self.staged
                .create_file(&format!("{}trajectory.csv", self.prefix))?,
        ));
        let mut layout = FrameLayout::default();
        for (id, name) in self.characters.iter().take(self.settings.animate) {
            let frame = world
                .frame(*id)
                .ok_or_else(|| OutputError::Failed(format!("no character with id {id}")))?;
            let skeleton = Skeleton::humanoid(frame.leg_rest_length_m)
                .map_err(|e| OutputError::Failed(format!("character `{name}`: {e}")))?;
            let rig = ExportRig::new(&skeleton, self.settings.rest_pose);
            let offset = layout.len();
            layout.extend(&rig.layout());
            self.animated.push(Animated {
                id: *id,
                name: name.clone(),
                skeleton,
                rig,
                offset,
                history: PoseHistory::on_terrain(world.terrain().clone()),
            });
        }
        if self.animated.is_empty() {
            return Ok(());
        }
        self.plank_offset = layout.len();
        for p in world.planks() {
            self.planks_at_start.push(PlankPose {
                pos_world_m: p.body.pos,
                orientation: p.body.orientation,
            });
            layout.push(Segment::Position);
            layout.push(Segment::Rotation);
        }
        let capacity = footwork_anim::frame_count(self.duration_s, self.settings.fps) + 1;
        self.store = Some(ChannelStore::create(
            self.staged.scratch_path(&format!(
                "{}animation-frames",
                self.prefix.replace('/', "-")
            )),
            layout.clone(),
            capacity,
        )?);
        self.resampler = Some(
            Resampler::new(self.settings.fps, layout)
                .map_err(|e| OutputError::usage(format!("--fps: {e}")))?,
        );
        Ok(())
    }

    /// Records one frame of the world.
    fn frame(&mut self, world: &World) -> Result<(), OutputError> {
        let io_error = |e: io::Error| {
            OutputError::io(
                std::path::Path::new("trajectory.csv"),
                "cannot write file",
                e,
            )
        };
        // Every character's CSV line.
        self.csv_rows
            .push_frame(world, self.characters.iter().map(|(id, _)| *id));
        if self.csv_rows.pending_len() >= CSV_BUFFER_BYTES {
            self.flush_csv().map_err(io_error)?;
        }
        // The animated characters' poses and the planks, as one record.
        let (Some(resampler), Some(store)) = (self.resampler.as_mut(), self.store.as_mut()) else {
            return Ok(());
        };
        self.record.clear();
        let pose = self.pose.get_or_insert_with(Pose::default);
        let mut time_s = world.time_s();
        for a in &mut self.animated {
            let frame = world
                .frame(a.id)
                .ok_or_else(|| OutputError::Failed(format!("no character with id {}", a.id)))?;
            time_s = frame.time_s;
            self.area.cover(&frame);
            a.history
                .pose_into(&a.skeleton, &frame, &self.style, pose)
                .map_err(|e| {
                    OutputError::Failed(format!(
                        "animation export failed, nothing written: character `{}` at {:.3} s: {e}",
                        a.name, frame.time_s
                    ))
                })?;
            // Nothing under the terrain (the pose knows the ground only at the contacts).
            footwork_anim::keep_above_terrain(&a.skeleton, world.terrain(), pose);
            debug_assert_eq!(self.record.len(), a.offset);
            a.rig.record(pose, &mut self.record);
        }
        debug_assert_eq!(self.record.len(), self.plank_offset);
        for p in world.planks() {
            let (x, q) = (p.body.pos, p.body.orientation);
            self.record
                .extend_from_slice(&[x.x, x.y, x.z, q.x, q.y, q.z, q.w]);
        }
        resampler
            .push(time_s, &self.record, ToStore(store))
            .map_err(|e| OutputError::io(&store.path, "cannot write scratch file", e))
    }

    fn flush_csv(&mut self) -> io::Result<()> {
        match self.csv.as_mut() {
            Some(csv) => self.csv_rows.write_to(csv),
            None => Ok(()),
        }
    }

    /// Ends the run: writes the rest of the CSV, assembles the GLB and the BVH files, removes
    /// the scratch file. Returns the names of the characters in the GLB.
    pub fn finish(mut self) -> Result<Vec<String>, OutputError> {
        if let Some(p) = &self.progress {
            p.finish();
        }
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let csv_path = std::path::Path::new("trajectory.csv");
        self.flush_csv()
            .and_then(|()| self.csv.take().map_or(Ok(()), |mut c| c.flush()))
            .map_err(|e| OutputError::io(csv_path, "cannot write file", e))?;
        let Some(mut store) = self.store.take() else {
            return Ok(Vec::new());
        };
        let result = self.assemble(&mut store);
        let _ = std::fs::remove_file(&store.path);
        result?;
        Ok(self.animated.iter().map(|a| a.name.clone()).collect())
    }

    fn assemble(&self, store: &mut ChannelStore) -> Result<(), OutputError> {
        let scratch = store.path.clone();
        let scratch_error = |e: io::Error| OutputError::io(&scratch, "cannot read scratch file", e);
        store.flush().map_err(scratch_error)?;
        let frames = store.frames;
        let frame_time_s = 1.0 / self.settings.fps;

        // The GLB, channel by channel from the store.
        let glb_path = std::path::Path::new("animation.glb");
        let mut glb = BufWriter::new(
            self.staged
                .create_file(&format!("{}animation.glb", self.prefix))?,
        );
        let scene = GlbScene {
            characters: self
                .animated
                .iter()
                .map(|a| GlbCharacter {
                    name: &a.name,
                    skeleton: a.rig.skeleton(),
                })
                .collect(),
            geometry: &self.geometry,
            planks_at_start: &self.planks_at_start,
            area: self.area,
            frame_count: frames,
            frame_time_s,
        };
        let options = GlbOptions {
            rest: self.settings.rest_pose,
            fps: Some(self.settings.fps),
            ..GlbOptions::default()
        };
        footwork_anim::write_glb(&scene, &options, &mut glb, &mut |channel, values| {
            let (offset, width) = match channel {
                GlbChannel::Root { character } => (self.animated[character].offset, 3),
                GlbChannel::Joint { character, joint } => {
                    (self.animated[character].offset + 3 + 4 * joint, 4)
                }
                GlbChannel::PlankPosition(k) => (self.plank_offset + 7 * k, 3),
                GlbChannel::PlankRotation(k) => (self.plank_offset + 7 * k + 3, 4),
            };
            store.read_segment(offset, width, values)
        })
        .and_then(|()| glb.flush())
        .map_err(|e| OutputError::io(glb_path, "cannot write file", e))?;

        // One BVH per animated character: its root and joints from the store, a line a frame.
        if self.settings.bvh {
            let names: Vec<&str> = self.animated.iter().map(|a| a.name.as_str()).collect();
            for (a, file) in self.animated.iter().zip(bvh_file_names(&names)) {
                let n = a.rig.skeleton().joint_count();
                let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
                let mut root = Vec::new();
                store
                    .read_segment(a.offset, 3, &mut root)
                    .map_err(scratch_error)?;
                columns.push(root);
                for j in 0..n {
                    let mut q = Vec::new();
                    store
                        .read_segment(a.offset + 3 + 4 * j, 4, &mut q)
                        .map_err(scratch_error)?;
                    columns.push(q);
                }
                let path = std::path::PathBuf::from(&file);
                let mut out =
                    BufWriter::new(self.staged.create_file(&format!("{}{file}", self.prefix))?);
                let write_error = |e: io::Error| OutputError::io(&path, "cannot write file", e);
                out.write_all(
                    bvh_header(
                        a.rig.skeleton(),
                        self.settings.bvh_units,
                        frames,
                        frame_time_s,
                    )
                    .as_bytes(),
                )
                .map_err(write_error)?;
                let mut record = Vec::with_capacity(3 + 4 * n);
                let mut line = String::new();
                for f in 0..frames as usize {
                    record.clear();
                    record.extend_from_slice(&columns[0][3 * f..3 * f + 3]);
                    for c in &columns[1..] {
                        record.extend_from_slice(&c[4 * f..4 * f + 4]);
                    }
                    line.clear();
                    bvh_motion_line(&record, n, self.settings.bvh_units, &mut line);
                    out.write_all(line.as_bytes()).map_err(write_error)?;
                }
                out.flush().map_err(write_error)?;
            }
        }
        Ok(())
    }
}

impl Observer for Exporter<'_> {
    fn on_frame(&mut self, world: &World) {
        if self.error.is_some() {
            return;
        }
        let result = if self.started {
            self.frame(world)
        } else {
            self.started = true;
            self.start(world).and_then(|()| self.frame(world))
        };
        if let Err(e) = result {
            self.error = Some(e);
        }
        if let Some(p) = self.progress.as_ref() {
            let t = world.time_s();
            p.advance(t - self.last_time_s);
            self.last_time_s = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::bvh_file_names;

    #[test]
    fn every_character_has_a_bvh_file_of_its_own() {
        // Names that are distinct but equal once file-safe, and one that is the suffixed form
        // of another (`w_x-2` is what the third character would get).
        let names = bvh_file_names(&["w_x-2", "w x", "w_x", "w?x"]);
        assert_eq!(
            names,
            [
                "animation-w_x-2.bvh",
                "animation-w_x.bvh",
                "animation-w_x-2-2.bvh",
                "animation-w_x-3.bvh"
            ]
        );
    }
}
