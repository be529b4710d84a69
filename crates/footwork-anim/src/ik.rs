//! Analytic two-bone IK (hip-knee-ankle), as a job with named inputs and outputs, after
//! ozz-animation's `IKTwoBoneJob`: fill the inputs, [`TwoBoneIkJob::validate`], then
//! [`TwoBoneIkJob::run`].
//!
//! Method: with upper length `u`, lower length `l` and start-to-target distance `d` clamped
//! into the reachable range `[|u - l|, u + l]`, the law of cosines places the middle joint at
//! `a = (u^2 - l^2 + d^2) / (2 d)` along the start-to-target axis and `h = sqrt(u^2 - a^2)`
//! off it, toward the pole direction. The interior angle at the middle joint is
//! `acos((u^2 + l^2 - d^2) / (2 u l))` (pi for a straight limb).

use std::fmt;

use glam::DVec3;

/// Distances below this are treated as zero, m.
const TINY_M: f64 = 1.0e-9;

/// Inputs of the two-bone IK. Every position and direction is in the same space (the
/// pose code uses world space, so the names say world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBoneIkJob {
    /// Start joint (hip) position, world space, m.
    pub start_pos_world_m: DVec3,
    /// Where the end joint (ankle) should go, world space, m.
    pub target_pos_world_m: DVec3,
    /// Direction the middle joint (knee) bends toward, world space, any non-zero length
    /// (for a knee: the character's or the foot's forward).
    pub pole_dir_world: DVec3,
    /// Upper bone length (start to middle joint), m, > 0.
    pub upper_length_m: f64,
    /// Lower bone length (middle to end joint), m, > 0.
    pub lower_length_m: f64,
}

/// Outputs of the two-bone IK, world space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBoneIkOutput {
    /// Middle joint (knee) position, world space, m.
    pub mid_pos_world_m: DVec3,
    /// End joint (ankle) position reached, world space, m: the target unless clamped.
    pub end_pos_world_m: DVec3,
    /// Interior angle at the middle joint between the two bones, rad: pi when straight.
    pub mid_interior_angle_rad: f64,
    /// Unit direction, perpendicular to the start-to-end axis, in which the middle joint is
    /// displaced (the pole made perpendicular), world space. Defined for a straight limb too.
    pub bend_dir_world: DVec3,
    /// The target was out of reach (too far, or too close for `|u - l|`) and was moved
    /// onto the edge of the reachable range along the start-to-target axis.
    pub clamped: bool,
}

/// Why a two-bone IK job is invalid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkError {
    /// A position or the pole is NaN or infinite (names the field).
    NonFinite(&'static str),
    /// A bone length is not a positive finite number (names the field).
    InvalidLength(&'static str),
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NonFinite(field) => write!(f, "two-bone IK: {field} is not finite"),
            IkError::InvalidLength(field) => {
                write!(f, "two-bone IK: {field} must be a positive finite length")
            }
        }
    }
}

impl std::error::Error for IkError {}

/// A unit vector perpendicular to `axis` (unit), as close to `pole` as possible; falls back
/// to world -Z, then +X, when the pole is (anti)parallel to the axis or zero.
#[inline]
pub(crate) fn perpendicular_toward(axis: DVec3, pole: DVec3) -> DVec3 {
    // The pole made perpendicular (the usual case, inlined), else the fallbacks.
    perpendicular_candidate(axis, pole).unwrap_or_else(|| perpendicular_fallback(axis))
}

/// [`perpendicular_toward`] for a unit `pole` (its length taken as 1 in the parallel test,
/// which saves computing it).
#[inline]
pub(crate) fn perpendicular_toward_unit(axis: DVec3, pole: DVec3) -> DVec3 {
    let p = pole - axis * axis.dot(pole);
    let len = p.length();
    if len > 1.0e-6 {
        p / len
    } else {
        perpendicular_fallback(axis)
    }
}

/// `candidate` made perpendicular to `axis` and normalised, unless it is (almost) parallel.
#[inline(always)]
fn perpendicular_candidate(axis: DVec3, candidate: DVec3) -> Option<DVec3> {
    let p = candidate - axis * axis.dot(candidate);
    let len = p.length();
    if len > 1.0e-6 * candidate.length().max(TINY_M) && len > TINY_M {
        Some(p / len)
    } else {
        None
    }
}

