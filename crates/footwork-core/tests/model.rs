//! Acceptance tests of the model (issue 2): each pins a behaviour with a number and a
//! tolerance that a physical argument justifies.

mod support;

use footwork_core::*;
use glam::{DVec2, DVec3};
use support::mean_and_sd;
use support::scenes::{bridge_world, cross_bridge, ramp_world, stairs_terrain, walk_along_z};

fn flat() -> World {
    World::new(WorldParams::default()).unwrap()
}

fn standing(world: &mut World, params: CharacterParams) -> usize {
    world
        .add_character(params, CharacterInit::default())
        .unwrap()
}

fn walk(world: &mut World, id: usize, speed_mps: f64) {
    world.set_command(id, walk_along_z(speed_mps)).unwrap();
}

/// Standing still for `seconds`: has the character come to rest, standing?
fn at_rest(world: &World, id: usize) -> bool {
    let s = world.state(id).unwrap();
    s.phase == GaitPhase::Standing && s.body.vel.length() < 0.05
}

#[test]
fn standing_sixty_seconds_drifts_under_a_millimetre_without_a_step() {
    let mut w = flat();
    let id = standing(&mut w, CharacterParams::default());
    let start = w.state(id).unwrap().body.pos;
    w.step_n(6000).unwrap();
    let s = w.state(id).unwrap();
    assert_eq!(s.steps, 0);
    assert!(
        (s.body.pos - start).length() < 1e-3,
        "drift {}",
        (s.body.pos - start).length()
    );
}

