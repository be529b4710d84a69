//! Trajectory CSV: one row per recorded frame with the CoM, body orientation and both feet.
//! The columns are documented in `docs/formats.md`.

use std::fmt::Write;

use footwork_core::{
    CharacterFrame, Controller, FallKind, FootContact, GaitPhase, GetUpStage, LyingPose, Side,
    SupportBody, World,
};

use crate::record::Recording;

/// Version of the column layout in [`CSV_HEADER`], stated in `docs/formats.md`: raised when a
/// column is added, removed or changes meaning.
pub const CSV_LAYOUT_VERSION: u32 = 4;

/// The header line (without the newline), column names with their units.
pub const CSV_HEADER: &str =
    "frame,time_s,character,com_x_m,com_y_m,com_z_m,com_vx_mps,com_vy_mps,com_vz_mps,\
quat_w,quat_x,quat_y,quat_z,phase,gait,fallen,\
left_x_m,left_y_m,left_z_m,left_contact,left_slipping,left_support,left_leg_length_m,\
right_x_m,right_y_m,right_z_m,right_contact,right_slipping,right_support,right_leg_length_m,\
state,state_detail,state_phase";

fn contact_name(c: FootContact) -> &'static str {
    match c {
        FootContact::Stance => "stance",
        FootContact::Swing => "swing",
        FootContact::Flight => "flight",
    }
}

/// The `phase` column: a step whose foot is still down (the double support that starts a
/// walking step, that foot pushing off before it swings) is `double_support_left` or
/// `double_support_right`, named by that trailing foot.
fn phase_name(f: &CharacterFrame) -> &'static str {
    let down = |side: Side| f.feet[side.index()].contact == FootContact::Stance;
    match f.phase {
        GaitPhase::Standing => "standing",
        GaitPhase::Stepping { swing: Side::Left } if down(Side::Left) => "double_support_left",
        GaitPhase::Stepping { swing: Side::Right } if down(Side::Right) => "double_support_right",
        GaitPhase::Stepping { swing: Side::Left } => "swing_left",
        GaitPhase::Stepping { swing: Side::Right } => "swing_right",
        GaitPhase::Flight => "flight",
    }
}

/// The `state` and `state_detail` columns: the gait controller's state and its fall kind,
/// lying pose or get-up stage (empty walking or running).
fn state_names(c: Controller) -> (&'static str, &'static str) {
    match c {
        Controller::Walking => ("walking", ""),
        Controller::Running => ("running", ""),
        Controller::Falling { kind } => (
            "falling",
            match kind {
                FallKind::Forward => "forward",
                FallKind::Backward => "backward",
                FallKind::Sideways { side: Side::Left } => "left",
                FallKind::Sideways { side: Side::Right } => "right",
                FallKind::Sit => "sit",
            },
        ),
        Controller::Lying { pose } => (
            "lying",
            match pose {
                LyingPose::FaceDown => "face_down",
                LyingPose::FaceUp => "face_up",
                LyingPose::OnSide { side: Side::Left } => "on_left_side",
                LyingPose::OnSide { side: Side::Right } => "on_right_side",
                LyingPose::Sitting => "sitting",
            },
        ),
        Controller::GettingUp { stage, .. } => (
            "getting_up",
            match stage {
                GetUpStage::Roll => "roll",
                GetUpStage::PlaceHands => "place_hands",
                GetUpStage::PushUp => "push_up",
                GetUpStage::SitUp => "sit_up",
                GetUpStage::Kneel => "kneel",
                GetUpStage::Stand => "stand",
            },
        ),
    }
}

