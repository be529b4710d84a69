//! The plots of a run and its `report.html`; the `index.html` of a demo.
//!
//! Pages open from disk (`file://`): plots are linked as relative SVG files, and the 3D
//! animation is the GLB embedded as base64 and played by a classic (non-module) script, the
//! viewer's bundle `generated/report-player.js`, inlined into the page.

use std::fmt::Write as _;

use footwork_scenes::{GaitShare, RunReport};

use crate::plot::{esc, polar_svg, Chart, Series, SeriesStyle};
use crate::summary::Summary;

/// The bundled 3D player (`window.FootworkPlayer.play(element, glbBase64)`), or empty if
/// `generated/report-player.js` was missing at build time (the build warns).
pub const PLAYER_JS: &str = include_str!(concat!(env!("OUT_DIR"), "/report-player.js"));

/// One plot: file stem, title, SVG.
pub struct Plot {
    /// File stem under `plots/` (`speed` gives `plots/speed.svg` and `plots/speed.png`).
    pub stem: &'static str,
    /// Caption in the report.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Plots draw the first this many characters (a crowd's thousand lines would be unreadable,
/// and slow to draw).
pub const PLOTTED_CHARACTERS: usize = 8;

/// The plots of a run: speed (with and without the Eq 8 bias when both run), CoM height,
/// top-down footprints and path, leg length, knee bend, and plank displacement (bridge).
pub fn plots(report: &RunReport) -> Vec<Plot> {
    let names: Vec<&str> = report.characters.iter().map(|c| c.name.as_str()).collect();
    let series_of = |f: &dyn Fn(usize, usize) -> f64| -> Vec<Series> {
        report
            .traces
            .iter()
            .take(PLOTTED_CHARACTERS)
            .enumerate()
            .map(|(i, t)| {
                Series::line(
                    names[i],
                    (0..t.time_s.len())
                        .map(|k| (t.time_s[k], f(i, k)))
                        .collect(),
                    i,
                )
            })
            .collect()
    };
    let mut out = Vec::new();

    let mut speed = Chart::new(
        format!("{}: horizontal CoM speed", report.scenario),
        "time (s)",
        "speed (m/s)",
    );
    speed.series = series_of(&|i, k| report.traces[i].speed_mps[k]);
    out.push(Plot {
        stem: "speed",
        caption: "Horizontal speed of the centre of mass over time (Eq 8's velocity plot when the scenario runs the bias on and off).".into(),
        svg: speed.to_svg(),
    });

    let mut height = Chart::new(
        format!("{}: CoM height", report.scenario),
        "time (s)",
        "CoM height above the terrain (m)",
    );
    height.series = series_of(&|i, k| report.traces[i].com_height_m[k]);
    out.push(Plot {
        stem: "com_height",
        caption: "Height of the centre of mass above the terrain under it.".into(),
        svg: height.to_svg(),
    });

    let mut map = Chart::new(
        format!("{}: top view", report.scenario),
        "x (m; +X, the character's left, is drawn on the left: seen from above)",
        "z (m, forward)",
    );
    map.equal_aspect = true;
    map.x_reversed = true;
    map.size_px = (720.0, 560.0);
    for (i, t) in report.traces.iter().take(PLOTTED_CHARACTERS).enumerate() {
        map.series.push(Series::line(
            format!("{} CoM path", names[i]),
            t.com_m.iter().map(|p| (p[0], p[2])).collect(),
            2 * i,
        ));
        map.series.push(
            Series::line(
                format!("{} footprints", names[i]),
                t.footprints
                    .iter()
                    .map(|f| (f.pos_m[0], f.pos_m[2]))
                    .collect(),
                2 * i + 1,
            )
            .styled(SeriesStyle::Dots),
        );
    }
    out.push(Plot {
        stem: "footprints",
        caption: "Top view: the CoM path and every touchdown.".into(),
        svg: map.to_svg(),
    });

    let mut legs = Chart::new(
        format!("{}: leg length", report.scenario),
        "time (s)",
        "hip-to-foot length (m)",
    );
    let mut knees = Chart::new(
        format!("{}: knee bend", report.scenario),
        "time (s)",
        "knee bend (degrees, 0 = straight)",
    );
    for (i, t) in report.traces.iter().take(PLOTTED_CHARACTERS).enumerate() {
        for (side, label, style) in [
            (0, "left", SeriesStyle::Line),
            (1, "right", SeriesStyle::Dashed),
        ] {
            legs.series.push(
                Series::line(
                    format!("{} {label}", names[i]),
                    t.time_s
                        .iter()
                        .zip(&t.leg_length_m)
                        .map(|(a, l)| (*a, l[side]))
                        .collect(),
                    i,
                )
                .styled(style),
            );
            knees.series.push(
                Series::line(
                    format!("{} {label}", names[i]),
                    t.time_s
                        .iter()
                        .zip(&t.knee_bend_deg)
                        .map(|(a, l)| (*a, l[side]))
                        .collect(),
                    i,
                )
                .styled(style),
            );
        }
    }
    out.push(Plot {
        stem: "leg_length",
        caption: "Hip-to-foot distance of each leg (the swing leg follows its arc; a stance leg shorter than rest is a bent knee, Eq 5).".into(),
        svg: legs.to_svg(),
    });
    out.push(Plot {
        stem: "knee_bend",
        caption: "Knee bend of a two-segment leg of half the rest length each.".into(),
        svg: knees.to_svg(),
    });

    if report.max_plank_displacement_m > 0.0 {
        let mut planks = Chart::new(
            format!("{}: plank displacement", report.scenario),
            "time (s)",
            "largest plank displacement (mm)",
        );
        planks.series.push(Series::line(
            "max over planks",
            report
                .plank_time_s
                .iter()
                .zip(&report.plank_displacement_m)
                .map(|(t, d)| (*t, d * 1000.0))
                .collect(),
            0,
        ));
        out.push(Plot {
            stem: "planks",
            caption: "Largest displacement of any bridge plank from its rest position.".into(),
            svg: planks.to_svg(),
        });
    }
    out
}

/// The GLB animation to embed: the characters it animates and the file's bytes.
pub struct Animation<'a> {
    /// Names of the animated characters.
    pub characters: &'a [String],
    /// Number of characters in the run (the GLB may animate only the first ones).
    pub total_characters: usize,
    /// File name of the GLB beside the report.
    pub file: String,
    /// The GLB bytes.
    pub glb: &'a [u8],
}