/// Pushes from standing: (force N, direction, whether a step is needed).
fn push_from_standing(force: DVec3) -> (u32, bool, Option<f64>) {
    let mut w = flat();
    let id = standing(&mut w, CharacterParams::default());
    w.add_push(
        id,
        Push {
            force_n: force,
            start_s: 0.5,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    let mut rest_since = None;
    for _ in 0..500 {
        w.step().unwrap();
        if w.time_s() > 0.6 && at_rest(&w, id) {
            rest_since.get_or_insert(w.time_s());
        } else {
            rest_since = None;
        }
    }
    let s = w.state(id).unwrap();
    // The delivered impulse is exactly force x duration.
    assert!((s.push_impulse_delivered_n_s - force * 0.1).length() < 1e-9);
    (s.steps, s.fall_time_s.is_some(), rest_since)
}

#[test]
fn a_small_push_is_absorbed_in_place() {
    let (steps, fell, rest) = push_from_standing(DVec3::new(0.0, 0.0, 100.0));
    assert_eq!(steps, 0);
    assert!(!fell);
    assert!(rest.unwrap() < 0.6 + 3.0);
}

#[test]
fn large_pushes_are_recovered_with_corrective_steps_and_rest_within_three_seconds() {
    for force in [
        DVec3::new(0.0, 0.0, 400.0),
        DVec3::new(0.0, 0.0, -400.0),
        DVec3::new(300.0, 0.0, 0.0),
        DVec3::new(-300.0, 0.0, 0.0),
    ] {
        let (steps, fell, rest) = push_from_standing(force);
        assert!(steps >= 1, "{force}: no step");
        assert!(!fell, "{force}: fell");
        let rest = rest.unwrap_or(f64::INFINITY);
        // The push ends at 0.6 s.
        assert!(rest - 0.6 <= 3.0, "{force}: at rest {rest} s");
    }
}

fn mean_speed_over(w: &mut World, id: usize, warmup_s: f64, seconds: f64) -> (f64, Vec<f64>) {
    w.step_n((warmup_s / w.dt_s()).round() as u64).unwrap();
    let z0 = w.state(id).unwrap().body.pos.z;
    let n = (seconds / w.dt_s()).round() as u64;
    let mut trace = Vec::with_capacity(n as usize);
    for _ in 0..n {
        w.step().unwrap();
        trace.push(w.state(id).unwrap().body.vel.z);
    }
    ((w.state(id).unwrap().body.pos.z - z0) / seconds, trace)
}

#[test]
fn walking_holds_the_commanded_speed_within_five_percent() {
    for leg in [LegModel::IMPULSE_DEFAULT, LegModel::SPRING_DEFAULT] {
        let mut w = flat();
        let id = standing(
            &mut w,
            CharacterParams {
                leg_model: leg,
                ..Default::default()
            },
        );
        walk(&mut w, id, 1.0);
        let (mean, _) = mean_speed_over(&mut w, id, 3.0, 10.0);
        println!("{leg:?}: mean speed over 10 s {mean:.3} m/s");
        assert!((mean - 1.0).abs() <= 0.05, "{leg:?}: mean speed {mean}");
        assert!(w.state(id).unwrap().fall_time_s.is_none());
    }
}

#[test]
fn a_constant_pull_keeps_the_speed_with_the_eq8_bias_and_both_traces_are_recorded() {
    let mut rows = Vec::new();
    let mut sds = Vec::new();
    for bias in [true, false] {
        let mut w = flat();
        let id = standing(
            &mut w,
            CharacterParams {
                pull_bias_enabled: bias,
                ..Default::default()
            },
        );
        walk(&mut w, id, 1.0);
        w.add_pull(
            id,
            Pull {
                force_n: DVec3::new(0.0, 0.0, 50.0),
                start_s: 0.0,
                end_s: f64::INFINITY,
            },
        )
        .unwrap();
        let (mean, trace) = mean_speed_over(&mut w, id, 3.0, 10.0);
        if bias {
            assert!((mean - 1.0).abs() <= 0.1, "bias on: mean speed {mean}");
        }
        assert!(w.state(id).unwrap().fall_time_s.is_none());
        sds.push(mean_and_sd(&trace).1);
        rows.push(trace);
    }
    // Record both traces for the docs (the paper's Eq 8 velocity plot).
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("pull-bias-speed.csv");
    let mut csv = String::from("time_s,speed_bias_on_mps,speed_bias_off_mps\n");
    for (i, (a, b)) in rows[0].iter().zip(&rows[1]).enumerate() {
        csv.push_str(&format!(
            "{:.2},{a:.4},{b:.4}\n",
            3.0 + (i + 1) as f64 * 0.01
        ));
    }
    std::fs::write(&path, csv).unwrap();
    println!(
        "speed std dev: bias on {:.4} m/s, bias off {:.4} m/s ({})",
        sds[0],
        sds[1],
        path.display()
    );
}

fn stairs_world() -> World {
    World::new(WorldParams {
        terrain: stairs_terrain(),
        ..Default::default()
    })
    .unwrap()
}

fn follow_path_to(w: &mut World, id: usize, goal_z: f64, speed: f64, seconds: f64) -> f64 {
    w.set_command(
        id,
        Command::Path {
            waypoints: vec![DVec3::new(0.0, 0.0, goal_z)],
            speed_mps: speed,
            goal_radius_m: 0.3,
        },
    )
    .unwrap();
    let mut top = f64::NEG_INFINITY;
    for _ in 0..(seconds / w.dt_s()) as u64 {
        w.step().unwrap();
        top = top.max(w.state(id).unwrap().body.pos.y);
    }
    top
}

#[test]
fn climbs_five_stairs_and_comes_down() {
    let mut w = stairs_world();
    let id = standing(&mut w, CharacterParams::default());
    let top = follow_path_to(&mut w, id, 7.9, 0.5, 25.0);
    let s = w.state(id).unwrap();
    assert!(s.fall_time_s.is_none(), "fell at {:?}", s.fall_time_s);
    // Over the landing the CoM is 0.75 m higher than on the ground.
    assert!(top > 1.7, "highest CoM {top}");
    assert!(s.goal_reached && s.phase == GaitPhase::Standing);
    assert!((s.body.pos.y - 1.0).abs() < 0.05);
}

#[test]
fn a_brisk_command_on_stairs_slows_to_one_tread_per_swing_instead_of_falling() {
    // Commanded at 1.0-1.6 m/s the climb used to outrun its one-tread steps and fall (at
    // 1.3 m/s after 2.75 s). Near stairs the command is held to run / swing duration.
    let limit = 0.3 / CharacterParams::default().swing_duration_s;
    for speed in [1.0, 1.3, 1.6] {
        let mut w = stairs_world();
        let id = standing(&mut w, CharacterParams::default());
        w.set_command(
            id,
            Command::Path {
                waypoints: vec![DVec3::new(0.0, 0.0, 7.9)],
                speed_mps: speed,
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
        // 25 s; when the CoM crosses the first (z = 2) and the last (z = 3.5) riser going up.
        let (mut top, mut t_in, mut t_out) = (f64::NEG_INFINITY, None, None);
        for _ in 0..2500 {
            w.step().unwrap();
            let p = w.state(id).unwrap().body.pos;
            top = top.max(p.y);
            if t_in.is_none() && p.z > 2.0 {
                t_in = Some(w.time_s());
            }
            if t_out.is_none() && p.z > 3.5 {
                t_out = Some(w.time_s());
            }
        }
        let s = w.state(id).unwrap();
        assert!(
            s.fall_time_s.is_none(),
            "{speed} m/s: fell at {:?}",
            s.fall_time_s
        );
        assert!(top > 1.7, "{speed} m/s: highest CoM {top}");
        assert!(s.goal_reached, "{speed} m/s: goal not reached");
        // Up the five treads (z = 2 .. 3.5) no faster than one tread (0.3 m) per swing
        // (0.45 s), whatever the command.
        let climb_speed = 1.5 / (t_out.unwrap() - t_in.unwrap());
        println!("{speed} m/s commanded: up the flight at {climb_speed:.2} m/s");
        assert!(
            climb_speed <= limit,
            "{speed} m/s: climbed at {climb_speed} m/s"
        );
    }
}

#[test]
fn walks_up_and_down_a_ten_degree_slope() {
    let angle = 10f64.to_radians();
    let mut w = World::new(WorldParams {
        terrain: Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: 0.0 },
                TerrainPiece::Ramp {
                    start_xz: DVec2::new(0.0, 2.0),
                    heading_rad: 0.0,
                    angle_rad: angle,
                    up_length_m: 4.0,
                    top_length_m: 1.0,
                    down_length_m: 4.0,
                },
            ],
        },
        ..Default::default()
    })
    .unwrap();
    let id = standing(&mut w, CharacterParams::default());
    let top = follow_path_to(&mut w, id, 13.0, 0.8, 25.0);
    let s = w.state(id).unwrap();
    assert!(s.fall_time_s.is_none());
    assert!(top > 1.0 + 4.0 * angle.tan() - 0.1, "highest CoM {top}");
    assert!(s.goal_reached);
}

#[test]
fn crosses_a_bridge_of_fourteen_planks_under_random_pushes_and_moves_the_planks() {
    let (mut w, far) = bridge_world();
    assert!(w.planks().len() >= 10);
    let id = standing(&mut w, CharacterParams::default());
    w.set_random_pushes(
        id,
        RandomPushes {
            seed: 3,
            start_s: 1.0,
            end_s: 12.0,
            min_interval_s: 1.0,
            max_interval_s: 2.0,
            min_force_n: 500.0,
            max_force_n: 1500.0,
        },
    )
    .unwrap();
    w.set_command(id, cross_bridge(far)).unwrap();
    let mut max_plank_displacement: f64 = 0.0;
    let mut on_planks = 0;
    for _ in 0..1500 {
        w.step().unwrap();
        max_plank_displacement =
            max_plank_displacement.max(w.bridge().unwrap().max_displacement_m());
        on_planks += w
            .events()
            .iter()
            .filter(|e| {
                matches!(e.support, SupportBody::Plank(_)) && e.kind == FootstepKind::Touchdown
            })
            .count();
    }
    let s = w.state(id).unwrap();
    assert!(s.fall_time_s.is_none(), "fell at {:?}", s.fall_time_s);
    assert!(s.push_impulse_delivered_n_s.length() > 0.0);
    assert!(s.body.pos.z > far, "did not cross: z = {}", s.body.pos.z);
    assert!(on_planks >= 5, "{on_planks} footsteps on planks");
    // A 70 kg body on a plank sprung at 3 Hz: static sag about m g / k = 2.7 cm.
    assert!(
        max_plank_displacement > 0.01,
        "planks moved {max_plank_displacement} m"
    );
}

#[test]
fn thrown_with_spin_keeps_its_angular_momentum_in_flight_then_lands() {
    let mut w = flat();
    let init = CharacterInit {
        drop_height_m: 0.3,
        velocity_mps: DVec3::new(0.0, 1.5, 1.0),
        angular_velocity_rps: DVec3::new(0.4, 3.0, 0.2),
        ..Default::default()
    };
    let id = w.add_character(CharacterParams::default(), init).unwrap();
    let b0 = w.state(id).unwrap().body;
    let l0 = b0.inertia_world() * b0.ang_vel;
    let mut flight_steps = 0;
    while w.state(id).unwrap().phase == GaitPhase::Flight {
        let before = w.state(id).unwrap().body;
        w.step().unwrap();
        let s = w.state(id).unwrap();
        if s.phase != GaitPhase::Flight {
            break;
        }
        flight_steps += 1;
        let l = s.body.inertia_world() * s.body.ang_vel;
        assert!(
            (l - l0).length() / l0.length() < 1e-6,
            "step {flight_steps}: {l} vs {l0}"
        );
        // The feet keep their pose in the body frame.
        for side in Side::BOTH {
            let f = s.feet[side.index()];
            let hip = w.character(id).unwrap().hip_pos_world(side);
            let local = s.body.orientation.inverse() * (f.pos_world - hip);
            assert!((local - f.flight_offset_body).length() < 1e-12);
        }
        assert!(s.body.pos.y != before.pos.y);
    }
    assert!(flight_steps > 20, "flight lasted {flight_steps} steps");
    w.step_n(1000).unwrap();
    let s = w.state(id).unwrap();
    assert!(s.steps >= 1 && s.phase != GaitPhase::Flight);
    assert!(s.fall_time_s.is_none(), "fell at {:?}", s.fall_time_s);
}

fn spring_energy(w: &World, id: usize, k_s: f64) -> f64 {
    let c = w.character(id).unwrap();
    let s = &c.state;
    let m = c.params.mass_kg;
    let mut e = 0.5 * m * s.body.vel.length_squared() + m * w.gravity_mps2() * s.body.pos.y;
    for f in &s.feet {
        if f.contact == FootContact::Stance && f.leg_length_m < c.params.leg_rest_length_m {
            e += 0.5 * k_s * (c.params.leg_rest_length_m - f.leg_length_m).powi(2);
        }
    }
    e
}

#[test]
fn an_undamped_spring_leg_bounces_with_energy_kept_within_one_percent_over_ten_seconds() {
    let mut w = flat();
    let params = CharacterParams {
        oriented_body: false,
        leg_model: LegModel::SpringDamper {
            frequency_hz: 3.0,
            damping_ratio: 0.0,
        },
        ..Default::default()
    };
    let (k_s, _) = leg::spring_damper_gains(params.mass_kg, 3.0, 0.0);
    let id = w
        .add_character(
            params,
            CharacterInit {
                drop_height_m: 0.1,
                ..Default::default()
            },
        )
        .unwrap();
    let e0 = spring_energy(&w, id, k_s);
    let mut worst: f64 = 0.0;
    let mut landings = 0;
    for _ in 0..1000 {
        w.step().unwrap();
        landings += w
            .events()
            .iter()
            .filter(|e| e.kind == FootstepKind::Touchdown)
            .count();
        worst = worst.max((spring_energy(&w, id, k_s) - e0).abs());
    }
    assert!(
        landings >= 10,
        "only {landings} landings: it did not bounce"
    );
    // Within 1% of the mechanical energy (potential measured from the ground). On the
    // stricter scale of the bounce energy m g h the error is a few percent, all of it from
    // landing between two steps (the foot is placed on the ground it passed through).
    assert!(worst / e0 <= 0.01, "energy error {worst} J of {e0} J");
    let bounce = 70.0 * 9.8 * 0.1;
    assert!(
        worst / bounce <= 0.05,
        "energy error {worst} J of bounce energy {bounce} J"
    );
    println!(
        "energy error: {:.3}% of total, {:.2}% of bounce energy",
        100.0 * worst / e0,
        100.0 * worst / bounce
    );
}

#[test]
fn a_loaded_foot_on_a_slope_sticks_below_the_friction_angle_and_slips_above() {
    let mu: f64 = 0.3;
    let friction_angle = mu.atan();
    for (delta_deg, should_slip) in [(-1.0, false), (1.0, true)] {
        let angle = friction_angle + f64::to_radians(delta_deg);
        let mut w = ramp_world(angle);
        let params = CharacterParams {
            friction_coefficient: mu,
            oriented_body: false,
            ..Default::default()
        };
        let id = w.add_character(params, CharacterInit::default()).unwrap();
        w.step_n(30).unwrap();
        let s = w.state(id).unwrap();
        let slid: f64 = s.feet.iter().map(|f| f.slip_distance_m).sum();
        if should_slip {
            assert!(s.slips >= 1 && slid > 1e-3, "{delta_deg}: slid {slid} m");
        } else {
            assert!(s.slips == 0 && slid == 0.0, "{delta_deg}: slid {slid} m");
        }
    }
}

#[test]
fn double_support_gives_both_legs_the_same_impulse_whatever_their_order() {
    let mut w = flat();
    let id = standing(&mut w, CharacterParams::default());
    w.step_n(10).unwrap();
    let s = w.state(id).unwrap();
    let (l, r) = (s.feet[0].impulse_n_s, s.feet[1].impulse_n_s);
    // Mirror images: same vertical part, opposite lateral part.
    assert!((l.y - r.y).abs() < 1e-9 * l.y.abs(), "{l} vs {r}");
    assert!((l.x + r.x).abs() < 1e-9, "{l} vs {r}");
    // Together they carry the weight over the step.
    let weight_impulse = 70.0 * 9.8 * 0.01;
    assert!(((l.y + r.y) - weight_impulse).abs() < 1e-3 * weight_impulse);
}

#[test]
fn invalid_parameters_are_rejected_with_a_typed_error_naming_the_field() {
    let cases: Vec<(CharacterParams, &str)> = vec![
        (
            CharacterParams {
                mass_kg: -70.0,
                ..Default::default()
            },
            "character.mass_kg",
        ),
        (
            CharacterParams {
                mass_kg: f64::NAN,
                ..Default::default()
            },
            "character.mass_kg",
        ),
        (
            CharacterParams {
                leg_rest_length_m: f64::INFINITY,
                ..Default::default()
            },
            "character.leg_rest_length_m",
        ),
        (
            CharacterParams {
                friction_coefficient: -0.1,
                ..Default::default()
            },
            "character.friction_coefficient",
        ),
        (
            CharacterParams {
                leg_model: LegModel::Impulse {
                    restitution: 1.5,
                    knee_bias_rate_per_s: 5.0,
                },
                ..Default::default()
            },
            "character.leg.restitution",
        ),
        (
            CharacterParams {
                leg_model: LegModel::SpringDamper {
                    frequency_hz: f64::NAN,
                    damping_ratio: 0.3,
                },
                ..Default::default()
            },
            "character.leg.frequency_hz",
        ),
    ];
    let mut w = flat();
    for (params, field) in cases {
        let err = w
            .add_character(params, CharacterInit::default())
            .unwrap_err();
        assert_eq!(err.field, field);
    }
    assert_eq!(w.character_count(), 0, "nothing was added");
    let err = World::new(WorldParams {
        dt_s: 0.0,
        ..Default::default()
    })
    .unwrap_err();
    assert_eq!(err.field, "world.dt_s");
    let err = World::new(WorldParams {
        gravity_mps2: f64::NAN,
        ..Default::default()
    })
    .unwrap_err();
    assert_eq!(err.field, "world.gravity_mps2");
    let id = standing(&mut w, CharacterParams::default());
    let before = w.state(id).unwrap().clone();
    assert!(w
        .add_push(
            id,
            Push {
                force_n: DVec3::new(f64::NAN, 0.0, 0.0),
                start_s: 0.0,
                duration_s: 0.1,
                point_body_m: DVec3::ZERO
            }
        )
        .is_err());
    assert!(w
        .set_command(
            id,
            Command::Path {
                waypoints: vec![],
                speed_mps: 1.0,
                goal_radius_m: 0.3
            }
        )
        .is_err());
    assert_eq!(w.state(id).unwrap(), &before, "state unchanged");
}

#[test]
fn turns_on_the_spot_and_stands_facing_the_new_heading() {
    let mut w = flat();
    let id = standing(&mut w, CharacterParams::default());
    let start = w.state(id).unwrap().body.pos;
    w.set_command(id, Command::Face { heading_rad: 1.5 })
        .unwrap();
    w.step_n(600).unwrap();
    let s = w.state(id).unwrap();
    assert!(s.steps >= 2, "{} steps", s.steps);
    assert_eq!(s.phase, GaitPhase::Standing);
    let moved = (s.body.pos - start).length();
    assert!(moved < 0.3, "moved {moved} m: not on the spot");
    let yaw = body::rotation_vector_from_quat(s.body.orientation).y;
    assert!((yaw - 1.5).abs() < 0.05, "body yaw {yaw}");
    for f in &s.feet {
        assert!((f.yaw_rad - 1.5).abs() < 0.6, "foot yaw {}", f.yaw_rad);
    }
}

#[test]
fn follows_a_path_with_corners_over_hills_and_stands_at_the_goal() {
    let mut w = World::new(WorldParams {
        terrain: Terrain {
            pieces: vec![TerrainPiece::Hills {
                amplitude_m: 0.15,
                wavelength_m: 6.0,
                offset_m: 0.0,
            }],
        },
        ..Default::default()
    })
    .unwrap();
    let id = standing(&mut w, CharacterParams::default());
    let goal = DVec3::new(3.0, 0.0, 12.0);
    w.set_command(
        id,
        Command::Path {
            waypoints: vec![DVec3::new(2.0, 0.0, 4.0), DVec3::new(-1.0, 0.0, 8.0), goal],
            speed_mps: 0.8,
            goal_radius_m: 0.3,
        },
    )
    .unwrap();
    w.step_n(3000).unwrap();
    let s = w.state(id).unwrap();
    assert!(s.fall_time_s.is_none(), "fell at {:?}", s.fall_time_s);
    assert!(s.goal_reached);
    assert_eq!(s.phase, GaitPhase::Standing);
    let miss = DVec2::new(s.body.pos.x - goal.x, s.body.pos.z - goal.z).length();
    assert!(miss < 0.5, "stopped {miss} m from the goal");
}

#[test]
fn drags_a_box_on_a_rope_against_ground_friction() {
    let mut w = World::new(WorldParams {
        boxes: vec![DragBox {
            pos: DVec3::new(0.0, 0.0, -1.5),
            vel: DVec3::ZERO,
            mass_kg: 20.0,
            friction_coefficient: 0.4,
            half_extents_m: DVec3::splat(0.25),
        }],
        ..Default::default()
    })
    .unwrap();
    let id = standing(&mut w, CharacterParams::default());
    w.attach_rope(
        id,
        Rope {
            box_id: 0,
            length_m: 1.2,
            stiffness_n_per_m: 2000.0,
            damping_n_s_per_m: 200.0,
        },
    )
    .unwrap();
    walk(&mut w, id, 0.8);
    w.step_n(1000).unwrap();
    let s = w.state(id).unwrap();
    let b = w.boxes()[0];
    assert!(s.fall_time_s.is_none());
    // The box followed: it stays about a rope's length behind.
    let gap = s.body.pos.z - b.pos.z;
    assert!(
        b.pos.z > 4.0 && gap > 1.0 && gap < 1.6,
        "box at {}, gap {gap}",
        b.pos.z
    );
    // Sliding friction mu m g = 78 N is what the rope carried on average: the pull impulse
    // over the 10 s is of that order (it is backwards, against the walk).
    let mean_pull = -s.pull_impulse_delivered_n_s.z / 10.0;
    assert!(
        mean_pull > 50.0 && mean_pull < 110.0,
        "mean rope pull {mean_pull} N"
    );
    // The sustained load the planner sees is the rope's pull.
    assert!(s.sustained_force_n.z < -40.0);
}

#[test]
fn walking_on_ice_slips_and_the_slips_are_counted_and_visible() {
    let mut w = flat();
    let id = standing(
        &mut w,
        CharacterParams {
            friction_coefficient: 0.1,
            ..Default::default()
        },
    );
    walk(&mut w, id, 0.8);
    w.step_n(1000).unwrap();
    let s = w.state(id).unwrap();
    let slid: f64 = s.feet.iter().map(|f| f.slip_distance_m).sum();
    assert!(s.slips >= 5, "{} slips", s.slips);
    assert!(slid > 0.01, "slid {slid} m");
    assert!(s.fall_time_s.is_none());
}

#[test]
fn a_bent_knee_straightens_at_the_eq5_rate() {
    let mut w = flat();
    let id = w
        .add_character(
            CharacterParams::default(),
            CharacterInit {
                leg_length_fraction: 0.9,
                ..Default::default()
            },
        )
        .unwrap();
    // Initially the legs lengthen at k_b (l_rest - l) = 5 /s x 0.1 m = 0.5 m/s.
    w.step().unwrap();
    let v0 = w.state(id).unwrap().body.vel.y;
    assert!((v0 - 0.5).abs() < 0.05, "initial straightening speed {v0}");
    w.step_n(150).unwrap();
    let s = w.state(id).unwrap();
    assert!(s.feet.iter().all(|f| (f.leg_length_m - 1.0).abs() < 0.01));
    assert_eq!(s.steps, 0);
}

#[test]
fn restitution_above_zero_bounces_on_landing() {
    for (e, bounces) in [(0.0, false), (0.8, true)] {
        let mut w = flat();
        let params = CharacterParams {
            oriented_body: false,
            leg_model: LegModel::Impulse {
                restitution: e,
                knee_bias_rate_per_s: 5.0,
            },
            // A rigid bounce happens in one step: lift the plausibility cap on leg forces.
            max_leg_force_body_weights: 1000.0,
            ..Default::default()
        };
        let id = w
            .add_character(
                params,
                CharacterInit {
                    drop_height_m: 0.3,
                    ..Default::default()
                },
            )
            .unwrap();
        let mut impact = 0.0;
        let mut rebound: f64 = 0.0;
        for _ in 0..60 {
            let before = w.state(id).unwrap().body.vel.y;
            w.step().unwrap();
            let s = w.state(id).unwrap();
            // The impact: the first step in which a leg pushes (a foot lands on the step
            // before it reaches the ground, its leg still at full length).
            let pushing = s.feet.iter().any(|f| f.impulse_n_s.length() > 0.0);
            if s.steps > 0 && impact == 0.0 && pushing {
                impact = before;
            }
            if s.steps > 0 {
                rebound = rebound.max(s.body.vel.y);
            }
        }
        // Falling 0.3 m: about 2.4 m/s at impact.
        assert!(impact < -2.0, "impact {impact}");
        if bounces {
            assert!(
                (rebound / -impact - e).abs() < 0.1,
                "e = {e}: {rebound} after {impact}"
            );
        } else {
            assert!(rebound < 0.6, "e = 0 should not bounce: rebound {rebound}");
        }
    }
}

/// Regression: the quick-step trigger once fired on every flat step at dt = 0.01 s, so the
/// walk ran at 0.28 s steps (214 steps/min). Flat walking takes the steady gait's steps:
/// at 1 m/s the step of `planner::steady_step_duration_s` (0.58 s for the 1 m leg, covered at
/// the speed: 0.58 m), within a frame or two of the gait's own rounding.
#[test]
fn regression_flat_walking_uses_the_nominal_swing_not_quick_steps() {
    let mut w = flat();
    let id = standing(&mut w, CharacterParams::default());
    walk(&mut w, id, 1.0);
    w.step_n(300).unwrap();
    let mut touchdowns = Vec::new();
    for _ in 0..500 {
        w.step().unwrap();
        for e in w.events() {
            if e.kind == FootstepKind::Touchdown {
                touchdowns.push((e.time_s, e.pos_world.z));
            }
        }
    }
    let n = touchdowns.len() - 1;
    let period = (touchdowns[n].0 - touchdowns[0].0) / n as f64;
    let length = (touchdowns[n].1 - touchdowns[0].1) / n as f64;
    let steady = footwork_core::planner::steady_step_duration_s(1.0, 1.0, w.gravity_mps2());
    assert!(
        (period - steady).abs() < 0.03,
        "step period {period} s, steady {steady} s"
    );
    assert!((length - steady).abs() < 0.05, "step length {length} m");
}

#[test]
fn an_idle_bridge_sleeps_and_only_the_planks_stepped_on_wake() {
    let bridge = BridgeParams {
        plank_count: 1000,
        ..Default::default()
    };
    let mut w = World::new(WorldParams {
        terrain: Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: -2.0 },
                TerrainPiece::Block {
                    min_xz: DVec2::new(-5.0, -5.0),
                    max_xz: DVec2::new(5.0, bridge.start_xz.y),
                    top_m: 0.0,
                },
            ],
        },
        bridge: Some(bridge),
        ..Default::default()
    })
    .unwrap();
    // The character walks onto the first planks from the ground before the bridge.
    let id = standing(&mut w, CharacterParams::default());
    walk(&mut w, id, 1.0);
    w.step_n(400).unwrap();
    let awake = w.planks().iter().filter(|p| p.awake).count();
    let touched: std::collections::BTreeSet<usize> = w
        .planks()
        .iter()
        .enumerate()
        .filter(|(_, p)| p.awake)
        .map(|(k, _)| k)
        .collect();
    assert!(awake > 0, "the walker woke no plank");
    assert!(awake <= 12, "{awake} planks awake: {touched:?}");
    assert!(
        touched.iter().all(|&k| k < 20),
        "far planks woke: {touched:?}"
    );
    // A plank at rest sits exactly where its weight holds it.
    let p = &w.planks()[999];
    assert!(!p.awake && p.body.vel == DVec3::ZERO);
    assert!(
        (p.rest_pos.y
            - p.body.pos.y
            - 6.0 * 9.8 / (76.0 * (2.0 * std::f64::consts::PI * 3.0).powi(2)))
        .abs()
            < 1e-12
    );
}

