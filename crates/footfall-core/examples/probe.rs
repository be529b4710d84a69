//! Development probe: prints a few gait metrics. `cargo run --release --example probe -- NAME`
use footfall_core::*;
use glam::{DVec2, DVec3};

fn world(terrain: Terrain) -> World {
    World::new(WorldParams {
        terrain,
        ..Default::default()
    })
    .unwrap()
}

fn report(w: &World, id: usize, label: &str) {
    let s = w.state(id).unwrap();
    println!(
        "{label}: t={:.2} pos=({:.3},{:.3},{:.3}) vel=({:.2},{:.2},{:.2}) steps={} slips={} fall={:?} phase={:?} peakBW={:.1}",
        w.time_s(), s.body.pos.x, s.body.pos.y, s.body.pos.z, s.body.vel.x, s.body.vel.y, s.body.vel.z,
        s.steps, s.slips, s.fall_time_s, s.phase, s.peak_leg_force_body_weights
    );
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let all = which == "all";
    if which == "more" {
        more();
        return;
    }
    if which == "tracewalk" {
        trace_walk(
            std::env::var("SPRING").is_ok(),
            std::env::var("SECS")
                .map(|v| v.parse().unwrap())
                .unwrap_or(5),
        );
        return;
    }
    if which == "trace" {
        trace_push(400.0, DVec3::Z, 150);
        return;
    }
    if all || which == "stand" {
        let mut w = world(Terrain::flat());
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let p0 = w.state(id).unwrap().body.pos;
        w.step_n(6000).unwrap();
        report(&w, id, "stand60");
        println!(
            "  drift={:.6}",
            (w.state(id).unwrap().body.pos - p0).length()
        );
    }
    if all || which == "push" {
        for (f, dir) in [
            (100.0, DVec3::Z),
            (400.0, DVec3::Z),
            (400.0, -DVec3::Z),
            (300.0, DVec3::X),
            (300.0, -DVec3::X),
        ] {
            let mut w = world(Terrain::flat());
            let id = w
                .add_character(CharacterParams::default(), CharacterInit::default())
                .unwrap();
            w.step_n(100).unwrap();
            w.add_push(
                id,
                Push {
                    force_n: dir * f,
                    start_s: 1.0,
                    duration_s: 0.1,
                    point_body_m: DVec3::ZERO,
                },
            )
            .unwrap();
            let mut rest_t = None;
            for _ in 0..500 {
                w.step().unwrap();
                let s = w.state(id).unwrap();
                let still = s.phase == GaitPhase::Standing && s.body.vel.length() < 0.05;
                if w.time_s() > 1.1 && still && rest_t.is_none() {
                    rest_t = Some(w.time_s());
                }
                if !still {
                    rest_t = None;
                }
            }
            report(&w, id, &format!("push {f} {dir}"));
            println!("  rest at {:?}", rest_t);
        }
    }
    if all || which == "walk" {
        for spring in [false, true] {
            let mut w = world(Terrain::flat());
            let mut p = CharacterParams::default();
            if spring {
                p.leg_model = LegModel::SPRING_DEFAULT;
            }
            let id = w.add_character(p, CharacterInit::default()).unwrap();
            w.set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, 1.0),
                },
            )
            .unwrap();
            w.step_n(300).unwrap();
            let z0 = w.state(id).unwrap().body.pos.z;
            for k in 0..10 {
                w.step_n(100).unwrap();
                report(
                    &w,
                    id,
                    &format!("walk{} {k}", if spring { "S" } else { "I" }),
                );
            }
            println!(
                "  mean speed {:.3}",
                (w.state(id).unwrap().body.pos.z - z0) / 10.0
            );
        }
    }
    if all || which == "pull" {
        for bias in [true, false] {
            let mut w = world(Terrain::flat());
            let mut p = CharacterParams::default();
            p.pull_bias_enabled = bias;
            let id = w.add_character(p, CharacterInit::default()).unwrap();
            w.set_command(
                id,
                Command::Velocity {
                    velocity_mps: DVec3::new(0.0, 0.0, 1.0),
                },
            )
            .unwrap();
            w.add_pull(
                id,
                Pull {
                    force_n: DVec3::new(0.0, 0.0, 50.0),
                    start_s: 0.0,
                    end_s: f64::INFINITY,
                },
            )
            .unwrap();
            w.step_n(300).unwrap();
            let z0 = w.state(id).unwrap().body.pos.z;
            let mut sp = vec![];
            for _ in 0..1000 {
                w.step().unwrap();
                sp.push(w.state(id).unwrap().body.vel.z);
            }
            let mean = sp.iter().sum::<f64>() / sp.len() as f64;
            let sd = (sp.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / sp.len() as f64).sqrt();
            report(&w, id, &format!("pull bias={bias}"));
            println!(
                "  mean speed {:.3} (disp {:.3}) sd {:.3}",
                mean,
                (w.state(id).unwrap().body.pos.z - z0) / 10.0,
                sd
            );
        }
    }
    if all || which == "stairs" {
        let t = Terrain {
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
        let mut w = world(t);
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(
            id,
            Command::Path {
                waypoints: vec![DVec3::new(0.0, 0.0, 8.0)],
                speed_mps: std::env::var("SPEED")
                    .map(|v| v.parse().unwrap())
                    .unwrap_or(0.8),
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
        for _ in 0..2000 {
            w.step().unwrap();
            trace_events(&w, id);
            if w.state(id).unwrap().fall_time_s.is_some() {
                break;
            }
        }
        report(&w, id, "stairs");
    }
    if all || which == "slope" {
        let t = Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: 0.0 },
                TerrainPiece::Ramp {
                    start_xz: DVec2::new(0.0, 2.0),
                    heading_rad: 0.0,
                    angle_rad: 10f64.to_radians(),
                    up_length_m: 4.0,
                    top_length_m: 1.0,
                    down_length_m: 4.0,
                },
            ],
        };
        let mut w = world(t);
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(
            id,
            Command::Path {
                waypoints: vec![DVec3::new(0.0, 0.0, 13.0)],
                speed_mps: 0.8,
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
        for _ in 0..2000 {
            w.step().unwrap();
            trace_events(&w, id);
            if w.state(id).unwrap().fall_time_s.is_some() {
                break;
            }
        }
        report(&w, id, "slope");
    }
    if all || which == "bridge" {
        let t = Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: -2.0 },
                TerrainPiece::Block {
                    min_xz: DVec2::new(-5.0, -5.0),
                    max_xz: DVec2::new(5.0, 2.0),
                    top_m: 0.0,
                },
                TerrainPiece::Block {
                    min_xz: DVec2::new(-5.0, 5.92),
                    max_xz: DVec2::new(5.0, 12.0),
                    top_m: 0.0,
                },
            ],
        };
        let mut w = World::new(WorldParams {
            terrain: t,
            bridge: Some(BridgeParams::default()),
            ..Default::default()
        })
        .unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(
            id,
            Command::Path {
                waypoints: vec![DVec3::new(0.0, 0.0, 9.0)],
                speed_mps: 0.8,
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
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
        let mut maxd: f64 = 0.0;
        for _ in 0..1500 {
            w.step().unwrap();
            maxd = maxd.max(w.bridge().unwrap().max_displacement_m());
            trace_events(&w, id);
            if w.state(id).unwrap().fall_time_s.is_some() {
                break;
            }
        }
        report(&w, id, "bridge");
        println!("  max plank displacement {:.4}", maxd);
    }
    if all || which == "flight" {
        let mut w = world(Terrain::flat());
        let env = |k: &str, d: f64| std::env::var(k).map(|v| v.parse().unwrap()).unwrap_or(d);
        let init = CharacterInit {
            drop_height_m: env("DROP", 0.3),
            velocity_mps: DVec3::new(0.0, env("VY", 1.5), env("VZ", 1.0)),
            angular_velocity_rps: DVec3::new(0.0, env("WY", 3.0), 0.0),
            ..Default::default()
        };
        let id = w.add_character(CharacterParams::default(), init).unwrap();
        for _ in 0..1000 {
            w.step().unwrap();
            trace_events(&w, id);
            if w.state(id).unwrap().fall_time_s.is_some() {
                break;
            }
        }
        report(&w, id, "flight");
    }
}

