//! The ground as the host describes it, checked and turned into footwork's terrain.
//!
//! footwork's terrain is a height map: the highest piece under a point is the surface there,
//! and everything below it is solid. A ground shape that a height map cannot hold (a tilted
//! or turned box, a box floating above the ground under it) is refused with a
//! [`GroundError`] naming the piece, the field, the value and what is allowed; nothing is
//! silently approximated.

use std::fmt;

use bevy::math::{Quat, Vec2, Vec3};
use footwork_embed::glam::DVec2;
use footwork_embed::{ParamError, Terrain, TerrainPiece};

/// Largest angle (rad) by which a box's rotation may differ from a quarter turn about +Y
/// and still count as axis-aligned: 1e-4 rad moves a 10 m box's corner by 1 mm.
pub const AXIS_ALIGNED_TOLERANCE_RAD: f32 = 1.0e-4;

/// How far (m) a box's bottom may float above the ground under it: f32 rounding of a box
/// placed on the ground, with room.
pub const RESTING_TOLERANCE_M: f32 = 1.0e-3;

/// One piece of the ground, in Bevy's world frame (metres, +Y up; footwork's heading 0 is
/// +Z, pi/2 is +X).
#[derive(Debug, Clone, PartialEq)]
pub enum Ground {
    /// An infinite horizontal plane.
    Flat {
        /// Height of the plane, m.
        height_m: f32,
    },
    /// A grid of heights, `columns` along +X by `rows` along +Z, `heights_m[row * columns +
    /// column]`, sample spacing `cell_m`, bilinear between samples; absent outside.
    Heightfield {
        /// World (x, z) of sample (0, 0), m.
        origin_xz_m: Vec2,
        /// Sample spacing, m.
        cell_m: f32,
        /// Samples along +X.
        columns: usize,
        /// Samples along +Z.
        rows: usize,
        /// Heights, m, row-major (x fastest).
        heights_m: Vec<f32>,
    },
    /// A box standing on the ground (a platform, a kerb): its top is walkable. Its
    /// rotation must be a quarter turn about +Y (footwork's blocks are axis-aligned), and its
    /// bottom must not float above the ground under it.
    Box {
        /// Centre of the box, m.
        center_m: Vec3,
        /// Half its size along its own axes, m.
        half_extents_m: Vec3,
        /// Its rotation.
        rotation: Quat,
    },
    /// A ramp rising at `angle_rad` along `heading_rad` for `up_length_m`, level for
    /// `top_length_m`, descending for `down_length_m`; infinite sideways.
    Ramp {
        /// Foot of the rising slope (x, z), m.
        start_xz_m: Vec2,
        /// Uphill heading, rad.
        heading_rad: f32,
        /// Slope angle, rad.
        angle_rad: f32,
        /// Horizontal length of the rising part, m.
        up_length_m: f32,
        /// Length of the plateau, m.
        top_length_m: f32,
        /// Horizontal length of the descending part, m.
        down_length_m: f32,
    },
    /// A staircase climbing along `heading_rad`: `steps_up` steps of `rise_m` by `run_m`, a
    /// landing of `top_length_m`, `steps_down` steps down; infinite sideways.
    Stairs {
        /// Where the first riser stands (x, z), m.
        start_xz_m: Vec2,
        /// Climbing heading, rad.
        heading_rad: f32,
        /// Height of one step, m.
        rise_m: f32,
        /// Depth of one tread, m.
        run_m: f32,
        /// Steps going up.
        steps_up: u32,
        /// Landing length, m.
        top_length_m: f32,
        /// Steps going down after the landing.
        steps_down: u32,
    },
}

/// Why a ground description was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum GroundError {
    /// A number out of its range (or NaN): `ground[index].field = value: allowed`.
    Value {
        /// Index of the piece in the list given.
        index: usize,
        /// The field, as named in [`Ground`].
        field: String,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// A shape footwork's height-map terrain cannot hold.
    Unsupported {
        /// Index of the piece.
        index: usize,
        /// What is wrong and what would be accepted.
        why: String,
    },
    /// The ground can only change while no biped exists (each biped's state is built on it).
    BipedsExist {
        /// How many bipeds there are.
        count: usize,
    },
}

impl fmt::Display for GroundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GroundError::Value {
                index,
                field,
                value,
                allowed,
            } => write!(f, "ground[{index}].{field} = {value}: allowed {allowed}"),
            GroundError::Unsupported { index, why } => write!(f, "ground[{index}]: {why}"),
            GroundError::BipedsExist { count } => write!(
                f,
                "the ground can change only while no biped exists ({count} do): despawn them first"
            ),
        }
    }
}

