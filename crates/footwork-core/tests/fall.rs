//! Falling and getting up (issue 22), measured: pushes from eight directions at two
//! strengths, standing and walking at 1.3 m/s, on flat ground and on a 10 degree slope.
//! Each run must fall the way it was pushed, come to rest lying within 3 s, be standing
//! again within 5 s more and carry on with its command; while it is down no body point is
//! more than 2 cm under the surface, the hands, knees and feet that bear weight stay where
//! they were put, and the CoM's velocity changes by at most 0.3 m/s in a 10 ms frame while
//! it gets up and after. With `get_up` off it stays down and the fall's time is the same.
//!
//! Run with `cargo test --release -p footwork-core --test fall -- --nocapture` for the
//! table of each run's times.

use footwork_core::character::{BODY_POINTS, BODY_POINT_RADII};
use footwork_core::terrain::TerrainPiece;
use footwork_core::*;
use glam::{DVec2, DVec3};

mod support;

use support::scenes;

/// The tolerance on a body point under the surface, m (the 2 cm).
const BELOW_SURFACE_TOLERANCE_M: f64 = 0.02;

/// The largest CoM velocity change in one 10 ms frame while getting up, m/s (the issue's).
const MAX_FRAME_DV_MPS: f64 = 0.3;

/// The fall's direction within this of the push's (with the walking velocity added), deg:
/// the recovery steps before the fall turn it a little (the runs below stay within 25).
const DIRECTION_TOLERANCE_DEG: f64 = 35.0;

#[derive(Debug, Default)]
struct Run {
    fall_s: Option<f64>,
    fall_direction_deg: Option<f64>,
    kind: Option<FallKind>,
    lying_s: Option<f64>,
    pose: Option<LyingPose>,
    getting_up_s: Option<f64>,
    standing_s: Option<f64>,
    worst_below_m: f64,
    worst_skate_m: f64,
    /// Which point (body points, then hands, knees, feet) and when.
    worst_below_at: (usize, f64),
    worst_dv_mps: f64,
    worst_dv_at_s: f64,
    stepped_since_up: bool,
    worst_rest_gap_m: f64,
    down_at_end: bool,
    goal_reached: bool,
    falls: u32,
    /// The largest sideways move of the trunk rolling from a side onto the front, m.
    roll_shift_m: f64,
    /// The largest sideways move of the feet's standing places from the lying place, m.
    stand_shift_m: f64,
    /// How much higher one foot stands than the other as the get-up ends, m.
    stand_feet_height_gap_m: Option<f64>,
}

fn heading_deg(v: DVec3) -> f64 {
    v.x.atan2(v.z).to_degrees()
}