/// [`perpendicular_toward`] for a pole (anti)parallel to the axis or zero.
#[cold]
#[inline(never)]
fn perpendicular_fallback(axis: DVec3) -> DVec3 {
    // Unreachable for a unit axis (-Z and +X cannot both be parallel to it): +Y.
    perpendicular_candidate(axis, DVec3::NEG_Z)
        .or_else(|| perpendicular_candidate(axis, DVec3::X))
        .unwrap_or(DVec3::Y)
}

impl TwoBoneIkJob {
    /// Checks the inputs: finite positions and pole, positive finite lengths.
    pub fn validate(&self) -> Result<(), IkError> {
        if !self.start_pos_world_m.is_finite() {
            return Err(IkError::NonFinite("start_pos_world_m"));
        }
        if !self.target_pos_world_m.is_finite() {
            return Err(IkError::NonFinite("target_pos_world_m"));
        }
        if !self.pole_dir_world.is_finite() {
            return Err(IkError::NonFinite("pole_dir_world"));
        }
        for (field, len) in [
            ("upper_length_m", self.upper_length_m),
            ("lower_length_m", self.lower_length_m),
        ] {
            if !(len.is_finite() && len > TINY_M) {
                return Err(IkError::InvalidLength(field));
            }
        }
        Ok(())
    }

    /// Solves the job. Unreachable targets are clamped (and flagged), a target at the start
    /// joint aims the limb down the pole's perpendicular; the output is always finite.
    pub fn run(&self) -> Result<TwoBoneIkOutput, IkError> {
        self.validate()?;
        let limb = TwoBoneLengths::new(self.upper_length_m, self.lower_length_m);
        let s = solve_two_bone(
            self.start_pos_world_m,
            self.target_pos_world_m,
            self.pole_dir_world,
            false,
            &limb,
        );
        // Middle joint `along_m` along the axis and `off_axis_m` off it, end at the reach.
        Ok(TwoBoneIkOutput {
            mid_pos_world_m: s.mid_pos_world_m(self.start_pos_world_m),
            end_pos_world_m: s.end_pos_world_m(self.start_pos_world_m),
            mid_interior_angle_rad: libm::acos(s.cos_mid),
            bend_dir_world: s.bend_dir_world,
            clamped: s.clamped,
        })
    }
}

/// The two-bone solution in its plane, before the joints are placed: what
/// [`TwoBoneIkJob::run`] and the pose share.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TwoBoneSolution {
    /// Unit start-to-target axis (a fallback direction for a target on the start joint).
    pub axis_world: DVec3,
    /// Unit bend direction, perpendicular to the axis.
    pub bend_dir_world: DVec3,
    /// Middle joint's distance along the axis from the start joint, m (law of cosines).
    pub along_m: f64,
    /// Middle joint's distance off the axis, toward the bend direction, m (>= 0).
    pub off_axis_m: f64,
    /// Start-to-end distance reached (the target distance clamped into reach), m.
    pub reach_m: f64,
    /// Cosine of the interior angle at the middle joint, in [-1, 1].
    pub cos_mid: f64,
    /// The target was out of reach and was clamped.
    pub clamped: bool,
}

impl TwoBoneSolution {
    /// Middle joint position for the start joint at `start`.
    #[inline]
    pub fn mid_pos_world_m(&self, start: DVec3) -> DVec3 {
        start + self.axis_world * self.along_m + self.bend_dir_world * self.off_axis_m
    }

    /// End joint position reached for the start joint at `start`.
    #[inline]
    pub fn end_pos_world_m(&self, start: DVec3) -> DVec3 {
        start + self.axis_world * self.reach_m
    }
}

/// The constants of a two-bone limb that [`solve_two_bone`] uses, from its bone lengths
/// (computed once per limb by the pose, per call by [`TwoBoneIkJob::run`]; the same
/// operations either way).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TwoBoneLengths {
    /// Upper bone length `u`, m.
    pub upper_m: f64,
    /// `u^2 - l^2`, m^2.
    uu_minus_ll: f64,
    /// `u^2 + l^2`, m^2.
    uu_plus_ll: f64,
    /// `2 u l`, m^2.
    two_ul: f64,
    /// Reach range `[|u - l|, u + l]`, m, and the tolerance of the clamped flag.
    min_reach_m: f64,
    max_reach_m: f64,
    tolerance_m: f64,
}

impl TwoBoneLengths {
    /// Constants of a limb with upper length `u` and lower length `l` (positive), m.
    pub fn new(u: f64, l: f64) -> Self {
        let max_reach_m = u + l;
        Self {
            upper_m: u,
            uu_minus_ll: u * u - l * l,
            uu_plus_ll: u * u + l * l,
            two_ul: 2.0 * u * l,
            min_reach_m: (u - l).abs(),
            max_reach_m,
            tolerance_m: 1.0e-9 * max_reach_m,
        }
    }
}