impl std::error::Error for GroundError {}

impl Ground {
    /// The kind's name, as in errors.
    fn kind(&self) -> &'static str {
        match self {
            Ground::Flat { .. } => "flat",
            Ground::Heightfield { .. } => "heightfield",
            Ground::Box { .. } => "box",
            Ground::Ramp { .. } => "ramp",
            Ground::Stairs { .. } => "stairs",
        }
    }
}

/// The footwork terrain of `pieces`, each checked: the first defect is the error.
pub fn terrain_of(pieces: &[Ground]) -> Result<Terrain, GroundError> {
    let mut out = Vec::with_capacity(pieces.len());
    for (index, piece) in pieces.iter().enumerate() {
        let p = piece_of(index, piece)?;
        p.validate(index)
            .map_err(|e| renamed(index, piece.kind(), e))?;
        out.push(p);
    }
    // Boxes must stand on what is under them: footwork's block is solid down to -infinity.
    for (index, piece) in pieces.iter().enumerate() {
        if let Ground::Box {
            center_m,
            half_extents_m,
            ..
        } = piece
        {
            check_resting(index, &out, *center_m, *half_extents_m)?;
        }
    }
    Ok(Terrain { pieces: out })
}

/// The footwork piece of one ground piece (numbers not yet range-checked).
fn piece_of(index: usize, piece: &Ground) -> Result<TerrainPiece, GroundError> {
    let xz = |v: Vec2| DVec2::new(f64::from(v.x), f64::from(v.y));
    Ok(match piece {
        Ground::Flat { height_m } => TerrainPiece::Flat {
            height_m: f64::from(*height_m),
        },
        Ground::Heightfield {
            origin_xz_m,
            cell_m,
            columns,
            rows,
            heights_m,
        } => TerrainPiece::Grid {
            origin_xz: xz(*origin_xz_m),
            cell_m: f64::from(*cell_m),
            nx: *columns,
            nz: *rows,
            heights_m: heights_m.iter().map(|h| f64::from(*h)).collect(),
        },
        Ground::Box {
            center_m,
            half_extents_m,
            rotation,
        } => {
            let half = axis_aligned_half_extents(index, *half_extents_m, *rotation)?;
            let (min, max) = (*center_m - half, *center_m + half);
            TerrainPiece::Block {
                min_xz: DVec2::new(f64::from(min.x), f64::from(min.z)),
                max_xz: DVec2::new(f64::from(max.x), f64::from(max.z)),
                top_m: f64::from(max.y),
            }
        }
        Ground::Ramp {
            start_xz_m,
            heading_rad,
            angle_rad,
            up_length_m,
            top_length_m,
            down_length_m,
        } => TerrainPiece::Ramp {
            start_xz: xz(*start_xz_m),
            heading_rad: f64::from(*heading_rad),
            angle_rad: f64::from(*angle_rad),
            up_length_m: f64::from(*up_length_m),
            top_length_m: f64::from(*top_length_m),
            down_length_m: f64::from(*down_length_m),
        },
        Ground::Stairs {
            start_xz_m,
            heading_rad,
            rise_m,
            run_m,
            steps_up,
            top_length_m,
            steps_down,
        } => TerrainPiece::Stairs {
            start_xz: xz(*start_xz_m),
            heading_rad: f64::from(*heading_rad),
            rise_m: f64::from(*rise_m),
            run_m: f64::from(*run_m),
            steps_up: *steps_up,
            top_length_m: f64::from(*top_length_m),
            steps_down: *steps_down,
        },
    })
}