fn angle_between_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Runs `world`'s character 0 for `seconds`, recording what the checks need.
fn record(w: &mut World, seconds: f64) -> Run {
    let mut run = Run::default();
    let l = w.character(0).unwrap().params.leg_rest_length_m;
    let mut prev: Option<(CharacterState, bool)> = None;
    let steps = (seconds / 0.01).round() as usize;
    for _ in 0..steps {
        w.step().unwrap();
        let t = w.time_s();
        let c = w.character(0).unwrap();
        let s = c.state.clone();
        // The surface: the terrain, or the bridge's deck where it is.
        let height = |x: f64, z: f64| w.surface(x, z).0;
        let down = s.controller.is_down();
        match s.controller {
            // The kind and direction it comes to rest with (a flight's landing may turn
            // them), the time of the first falling frame.
            Controller::Falling { kind } if run.lying_s.is_none() => {
                run.kind = Some(kind);
                run.fall_s.get_or_insert(t);
                run.fall_direction_deg = Some(heading_deg(s.fall.direction));
            }
            Controller::Lying { pose } if run.lying_s.is_none() => {
                run.lying_s = Some(t);
                run.pose = Some(pose);
            }
            Controller::GettingUp { .. } if run.getting_up_s.is_none() => {
                run.getting_up_s = Some(t)
            }
            Controller::Walking if run.getting_up_s.is_some() && run.standing_s.is_none() => {
                run.standing_s = Some(t);
                run.stand_feet_height_gap_m =
                    Some((s.feet[0].pos_world.y - s.feet[1].pos_world.y).abs());
            }
            _ => {}
        }
        if down {
            run.roll_shift_m = run.roll_shift_m.max(s.fall.roll_shift_world.length());
            run.stand_shift_m = run.stand_shift_m.max(s.fall.stand_shift_world.length());
            // Body points and weight-bearing contacts against the surface.
            let points = BODY_POINTS.map(|p| s.body.pos + s.body.orientation * (p * l));
            let contacts = s.fall.hands_world.iter().chain(&s.fall.knees_world);
            let feet = s.feet.iter().map(|f| &f.pos_world);
            for (i, q) in points.iter().chain(contacts).chain(feet).enumerate() {
                let below = height(q.x, q.z) - q.y;
                if below > run.worst_below_m {
                    run.worst_below_m = below;
                    run.worst_below_at = (i, t);
                }
            }
            // Lying still: the trunk rests on the surface (its nearest point at its radius).
            if matches!(s.controller, Controller::Lying { .. }) && s.fall.time_in_state_s > 0.35 {
                let gap = BODY_POINTS
                    .iter()
                    .zip(BODY_POINT_RADII)
                    .map(|(p, r)| {
                        let q = s.body.pos + s.body.orientation * (*p * l);
                        q.y - height(q.x, q.z) - r * l
                    })
                    .fold(f64::INFINITY, f64::min);
                run.worst_rest_gap_m = run.worst_rest_gap_m.max(gap.abs());
            }
        }
        if let Some((p, was_down)) = &prev {
            let getting_up = matches!(s.controller, Controller::GettingUp { .. });
            // The standing balance's frames after the get-up, up to its first step (a walk
            // starting is the gait's, measured in tests/transitions.rs).
            let after = run.standing_s.is_some()
                && c.gait_state() == GaitState::Standing
                && !run.stepped_since_up;
            if run.standing_s.is_some() && c.gait_state() != GaitState::Standing {
                run.stepped_since_up = true;
            }
            if (*was_down && getting_up) || after {
                let dv = (s.body.vel - p.body.vel).length();
                if dv > run.worst_dv_mps {
                    run.worst_dv_mps = dv;
                    run.worst_dv_at_s = t;
                }
            }
            if *was_down && down {
                let pf = &p.fall;
                let f = &s.fall;
                for i in 0..2 {
                    let pairs = [
                        (
                            pf.hands_loaded[i] && f.hands_loaded[i],
                            pf.hands_world[i],
                            f.hands_world[i],
                        ),
                        (
                            pf.knees_loaded[i] && f.knees_loaded[i],
                            pf.knees_world[i],
                            f.knees_world[i],
                        ),
                        (
                            pf.feet_loaded[i] && f.feet_loaded[i],
                            p.feet[i].pos_world,
                            s.feet[i].pos_world,
                        ),
                    ];
                    for (loaded, a, b) in pairs {
                        if loaded {
                            run.worst_skate_m = run.worst_skate_m.max((a - b).length());
                        }
                    }
                }
            }
        }
        prev = Some((s, down));
    }
    let s = w.state(0).unwrap();
    run.down_at_end = s.controller.is_down();
    run.goal_reached = s.goal_reached;
    run.falls = s.fall.falls;
    run
}

