//! Expectations: the checks a scenario states about each character (falls, steps, slips,
//! distances, speeds, push recovery, legs) and about the shared world (planks, boxes),
//! evaluated on the metrics of a finished run.

use super::{CharacterMetrics, ExpectationResult};
use crate::scene::Scene;

/// Every expectation of `scene`, checked against the characters' `metrics` (in scene order),
/// the largest plank displacement `max_plank` (m) and each box's travel (m).
pub(super) fn check(
    scene: &Scene,
    metrics: &[CharacterMetrics],
    max_plank: f64,
    box_travel_m: &[f64],
) -> Vec<ExpectationResult> {
    let mut out = Vec::new();
    for (c, m) in scene.characters.iter().zip(metrics) {
        let e = &c.expectations;
        let mut push = |name: &str, expected: String, actual: String, passed: bool| {
            out.push(ExpectationResult {
                character: Some(c.name.clone()),
                name: name.to_string(),
                expected,
                actual,
                passed,
            })
        };
        let fall_words = |m: &CharacterMetrics| match m.fall_time_s {
            Some(t) => format!("fell at {t:.2} s"),
            None => "did not fall".to_string(),
        };
        if e.must_not_fall {
            push(
                "must_not_fall",
                "does not fall".into(),
                fall_words(m),
                !m.fell,
            );
        }
        if e.must_fall {
            push("must_fall", "falls".into(), fall_words(m), m.fell);
        }
        if e.reach_goal {
            push(
                "reach_goal",
                "reaches the path's goal".into(),
                if m.goal_reached {
                    "reached".into()
                } else {
                    "not reached".into()
                },
                m.goal_reached,
            );
        }
        if let Some(n) = e.min_steps {
            push(
                "min_steps",
                format!(">= {n} steps"),
                format!("{} steps", m.steps),
                m.steps >= n,
            );
        }
        if let Some(n) = e.max_steps {
            push(
                "max_steps",
                format!("<= {n} steps"),
                format!("{} steps", m.steps),
                m.steps <= n,
            );
        }
        if let Some(n) = e.min_slips {
            push(
                "min_slips",
                format!(">= {n} slips"),
                format!("{} slips", m.slips),
                m.slips >= n,
            );
        }
        if let Some(n) = e.max_slips {
            push(
                "max_slips",
                format!("<= {n} slips"),
                format!("{} slips", m.slips),
                m.slips <= n,
            );
        }
        if let Some(d) = e.min_distance_m {
            push(
                "min_distance_m",
                format!(">= {d} m"),
                format!("{:.3} m", m.distance_m),
                m.distance_m >= d,
            );
        }
        if let Some(d) = e.max_distance_m {
            push(
                "max_distance_m",
                format!("<= {d} m"),
                format!("{:.3} m", m.distance_m),
                m.distance_m <= d,
            );
        }
        if let Some(s) = e.cruise_speed {
            push(
                "cruise_speed",
                format!(
                    "{} +- {} m/s after {} s",
                    s.target_mps, s.tolerance_mps, e.settle_s
                ),
                format!("{:.3} m/s", m.cruise_speed_mps),
                (m.cruise_speed_mps - s.target_mps).abs() <= s.tolerance_mps,
            );
        }
        if let Some(s) = e.max_speed_std_mps {
            push(
                "max_speed_std_mps",
                format!("speed std <= {s} m/s after {} s", e.settle_s),
                format!("{:.3} m/s", m.cruise_speed_std_mps),
                m.cruise_speed_std_mps <= s,
            );
        }
        if let Some(s) = e.max_step_speed_std_mps {
            push(
                "max_step_speed_std_mps",
                format!("step-to-step speed std <= {s} m/s after {} s", e.settle_s),
                format!("{:.3} m/s", m.step_speed_std_mps),
                m.step_speed_std_mps <= s,
            );
        }
        if let Some(k) = e.steadier_than {
            let other = &metrics[k];
            push(
                "steadier_than",
                format!(
                    "step-to-step speed std below {:?}'s ({:.3} m/s)",
                    other.name, other.step_speed_std_mps
                ),
                format!("{:.3} m/s", m.step_speed_std_mps),
                m.step_speed_std_mps < other.step_speed_std_mps,
            );
        }
        if let Some(limit) = e.max_recovery_s {
            let worst: Option<Option<f64>> =
                m.pushes
                    .iter()
                    .map(|p| p.recovery_time_s)
                    .fold(None, |acc, r| match (acc, r) {
                        (Some(None), _) | (_, None) => Some(None),
                        (Some(Some(a)), Some(b)) => Some(Some(a.max(b))),
                        (None, Some(b)) => Some(Some(b)),
                    });
            let (actual, passed) = match worst {
                None => ("no push".to_string(), true),
                Some(None) => ("a push was not recovered from".to_string(), false),
                Some(Some(w)) => (format!("slowest recovery {w:.2} s"), w <= limit),
            };
            push(
                "max_recovery_s",
                format!("every push recovered within {limit} s"),
                actual,
                passed,
            );
        }
        if let Some(fr) = e.min_final_leg_length_fraction {
            let least = m.final_leg_length_fraction[0].min(m.final_leg_length_fraction[1]);
            push(
                "min_final_leg_length_fraction",
                format!("both legs >= {fr} of rest at the end"),
                format!("{least:.3}"),
                least >= fr,
            );
        }
        if let Some(bw) = e.max_peak_leg_force_body_weights {
            push(
                "max_peak_leg_force_body_weights",
                format!("peak leg force <= {bw} body weights"),
                format!("{:.2}", m.peak_leg_force_body_weights),
                m.peak_leg_force_body_weights <= bw,
            );
        }
    }
    let w = &scene.world_expectations;
    let mut world = |name: &str, expected: String, actual: String, passed: bool| {
        out.push(ExpectationResult {
            character: None,
            name: name.to_string(),
            expected,
            actual,
            passed,
        })
    };
    if let Some(d) = w.min_plank_displacement_m {
        world(
            "min_plank_displacement_m",
            format!(">= {d} m"),
            format!("{max_plank:.4} m"),
            max_plank >= d,
        );
    }
    if let Some(d) = w.max_plank_displacement_m {
        world(
            "max_plank_displacement_m",
            format!("<= {d} m"),
            format!("{max_plank:.4} m"),
            max_plank <= d,
        );
    }
    if let Some(d) = w.min_box_travel_m {
        let least = box_travel_m.iter().copied().fold(f64::INFINITY, f64::min);
        let least = if least.is_finite() { least } else { 0.0 };
        world(
            "min_box_travel_m",
            format!("every box >= {d} m"),
            format!("{least:.3} m"),
            least >= d && !box_travel_m.is_empty(),
        );
    }
    out
}