/// A box's half extents along world x, y, z, or why the box is not axis-aligned.
fn axis_aligned_half_extents(
    index: usize,
    half: Vec3,
    rotation: Quat,
) -> Result<Vec3, GroundError> {
    let value = |field: &str, value: f32, allowed: &str| GroundError::Value {
        index,
        field: field.to_string(),
        value: f64::from(value),
        allowed: allowed.to_string(),
    };
    for (axis, h) in ["x", "y", "z"].iter().zip(half.to_array()) {
        if !(h.is_finite() && h >= 0.0) {
            return Err(value(
                &format!("half_extents_m.{axis}"),
                h,
                ">= 0 and finite",
            ));
        }
    }
    if !rotation.is_finite() || (rotation.length() - 1.0).abs() > 1.0e-3 {
        return Err(value(
            "rotation.length",
            rotation.length(),
            "a unit quaternion",
        ));
    }
    let rotation = rotation.normalize();
    // The box's up axis must stay +Y, and its yaw must be a quarter turn.
    let up = rotation * Vec3::Y;
    let tilt = up.angle_between(Vec3::Y);
    if tilt > AXIS_ALIGNED_TOLERANCE_RAD {
        return Err(GroundError::Unsupported {
            index,
            why: format!(
                "a box tilted {tilt:.4} rad from upright: footwork's terrain holds only boxes \
                 upright and turned by quarter turns about +Y (a slope is a `Ground::Ramp`)"
            ),
        });
    }
    let side = rotation * Vec3::X;
    // The turn about +Y that takes +X to `side` (a yaw of a takes +X to (cos a, 0, -sin a)).
    let yaw = (-side.z).atan2(side.x);
    let quarter = std::f32::consts::FRAC_PI_2;
    let turns = (yaw / quarter).round();
    if (yaw - turns * quarter).abs() > AXIS_ALIGNED_TOLERANCE_RAD {
        return Err(GroundError::Unsupported {
            index,
            why: format!(
                "a box turned {yaw:.4} rad about +Y: footwork's blocks are axis-aligned, so \
                 allowed are quarter turns (0, pi/2, pi, 3pi/2) within \
                 {AXIS_ALIGNED_TOLERANCE_RAD} rad"
            ),
        });
    }
    Ok(if (turns as i32).rem_euclid(2) == 1 {
        Vec3::new(half.z, half.y, half.x)
    } else {
        half
    })
}

/// Refuses a box whose bottom floats above the other pieces under its corners and centre.
fn check_resting(
    index: usize,
    pieces: &[TerrainPiece],
    center: Vec3,
    half: Vec3,
) -> Result<(), GroundError> {
    let others = Terrain {
        pieces: pieces
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != index)
            .map(|(_, p)| p.clone())
            .collect(),
    };
    if others.pieces.is_empty() {
        return Ok(());
    }
    let bottom = center.y - half.y;
    for (sx, sz) in [
        (0.0, 0.0),
        (-1.0, -1.0),
        (-1.0, 1.0),
        (1.0, -1.0),
        (1.0, 1.0),
    ] {
        let x = f64::from(center.x + sx * half.x);
        let z = f64::from(center.z + sz * half.z);
        let under = others.height(x, z) as f32;
        if bottom > under + RESTING_TOLERANCE_M {
            return Err(GroundError::Unsupported {
                index,
                why: format!(
                    "a box whose bottom (y = {bottom} m) floats above the ground under it \
                     (y = {under} m at x = {x}, z = {z}): footwork's terrain is a height map, \
                     nothing can pass under a box; lower it to rest on the ground"
                ),
            });
        }
    }
    Ok(())
}

/// A core range error of piece `index` in the names of [`Ground`].
fn renamed(index: usize, kind: &str, e: ParamError) -> GroundError {
    let prefix = format!("world.terrain[{index}].");
    let core = e.field.strip_prefix(&prefix).unwrap_or(&e.field);
    let field = match (kind, core) {
        ("heightfield", "origin_x") => "origin_xz_m.x".to_string(),
        ("heightfield", "origin_z") => "origin_xz_m.y".to_string(),
        ("heightfield", "nx") => "columns".to_string(),
        ("heightfield", "nz") => "rows".to_string(),
        ("heightfield", "heights_m.len") => "heights_m.len()".to_string(),
        ("box", "min_x" | "max_x") => "half_extents_m.x / center_m.x".to_string(),
        ("box", "min_z" | "max_z") => "half_extents_m.z / center_m.z".to_string(),
        ("box", "top_m") => "center_m.y + half_extents_m.y".to_string(),
        (_, "start_x") => "start_xz_m.x".to_string(),
        (_, "start_z") => "start_xz_m.y".to_string(),
        (_, other) => other.to_string(),
    };
    GroundError::Value {
        index,
        field: format!("{kind}.{field}"),
        value: e.value,
        allowed: e.allowed,
    }
}

/// The index of the piece that is the surface at (x, z): the highest present there, as
/// footwork's terrain picks it (`None` where no piece is, the void).
pub(crate) fn piece_under(singles: &[Terrain], x: f64, z: f64) -> Option<usize> {
    /// footwork's terrain height where no piece covers a point.
    const VOID_HEIGHT_M: f64 = -1.0e3;
    let mut best: Option<(usize, f64)> = None;
    for (i, t) in singles.iter().enumerate() {
        let h = t.height(x, z);
        if h > VOID_HEIGHT_M && best.is_none_or(|(_, b)| h > b) {
            best = Some((i, h));
        }
    }
    best.map(|(i, _)| i)
}