#[test]
fn footstep_events_name_the_character_that_stepped() {
    // Walkers 10 m apart along x (more than the sequential/parallel switch of the world's
    // step, so both paths are covered across the sizes): each event's foot lies within a
    // metre of its own character's line.
    for count in [3, 70] {
        let mut w = flat();
        for i in 0..count {
            let init = CharacterInit {
                position_xz: DVec2::new(10.0 * i as f64, 0.0),
                ..CharacterInit::default()
            };
            let id = w.add_character(CharacterParams::default(), init).unwrap();
            walk(&mut w, id, 1.0);
        }
        let mut seen = vec![0; count];
        for _ in 0..300 {
            w.step().unwrap();
            for e in w.events() {
                assert!(
                    (e.pos_world.x - 10.0 * e.character as f64).abs() < 1.0,
                    "event of character {} at x {}",
                    e.character,
                    e.pos_world.x
                );
                seen[e.character] += 1;
            }
        }
        assert!(
            seen.iter().all(|&n| n >= 4),
            "events per character {seen:?}"
        );
    }
}

#[test]
fn level_ground_shortcuts_give_the_same_bits_as_the_general_surface_queries() {
    // A flat world hands its one height to the step (no foothold search, no clearance
    // samples, no staircase search); the same ground with a block 500 m away does not, so
    // every query there goes through the terrain. A walker that turns and is pushed sideways
    // (quick steps, limits of the plan) never comes near the block: both must give the same
    // bits, step for step.
    let run = |terrain: Terrain| {
        let mut w = World::new(WorldParams {
            terrain,
            ..Default::default()
        })
        .unwrap();
        let id = standing(&mut w, CharacterParams::default());
        w.set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.6, 0.0, 1.1),
            },
        )
        .unwrap();
        w.add_push(
            id,
            Push {
                force_n: DVec3::new(-350.0, 0.0, 0.0),
                start_s: 2.0,
                duration_s: 0.1,
                point_body_m: DVec3::ZERO,
            },
        )
        .unwrap();
        let mut trace = Vec::new();
        for _ in 0..600 {
            w.step().unwrap();
            let s = w.state(id).unwrap();
            let bits = |v: DVec3| v.to_array().map(f64::to_bits);
            trace.push([
                bits(s.body.pos),
                bits(s.body.vel),
                bits(s.feet[0].pos_world),
                bits(s.feet[1].pos_world),
            ]);
        }
        (trace, w.state(id).unwrap().steps)
    };
    let level = run(Terrain::flat());
    let general = run(Terrain {
        pieces: vec![
            TerrainPiece::Flat { height_m: 0.0 },
            TerrainPiece::Block {
                min_xz: DVec2::new(500.0, 500.0),
                max_xz: DVec2::new(501.0, 501.0),
                top_m: 0.3,
            },
        ],
    });
    assert!(level.1 >= 8, "the walker stepped only {} times", level.1);
    for (k, (a, b)) in level.0.iter().zip(&general.0).enumerate() {
        assert!(a == b, "step {k}: level {a:?} vs general {b:?}");
    }
}

