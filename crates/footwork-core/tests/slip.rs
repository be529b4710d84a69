//! The one slip law of both leg models (issue 24): a stance foot outside the Coulomb cone
//! (Eq 3-4 of docs/model.md) gets a ground impulse on the cone's edge, `|P_t| = mu P_n`, and
//! slides along its surface against the friction it gets (friction opposes the slide),
//! whichever leg model carries it.

mod support;

use footwork_core::*;
use glam::DVec3;
use support::scenes::ramp_world;
use support::transitions::LEG_MODELS;

/// The fastest a slipping foot slides (the slip law's cap), m/s.
const MAX_SLIDE_MPS: f64 = 5.0;

/// What a run's slipping frames showed.
#[derive(Debug, Default)]
struct SlipFigures {
    /// Frames a stance foot slid in (its slide distance grew).
    sliding_frames: usize,
    /// The largest `|P_t| / (mu P_n)` of any stance foot in any frame (at most 1: the cone).
    max_cone_ratio: f64,
    /// The smallest `|P_t| / (mu P_n)` of a rigid foot reported slipping (1: on the edge).
    min_slipping_ratio: f64,
    /// The largest cosine between a slide and the friction the ground gave in its frame
    /// (-1: exactly against it).
    max_slide_friction_cos: f64,
    /// The largest normal component of a slide (m): the slide is along the surface.
    max_slide_off_surface_m: f64,
    /// The fastest slide, m/s.
    max_slide_speed_mps: f64,
    /// The frames in which a foot's position change differs from the slide distance it
    /// added (m): on static ground a stance foot moves only by its slide.
    max_slide_bookkeeping_error_m: f64,
}

fn tangential(p: DVec3, n: DVec3) -> (DVec3, f64) {
    let p_n = p.dot(n);
    (p - n * p_n, p_n)
}

/// Steps `w` for `steps` frames and gathers [`SlipFigures`] of character `id`, friction `mu`.
fn slip_figures(w: &mut World, id: usize, mu: f64, steps: usize) -> SlipFigures {
    let mut fig = SlipFigures {
        min_slipping_ratio: f64::INFINITY,
        max_slide_friction_cos: -1.0,
        ..Default::default()
    };
    let dt = WorldParams::default().dt_s;
    let spring = matches!(
        w.character(id).unwrap().params.leg_model,
        LegModel::SpringDamper { .. }
    );
    for _ in 0..steps {
        let before = w.state(id).unwrap().feet;
        w.step().unwrap();
        let s = w.state(id).unwrap();
        assert!(s.fall_time_s.is_none(), "fell at {:?}", s.fall_time_s);
        for (b, f) in before.iter().zip(&s.feet) {
            if f.contact != FootContact::Stance || b.contact != FootContact::Stance {
                continue;
            }
            let n = f.surface_normal;
            let (p_t, p_n) = tangential(f.impulse_n_s, n);
            if p_n > 1e-9 {
                let ratio = p_t.length() / (mu * p_n);
                fig.max_cone_ratio = fig.max_cone_ratio.max(ratio);
                if f.slipping && !spring {
                    fig.min_slipping_ratio = fig.min_slipping_ratio.min(ratio);
                }
            }
            let slid = f.slip_distance_m - b.slip_distance_m;
            if slid <= 0.0 {
                continue;
            }
            fig.sliding_frames += 1;
            let moved = f.pos_world - b.pos_world;
            fig.max_slide_speed_mps = fig.max_slide_speed_mps.max(moved.length() / dt);
            fig.max_slide_off_surface_m = fig.max_slide_off_surface_m.max(moved.dot(n).abs());
            // A rigid foot slides once per frame (its distance is its move); a spring foot at
            // each sub-step, its moves adding up to at least the frame's straight move.
            let error = if spring {
                (moved.length() - slid).max(0.0)
            } else {
                (moved.length() - slid).abs()
            };
            fig.max_slide_bookkeeping_error_m = fig.max_slide_bookkeeping_error_m.max(error);
            if p_t.length() > 1e-9 && moved.length() > 1e-12 {
                let cos = moved.dot(p_t) / (moved.length() * p_t.length());
                fig.max_slide_friction_cos = fig.max_slide_friction_cos.max(cos);
            }
        }
    }
    fig
}

fn walker_on_ice(leg_model: LegModel, mu: f64, speed_mps: f64) -> (World, usize) {
    let mut w = World::new(WorldParams::default()).unwrap();
    let params = CharacterParams {
        leg_model,
        friction_coefficient: mu,
        ..Default::default()
    };
    let id = w.add_character(params, CharacterInit::default()).unwrap();
    w.step_n(50).unwrap();
    w.set_command(
        id,
        Command::Velocity {
            velocity_mps: DVec3::new(0.0, 0.0, speed_mps),
        },
    )
    .unwrap();
    (w, id)
}

