//! A scenario's characters: parameters, initial state, commands, pushes and expectations,
//! each value checked and its span kept for the core's errors.

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{
    CharacterInit, CharacterParams, Command, LegModel, Pull, Push, RandomPushes, Rope, World,
};
use toml::Spanned;

use super::{Expectations, Scenario, SceneCharacter, SpeedTarget, TimedCommand};
use crate::error::ScenarioError;
use crate::located::{opt, vec3, Ctx, Spans};
use crate::schema::*;

impl Scenario {
    /// Character `i` added to `world`: its parameters, start, commands, pushes, pulls,
    /// rope and expectations, each value checked against the line that wrote it.
    pub(super) fn character(
        &self,
        ctx: &Ctx,
        world: &mut World,
        i: usize,
        c: &CharacterToml,
        names: &[String],
        duration_s: f64,
    ) -> Result<SceneCharacter, ScenarioError> {
        let table = format!("characters[{i}]");
        let table_span = self.file.characters.span();
        let mut spans = Spans::new(table.clone(), table_span.clone());
        let p = |n: &str| format!("{table}.{n}");
        // The defaults follow the leg: a file that sets only the leg length gets a person
        // of that size (`CharacterParams::for_leg_length`).
        let leg_m = c
            .leg_rest_length_m
            .as_ref()
            .map_or(CharacterParams::DEFAULT_LEG_REST_LENGTH_M, |l| *l.get_ref());
        let d = CharacterParams::for_leg_length(leg_m);
        // The leg model the file names, at the defaults of this leg, then every parameter
        // the table gives by the core's parameter tables (a leg's by its `LEG_PARAMS` name);
        // the world validates them together when the character is added.
        let (leg_model, leg_given) = match c.leg.as_ref() {
            None => (d.leg_model, vec![]),
            Some(LegToml::Impulse {
                restitution,
                knee_bias_rate_per_s,
            }) => (
                LegModel::IMPULSE_DEFAULT.for_leg_length(leg_m),
                vec![
                    ("leg.impulse.restitution", restitution),
                    ("leg.impulse.knee_bias_rate_per_s", knee_bias_rate_per_s),
                ],
            ),
            Some(LegToml::SpringDamper {
                frequency_hz,
                damping_ratio,
            }) => (
                LegModel::SPRING_DEFAULT.for_leg_length(leg_m),
                vec![
                    ("leg.spring_damper.frequency_hz", frequency_hz),
                    ("leg.spring_damper.damping_ratio", damping_ratio),
                ],
            ),
        };
        let mut params = CharacterParams { leg_model, ..d };
        for (name, value, span) in c.given_params() {
            params.set_unchecked(name, value);
            spans.add(format!("character.{name}"), p(name), span);
        }
        for (name, value) in leg_given {
            let Some(v) = value else { continue };
            let spec =
                CharacterParams::spec(name).expect("the schema's leg keys are LEG_PARAMS rows");
            params.set_unchecked(name, *v.get_ref());
            spans.add(spec.error_field(), p(name), v.span());
        }
        let s = &c.start;
        let di = CharacterInit::default();
        let position_xz = match &s.position_xz_m {
            Some(v) => {
                spans.add("init.position_x", p("start.position_xz_m"), v.span());
                spans.add("init.position_z", p("start.position_xz_m"), v.span());
                DVec2::from_array(*v.get_ref())
            }
            None => di.position_xz,
        };
        let init = CharacterInit {
            position_xz,
            heading_rad: opt(
                &mut spans,
                "init.heading_rad",
                &p("start.heading_rad"),
                &s.heading_rad,
                di.heading_rad,
            ),
            leg_length_fraction: opt(
                &mut spans,
                "init.leg_length_fraction",
                &p("start.leg_length_fraction"),
                &s.leg_length_fraction,
                di.leg_length_fraction,
            ),
            drop_height_m: opt(
                &mut spans,
                "init.drop_height_m",
                &p("start.drop_height_m"),
                &s.drop_height_m,
                di.drop_height_m,
            ),
            velocity_mps: vec3(
                &mut spans,
                "init.velocity_mps",
                &p("start.velocity_mps"),
                &s.velocity_mps,
                di.velocity_mps,
            ),
            angular_velocity_rps: vec3(
                &mut spans,
                "init.angular_velocity_rps",
                &p("start.angular_velocity_rps"),
                &s.angular_velocity_rps,
                di.angular_velocity_rps,
            ),
        };
        let id = world
            .add_character(params, init)
            .map_err(|e| ctx.param(&spans, e))?;

        // Commands: each is checked by the world now, so a late one cannot fail mid-run.
        let mut commands = Vec::with_capacity(c.commands.len());
        let mut last_at = 0.0;
        for (k, entry) in c.commands.iter().enumerate() {
            let path = p(&format!("commands[{k}]"));
            let mut cspans = Spans::new(path.clone(), entry.span());
            let e = entry.get_ref();
            let at_s = match &e.at_s {
                Some(n) => ctx.range(n, &format!("{path}.at_s"), last_at, 1.0e7)?,
                None => last_at,
            };
            last_at = at_s;
            let given = [
                e.stand.is_some(),
                e.velocity.is_some(),
                e.path.is_some(),
                e.face.is_some(),
            ]
            .iter()
            .filter(|b| **b)
            .count();
            if given != 1 {
                return Err(ctx.invalid(
                    entry.span(),
                    &path,
                    format!("{given} commands"),
                    "exactly one of `stand`, `velocity`, `path`, `face`",
                ));
            }
            let command = if e.stand.is_some() {
                Command::Stand
            } else if let Some(v) = &e.velocity {
                cspans.add(
                    "command.velocity_mps",
                    format!("{path}.velocity.velocity_mps"),
                    v.velocity_mps.span(),
                );
                Command::Velocity {
                    velocity_mps: DVec3::from_array(*v.velocity_mps.get_ref()),
                }
            } else if let Some(pt) = &e.path {
                cspans.add(
                    "command.waypoints",
                    format!("{path}.path.waypoints_xz_m"),
                    pt.waypoints_xz_m.span(),
                );
                cspans.add(
                    "command.speed_mps",
                    format!("{path}.path.speed_mps"),
                    pt.speed_mps.span(),
                );
                Command::Path {
                    waypoints: pt
                        .waypoints_xz_m
                        .get_ref()
                        .iter()
                        .map(|[x, z]| DVec3::new(*x, 0.0, *z))
                        .collect(),
                    speed_mps: *pt.speed_mps.get_ref(),
                    goal_radius_m: opt(
                        &mut cspans,
                        "command.goal_radius_m",
                        &format!("{path}.path.goal_radius_m"),
                        &pt.goal_radius_m,
                        crate::DEFAULT_GOAL_RADIUS_M,
                    ),
                }
            } else if let Some(fc) = &e.face {
                cspans.add(
                    "command.heading_rad",
                    format!("{path}.face.heading_rad"),
                    fc.heading_rad.span(),
                );
                Command::Face {
                    heading_rad: *fc.heading_rad.get_ref(),
                }
            } else {
                Command::Stand
            };
            world
                .set_command(id, command.clone())
                .map_err(|e| ctx.sim(&cspans, e))?;
            commands.push(TimedCommand { at_s, command });
        }
        // The command in force at t = 0.
        let first = commands
            .iter()
            .take_while(|c| c.at_s <= 0.0)
            .last()
            .map_or(Command::Stand, |c| c.command.clone());
        world
            .set_command(id, first)
            .map_err(|e| ctx.sim(&spans, e))?;

        let mut pushes = Vec::with_capacity(c.pushes.len());
        for (k, entry) in c.pushes.iter().enumerate() {
            let path = p(&format!("pushes[{k}]"));
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            ps.add("push.force_n", format!("{path}.force_n"), t.force_n.span());
            ps.add("push.start_s", format!("{path}.start_s"), t.start_s.span());
            ps.add(
                "push.duration_s",
                format!("{path}.duration_s"),
                t.duration_s.span(),
            );
            let push = Push {
                force_n: DVec3::from_array(*t.force_n.get_ref()),
                start_s: *t.start_s.get_ref(),
                duration_s: *t.duration_s.get_ref(),
                point_body_m: vec3(
                    &mut ps,
                    "push.point_body_m",
                    &format!("{path}.point_body_m"),
                    &t.point_body_m,
                    DVec3::ZERO,
                ),
            };
            world.add_push(id, push).map_err(|e| ctx.sim(&ps, e))?;
            pushes.push(push);
        }
        for (k, entry) in c.pulls.iter().enumerate() {
            let path = p(&format!("pulls[{k}]"));
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            ps.add("pull.force_n", format!("{path}.force_n"), t.force_n.span());
            let pull = Pull {
                force_n: DVec3::from_array(*t.force_n.get_ref()),
                start_s: opt(
                    &mut ps,
                    "pull.start_s",
                    &format!("{path}.start_s"),
                    &t.start_s,
                    0.0,
                ),
                end_s: opt(
                    &mut ps,
                    "pull.end_s",
                    &format!("{path}.end_s"),
                    &t.end_s,
                    f64::INFINITY,
                ),
            };
            world.add_pull(id, pull).map_err(|e| ctx.sim(&ps, e))?;
        }
        if let Some(entry) = &c.random_pushes {
            let path = p("random_pushes");
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            let seed = ctx.int(&t.seed, &format!("{path}.seed"), 0, i64::MAX)? as u64;
            let mut n = |name: &str, v: &Num| {
                ps.add(
                    format!("random_pushes.{name}"),
                    format!("{path}.{name}"),
                    v.span(),
                );
                *v.get_ref()
            };
            let rp = RandomPushes {
                seed,
                start_s: n("start_s", &t.start_s),
                end_s: n("end_s", &t.end_s),
                min_interval_s: n("min_interval_s", &t.min_interval_s),
                max_interval_s: n("max_interval_s", &t.max_interval_s),
                min_force_n: n("min_force_n", &t.min_force_n),
                max_force_n: n("max_force_n", &t.max_force_n),
            };
            world
                .set_random_pushes(id, rp)
                .map_err(|e| ctx.sim(&ps, e))?;
        }
        if let Some(entry) = &c.rope {
            let path = p("rope");
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            let box_count = self.file.world.boxes.len() as i64;
            if box_count == 0 {
                return Err(ctx.invalid(
                    t.box_index.span(),
                    &format!("{path}.box_index"),
                    t.box_index.get_ref(),
                    "an index into world.boxes, but the world has no [[world.boxes]]",
                ));
            }
            let box_id =
                ctx.int(&t.box_index, &format!("{path}.box_index"), 0, box_count - 1)? as usize;
            ps.add(
                "rope.length_m",
                format!("{path}.length_m"),
                t.length_m.span(),
            );
            let rope = Rope {
                box_id,
                length_m: *t.length_m.get_ref(),
                stiffness_n_per_m: opt(
                    &mut ps,
                    "rope.stiffness_n_per_m",
                    &format!("{path}.stiffness_n_per_m"),
                    &t.stiffness_n_per_m,
                    2000.0,
                ),
                damping_n_s_per_m: opt(
                    &mut ps,
                    "rope.damping_n_s_per_m",
                    &format!("{path}.damping_n_s_per_m"),
                    &t.damping_n_s_per_m,
                    200.0,
                ),
            };
            world.attach_rope(id, rope).map_err(|e| ctx.sim(&ps, e))?;
        }
        let expectations = expectations(ctx, &p("expect"), &c.expect, names, i, duration_s)?;
        Ok(SceneCharacter {
            name: names[i].clone(),
            id,
            commands,
            pushes,
            expectations,
        })
    }
}

