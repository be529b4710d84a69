//! The world's parts of a scenario: terrain pieces, the bridge and the drag boxes, each value
//! checked and its span kept for the core's errors.

use std::ops::Range;

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{BridgeParams, DragBox, TerrainPiece};

use super::Scenario;
use crate::located::{opt, vec3, written_key, Spans};
use crate::schema::*;

impl Scenario {
    /// The terrain pieces (flat ground at 0 when the file has none), their spans kept.
    pub(super) fn terrain(&self, spans: &mut Spans) -> Vec<TerrainPiece> {
        let mut pieces = Vec::new();
        let toml_pieces = &self.file.world.terrain;
        if toml_pieces.is_empty() {
            pieces.push(TerrainPiece::Flat { height_m: 0.0 });
        }
        for (i, p) in toml_pieces.iter().enumerate() {
            let core = |n: &str| format!("world.terrain[{i}].{n}");
            let reg =
                |spans: &mut Spans, kind: &str, names: &[&str], field: &str, span: Range<usize>| {
                    for n in names {
                        spans.add(
                            core(n),
                            format!("world.terrain[{i}].{kind}.{field}"),
                            span.clone(),
                        );
                    }
                };
            let xz = |v: &Xz| DVec2::from_array(*v.get_ref());
            let piece = match p {
                TerrainToml::Flat { height_m } => {
                    reg(spans, "flat", &["height_m"], "height_m", height_m.span());
                    TerrainPiece::Flat {
                        height_m: *height_m.get_ref(),
                    }
                }
                TerrainToml::Block {
                    min_xz_m,
                    max_xz_m,
                    top_m,
                } => {
                    reg(
                        spans,
                        "block",
                        &["min_x", "min_z"],
                        "min_xz_m",
                        min_xz_m.span(),
                    );
                    reg(
                        spans,
                        "block",
                        &["max_x", "max_z"],
                        "max_xz_m",
                        max_xz_m.span(),
                    );
                    reg(spans, "block", &["top_m"], "top_m", top_m.span());
                    TerrainPiece::Block {
                        min_xz: xz(min_xz_m),
                        max_xz: xz(max_xz_m),
                        top_m: *top_m.get_ref(),
                    }
                }
                TerrainToml::Ramp {
                    start_xz_m,
                    heading_rad,
                    angle_rad,
                    up_length_m,
                    top_length_m,
                    down_length_m,
                } => {
                    // The key as written (`ramp` or its alias `slope`), found before the
                    // first of the piece's values.
                    let first = [start_xz_m.span(), angle_rad.span(), up_length_m.span()]
                        .into_iter()
                        .chain(
                            [heading_rad, top_length_m, down_length_m]
                                .into_iter()
                                .flatten()
                                .map(|v| v.span()),
                        )
                        .map(|span| span.start)
                        .min()
                        .unwrap_or_default();
                    let k = written_key(&self.text, first, &["ramp", "slope"]);
                    reg(
                        spans,
                        k,
                        &["start_x", "start_z"],
                        "start_xz_m",
                        start_xz_m.span(),
                    );
                    reg(spans, k, &["angle_rad"], "angle_rad", angle_rad.span());
                    reg(
                        spans,
                        k,
                        &["up_length_m"],
                        "up_length_m",
                        up_length_m.span(),
                    );
                    let path = |n: &str| format!("world.terrain[{i}].{k}.{n}");
                    TerrainPiece::Ramp {
                        start_xz: xz(start_xz_m),
                        heading_rad: opt(
                            spans,
                            &core("heading_rad"),
                            &path("heading_rad"),
                            heading_rad,
                            0.0,
                        ),
                        angle_rad: *angle_rad.get_ref(),
                        up_length_m: *up_length_m.get_ref(),
                        top_length_m: opt(
                            spans,
                            &core("top_length_m"),
                            &path("top_length_m"),
                            top_length_m,
                            0.0,
                        ),
                        down_length_m: opt(
                            spans,
                            &core("down_length_m"),
                            &path("down_length_m"),
                            down_length_m,
                            0.0,
                        ),
                    }
                }
                TerrainToml::Stairs {
                    start_xz_m,
                    heading_rad,
                    rise_m,
                    run_m,
                    steps_up,
                    top_length_m,
                    steps_down,
                } => {
                    let k = "stairs";
                    reg(
                        spans,
                        k,
                        &["start_x", "start_z"],
                        "start_xz_m",
                        start_xz_m.span(),
                    );
                    reg(spans, k, &["rise_m"], "rise_m", rise_m.span());
                    reg(spans, k, &["run_m"], "run_m", run_m.span());
                    let counts = [
                        ("steps_up", Some(steps_up)),
                        ("steps_down", steps_down.as_ref()),
                    ];
                    for (name, count) in counts {
                        if let Some(c) = count {
                            spans.add_as_written(
                                core(name),
                                format!("world.terrain[{i}].{k}.{name}"),
                                c.span(),
                            );
                        }
                    }
                    let path = |n: &str| format!("world.terrain[{i}].{k}.{n}");
                    // Counts outside u32 are clamped to a value the core rejects, with the span.
                    let count = |v: i64| u32::try_from(v).unwrap_or(u32::MAX);
                    TerrainPiece::Stairs {
                        start_xz: xz(start_xz_m),
                        heading_rad: opt(
                            spans,
                            &core("heading_rad"),
                            &path("heading_rad"),
                            heading_rad,
                            0.0,
                        ),
                        rise_m: *rise_m.get_ref(),
                        run_m: *run_m.get_ref(),
                        steps_up: count(*steps_up.get_ref()),
                        top_length_m: opt(
                            spans,
                            &core("top_length_m"),
                            &path("top_length_m"),
                            top_length_m,
                            1.0,
                        ),
                        steps_down: steps_down.as_ref().map_or(0, |s| count(*s.get_ref())),
                    }
                }
                TerrainToml::Hills {
                    amplitude_m,
                    wavelength_m,
                    offset_m,
                } => {
                    let k = "hills";
                    reg(
                        spans,
                        k,
                        &["amplitude_m"],
                        "amplitude_m",
                        amplitude_m.span(),
                    );
                    reg(
                        spans,
                        k,
                        &["wavelength_m"],
                        "wavelength_m",
                        wavelength_m.span(),
                    );
                    let path = format!("world.terrain[{i}].{k}.offset_m");
                    TerrainPiece::Hills {
                        amplitude_m: *amplitude_m.get_ref(),
                        wavelength_m: *wavelength_m.get_ref(),
                        offset_m: opt(spans, &core("offset_m"), &path, offset_m, 0.0),
                    }
                }
                TerrainToml::Grid {
                    origin_xz_m,
                    cell_m,
                    nx,
                    nz,
                    heights_m,
                } => {
                    let k = "grid";
                    reg(
                        spans,
                        k,
                        &["origin_x", "origin_z"],
                        "origin_xz_m",
                        origin_xz_m.span(),
                    );
                    reg(spans, k, &["cell_m"], "cell_m", cell_m.span());
                    for (name, count) in [("nx", nx), ("nz", nz)] {
                        spans.add_as_written(
                            core(name),
                            format!("world.terrain[{i}].{k}.{name}"),
                            count.span(),
                        );
                    }
                    reg(spans, k, &["heights_m"], "heights_m", heights_m.span());
                    // A negative or huge count becomes 0, which the core rejects at its span.
                    let count = |v: i64| {
                        usize::try_from(v)
                            .ok()
                            .filter(|n| *n <= 1_000_000)
                            .unwrap_or(0)
                    };
                    TerrainPiece::Grid {
                        origin_xz: xz(origin_xz_m),
                        cell_m: *cell_m.get_ref(),
                        nx: count(*nx.get_ref()),
                        nz: count(*nz.get_ref()),
                        heights_m: heights_m.get_ref().clone(),
                    }
                }
            };
            pieces.push(piece);
        }
        pieces
    }