#[allow(dead_code)]
pub fn trace_push(f: f64, dir: DVec3, n: usize) {
    let mut w = World::new(WorldParams::default()).unwrap();
    let id = w
        .add_character(CharacterParams::default(), CharacterInit::default())
        .unwrap();
    w.add_push(
        id,
        Push {
            force_n: dir * f,
            start_s: 0.2,
            duration_s: 0.1,
            point_body_m: DVec3::ZERO,
        },
    )
    .unwrap();
    for _ in 0..n {
        w.step().unwrap();
        let s = w.state(id).unwrap();
        let fl = s.feet[0];
        let fr = s.feet[1];
        println!("t={:.2} com=({:.3},{:.3},{:.3}) v=({:.2},{:.2},{:.2}) {:?} L=({:.2},{:.2},{:.2}) {:?} l={:.3} R=({:.2},{:.2},{:.2}) {:?} l={:.3} tgtR=({:.2},{:.2})",
          w.time_s(), s.body.pos.x, s.body.pos.y, s.body.pos.z, s.body.vel.x, s.body.vel.y, s.body.vel.z, s.phase,
          fl.pos_world.x, fl.pos_world.y, fl.pos_world.z, fl.contact, fl.leg_length_m, fr.pos_world.x, fr.pos_world.y, fr.pos_world.z, fr.contact, fr.leg_length_m, fr.swing_target.x, fr.swing_target.z);
        if s.fall_time_s.is_some() {
            break;
        }
    }
}