fn expectations(
    ctx: &Ctx,
    path: &str,
    e: &ExpectToml,
    names: &[String],
    index: usize,
    duration_s: f64,
) -> Result<Expectations, ScenarioError> {
    let count = |v: &Option<Spanned<i64>>, name: &str| {
        v.as_ref()
            .map(|n| {
                ctx.int(n, &format!("{path}.{name}"), 0, u32::MAX as i64)
                    .map(|v| v as u32)
            })
            .transpose()
    };
    let num = |v: &OptNum, name: &str, lo: f64, hi: f64| {
        v.as_ref()
            .map(|n| ctx.range(n, &format!("{path}.{name}"), lo, hi))
            .transpose()
    };
    let must_not_fall = e.must_not_fall.unwrap_or(false);
    let must_fall = e.must_fall.unwrap_or(false);
    if must_fall && must_not_fall {
        return Err(ctx.invalid(
            0..0,
            &format!("{path}.must_fall"),
            true,
            "not together with must_not_fall = true",
        ));
    }
    let cruise_speed = match &e.cruise_speed {
        Some(s) => {
            let t = s.get_ref();
            Some(SpeedTarget {
                target_mps: ctx.range(
                    &t.target_mps,
                    &format!("{path}.cruise_speed.target_mps"),
                    0.0,
                    20.0,
                )?,
                tolerance_mps: ctx.range(
                    &t.tolerance_mps,
                    &format!("{path}.cruise_speed.tolerance_mps"),
                    0.0,
                    20.0,
                )?,
            })
        }
        None => None,
    };
    let steadier_than = match &e.steadier_than {
        Some(name) => match names.iter().position(|n| n == name.get_ref()) {
            Some(k) if k != index => Some(k),
            _ => {
                let others: Vec<String> = names
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != index)
                    .map(|(_, n)| format!("{n:?}"))
                    .collect();
                return Err(ctx.invalid(
                    name.span(),
                    &format!("{path}.steadier_than"),
                    format!("{:?}", name.get_ref()),
                    format!(
                        "the name of another character: {}",
                        if others.is_empty() {
                            "none".into()
                        } else {
                            others.join(", ")
                        }
                    ),
                ));
            }
        },
        None => None,
    };
    Ok(Expectations {
        must_not_fall,
        must_fall,
        reach_goal: e.reach_goal.unwrap_or(false),
        min_steps: count(&e.min_steps, "min_steps")?,
        max_steps: count(&e.max_steps, "max_steps")?,
        min_slips: count(&e.min_slips, "min_slips")?,
        max_slips: count(&e.max_slips, "max_slips")?,
        min_distance_m: num(&e.min_distance_m, "min_distance_m", 0.0, 1.0e5)?,
        max_distance_m: num(&e.max_distance_m, "max_distance_m", 0.0, 1.0e5)?,
        settle_s: num(&e.settle_s, "settle_s", 0.0, duration_s)?
            .unwrap_or(Expectations::default_settle_s(duration_s)),
        cruise_speed,
        max_speed_std_mps: num(&e.max_speed_std_mps, "max_speed_std_mps", 0.0, 20.0)?,
        max_step_speed_std_mps: num(
            &e.max_step_speed_std_mps,
            "max_step_speed_std_mps",
            0.0,
            20.0,
        )?,
        steadier_than,
        max_recovery_s: num(&e.max_recovery_s, "max_recovery_s", 0.0, 1.0e5)?,
        min_final_leg_length_fraction: num(
            &e.min_final_leg_length_fraction,
            "min_final_leg_length_fraction",
            0.0,
            1.5,
        )?,
        max_peak_leg_force_body_weights: num(
            &e.max_peak_leg_force_body_weights,
            "max_peak_leg_force_body_weights",
            0.0,
            1.0e3,
        )?,
    })
}