/// Writes the recording as CSV (header line, then one line per frame, `\n` line ends), with
/// the recording's character id in the `character` column. Numbers have 6 decimals; the same
/// recording always gives the same text.
pub fn to_csv(recording: &Recording) -> String {
    let mut out = String::with_capacity(256 * (recording.frames.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for (i, f) in recording.frames.iter().enumerate() {
        csv_row(&mut out, i as u64, recording.character_id, f);
    }
    out
}

/// A run's trajectory CSV, written frame by frame from the running world: the header, then
/// at each frame one line per character (its place in the character list in the `character`
/// column). The text grows until it is taken ([`TrajectoryCsv::write_to`] streams it out,
/// [`TrajectoryCsv::into_text`] keeps it), so a host that streams holds one buffer of lines.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryCsv {
    /// Lines not yet taken (the header until the first take).
    text: String,
    /// Index of the next frame.
    frame: u64,
}

impl Default for TrajectoryCsv {
    fn default() -> Self {
        Self::new()
    }
}

impl TrajectoryCsv {
    /// A trajectory with the header line and no frames.
    pub fn new() -> Self {
        let mut text = String::with_capacity(CSV_HEADER.len() + 1);
        text.push_str(CSV_HEADER);
        text.push('\n');
        Self { text, frame: 0 }
    }

    /// Appends the next frame: a line for each of the characters `ids` (in that order) that
    /// `world` has.
    pub fn push_frame(&mut self, world: &World, ids: impl IntoIterator<Item = usize>) {
        for (i, id) in ids.into_iter().enumerate() {
            if let Some(frame) = world.frame(id) {
                csv_row(&mut self.text, self.frame, i, &frame);
            }
        }
        self.frame += 1;
    }

    /// Bytes of text not yet taken.
    pub fn pending_len(&self) -> usize {
        self.text.len()
    }

    /// Writes the text not yet taken to `out` and drops it from memory.
    pub fn write_to(&mut self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        out.write_all(self.text.as_bytes())?;
        self.text.clear();
        Ok(())
    }

    /// The text not yet taken (all of it when nothing was).
    pub fn into_text(self) -> String {
        self.text
    }
}

/// Appends the CSV line (with its `\n`) of frame `frame` of character `character`.
fn csv_row(out: &mut String, frame: u64, character: usize, f: &CharacterFrame) {
    let (p, v, q) = (f.com_pos_world, f.com_vel_world, f.orientation);
    // Writing to a String cannot fail.
    let _ = write!(
        out,
        "{frame},{:.6},{character},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{}",
        f.time_s,
        p.x,
        p.y,
        p.z,
        v.x,
        v.y,
        v.z,
        q.w,
        q.x,
        q.y,
        q.z,
        phase_name(f),
        f.gait.name(),
        u8::from(f.fall_time_s.is_some()),
    );
    for foot in &f.feet {
        let _ = write!(
            out,
            ",{:.6},{:.6},{:.6},",
            foot.pos_world.x, foot.pos_world.y, foot.pos_world.z
        );
        out.push_str(contact_name(foot.contact));
        out.push(',');
        out.push(if foot.slipping { '1' } else { '0' });
        out.push(',');
        match foot.support {
            SupportBody::Ground => out.push_str("ground"),
            SupportBody::Plank(k) => {
                let _ = write!(out, "plank{k}");
            }
        }
        let _ = write!(out, ",{:.6}", foot.leg_length_m);
    }
    let (state, detail) = state_names(f.controller.state);
    let _ = write!(out, ",{state},{detail},{:.6}", f.controller.phase);
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::record_steps;
    use footwork_core::{CharacterInit, CharacterParams, Command, World, WorldParams};

    #[test]
    fn every_row_has_as_many_fields_as_the_header_and_parses_back() {
        let mut w = World::new(WorldParams::default()).unwrap();
        w.add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let rec = record_steps(&mut w, 0, 20, 5).unwrap();
        let text = to_csv(&rec);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), rec.frame_count() + 1);
        let columns = lines[0].split(',').count();
        assert_eq!(columns, 33);
        for (i, line) in lines[1..].iter().enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), columns);
            assert_eq!(fields[2], "0", "the character column");
            let com_y: f64 = fields[4].parse().unwrap();
            assert!((com_y - rec.frames[i].com_pos_world.y).abs() < 1e-6);
            assert_eq!(
                fields[14], "standing",
                "the gait column of a standing character"
            );
            assert!(["stance", "swing", "flight"].contains(&fields[19]));
        }
    }

    #[test]
    fn a_walking_steps_double_support_is_named_by_its_trailing_foot() {
        let header: Vec<&str> = CSV_HEADER.split(',').collect();
        let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
        let (phase, left, right) = (col("phase"), col("left_contact"), col("right_contact"));
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let command = Command::Velocity {
            velocity_mps: glam::DVec3::new(0.0, 0.0, 1.0),
        };
        w.set_command(id, command).unwrap();
        let mut csv = TrajectoryCsv::new();
        for _ in 0..400 {
            w.step().unwrap();
            csv.push_frame(&w, [id]);
        }
        let text = csv.into_text();
        let mut seen = [0; 2];
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let both_down = f[left] == "stance" && f[right] == "stance";
            match f[phase] {
                "double_support_left" | "double_support_right" => {
                    assert!(both_down, "{line}");
                    seen[usize::from(f[phase].ends_with("right"))] += 1;
                }
                "swing_left" => assert_eq!(f[left], "swing", "{line}"),
                "swing_right" => assert_eq!(f[right], "swing", "{line}"),
                _ => {}
            }
        }
        // Both feet trail in turn, each double support lasting several frames.
        assert!(seen[0] > 10 && seen[1] > 10, "{seen:?}");
    }

    #[test]
    fn the_gait_column_follows_the_commanded_speed_after_the_phase_column() {
        let header: Vec<&str> = CSV_HEADER.split(',').collect();
        let gait = header.iter().position(|c| *c == "gait").unwrap();
        assert_eq!(header[gait - 1], "phase");
        let mut w = World::new(WorldParams::default()).unwrap();
        let ids: Vec<usize> = [0.0, 1.0, 3.0]
            .iter()
            .enumerate()
            .map(|(i, &speed)| {
                let init = CharacterInit {
                    position_xz: glam::DVec2::new(2.0 * i as f64, 0.0),
                    ..CharacterInit::default()
                };
                let id = w.add_character(CharacterParams::default(), init).unwrap();
                if speed > 0.0 {
                    let command = Command::Velocity {
                        velocity_mps: glam::DVec3::new(0.0, 0.0, speed),
                    };
                    w.set_command(id, command).unwrap();
                }
                id
            })
            .collect();
        let mut csv = TrajectoryCsv::new();
        csv.push_frame(&w, ids.iter().copied());
        w.step_n(120).unwrap();
        csv.push_frame(&w, ids.iter().copied());
        let text = csv.into_text();
        let gaits: Vec<&str> = text
            .lines()
            .skip(1)
            .map(|line| line.split(',').nth(gait).unwrap())
            .collect();
        // Frame 0 (before any step): every character stands; after 1.2 s each has the gait
        // of its command (standing, 1 m/s walking, 3 m/s running on a 1 m leg: a command
        // that asks for a run runs at once).
        assert_eq!(
            gaits,
            ["standing", "standing", "standing", "standing", "walking", "running"]
        );
    }

    #[test]
    fn a_streamed_trajectory_is_the_kept_one_with_a_line_per_character_and_frame() {
        let mut w = World::new(WorldParams::default()).unwrap();
        let ids: Vec<usize> = (0..2)
            .map(|_| {
                w.add_character(CharacterParams::default(), CharacterInit::default())
                    .unwrap()
            })
            .collect();
        let (mut streamed, mut kept) = (TrajectoryCsv::new(), TrajectoryCsv::new());
        let mut out = Vec::new();
        for _ in 0..3 {
            streamed.push_frame(&w, ids.iter().copied());
            kept.push_frame(&w, ids.iter().copied());
            streamed.write_to(&mut out).unwrap();
            assert_eq!(streamed.pending_len(), 0);
            w.step_n(5).unwrap();
        }
        let text = kept.into_text();
        assert_eq!(String::from_utf8(out).unwrap(), text);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], CSV_HEADER);
        // Frames 0, 0, 1, 1, 2, 2; characters 0, 1, 0, 1, 0, 1.
        for (n, line) in lines[1..].iter().enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields[0], (n / 2).to_string());
            assert_eq!(fields[2], (n % 2).to_string());
        }
        assert_eq!(lines.len(), 1 + 3 * 2);
    }
}