#[test]
fn the_body_gains_only_the_momentum_the_ground_gives_its_feet() {
    // Newton's third law at the feet: with no external force but gravity and no push-off,
    // every step's change of the body's linear momentum is gravity's impulse plus the sum
    // of the impulses the ground gave the stance feet (the leg's and the ankle's together,
    // as recorded in `impulse_n_s`). A foot that does not press on the ground gets nothing
    // from it, so the ankle's share through that foot must be taken back. Thrown sideways
    // from standing, the character steps to recover: stance, swing, single and double
    // support, unloaded and slipping feet all occur. Rounding only: 1e-9 N s.
    let mut w = flat();
    let params = CharacterParams {
        push_off_enabled: false,
        ..Default::default()
    };
    let m = params.mass_kg;
    let id = w
        .add_character(
            params,
            CharacterInit {
                velocity_mps: DVec3::new(0.7, 0.0, 0.2),
                ..Default::default()
            },
        )
        .unwrap();
    let g = w.gravity_mps2();
    let dt = w.dt_s();
    let mut worst = 0.0f64;
    let mut steps_with_ground = 0;
    for _ in 0..400 {
        let v0 = w.state(id).unwrap().body.vel;
        w.step().unwrap();
        let s = w.state(id).unwrap();
        let ground: DVec3 = s
            .feet
            .iter()
            .filter(|f| f.contact == FootContact::Stance)
            .map(|f| f.impulse_n_s)
            .sum();
        if ground.y > 0.0 {
            steps_with_ground += 1;
        }
        let gained = (s.body.vel - v0) * m - DVec3::new(0.0, -m * g * dt, 0.0);
        worst = worst.max((gained - ground).length());
    }
    assert!(w.state(id).unwrap().fall_time_s.is_none(), "fell");
    assert!(steps_with_ground > 300, "{steps_with_ground}");
    assert!(worst < 1e-9, "momentum not from the ground: {worst:e} N s");
}