/// Walking on ice (friction 0.1 and 0.2, 0.6-1.0 m/s, 10 s), both leg models: the feet slip
/// and slide, and every slide obeys Coulomb's law. The ground's impulse stays inside the
/// cone at every stance foot in every frame (ratio at most 1 + 1e-9, rounding), a slipping
/// rigid foot's is on the edge (ratio 1 within 1e-9: the clamp itself); a spring foot's
/// frame total sums eight sub-steps' impulses, each inside the cone, so it is inside too.
/// Every slide lies along the flat surface (normal part below 1e-12 m) and against the
/// friction the ground gave in that frame (cosine below -0.99: a rigid foot's one slide is
/// along its one impulse's tangent, -1 to rounding; a spring foot's eight sub-step slides
/// each oppose their own sub-step's friction, which turns little within a frame), no faster
/// than the law's cap, and the slide distance the state keeps is the foot's motion.
#[test]
fn a_slipping_foot_slides_against_its_friction_on_the_cone_edge_for_both_leg_models() {
    for (name, leg) in LEG_MODELS {
        for (mu, speed) in [(0.1, 0.8), (0.2, 0.6), (0.2, 1.0)] {
            let (mut w, id) = walker_on_ice(leg, mu, speed);
            let fig = slip_figures(&mut w, id, mu, 1000);
            let s = w.state(id).unwrap();
            println!("{name} mu {mu} at {speed} m/s: {} slips, {fig:?}", s.slips);
            let what = format!("{name}, mu {mu}, {speed} m/s: {fig:?}");
            assert!(s.slips >= 1 && fig.sliding_frames >= 1, "{what}");
            assert!(fig.max_cone_ratio <= 1.0 + 1e-9, "{what}");
            if name == "impulse" {
                assert!((fig.min_slipping_ratio - 1.0).abs() < 1e-9, "{what}");
            }
            assert!(fig.max_slide_friction_cos < -0.99, "{what}");
            assert!(fig.max_slide_off_surface_m < 1e-12, "{what}");
            assert!(fig.max_slide_speed_mps <= MAX_SLIDE_MPS + 1e-9, "{what}");
            assert!(fig.max_slide_bookkeeping_error_m < 1e-9, "{what}");
        }
    }
}

/// A standing character on a ramp steeper than the friction angle `atan(mu)` slips and
/// slides downhill, along the ramp; on one shallower it holds without a slip (Coulomb's
/// threshold, `tan(angle) = mu` for a vertical load), both leg models. The hold is tested 2
/// degrees below the threshold: a spring leg's force is along the leg, and as the body
/// settles onto its springs the leg tilts past the cone by a fraction of a degree (at 1 degree
/// below, 2 slips of a micrometre). The slide is the leg's length-rate shortfall of each
/// impulse (the one slip law): a rigid leg's landing impulse slides its foot millimetres in
/// the first 30 steps, a spring leg's sub-step impulses, 8 per step and smooth, a tenth of a
/// millimetre and more.
#[test]
fn both_leg_models_hold_below_the_friction_angle_and_slide_downhill_above_it() {
    let mu: f64 = 0.3;
    let friction_angle = mu.atan();
    for (name, leg) in LEG_MODELS {
        for (delta_deg, should_slip) in [(-2.0, false), (1.0, true), (3.0, true)] {
            let angle = friction_angle + f64::to_radians(delta_deg);
            let mut w = ramp_world(angle);
            let params = CharacterParams {
                leg_model: leg,
                friction_coefficient: mu,
                oriented_body: false,
                ..Default::default()
            };
            let id = w.add_character(params, CharacterInit::default()).unwrap();
            let least_slide_m = if name == "impulse" { 1e-3 } else { 1e-5 };
            // Each frame a stance foot slides in: along the ramp, downhill (the ramp rises
            // along +Z).
            let mut slides = 0;
            for _ in 0..30 {
                let before = w.state(id).unwrap().feet;
                w.step().unwrap();
                for (b, f) in before.iter().zip(&w.state(id).unwrap().feet) {
                    let both_stance =
                        b.contact == FootContact::Stance && f.contact == FootContact::Stance;
                    if both_stance && f.slip_distance_m > b.slip_distance_m {
                        slides += 1;
                        let moved = f.pos_world - b.pos_world;
                        let off_ramp = moved.dot(f.surface_normal);
                        assert!(moved.z < 0.0, "{name}: a foot slid {moved} (uphill)");
                        assert!(off_ramp.abs() < 1e-12, "{name}: off the ramp by {off_ramp}");
                    }
                }
            }
            let s = w.state(id).unwrap();
            let slid: f64 = s.feet.iter().map(|f| f.slip_distance_m).sum();
            let what = format!(
                "{name}, {delta_deg:+} deg: {} slips, {slides} sliding frames, slid {slid} m",
                s.slips
            );
            println!("{what}");
            if should_slip {
                assert!(s.slips >= 1 && slid > least_slide_m, "{what}");
            } else {
                assert!(s.slips == 0 && slid == 0.0, "{what}");
            }
        }
    }
}