#[allow(dead_code)]
pub fn trace_walk(spring: bool, secs: u64) {
    let mut w = World::new(WorldParams::default()).unwrap();
    let mut p = CharacterParams::default();
    if spring {
        p.leg_model = LegModel::SPRING_DEFAULT;
    }
    if std::env::var("NOPUSH").is_ok() {
        p.push_off_enabled = false;
    }
    if std::env::var("POINT").is_ok() {
        p.oriented_body = false;
    }
    if let Ok(v) = std::env::var("KB") {
        p.leg_model = LegModel::Impulse {
            restitution: 0.0,
            knee_bias_rate_per_s: v.parse().unwrap(),
        };
    }
    if let Ok(v) = std::env::var("SWING") {
        p.swing_duration_s = v.parse().unwrap();
    }
    let id = w.add_character(p, CharacterInit::default()).unwrap();
    let vz: f64 = std::env::var("VZ")
        .map(|v| v.parse().unwrap())
        .unwrap_or(1.0);
    w.set_command(
        id,
        Command::Velocity {
            velocity_mps: DVec3::new(0.0, 0.0, vz),
        },
    )
    .unwrap();
    for _ in 0..secs * 100 {
        w.step().unwrap();
        for e in w.events() {
            let s = w.state(id).unwrap();
            println!("t={:.2} {:?} {:?} foot=({:.3},{:.3},{:.3}) com=({:.3},{:.3},{:.3}) v=({:.2},{:.2},{:.2}) w=({:.2},{:.2},{:.2})", e.time_s, e.foot, e.kind, e.pos_world.x, e.pos_world.y, e.pos_world.z,
                s.body.pos.x, s.body.pos.y, s.body.pos.z, s.body.vel.x, s.body.vel.y, s.body.vel.z, s.body.ang_vel.x, s.body.ang_vel.y, s.body.ang_vel.z);
        }
        if w.state(id).unwrap().fall_time_s.is_some() {
            println!("fell {:?}", w.state(id).unwrap().fall_time_s);
            break;
        }
    }
}