/// The gaits a character was in with their share of the run's steps in per cent, in the
/// order standing, walking, running (`standing 25%, walking 75%`); a gait with no step is
/// left out, and `-` stands for a run with no step.
fn gait_share_text(share: &GaitShare) -> String {
    let parts: Vec<String> = [
        ("standing", share.standing),
        ("walking", share.walking),
        ("running", share.running),
    ]
    .iter()
    .filter(|(_, fraction)| *fraction > 0.0)
    .map(|(name, fraction)| format!("{name} {:.0}%", fraction * 100.0))
    .collect();
    if parts.is_empty() {
        "-".to_string()
    } else {
        parts.join(", ")
    }
}

/// The standalone `report.html` of one run.
pub fn report_html(
    summary: &Summary,
    plots: &[Plot],
    animation: Option<&Animation>,
    anim_note: Option<&str>,
) -> String {
    let mut h = page_head(&format!("footwork: {}", summary.scenario));
    let badge = if summary.passed {
        r#"<span class="pass">PASSED</span>"#
    } else {
        r#"<span class="fail">FAILED</span>"#
    };
    let _ = writeln!(
        h,
        "<h1>{} {badge}</h1><p>{}</p>",
        esc(&summary.scenario),
        esc(&summary.description)
    );
    let _ = writeln!(
        h,
        "<p class=\"meta\">source <code>{}</code> &middot; {:.2} s simulated in {} steps of {} s &middot; wall time {:.3} s ({:.0}x real time)</p>",
        esc(&summary.source),
        summary.sim_time_s,
        summary.steps_simulated,
        summary.dt_s,
        summary.wall_time_s,
        summary.realtime_factor
    );
    if let Some(e) = &summary.error {
        let _ = writeln!(
            h,
            "<p class=\"fail\">The simulation stopped early: {}</p>",
            esc(e)
        );
    }

    h.push_str("<h2>3D animation</h2>\n");
    match animation {
        None => {
            let _ = writeln!(
                h,
                "<p class=\"note\">{}</p>",
                esc(anim_note.unwrap_or("No animation was exported."))
            );
        }
        Some(a) if PLAYER_JS.trim().is_empty() => {
            let _ = writeln!(
                h,
                "<p class=\"note\">3D player missing: this build of footwork has no report player bundle. The animation is beside this page: <a href=\"{0}\">{0}</a>.</p>",
                esc(&a.file)
            );
        }
        Some(a) => {
            h.push_str("<script>\n");
            // A closing script tag inside the bundle would end the element early.
            h.push_str(&PLAYER_JS.replace("</script", "<\\/script"));
            h.push_str("\n</script>\n");
            let who = if a.characters.len() == a.total_characters {
                match a.characters {
                    [one] => esc(one),
                    _ => format!("all {} characters", a.characters.len()),
                }
            } else {
                format!(
                    "the first {} of {} characters (<code>--animate</code>)",
                    a.characters.len(),
                    a.total_characters
                )
            };
            let _ = writeln!(
                h,
                "<figure><div id=\"player0\" class=\"player\"></div><figcaption>{who}; the camera follows {} (<a href=\"{}\">{}</a>)</figcaption></figure>",
                esc(a.characters.first().map_or("", String::as_str)),
                esc(&a.file),
                esc(&a.file)
            );
            let _ = writeln!(
                h,
                "<script>(function(){{var el=document.getElementById('player0');try{{window.FootworkPlayer.play(el,\"{}\");}}catch(e){{el.textContent='3D player failed: '+e;}}}})();</script>",
                base64(a.glb)
            );
        }
    }
    if summary.characters.len() > PLOTTED_CHARACTERS {
        let _ = writeln!(
            h,
            "<p class=\"note\">The plots show the first {PLOTTED_CHARACTERS} of {} characters; <code>trajectory.csv</code> and <code>summary.json</code> have every one.</p>",
            summary.characters.len()
        );
    }

    h.push_str("<h2>Characters</h2>\n<table><tr><th>name</th><th>fell</th><th>steps</th><th>slips</th><th>distance (m)</th><th>mean speed (m/s)</th><th>cruise speed (m/s)</th><th>speed std (m/s)</th><th>goal</th><th>peak leg force (body weights)</th><th>gait (% of steps)</th></tr>\n");
    for c in &summary.characters {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{:.2}</td><td>{}</td></tr>",
            esc(&c.name),
            c.fall_time_s.map_or("no".to_string(), |t| format!("at {t:.2} s")),
            c.steps,
            c.slips,
            c.distance_m,
            c.mean_speed_mps,
            c.cruise_speed_mps,
            c.cruise_speed_std_mps,
            if c.goal_reached { "reached" } else { "-" },
            c.peak_leg_force_body_weights,
            gait_share_text(&c.gait_share)
        );
    }
    h.push_str("</table>\n");

    let pushes: Vec<_> = summary
        .characters
        .iter()
        .flat_map(|c| c.pushes.iter().map(move |p| (c, p)))
        .collect();
    if !pushes.is_empty() {
        h.push_str("<h2>Pushes</h2>\n<table><tr><th>character</th><th>source</th><th>start (s)</th><th>end (s)</th><th>impulse (N s)</th><th>recovery (s)</th></tr>\n");
        for (c, p) in pushes {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.1}</td><td>{}</td></tr>",
                esc(&c.name),
                p.source,
                p.start_s,
                p.end_s,
                p.impulse_magnitude_n_s,
                p.recovery_time_s.map_or("not recovered".to_string(), |r| format!("{r:.2}"))
            );
        }
        h.push_str("</table>\n");
    }

    h.push_str("<h2>Expectations</h2>\n");
    if summary.expectations.is_empty() {
        h.push_str("<p>The scenario states none.</p>\n");
    } else {
        h.push_str("<table><tr><th>character</th><th>expectation</th><th>expected</th><th>measured</th><th>result</th></tr>\n");
        for e in &summary.expectations {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(e.character.as_deref().unwrap_or("world")),
                esc(&e.name),
                esc(&e.expected),
                esc(&e.actual),
                if e.passed {
                    r#"<span class="pass">pass</span>"#
                } else {
                    r#"<span class="fail">FAIL</span>"#
                }
            );
        }
        h.push_str("</table>\n");
    }

    h.push_str("<h2>Plots</h2>\n");
    for p in plots {
        let _ = writeln!(
            h,
            "<figure><img src=\"plots/{0}.svg\" alt=\"{1}\"><figcaption>{1} (<a href=\"plots/{0}.png\">PNG</a>)</figcaption></figure>",
            p.stem,
            esc(&p.caption)
        );
    }
    h.push_str("<h2>Files</h2>\n<ul>\n");
    for f in &summary.files {
        let _ = writeln!(h, "<li><a href=\"{0}\">{0}</a></li>", esc(f));
    }
    h.push_str("</ul>\n</body>\n</html>\n");
    h
}