/// Share of a limb's full reach over which the pose's leg straightens softly: a target
/// farther than `(1 - share)` of the reach is drawn in along the limb's axis so that its
/// distance approaches the full reach exponentially and never gets there ("soft IK"). Near a
/// straight knee the knee's bend changes without bound per millimetre of reach (it goes as
/// the square root of the reach left), so a leg the core holds at its rest length would snap
/// straight and bent again from frame to frame; softened, the knee keeps about 4.4 degrees of
/// bend at the full reach (people's knee at heel strike and in mid stance: 0-5 degrees) and
/// turns at most about 2 degrees per millimetre of reach, the ankle falling short of its
/// target by at most 0.37 of the share (0.7 mm on a 1 m leg).
pub(crate) const SOFT_REACH_SHARE: f64 = 0.002;

/// The largest share of the full reach a softened target reaches.
const SOFT_REACH_FLOOR: f64 = 1.0 - 1.0e-6;

/// The target `target` for a limb from `start`, drawn in softly near the limb's full reach
/// ([`SOFT_REACH_SHARE`]), and whether the target itself is out of reach.
#[inline]
pub(crate) fn soften_reach(start: DVec3, target: DVec3, limb: &TwoBoneLengths) -> (DVec3, bool) {
    let to_target = target - start;
    let distance = to_target.length();
    let clamped = distance > limb.max_reach_m + limb.tolerance_m
        || distance < limb.min_reach_m - limb.tolerance_m;
    let band = SOFT_REACH_SHARE * limb.max_reach_m;
    let soft_from = limb.max_reach_m - band;
    if distance <= soft_from {
        return (target, clamped);
    }
    // (Kept a millionth short of the full reach, where the knee's position is still well
    // conditioned: a target far out of reach would bring it within rounding of straight.)
    let soft = (soft_from + band * (1.0 - libm::exp(-(distance - soft_from) / band)))
        .min(limb.max_reach_m * SOFT_REACH_FLOOR);
    (start + to_target * (soft / distance), clamped)
}