    /// The bridge, if the file has one, its defaults filled in.
    pub(super) fn bridge(&self, spans: &mut Spans) -> Option<BridgeParams> {
        let b = self.file.world.bridge.as_ref()?;
        let d = BridgeParams::default();
        let t = b.get_ref();
        let mut num = |name: &str, v: &OptNum, default: f64| {
            opt(
                spans,
                &format!("world.bridge.{name}"),
                &format!("world.bridge.{name}"),
                v,
                default,
            )
        };
        let heading_rad = num("heading_rad", &t.heading_rad, d.heading_rad);
        let deck_height_m = num("deck_height_m", &t.deck_height_m, d.deck_height_m);
        let plank_depth_m = num("plank_depth_m", &t.plank_depth_m, d.plank_depth_m);
        let gap_m = num("gap_m", &t.gap_m, d.gap_m);
        let width_m = num("width_m", &t.width_m, d.width_m);
        let thickness_m = num("thickness_m", &t.thickness_m, d.thickness_m);
        let plank_mass_kg = num("plank_mass_kg", &t.plank_mass_kg, d.plank_mass_kg);
        let linear_frequency_hz = num(
            "linear_frequency_hz",
            &t.linear_frequency_hz,
            d.linear_frequency_hz,
        );
        let linear_damping_ratio = num(
            "linear_damping_ratio",
            &t.linear_damping_ratio,
            d.linear_damping_ratio,
        );
        let angular_frequency_hz = num(
            "angular_frequency_hz",
            &t.angular_frequency_hz,
            d.angular_frequency_hz,
        );
        let angular_damping_ratio = num(
            "angular_damping_ratio",
            &t.angular_damping_ratio,
            d.angular_damping_ratio,
        );
        let design_load_kg = num("design_load_kg", &t.design_load_kg, d.design_load_kg);
        let start_xz = match &t.start_xz_m {
            Some(s) => {
                spans.add("world.bridge.start_x", "world.bridge.start_xz_m", s.span());
                spans.add("world.bridge.start_z", "world.bridge.start_xz_m", s.span());
                DVec2::from_array(*s.get_ref())
            }
            None => d.start_xz,
        };
        let plank_count = match &t.plank_count {
            Some(s) => {
                spans.add_as_written(
                    "world.bridge.plank_count",
                    "world.bridge.plank_count",
                    s.span(),
                );
                usize::try_from(*s.get_ref())
                    .ok()
                    .filter(|n| *n <= 1_000_000)
                    .unwrap_or(0)
            }
            None => d.plank_count,
        };
        Some(BridgeParams {
            start_xz,
            heading_rad,
            deck_height_m,
            plank_count,
            plank_depth_m,
            gap_m,
            width_m,
            thickness_m,
            plank_mass_kg,
            linear_frequency_hz,
            linear_damping_ratio,
            angular_frequency_hz,
            angular_damping_ratio,
            design_load_kg,
        })
    }

    /// The drag boxes.
    pub(super) fn boxes(&self, spans: &mut Spans) -> Vec<DragBox> {
        self.file
            .world
            .boxes
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let t = b.get_ref();
                let core = |n: &str| format!("world.boxes[{i}].{n}");
                let path = |n: &str| format!("world.boxes[{i}].{n}");
                spans.add(core("pos"), path("position_xz_m"), t.position_xz_m.span());
                spans.add(core("mass_kg"), path("mass_kg"), t.mass_kg.span());
                spans.add(
                    core("friction_coefficient"),
                    path("friction_coefficient"),
                    t.friction_coefficient.span(),
                );
                let [x, z] = *t.position_xz_m.get_ref();
                DragBox {
                    pos: DVec3::new(x, 0.0, z),
                    vel: DVec3::ZERO,
                    mass_kg: *t.mass_kg.get_ref(),
                    friction_coefficient: *t.friction_coefficient.get_ref(),
                    half_extents_m: vec3(
                        spans,
                        &core("half_extents_m"),
                        &path("half_extents_m"),
                        &t.half_extents_m,
                        DVec3::splat(0.25),
                    ),
                }
            })
            .collect()
    }
}