/// One line of the demo index.
pub struct IndexEntry {
    /// Scenario name (also its folder).
    pub name: String,
    /// Its summary.
    pub summary: Summary,
}

/// The demo's `index.html`: every scenario with its result and its speed plot.
pub fn index_html(entries: &[IndexEntry]) -> String {
    let mut h = page_head("footwork demo");
    let passed = entries.iter().filter(|e| e.summary.passed).count();
    let _ = writeln!(
        h,
        "<h1>footwork: built-in scenarios</h1><p>{passed} of {} scenarios met every expectation they state.</p>",
        entries.len()
    );
    h.push_str("<table><tr><th>scenario</th><th>result</th><th>fell</th><th>steps</th><th>slips</th><th>distance (m)</th><th>mean speed (m/s)</th><th>failed expectations</th></tr>\n");
    for e in entries {
        let s = &e.summary;
        let failed: Vec<String> = s
            .expectations
            .iter()
            .filter(|x| !x.passed)
            .map(|x| {
                format!(
                    "{}{}: {}",
                    x.character
                        .as_deref()
                        .map_or(String::new(), |c| format!("{c} ")),
                    x.name,
                    x.actual
                )
            })
            .collect();
        let _ = writeln!(
            h,
            "<tr><td><a href=\"{0}/report.html\">{0}</a><br><small>{1}</small></td><td>{2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6:.2}</td><td>{7:.2}</td><td>{8}</td></tr>",
            esc(&e.name),
            esc(&s.description),
            if s.passed { r#"<span class="pass">pass</span>"# } else { r#"<span class="fail">FAIL</span>"# },
            s.characters.iter().filter(|c| c.fell).count(),
            s.steps,
            s.slips,
            s.distance_m,
            s.mean_speed_mps,
            esc(&failed.join("; "))
        );
    }
    h.push_str("</table>\n<h2>Speed over time</h2>\n<div class=\"grid\">\n");
    for e in entries {
        let _ = writeln!(
            h,
            "<a href=\"{0}/report.html\"><img src=\"{0}/plots/speed.svg\" alt=\"speed of {0}\"></a>",
            esc(&e.name)
        );
    }
    h.push_str("</div>\n</body>\n</html>\n");
    h
}

/// The sweep's polar plot of the largest impulse recovered per direction.
pub fn sweep_polar_svg(title: &str, series: &[Series]) -> String {
    polar_svg(title, "largest impulse recovered (N s)", series)
}

fn page_head(title: &str) -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; padding: 0 1em; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
th, td {{ border: 1px solid #ccc; padding: 4px 8px; text-align: left; vertical-align: top; }}
th {{ background: #f2f2f2; }}
.pass {{ color: #fff; background: #2a7d2a; padding: 1px 6px; border-radius: 3px; }}
.fail {{ color: #fff; background: #b22222; padding: 1px 6px; border-radius: 3px; }}
.note {{ background: #fff6d5; border: 1px solid #e0c97a; padding: 8px; }}
.meta {{ color: #555; }}
figure {{ margin: 1em 0; }}
img {{ max-width: 100%; }}
.player {{ width: 100%; height: 480px; background: #eef; }}
.grid {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(320px, 1fr)); gap: 8px; }}
</style>
</head>
<body>
"#,
        esc(title)
    )
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const TABLE: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(TABLE[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }

    #[test]
    fn gait_shares_read_as_per_cent_in_gait_order_without_empty_gaits() {
        let share = |standing, walking, running| GaitShare {
            standing,
            walking,
            running,
        };
        assert_eq!(
            gait_share_text(&share(0.25, 0.75, 0.0)),
            "standing 25%, walking 75%"
        );
        assert_eq!(
            gait_share_text(&share(0.0, 0.1, 0.9)),
            "walking 10%, running 90%"
        );
        assert_eq!(gait_share_text(&share(1.0, 0.0, 0.0)), "standing 100%");
        assert_eq!(gait_share_text(&GaitShare::default()), "-");
    }
}