/// What a foot's `impulse_n_s` says: the impulse the ground gave it in the last step, so
/// a foot off the ground (swinging, in flight) reads exactly zero, and the stance feet
/// carry the body's weight over a walk: their vertical impulses over 4 s of steady walking
/// sum to m g T less the vertical part of the push-offs, which the trailing leg delivers
/// apart from the solve (about a tenth of the weight at 1.2 m/s), and the CoM's vertical
/// momentum change, which is bounded by its oscillation: 0.8-1.05 of m g T, on both leg
/// models.
#[test]
fn a_foot_off_the_ground_reads_no_impulse_and_the_stance_feet_carry_the_weight() {
    for leg_model in [
        CharacterParams::default().leg_model,
        LegModel::SPRING_DEFAULT,
    ] {
        let mut w = flat();
        let id = standing(
            &mut w,
            CharacterParams {
                leg_model,
                ..CharacterParams::default()
            },
        );
        walk(&mut w, id, 1.2);
        w.step_n(200).unwrap();
        let (mut vertical_n_s, mut swung) = (0.0, 0);
        let steps = 400;
        for _ in 0..steps {
            w.step().unwrap();
            let s = w.state(id).unwrap();
            for f in &s.feet {
                if f.contact == FootContact::Stance {
                    vertical_n_s += f.impulse_n_s.y;
                } else {
                    assert_eq!(f.impulse_n_s, DVec3::ZERO, "{leg_model:?}: a lifted foot");
                    swung += 1;
                }
            }
        }
        let p = CharacterParams::default();
        let weight_n_s = p.mass_kg * GRAVITY_MPS2 * w.dt_s() * steps as f64;
        let share = vertical_n_s / weight_n_s;
        assert!(swung > 100, "{leg_model:?}: {swung} swing foot-steps");
        assert!(
            (0.8..=1.05).contains(&share),
            "{leg_model:?}: the stance feet carried {share:.3} of the weight"
        );
    }
}