/// The law-of-cosines solve of [`TwoBoneIkJob::run`] without input validation (the caller
/// guarantees finite positions and pole and positive lengths); `unit_pole`: the pole is a
/// unit vector (see [`perpendicular_toward_unit`]).
#[inline(always)]
pub(crate) fn solve_two_bone(
    start: DVec3,
    target: DVec3,
    pole: DVec3,
    unit_pole: bool,
    limb: &TwoBoneLengths,
) -> TwoBoneSolution {
    let to_target = target - start;
    let distance = to_target.length();

    // Axis from start to target; a target on the start joint has none: hang the limb
    // straight down (world -Y), or perpendicular to the pole if the pole is vertical.
    let axis = if distance > TINY_M {
        to_target / distance
    } else {
        let down = DVec3::NEG_Y;
        let pole = pole.normalize_or_zero();
        if pole.dot(down).abs() < 0.999 {
            down
        } else {
            perpendicular_toward(pole, DVec3::NEG_Y)
        }
    };

    // Clamp the distance into the reachable range (with a hair of margin at zero so the
    // knee position stays defined).
    let (min_reach, max_reach) = (limb.min_reach_m, limb.max_reach_m);
    let clamped =
        distance > max_reach + limb.tolerance_m || distance < min_reach - limb.tolerance_m;
    let d = distance.clamp(min_reach.max(TINY_M), max_reach);

    // Law of cosines: middle joint at `a` along the axis, `h` off it toward the pole.
    let u = limb.upper_m;
    let a = (limb.uu_minus_ll + d * d) / (2.0 * d);
    let h = (u * u - a * a).max(0.0).sqrt();
    TwoBoneSolution {
        axis_world: axis,
        bend_dir_world: if unit_pole {
            perpendicular_toward_unit(axis, pole)
        } else {
            perpendicular_toward(axis, pole)
        },
        along_m: a,
        off_axis_m: h,
        reach_m: d,
        cos_mid: ((limb.uu_plus_ll - d * d) / limb.two_ul).clamp(-1.0, 1.0),
        clamped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(target: DVec3) -> TwoBoneIkJob {
        TwoBoneIkJob {
            start_pos_world_m: DVec3::new(0.1, 1.0, 0.0),
            target_pos_world_m: target,
            pole_dir_world: DVec3::Z,
            upper_length_m: 0.48,
            lower_length_m: 0.47,
        }
    }

    fn angle_between(a: DVec3, b: DVec3) -> f64 {
        libm::acos((a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0))
    }

    #[test]
    fn target_at_nine_tenths_of_the_leg_gives_the_law_of_cosines_knee_angle() {
        let (u, l) = (0.48, 0.47);
        let d = 0.9 * (u + l);
        let start = DVec3::new(0.1, 1.0, 0.0);
        // Slanted target: forward and down.
        let dir = DVec3::new(0.0, -0.9, 0.3).normalize();
        let out = job(start + dir * d).run().unwrap();
        let expected = libm::acos((u * u + l * l - d * d) / (2.0 * u * l));
        let measured = angle_between(
            start - out.mid_pos_world_m,
            out.end_pos_world_m - out.mid_pos_world_m,
        );
        assert!(
            (measured - expected).abs().to_degrees() < 0.1,
            "{measured} vs {expected}"
        );
        assert!((out.mid_interior_angle_rad - expected).abs().to_degrees() < 0.1);
        assert!(!out.clamped);
        // Bone lengths are kept and the end reaches the target.
        assert!(((out.mid_pos_world_m - start).length() - u).abs() < 1e-9);
        assert!(((out.end_pos_world_m - out.mid_pos_world_m).length() - l).abs() < 1e-9);
        assert!((out.end_pos_world_m - (start + dir * d)).length() < 1e-9);
        // The knee bends toward the pole (forward).
        assert!(out.mid_pos_world_m.z > start.z + dir.z * a_along(&out, start, dir));
    }

    fn a_along(out: &TwoBoneIkOutput, start: DVec3, dir: DVec3) -> f64 {
        (out.mid_pos_world_m - start).dot(dir)
    }

    #[test]
    fn unreachable_target_is_clamped_straight_without_nan() {
        let start = DVec3::new(0.1, 1.0, 0.0);
        let target = start + DVec3::new(0.0, -5.0, 1.0);
        let out = job(target).run().unwrap();
        assert!(out.clamped);
        assert!(out.mid_pos_world_m.is_finite() && out.end_pos_world_m.is_finite());
        assert!((out.mid_interior_angle_rad - std::f64::consts::PI).abs() < 1e-6);
        let reach = (out.end_pos_world_m - start).length();
        assert!((reach - 0.95).abs() < 1e-9);
        // Clamped along the start-to-target axis.
        let along = (out.end_pos_world_m - start)
            .normalize()
            .dot((target - start).normalize());
        assert!((along - 1.0).abs() < 1e-12);
    }

    #[test]
    fn zero_distance_and_degenerate_poles_stay_finite() {
        let start = DVec3::new(0.1, 1.0, 0.0);
        // Target on the start joint, unequal bones: clamped to |u - l|.
        let out = job(start).run().unwrap();
        assert!(out.clamped);
        assert!(out.mid_pos_world_m.is_finite() && out.end_pos_world_m.is_finite());
        // Equal bones at zero distance: fully folded, reachable.
        let mut j = job(start);
        j.lower_length_m = j.upper_length_m;
        let out = j.run().unwrap();
        assert!(out.mid_pos_world_m.is_finite() && out.end_pos_world_m.is_finite());
        assert!(out.mid_interior_angle_rad < 1e-3);
        // Pole along the leg, zero pole, vertical pole at zero distance.
        for pole in [DVec3::NEG_Y, DVec3::ZERO, DVec3::Y] {
            for target in [start + DVec3::new(0.0, -0.8, 0.0), start] {
                let mut j = job(target);
                j.pole_dir_world = pole;
                let out = j.run().unwrap();
                assert!(
                    out.mid_pos_world_m.is_finite(),
                    "pole {pole} target {target}"
                );
                assert!(out.mid_interior_angle_rad.is_finite());
            }
        }
    }

    #[test]
    fn non_finite_inputs_are_rejected_by_validate() {
        let mut j = job(DVec3::new(f64::NAN, 0.0, 0.0));
        assert_eq!(j.validate(), Err(IkError::NonFinite("target_pos_world_m")));
        j.target_pos_world_m = DVec3::ZERO;
        j.upper_length_m = 0.0;
        assert_eq!(j.run(), Err(IkError::InvalidLength("upper_length_m")));
        j.upper_length_m = 0.5;
        j.pole_dir_world = DVec3::INFINITY;
        assert_eq!(j.validate(), Err(IkError::NonFinite("pole_dir_world")));
    }
}
