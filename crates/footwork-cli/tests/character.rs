//! `footwork run SCENARIO --character FILE [--bone-map FILE]`: the characters sized from the
//! rig, the user's glTF written back with one animation per animated character (everything
//! of the file kept), a BVH of the rig per character, the same bytes on every run; a bad rig
//! or bone map is one clear message, exit 2, and nothing written.

mod common;

use common::{footwork, Scratch};
use footwork_anim::rig::sample::{ArmRest, BoneAxes, Naming, SampleRig};
use footwork_anim::rig::Rig;

/// Two walkers, one of the rig's size (no leg length given) and one with a 1 m leg.
const TWO: &str = r#"schema_version = 1
name = "two"
duration_s = 2.0

[[characters]]
name = "a"
[[characters.commands]]
velocity = { velocity_mps = [0.0, 0.0, 0.8] }

[[characters]]
name = "b"
leg_rest_length_m = 1.0
start = { position_xz_m = [2.0, 0.0] }
[[characters.commands]]
velocity = { velocity_mps = [0.0, 0.0, 1.0] }
"#;

fn write_bytes(dir: &Scratch, name: &str, bytes: &[u8]) {
    std::fs::write(dir.path(name), bytes).unwrap();
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).trim().to_string()
}

/// The files a summary.json (its bytes) lists.
fn summary_files(summary_json: &[u8]) -> Vec<String> {
    let summary: serde_json::Value = serde_json::from_slice(summary_json).unwrap();
    summary["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect()
}

fn glb_json(bytes: &[u8]) -> serde_json::Value {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

#[test]
fn a_run_writes_the_users_character_with_one_animation_per_character() {
    let dir = Scratch::new("character-run");
    dir.write("two.toml", TWO);
    let sample = SampleRig {
        naming: Naming::Mixamo,
        centimetres: true,
        scaled_armature: true,
        leg_length_m: 0.8,
        ..SampleRig::default()
    };
    let input = sample.to_glb();
    write_bytes(&dir, "hero.glb", &input);
    for out_dir in ["out1", "out2"] {
        let out = footwork(
            &dir.0,
            &[
                "run",
                "two.toml",
                "--out",
                out_dir,
                "--character",
                "hero.glb",
            ],
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    }
    let read = |f: &str| std::fs::read(dir.path(f)).unwrap();
    let glb = read("out1/character.glb");
    assert_eq!(
        glb,
        read("out2/character.glb"),
        "same bytes for the same inputs"
    );
    for bvh in ["character-a.bvh", "character-b.bvh"] {
        assert_eq!(read(&format!("out1/{bvh}")), read(&format!("out2/{bvh}")));
        let text = String::from_utf8(read(&format!("out1/{bvh}"))).unwrap();
        assert!(
            text.contains("ROOT mixamorig:Hips") && text.contains("Frame Time: 0.033333"),
            "{bvh}"
        );
        // 2 s at 30 fps: 61 frames.
        assert!(text.contains("Frames: 61"), "{bvh}");
    }
    // The rig reads back the same; the user's content is kept; two animations were added.
    let (rig_in, rig_out) = (Rig::from_glb(&input).unwrap(), Rig::from_glb(&glb).unwrap());
    assert_eq!(rig_in.bones(), rig_out.bones());
    let (a, b) = (glb_json(&input), glb_json(&glb));
    for key in [
        "nodes",
        "meshes",
        "materials",
        "skins",
        "images",
        "textures",
        "scenes",
    ] {
        assert_eq!(a[key], b[key], "{key} changed");
    }
    let names: Vec<&str> = b["animations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["a", "b"]);
    // summary.json lists the files.
    let files = summary_files(&read("out1/summary.json"));
    for f in [
        "character.glb",
        "character-a.bvh",
        "character-b.bvh",
        "animation.glb",
    ] {
        assert!(files.iter().any(|g| g == f), "{f} not in {files:?}");
    }
}

#[test]
fn the_characters_are_sized_from_the_rig_unless_the_scenario_sets_them() {
    let dir = Scratch::new("character-size");
    let sample = SampleRig {
        naming: Naming::Rigify,
        arms: ArmRest::APose,
        leg_length_m: 0.7,
        ..SampleRig::default()
    };
    write_bytes(&dir, "small.gltf", &sample.to_gltf());
    let rig =
        footwork_output::character::CharacterRig::load(&dir.path("small.gltf"), None).unwrap();
    let scenario = footwork_scenes::parse(TWO, "two.toml").unwrap();
    let scene = rig.sized(&scenario).build().unwrap();
    let params = |i: usize| {
        scene
            .world
            .character(scene.characters[i].id)
            .unwrap()
            .params
            .clone()
    };
    let (a, b) = (params(0), params(1));
    assert!(
        (a.leg_rest_length_m - 0.7).abs() < 1e-9,
        "{}",
        a.leg_rest_length_m
    );
    assert!(
        (a.hip_half_width_m - 0.07).abs() < 1e-9,
        "{}",
        a.hip_half_width_m
    );
    // The rig's ankle-to-toe-tip length (0.19 of the leg) times the support's share.
    assert!(
        (a.foot_length_m - 0.2 * 0.7).abs() < 1e-9,
        "{}",
        a.foot_length_m
    );
    assert_eq!(b.leg_rest_length_m, 1.0, "the scenario's own leg is kept");
}

#[test]
fn bad_rigs_and_bone_maps_are_one_message_and_write_nothing() {
    let dir = Scratch::new("character-bad");
    dir.write("two.toml", TWO);
    let footless = SampleRig {
        naming: Naming::Unreal,
        without_left_foot: true,
        ..SampleRig::default()
    };
    write_bytes(&dir, "footless.glb", &footless.to_glb());
    let good = SampleRig::default().to_glb();
    write_bytes(&dir, "cut.glb", &good[..good.len() / 2]);
    write_bytes(&dir, "hero.fbx", b"Kaydara FBX Binary");
    let renamed = SampleRig {
        naming: Naming::Cmu,
        axes: BoneAxes::Scene,
        arms: ArmRest::Down,
        ..SampleRig::default()
    }
    .to_bvh()
    .replace("LeftFoot", "AnkleL");
    dir.write("renamed.bvh", &renamed);
    dir.write("good.toml", "[bones]\nLeftFoot = \"AnkleL\"\n");
    dir.write("wrong.toml", "[bones]\nLeftFoot = \"Ankle_L\"\n");
    let before = dir.entries();
    for (args, says) in [
        (
            vec!["--character", "footless.glb"],
            vec!["footless.glb", "missing: LeftFoot", "--bone-map"],
        ),
        (vec!["--character", "cut.glb"], vec!["cut.glb", "truncated"]),
        (
            vec!["--character", "hero.fbx"],
            vec!["hero.fbx", ".glb, .gltf or .bvh"],
        ),
        (
            vec!["--character", "nope.glb"],
            vec!["nope.glb", "cannot read character"],
        ),
        (
            vec!["--character", "renamed.bvh"],
            vec!["renamed.bvh", "LeftFoot"],
        ),
        (
            vec!["--character", "renamed.bvh", "--bone-map", "wrong.toml"],
            vec!["wrong.toml", "\"Ankle_L\"", "no bone of that name"],
        ),
        (vec!["--bone-map", "good.toml"], vec!["--character"]),
    ] {
        let mut all = vec!["run", "two.toml", "--out", "out"];
        all.extend(&args);
        let out = footwork(&dir.0, &all);
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        for w in says {
            assert!(err.contains(w), "{args:?}: {err:?} does not say {w:?}");
        }
        assert_eq!(dir.entries(), before, "{args:?}: something was written");
    }
    // The bone map mends the renamed rig.
    let out = footwork(
        &dir.0,
        &[
            "run",
            "two.toml",
            "--out",
            "out",
            "--character",
            "renamed.bvh",
            "--bone-map",
            "good.toml",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let bvh = std::fs::read_to_string(dir.path("out/character-a.bvh")).unwrap();
    assert!(bvh.contains("JOINT AnkleL"));
    assert!(
        !dir.path("out/character.glb").exists(),
        "a BVH rig has no glTF to write"
    );
}

#[test]
fn a_gltf_with_its_buffer_beside_it_is_read_and_written_standalone() {
    use base64::Engine as _;
    let dir = Scratch::new("character-split");
    dir.write("two.toml", TWO);
    let mut doc: serde_json::Value = serde_json::from_slice(
        &SampleRig {
            naming: Naming::Vrm,
            ..SampleRig::default()
        }
        .to_gltf(),
    )
    .unwrap();
    let uri = doc["buffers"][0]["uri"].as_str().unwrap().to_string();
    let bin = base64::engine::general_purpose::STANDARD
        .decode(uri.split_once(',').unwrap().1)
        .unwrap();
    write_bytes(&dir, "hero.bin", &bin);
    doc["buffers"][0]["uri"] = serde_json::json!("hero.bin");
    dir.write("hero.gltf", &doc.to_string());
    doc["buffers"][0]["uri"] = serde_json::json!("../hero.bin");
    dir.write("escape.gltf", &doc.to_string());
    let out = footwork(
        &dir.0,
        &[
            "run",
            "two.toml",
            "--out",
            "bad",
            "--character",
            "escape.gltf",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("\"../hero.bin\", which cannot be read"),
        "{}",
        stderr_of(&out)
    );
    let out = footwork(
        &dir.0,
        &[
            "run",
            "two.toml",
            "--out",
            "out",
            "--character",
            "hero.gltf",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let written: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path("out/character.gltf")).unwrap()).unwrap();
    for b in written["buffers"].as_array().unwrap() {
        assert!(
            b["uri"].as_str().unwrap().starts_with("data:"),
            "an external buffer left in the output"
        );
    }
    assert_eq!(written["animations"].as_array().unwrap().len(), 2);
}

#[test]
fn a_scenarios_model_key_puts_that_character_on_its_own_rig() {
    let dir = Scratch::new("character-model");
    std::fs::create_dir_all(dir.path("scenes/rigs")).unwrap();
    let with_model = TWO.replacen(
        "name = \"a\"\n",
        "name = \"a\"\nmodel = \"rigs/hero.glb\"\nbone_map = \"rigs/hero.toml\"\n",
        1,
    );
    dir.write("scenes/two.toml", &with_model);
    let hero = SampleRig {
        naming: Naming::Unreal,
        leg_length_m: 0.75,
        ..SampleRig::default()
    }
    .to_glb();
    write_bytes(&dir, "scenes/rigs/hero.glb", &hero);
    dir.write("scenes/rigs/hero.toml", "[bones]\nHead = \"head\"\n");
    write_bytes(&dir, "other.glb", &SampleRig::default().to_glb());
    let out = footwork(
        &dir.0,
        &[
            "run",
            "scenes/two.toml",
            "--out",
            "out",
            "--character",
            "other.glb",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    // What was found and measured is stated (the Mixamo sample: 27 bones, a 1 m leg).
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("character other.glb: 27 bones (Mixamo / CMU / footwork), leg rest length 1.000 m, hip half width 0.100 m, foot 0.200 m"),
        "{stdout}"
    );
    let read = |f: &str| std::fs::read(dir.path(f)).unwrap();
    let names = |f: &str| -> Vec<String> {
        glb_json(&read(f))["animations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names("out/character-hero.glb"), ["a"]);
    assert_eq!(names("out/character.glb"), ["b"]);
    assert!(String::from_utf8(read("out/character-a.bvh"))
        .unwrap()
        .contains("ROOT pelvis"));
    assert!(String::from_utf8(read("out/character-b.bvh"))
        .unwrap()
        .contains("ROOT mixamorig:Hips"));
    let files = summary_files(&read("out/summary.json"));
    for f in [
        "character.glb",
        "character-hero.glb",
        "character-a.bvh",
        "character-b.bvh",
    ] {
        assert!(files.iter().any(|g| g == f), "{f} not in {files:?}");
    }
    // A bad model is one message naming the scenario and the key; nothing is written.
    let footless = SampleRig {
        naming: Naming::Unreal,
        without_left_foot: true,
        ..SampleRig::default()
    }
    .to_glb();
    write_bytes(&dir, "scenes/rigs/hero.glb", &footless);
    let out = footwork(&dir.0, &["run", "scenes/two.toml", "--out", "out2"]);
    let err = stderr_of(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for w in [
        "scenes/two.toml",
        "characters[0].model",
        "hero.glb",
        "LeftFoot",
    ] {
        assert!(err.contains(w), "{err:?} does not say {w:?}");
    }
    assert!(!dir.path("out2").exists(), "something was written");
}

#[test]
fn the_demo_puts_every_scenario_on_the_users_character_and_a_bad_one_writes_nothing() {
    let dir = Scratch::new("character-demo");
    let sample = SampleRig {
        naming: Naming::Rigify,
        arms: ArmRest::APose,
        leg_length_m: 0.9,
        ..SampleRig::default()
    };
    let input = sample.to_glb();
    write_bytes(&dir, "hero.glb", &input);
    let out = footwork(
        &dir.0,
        &["demo", "--out", "demo", "--character", "hero.glb"],
    );
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        stderr_of(&out)
    );
    let names = footwork_scenes::builtin_names();
    for name in &names {
        let summary = std::fs::read(dir.path(&format!("demo/{name}/summary.json"))).unwrap();
        let files = summary_files(&summary);
        assert!(
            files.iter().any(|f| f == "character.glb"),
            "{name}: {files:?}"
        );
        let glb = std::fs::read(dir.path(&format!("demo/{name}/character.glb"))).unwrap();
        let doc = glb_json(&glb);
        assert!(
            !doc["animations"].as_array().unwrap().is_empty(),
            "{name}: an animation on the rig"
        );
        // The user's file is the start of the written one: its bones, as read.
        let rig = Rig::from_glb(&glb).unwrap();
        assert_eq!(
            rig.bones().len(),
            Rig::from_glb(&input).unwrap().bones().len()
        );
    }
    // A rig missing a foot: one message, exit 2, no demo folder.
    let broken = SampleRig {
        without_left_foot: true,
        ..sample
    };
    write_bytes(&dir, "broken.glb", &broken.to_glb());
    let out = footwork(
        &dir.0,
        &["demo", "--out", "demo2", "--character", "broken.glb"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert!(stderr_of(&out).contains("LeftFoot"), "{}", stderr_of(&out));
    assert!(!dir.path("demo2").exists(), "nothing written");
}