fn trace_events(w: &World, id: usize) {
    if std::env::var("EV").is_err() {
        return;
    }
    if let (Ok(a), Ok(b)) = (std::env::var("T0"), std::env::var("T1")) {
        let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
        if w.time_s() >= a && w.time_s() <= b {
            let s = w.state(id).unwrap();
            let f = &s.feet;
            println!("  {:.2} com=({:.3},{:.3}) v=({:.2},{:.2}) L {:?} ({:.3},{:.3},{:.3}) l={:.3} lt={:.3} tgt=({:.3},{:.3}) R {:?} ({:.3},{:.3},{:.3}) l={:.3} lt={:.3} tgt=({:.3},{:.3}) lim={:.2}", w.time_s(), s.body.pos.y, s.body.pos.z, s.body.vel.y, s.body.vel.z,
              f[0].contact, f[0].pos_world.x, f[0].pos_world.y, f[0].pos_world.z, f[0].leg_length_m, f[0].leg_target_length_m, f[0].swing_target.y, f[0].swing_target.z,
              f[1].contact, f[1].pos_world.x, f[1].pos_world.y, f[1].pos_world.z, f[1].leg_length_m, f[1].leg_target_length_m, f[1].swing_target.y, f[1].swing_target.z, s.speed_limit_mps);
        }
    }
    for e in w.events() {
        let s = w.state(id).unwrap();
        if e.kind != FootstepKind::Touchdown {
            continue;
        }
        println!("t={:.2} {:?} foot=({:.3},{:.3},{:.3}) com=({:.3},{:.3},{:.3}) v=({:.2},{:.2},{:.2}) w=({:.2},{:.2},{:.2}) l=({:.3},{:.3})", e.time_s, e.foot, e.pos_world.x, e.pos_world.y, e.pos_world.z,
            s.body.pos.x, s.body.pos.y, s.body.pos.z, s.body.vel.x, s.body.vel.y, s.body.vel.z, s.body.ang_vel.x, s.body.ang_vel.y, s.body.ang_vel.z, s.feet[0].leg_length_m, s.feet[1].leg_length_m);
    }
}

/// More scenes: ice, box, bent knee, turn, hills.
pub fn more() {
    // Ice: walking on low friction.
    for mu in [0.05, 0.1, 0.2] {
        let mut w = World::new(WorldParams::default()).unwrap();
        let p = CharacterParams {
            friction_coefficient: mu,
            ..Default::default()
        };
        let id = w.add_character(p, CharacterInit::default()).unwrap();
        w.set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 0.8),
            },
        )
        .unwrap();
        w.step_n(1000).unwrap();
        report(&w, id, &format!("ice mu={mu}"));
    }
    // Drag a box.
    {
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
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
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
        w.set_command(
            id,
            Command::Velocity {
                velocity_mps: DVec3::new(0.0, 0.0, 0.8),
            },
        )
        .unwrap();
        w.step_n(1000).unwrap();
        report(&w, id, "box");
        println!("  box at {:?}", w.boxes()[0].pos);
    }
    // Bent knee.
    {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(
                CharacterParams::default(),
                CharacterInit {
                    leg_length_fraction: 0.8,
                    ..Default::default()
                },
            )
            .unwrap();
        for k in 0..5 {
            w.step_n(20).unwrap();
            report(&w, id, &format!("bent {k}"));
        }
    }
    // Turn on the spot.
    {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(id, Command::Face { heading_rad: 1.5 })
            .unwrap();
        w.step_n(600).unwrap();
        report(&w, id, "turn");
        let s = w.state(id).unwrap();
        println!(
            "  yaw feet {:.2} {:.2}",
            s.feet[0].yaw_rad, s.feet[1].yaw_rad
        );
    }
    // Hills path.
    {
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
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let wps = if std::env::var("STRAIGHT").is_ok() {
            vec![DVec3::new(0.0, 0.0, 14.0)]
        } else {
            vec![
                DVec3::new(2.0, 0.0, 4.0),
                DVec3::new(-1.0, 0.0, 8.0),
                DVec3::new(3.0, 0.0, 12.0),
            ]
        };
        let amp: f64 = std::env::var("AMP")
            .map(|v| v.parse().unwrap())
            .unwrap_or(0.15);
        w = World::new(WorldParams {
            terrain: Terrain {
                pieces: vec![TerrainPiece::Hills {
                    amplitude_m: amp,
                    wavelength_m: 6.0,
                    offset_m: 0.0,
                }],
            },
            ..Default::default()
        })
        .unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w.set_command(
            id,
            Command::Path {
                waypoints: wps,
                speed_mps: 0.8,
                goal_radius_m: 0.3,
            },
        )
        .unwrap();
        for _ in 0..3000 {
            w.step().unwrap();
            trace_events(&w, id);
            if w.state(id).unwrap().fall_time_s.is_some() {
                break;
            }
        }
        report(&w, id, "hills");
        println!("  goal {}", w.state(id).unwrap().goal_reached);
    }
}