/// One character on `terrain` at `start`, pushed at 2 s in direction `dir_deg` (from +Z
/// towards +X) with `impulse_n_s` over 0.1 s, standing or walking a path 14 m along +Z.
fn pushed_world(
    terrain: Terrain,
    start: DVec2,
    walk_mps: f64,
    dir_deg: f64,
    impulse_n_s: f64,
) -> World {
    let mut w = World::new(WorldParams {
        terrain,
        ..Default::default()
    })
    .unwrap();
    let params = CharacterParams {
        get_up: true,
        ..Default::default()
    };
    let id = w
        .add_character(
            params,
            CharacterInit {
                position_xz: start,
                ..Default::default()
            },
        )
        .unwrap();
    if walk_mps > 0.0 {
        w.set_command(
            id,
            Command::Path {
                waypoints: vec![DVec3::new(start.x, 0.0, start.y + 14.0)],
                speed_mps: walk_mps,
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
    }
    let d = dir_deg.to_radians();
    w.add_push(
        id,
        Push {
            force_n: DVec3::new(d.sin(), 0.0, d.cos()) * (impulse_n_s / 0.1),
            start_s: 2.0,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    w
}

/// The checks of one pushed run; returns a row of its figures.
fn check(
    run: &Run,
    label: &str,
    push_dir_deg: f64,
    walk_mps: f64,
    impulse_n_s: f64,
    goal: bool,
) -> String {
    let fall = run
        .fall_s
        .unwrap_or_else(|| panic!("{label}: did not fall {run:?}"));
    // The way it was pushed: the push's velocity change plus the walk's velocity.
    let d = push_dir_deg.to_radians();
    let pushed = DVec3::new(d.sin(), 0.0, d.cos()) * (impulse_n_s / 70.0) + DVec3::Z * walk_mps;
    let off = angle_between_deg(run.fall_direction_deg.unwrap(), heading_deg(pushed));
    assert!(
        off <= DIRECTION_TOLERANCE_DEG,
        "{label}: fell {off:.0} deg off the push {run:?}"
    );
    // The lying pose is the fall's.
    let expected = match run.kind.unwrap() {
        FallKind::Forward => matches!(run.pose, Some(LyingPose::FaceDown)),
        FallKind::Backward => matches!(run.pose, Some(LyingPose::FaceUp)),
        FallKind::Sit => matches!(run.pose, Some(LyingPose::Sitting)),
        FallKind::Sideways { side } => run.pose == Some(LyingPose::OnSide { side }),
    };
    assert!(
        expected,
        "{label}: {:?} came to rest {:?}",
        run.kind, run.pose
    );
    let lying = run.lying_s.unwrap() - fall;
    assert!(lying <= 3.0, "{label}: lying {lying:.2} s after the fall");
    let standing = run
        .standing_s
        .unwrap_or_else(|| panic!("{label}: never stood up {run:?}"));
    let up = standing - run.lying_s.unwrap();
    assert!(up <= 5.0, "{label}: standing {up:.2} s after lying down");
    let get_up = standing - run.getting_up_s.unwrap();
    assert!(
        (2.0..=5.0).contains(&get_up),
        "{label}: the get-up took {get_up:.2} s"
    );
    let lay_still = run.getting_up_s.unwrap() - run.lying_s.unwrap();
    assert!(
        (0.5..=1.5).contains(&lay_still),
        "{label}: lay {lay_still:.2} s"
    );
    assert!(
        !run.down_at_end && run.falls == 1,
        "{label}: fell again {run:?}"
    );
    assert!(
        run.worst_below_m <= BELOW_SURFACE_TOLERANCE_M,
        "{label}: {:.3} m under the surface",
        run.worst_below_m
    );
    assert!(
        run.worst_rest_gap_m <= BELOW_SURFACE_TOLERANCE_M,
        "{label}: lying {:.3} m off the surface",
        run.worst_rest_gap_m
    );
    assert!(
        run.worst_skate_m <= 1e-9,
        "{label}: a weight-bearing contact moved {:.2e} m",
        run.worst_skate_m
    );
    assert!(
        run.worst_dv_mps <= MAX_FRAME_DV_MPS,
        "{label}: CoM velocity changed {:.3} m/s in a frame {run:?}",
        run.worst_dv_mps
    );
    if goal {
        assert!(run.goal_reached, "{label}: did not reach its goal");
    }
    format!(
        "{label:>28} {:>20} {:>22} fall {fall:5.2} s dir {off:4.1} deg lying +{lying:4.2} s standing +{up:4.2} s (get-up {get_up:4.2} s) under {:5.3} m rest gap {:5.3} m dv {:5.3} m/s roll shift {:4.2} m",
        format!("{:?}", run.kind.unwrap()),
        format!("{:?}", run.pose.unwrap()),
        run.worst_below_m.max(0.0),
        run.worst_rest_gap_m,
        run.worst_dv_mps,
        run.roll_shift_m,
    )
}

#[test]
fn pushed_from_eight_directions_standing_and_walking_it_falls_that_way_and_gets_up() {
    // Standing: 450 and 700 N s (6.4 and 10 m/s on 70 kg; below about 400 N s the
    // recovery steps catch it). Walking at 1.3 m/s: 700 and 1000 N s (a forward push below
    // that is run out).
    for (walk, strengths) in [(0.0, [450.0, 700.0]), (1.3, [700.0, 1000.0])] {
        for impulse in strengths {
            for k in 0..8 {
                let dir = 45.0 * k as f64;
                let mut w = pushed_world(Terrain::flat(), DVec2::ZERO, walk, dir, impulse);
                let run = record(&mut w, if walk > 0.0 { 30.0 } else { 16.0 });
                let label = format!("walk {walk} push {impulse} N s {dir} deg");
                println!("{}", check(&run, &label, dir, walk, impulse, walk > 0.0));
                // On open ground it rolls where it lies.
                assert_eq!(run.roll_shift_m, 0.0, "{label}");
            }
        }
    }
}

#[test]
fn on_a_ten_degree_slope_it_falls_lies_on_the_slope_and_gets_up() {
    let angle = 10.0_f64.to_radians();
    let slope = || Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Ramp {
                start_xz: DVec2::new(0.0, 0.0),
                heading_rad: 0.0,
                angle_rad: angle,
                up_length_m: 30.0,
                top_length_m: 1.0,
                down_length_m: 30.0,
            },
        ],
    };
    for (walk, impulse) in [(0.0, 450.0), (1.3, 700.0)] {
        for k in 0..8 {
            let dir = 45.0 * k as f64;
            let mut w = pushed_world(slope(), DVec2::new(0.0, 6.0), walk, dir, impulse);
            let run = record(&mut w, if walk > 0.0 { 30.0 } else { 16.0 });
            let label = format!("slope walk {walk} push {impulse} N s {dir} deg");
            println!("{}", check(&run, &label, dir, walk, impulse, walk > 0.0));
            assert_eq!(run.roll_shift_m, 0.0, "{label}");
        }
    }
}

#[test]
fn with_get_up_off_it_falls_at_the_same_time_and_stays_down() {
    for dir in [0.0, 90.0, 180.0] {
        let mut on = pushed_world(Terrain::flat(), DVec2::ZERO, 0.0, dir, 450.0);
        let mut off = pushed_world(Terrain::flat(), DVec2::ZERO, 0.0, dir, 450.0);
        let mut p = off.character(0).unwrap().params.clone();
        p.get_up = false;
        off.set_character_params(0, p).unwrap();
        let run_on = record(&mut on, 12.0);
        let run_off = record(&mut off, 12.0);
        assert_eq!(run_on.fall_s, run_off.fall_s, "{dir}");
        assert_eq!(
            on.state(0).unwrap().fall_time_s,
            off.state(0).unwrap().fall_time_s
        );
        assert!(off.character(0).unwrap().fallen());
        // Off: it lies where it came to rest for the rest of the run, still.
        assert!(
            run_off.getting_up_s.is_none() && run_off.down_at_end,
            "{dir}: {run_off:?}"
        );
        let s = off.state(0).unwrap();
        assert!(matches!(s.controller, Controller::Lying { .. }));
        assert_eq!(s.body.vel, DVec3::ZERO);
        // The CoM at a lying height: 0.13 m face down or up, 0.165 m on a side.
        assert!(s.body.pos.y < 0.25, "{dir}: CoM {:.2} m up", s.body.pos.y);
        // On: it got up, and the run still counts the fall (fallen, its time).
        assert!(!run_on.down_at_end && on.character(0).unwrap().fallen());
    }
}

#[test]
fn a_push_while_getting_up_knocks_it_down_and_it_starts_over() {
    let mut w = pushed_world(Terrain::flat(), DVec2::ZERO, 0.0, 0.0, 450.0);
    // Find when it is in the stand stage, then push it over backwards.
    let mut stand_at = None;
    for _ in 0..1000 {
        w.step().unwrap();
        let s = w.state(0).unwrap();
        if matches!(
            s.controller,
            Controller::GettingUp {
                stage: GetUpStage::Stand,
                ..
            }
        ) && s.fall.phase > 0.5
        {
            stand_at = Some(w.time_s());
            break;
        }
    }
    let t = stand_at.expect("it reached the stand stage");
    w.add_push(
        0,
        Push {
            force_n: DVec3::new(0.0, 0.0, -3000.0),
            start_s: t,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    let run = record(&mut w, 12.0);
    assert_eq!(run.falls, 2, "{run:?}");
    assert!(
        run.lying_s.is_some() && run.standing_s.is_some() && !run.down_at_end,
        "{run:?}"
    );
    assert!(run.worst_below_m <= BELOW_SURFACE_TOLERANCE_M, "{run:?}");
}

#[test]
fn pushed_off_a_ledge_into_the_void_it_stays_down() {
    // A platform over the void: pushed off its edge, nothing to get up on.
    let terrain = Terrain {
        pieces: vec![TerrainPiece::Block {
            min_xz: DVec2::new(-2.0, -2.0),
            max_xz: DVec2::new(2.0, 0.4),
            top_m: 0.0,
        }],
    };
    let mut w = pushed_world(terrain, DVec2::ZERO, 0.0, 0.0, 450.0);
    let run = record(&mut w, 20.0);
    let s = w.state(0).unwrap();
    assert!(
        run.fall_s.is_some() && run.getting_up_s.is_none(),
        "{run:?}"
    );
    assert!(
        s.fall.no_ground && s.controller.is_down(),
        "{:?}",
        s.controller
    );
    assert!(s.body.pos.y < -100.0, "{:?}", s.body.pos);
}

#[test]
fn on_stairs_it_comes_to_rest_on_the_steps() {
    // 5 steps of 0.15 m x 0.3 m from z = 2 m, a landing, 5 down; standing on the third tread.
    let stairs = || Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Stairs {
                start_xz: DVec2::new(0.0, 2.0),
                heading_rad: 0.0,
                rise_m: 0.15,
                run_m: 0.3,
                steps_up: 5,
                top_length_m: 1.0,
                steps_down: 5,
            },
        ],
    };
    for k in 0..8 {
        let dir = 45.0 * k as f64;
        let mut w = pushed_world(stairs(), DVec2::new(0.0, 2.75), 0.0, dir, 450.0);
        let run = record(&mut w, 16.0);
        println!(
            "stairs {dir:5.0} deg: {:?} {:?} lying +{:.2} s, standing {:?}, under {:.3} m",
            run.kind,
            run.pose,
            run.lying_s.unwrap() - run.fall_s.unwrap(),
            run.standing_s,
            run.worst_below_m
        );
        assert!(
            run.lying_s.unwrap() - run.fall_s.unwrap() <= 3.0,
            "{dir}: {run:?}"
        );
        assert!(
            run.worst_below_m <= BELOW_SURFACE_TOLERANCE_M,
            "{dir}: {run:?}"
        );
        assert!(run.worst_skate_m <= 1e-9, "{dir}: {run:?}");
    }
}

/// A pushed run beyond the 48 above: its terrain and bridge, the character's parameters, its
/// start, a path along +Z (`goal_m` long) walked or run at `speed_mps` (0: standing), and the
/// push at 2 s.
struct Case {
    label: String,
    terrain: Terrain,
    bridge: Option<BridgeParams>,
    params: CharacterParams,
    start: DVec2,
    speed_mps: f64,
    goal_m: f64,
    dir_deg: f64,
    impulse_n_s: f64,
}

impl Case {
    fn new(label: String, speed_mps: f64, dir_deg: f64, impulse_n_s: f64) -> Self {
        Case {
            label,
            terrain: Terrain::flat(),
            bridge: None,
            params: CharacterParams {
                get_up: true,
                ..Default::default()
            },
            start: DVec2::ZERO,
            speed_mps,
            goal_m: 20.0,
            dir_deg,
            impulse_n_s,
        }
    }

    fn world(&self) -> World {
        let mut w = World::new(WorldParams {
            terrain: self.terrain.clone(),
            bridge: self.bridge.clone(),
            ..Default::default()
        })
        .unwrap();
        let init = CharacterInit {
            position_xz: self.start,
            ..Default::default()
        };
        let id = w.add_character(self.params.clone(), init).unwrap();
        if self.speed_mps > 0.0 {
            let goal = DVec3::new(self.start.x, 0.0, self.start.y + self.goal_m);
            w.set_command(
                id,
                Command::Path {
                    waypoints: vec![goal],
                    speed_mps: self.speed_mps,
                    goal_radius_m: 0.3,
                },
            )
            .unwrap();
        }
        let d = self.dir_deg.to_radians();
        w.add_push(
            id,
            Push {
                force_n: DVec3::new(d.sin(), 0.0, d.cos()) * (self.impulse_n_s / 0.1),
                start_s: 2.0,
                duration_s: 0.1,
                point_body_m: DVec3::ZERO,
            },
        )
        .unwrap();
        w
    }

    /// Runs it for `seconds` and checks it as the 48 runs are checked (the way it fell, lying
    /// within 3 s, standing within 5 s more, the weight-bearing contacts planted, the
    /// smoothness limit, the goal reached when it walks); returns the row of its figures.
    fn check(&self, seconds: f64) -> String {
        self.checked_run(seconds).1
    }

    /// [`Case::check`], with the run's record.
    fn checked_run(&self, seconds: f64) -> (Run, String) {
        let mut w = self.world();
        let run = record(&mut w, seconds);
        let mass = self.params.mass_kg;
        let row = check(
            &run,
            &self.label,
            self.dir_deg,
            self.speed_mps,
            self.impulse_n_s * 70.0 / mass,
            self.speed_mps > 0.0,
        );
        (run, row)
    }
}

#[test]
fn pushed_down_from_a_run_and_a_brisk_walk_it_falls_that_way_and_gets_up() {
    // Running at 3 m/s and walking briskly at 1.8 m/s along a 20 m path, pushed from four
    // directions hard enough that no step catches it.
    for (speed, impulse) in [(3.0, 1000.0), (1.8, 1000.0)] {
        for dir in [0.0, 90.0, 180.0, 270.0] {
            let case = Case::new(
                format!("speed {speed} push {impulse} N s {dir} deg"),
                speed,
                dir,
                impulse,
            );
            println!("{}", case.check(30.0));
        }
    }
}

#[test]
fn other_legs_and_the_spring_leg_fall_and_get_up() {
    // 0.8 and 1.2 m legs (walking at 1.3 sqrt(l) m/s, the same Froude number), and the
    // spring-damper leg, standing and walking, pushed from four directions (450 N s standing,
    // 1000 N s walking: at 700 N s from behind the 1.2 m leg steps back and falls 1.5 s
    // later to a side).
    for (leg, model) in [
        (0.8, LegModel::IMPULSE_DEFAULT),
        (1.2, LegModel::IMPULSE_DEFAULT),
        (1.0, LegModel::SPRING_DEFAULT),
    ] {
        for walk in [0.0, 1.3] {
            for dir in [0.0, 90.0, 180.0, 270.0] {
                let mut case = Case::new(
                    format!("leg {leg} {model:?} walk {walk} {dir} deg"),
                    walk * f64::sqrt(leg),
                    dir,
                    if walk > 0.0 { 1000.0 } else { 450.0 },
                );
                case.params = CharacterParams {
                    get_up: true,
                    leg_model: model.for_leg_length(leg),
                    ..CharacterParams::for_leg_length(leg)
                };
                case.goal_m = 14.0;
                println!("{}", case.check(if walk > 0.0 { 30.0 } else { 16.0 }));
            }
        }
    }
}

#[test]
fn pushed_down_on_stairs_it_gets_up_there_and_climbs_on() {
    // Standing on the third tread and pushed from 8 directions; walking up from the foot of
    // the stairs (0.5 m before them) over them to 3.5 m past their top, pushed on the steps.
    // Pushed to a side it lies along a tread; the trunk, 0.45 m wide face down, does not fit
    // on the 0.3 m tread, and rolled onto the front where it lay a shoulder would meet the
    // next riser and the body be lifted over its edge in one step (0.6 m/s in a frame): it
    // rolls away from the riser, and the smoothness limit holds here as everywhere.
    for (speed, start, impulse, dirs) in [
        (
            0.0,
            2.75,
            450.0,
            vec![0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0],
        ),
        (1.0, 1.5, 700.0, vec![0.0, 90.0, 180.0, 270.0]),
    ] {
        for dir in dirs {
            let mut case = Case::new(
                format!("stairs speed {speed} push {impulse} N s {dir} deg"),
                speed,
                dir,
                impulse,
            );
            case.terrain = scenes::stairs_terrain();
            case.start = DVec2::new(0.0, start);
            case.goal_m = 9.0;
            let (run, row) = case.checked_run(30.0);
            println!(
                "{row} stand shift {:4.2} m feet {:5.3} m apart in height",
                run.stand_shift_m,
                run.stand_feet_height_gap_m.unwrap_or(f64::NAN)
            );
            // Standing pushed to a side it lay along the third tread by its riser and moved
            // away from the riser to roll.
            if speed == 0.0 && (dir == 90.0 || dir == 270.0) {
                assert!(run.roll_shift_m >= 0.01, "{}: {run:?}", case.label);
            }
            // It stands up with both feet on one tread (lying along a tread, the feet's
            // places about where it lay are on two).
            assert!(
                run.stand_feet_height_gap_m.is_some_and(|gap| gap <= 1e-9),
                "{}: stood up {:?} m apart in height {run:?}",
                case.label,
                run.stand_feet_height_gap_m
            );
        }
    }
}

#[test]
fn on_the_bridge_it_gets_up_on_the_deck_and_stays_down_off_it_over_the_void() {
    let bridge = BridgeParams::default();
    // The platforms at both ends only: under and beside the deck is the void.
    let mut void = bridge.ravine_terrain(2.0, 7.0, 10.0);
    void.pieces
        .retain(|p| !matches!(p, TerrainPiece::Flat { .. }));
    // Pushed along the deck (it lies on it) while crossing: it gets up and crosses on.
    for dir in [0.0, 180.0] {
        let mut case = Case::new(format!("bridge push 450 N s {dir} deg"), 0.8, dir, 450.0);
        case.terrain = void.clone();
        case.bridge = Some(bridge.clone());
        case.start = DVec2::new(0.0, 3.2);
        case.goal_m = 6.0;
        println!("{}", case.check(30.0));
    }
    // Pushed off its side: it falls into the void and stays down.
    for dir in [90.0, 270.0] {
        let mut case = Case::new(format!("off the bridge {dir} deg"), 0.0, dir, 450.0);
        case.terrain = void.clone();
        case.bridge = Some(bridge.clone());
        case.start = DVec2::new(0.0, 3.5);
        let mut w = case.world();
        // 14 s to fall the 1 km to the void's floor (sqrt(2 * 1000 / g)), then lying there.
        let run = record(&mut w, 20.0);
        let s = w.state(0).unwrap();
        println!(
            "off the bridge {dir} deg: {:?} {:?} at {:?}",
            run.kind, run.pose, s.body.pos
        );
        assert!(
            run.fall_s.is_some() && run.getting_up_s.is_none(),
            "{run:?}"
        );
        assert!(
            s.fall.no_ground && s.controller.is_down() && s.body.pos.y < -100.0,
            "{dir}: {:?} at {:?}",
            s.controller,
            s.body.pos
        );
    }
}

/// Steps `w` until its character is half way through get-up stage `stage`, then pushes it
/// (3000 N for 0.1 s) at `dir_deg` from the way it faces getting up (from the lying place's
/// `u`, towards its left); returns the lying pose the get-up started from.
fn knock_during(w: &mut World, stage: GetUpStage, dir_deg: f64) -> LyingPose {
    for _ in 0..2000 {
        w.step().unwrap();
        let s = w.state(0).unwrap();
        if let Controller::GettingUp { from, stage: now } = s.controller {
            if now == stage && s.fall.phase > 0.5 {
                let u = s.fall.place_forward;
                let left = DVec3::Y.cross(u);
                let d = dir_deg.to_radians();
                let t = w.time_s();
                w.add_push(
                    0,
                    Push {
                        force_n: (u * d.cos() + left * d.sin()) * 3000.0,
                        start_s: t,
                        duration_s: 0.1,
                        point_body_m: DVec3::ZERO,
                    },
                )
                .unwrap();
                return from;
            }
        }
    }
    panic!(
        "never reached {stage:?}: {:?}",
        w.state(0).unwrap().controller
    );
}

#[test]
fn a_push_while_getting_up_from_each_lying_pose_knocks_it_down_and_it_starts_over() {
    use GetUpStage::*;
    // Face down (pushed forward), on a side (to its left), face up (back); sitting is reached
    // by a knock-down: pushed back on hands and knees it is laid down sitting. Each is
    // knocked down in a low stage (laid down the way of the push) and in the stand stage
    // (toppling about its feet), and gets up again from the start.
    let cases: [(f64, &[(GetUpStage, f64)]); 4] = [
        (0.0, &[(PushUp, 90.0)]),
        (90.0, &[(Roll, 180.0)]),
        (180.0, &[(Kneel, 0.0)]),
        (0.0, &[(PushUp, 180.0), (SitUp, 90.0)]),
    ];
    let mut poses_knocked = std::collections::BTreeSet::new();
    for (first_dir, knocks) in cases {
        for last in [None, Some((Stand, 180.0))] {
            let mut w = pushed_world(Terrain::flat(), DVec2::ZERO, 0.0, first_dir, 450.0);
            let mut froms = Vec::new();
            for &(stage, dir) in knocks.iter().chain(last.iter()) {
                froms.push(knock_during(&mut w, stage, dir));
            }
            let run = record(&mut w, 16.0);
            let label = format!("pushed {first_dir} deg, knocked {knocks:?} then {last:?}");
            println!("{label}: getting up from {froms:?}, falls {}", run.falls);
            poses_knocked.extend(froms.iter().map(|p| format!("{p:?}")));
            let expected = 1 + froms.len() as u32;
            assert_eq!(run.falls, expected, "{label}: {run:?}");
            assert!(
                run.lying_s.is_some() && run.standing_s.is_some() && !run.down_at_end,
                "{label}: {run:?}"
            );
            assert!(
                run.worst_below_m <= BELOW_SURFACE_TOLERANCE_M,
                "{label}: {run:?}"
            );
            assert!(run.worst_skate_m <= 1e-9, "{label}: {run:?}");
            assert!(run.worst_dv_mps <= MAX_FRAME_DV_MPS, "{label}: {run:?}");
        }
    }
    // The get-up from each of the four lying poses was knocked into.
    assert_eq!(poses_knocked.len(), 4, "{poses_knocked:?}");
}
