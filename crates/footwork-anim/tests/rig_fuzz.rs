//! A user's rig file is untrusted input. Named defects (a truncated GLB, a chunk longer than
//! the file, a cycle, a node with two parents, a missing child, NaN, zero and non-uniform
//! scales, a million joints, broken BVH) are typed errors that say what is wrong; and
//! bounded fuzzing (proptest) of mutated sample rigs (bytes flipped, ranges cut and
//! repeated, numbers garbled in the JSON and the BVH text) gives `Ok` or `Err`, never a
//! panic, and whatever reads is mapped, posed and written without one.
//!
//! 256 cases per property by default; `PROPTEST_CASES=100000 cargo test --release -p
//! footwork-anim --test rig_fuzz` runs a longer fuzz (see docs/reliability.md).

use std::sync::OnceLock;

use footwork_anim::rig::sample::{ArmRest, BoneAxes, Naming, SampleRig};
use footwork_anim::rig::{rig_bvh, write_rig_gltf, BoneMap, Retargeter, Rig, RigClip, RigError};
use footwork_anim::{pose_from_frame, PoseStyle};
use footwork_core::{CharacterInit, World, WorldParams};
use proptest::prelude::*;

fn glb() -> &'static [u8] {
    static GLB: OnceLock<Vec<u8>> = OnceLock::new();
    GLB.get_or_init(|| {
        SampleRig {
            naming: Naming::Unreal,
            ..SampleRig::default()
        }
        .to_glb()
    })
}

fn gltf_text() -> &'static str {
    static GLTF: OnceLock<String> = OnceLock::new();
    GLTF.get_or_init(|| {
        String::from_utf8(
            SampleRig {
                arms: ArmRest::APose,
                ..SampleRig::default()
            }
            .to_gltf(),
        )
        .unwrap()
    })
}

fn bvh_text() -> &'static str {
    static BVH: OnceLock<String> = OnceLock::new();
    BVH.get_or_init(|| {
        SampleRig {
            naming: Naming::Cmu,
            axes: BoneAxes::Scene,
            ..SampleRig::default()
        }
        .to_bvh()
    })
}

/// Whatever reads is mapped, measured, posed on a standing frame and written; errors are
/// fine, panics are not.
fn exercise(rig: Result<Rig, RigError>) {
    let Ok(rig) = rig else { return };
    let _ = rig.rest_world();
    let Ok(map) = BoneMap::detect(&rig) else {
        return;
    };
    let Ok(target) = Retargeter::new(rig.clone(), &map) else {
        return;
    };
    let params = target.measure().character_params();
    let Ok(mut world) = World::new(WorldParams::default()) else {
        return;
    };
    let Ok(id) = world.add_character(params, CharacterInit::default()) else {
        return;
    };
    let Some(frame) = world.frame(id) else { return };
    let Ok(pose) = pose_from_frame(target.proxy_skeleton(), &frame, &PoseStyle::default()) else {
        return;
    };
    let Ok(rig_pose) = target.pose(&pose) else {
        return;
    };
    for w in &rig_pose.world {
        assert!(
            w.translation.is_finite() && w.rotation.is_finite(),
            "a non-finite bone"
        );
    }
    let clip = RigClip {
        name: "c".into(),
        frame_time_s: 0.01,
        frames: vec![rig_pose.clone(), rig_pose],
    };
    let _ = write_rig_gltf(
        &rig,
        std::slice::from_ref(&clip),
        &target.driven_bones(),
        target.hips_bone(),
    );
    let _ = rig_bvh(&rig, &clip, target.hips_bone());
}

/// A GLB with its JSON chunk replaced.
fn with_json(json: &str) -> Vec<u8> {
    let src = glb();
    let json_len = u32::from_le_bytes(src[12..16].try_into().unwrap()) as usize;
    let bin = &src[20 + json_len..];
    let mut j = json.as_bytes().to_vec();
    j.resize(j.len().next_multiple_of(4), b' ');
    let mut out = Vec::new();
    out.extend_from_slice(&src[0..8]);
    out.extend_from_slice(&((20 + j.len() + bin.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(&src[16..20]);
    out.extend_from_slice(&j);
    out.extend_from_slice(bin);
    out
}

fn glb_json() -> serde_json::Value {
    let src = glb();
    let json_len = u32::from_le_bytes(src[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&src[20..20 + json_len]).unwrap()
}

fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> Result<Rig, RigError> {
    let mut doc = glb_json();
    edit(&mut doc);
    Rig::from_glb(&with_json(&doc.to_string()))
}

fn says(result: Result<Rig, RigError>, words: &[&str]) {
    let text = match result {
        Ok(_) => panic!("accepted, expected an error saying {words:?}"),
        Err(e) => e.to_string(),
    };
    for w in words {
        assert!(text.contains(w), "{text:?} does not say {w:?}");
    }
}

#[test]
fn named_defects_are_typed_errors_that_say_what_is_wrong() {
    let g = glb();
    says(Rig::from_glb(&g[..7]), &["shorter than a GLB header"]);
    says(Rig::from_glb(&g[..g.len() - 10]), &["truncated"]);
    says(
        Rig::from_glb(b"PK\x03\x04 not a glb at all"),
        &["not a GLB"],
    );
    let mut long_chunk = g.to_vec();
    long_chunk[12..16].copy_from_slice(&(1u32 << 30).to_le_bytes());
    says(Rig::from_glb(&long_chunk), &["past the end of the file"]);
    says(
        Rig::from_gltf(b"{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [}"),
        &["glTF JSON"],
    );
    says(
        Rig::from_gltf(b"{\"asset\": {\"version\": \"1.0\"}}"),
        &["asset.version"],
    );
    // A member of the wrong shape is named (the document is parsed once, each member read
    // from its text once).
    says(
        Rig::from_gltf(b"{\"asset\": {\"version\": \"2.0\"}, \"nodes\": 5}"),
        &["glTF `nodes`", "expected a sequence"],
    );
    says(Rig::from_gltf(b"{\"nodes\": []}"), &["glTF JSON", "asset"]);
    says(
        edited(|d| d["skins"] = serde_json::json!([])),
        &["no bones"],
    );
    // Node 1 (pelvis) made a child of its own child spine_01 (node 2): a cycle.
    says(
        edited(|d| {
            d["nodes"][2]["children"]
                .as_array_mut()
                .unwrap()
                .push(serde_json::json!(1));
            d["nodes"][0]["children"] = serde_json::json!([]);
        }),
        &["cycle"],
    );
    says(
        edited(|d| {
            d["nodes"][3]["children"]
                .as_array_mut()
                .unwrap()
                .push(serde_json::json!(5))
        }),
        &["more than one parent"],
    );
    says(
        edited(|d| d["nodes"][1]["children"] = serde_json::json!([9999])),
        &["has child 9999"],
    );
    says(
        edited(|d| d["skins"][0]["joints"] = serde_json::json!([0, 1, 123456])),
        &["joint node 123456"],
    );
    says(
        edited(|d| d["nodes"][4]["scale"] = serde_json::json!([0.0, 0.0, 0.0])),
        &["spine_03", "scale"],
    );
    says(
        edited(|d| d["nodes"][4]["scale"] = serde_json::json!([1.0, 2.0, 1.0])),
        &["uniform"],
    );
    says(
        edited(|d| d["nodes"][4]["rotation"] = serde_json::json!([0.0, 0.0, 0.0, 0.0])),
        &["unit quaternion"],
    );
    says(
        edited(|d| d["nodes"][4]["translation"] = serde_json::json!([1e300, 0.0, 0.0])),
        &["translation"],
    );
    // JSON has no NaN: a NaN can only come as text, which is a syntax error.
    says(
        Rig::from_gltf(
            gltf_text()
                .replacen("\"translation\":[", "\"translation\":[NaN,", 1)
                .as_bytes(),
        ),
        &["glTF JSON"],
    );
    // Thousands of joints: refused at the cap.
    let mut doc = glb_json();
    let n = doc["nodes"].as_array().unwrap().len();
    for k in 0..2000 {
        doc["nodes"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"name": format!("extra{k}")}));
    }
    doc["skins"][0]["joints"] = serde_json::json!((0..n + 2000).collect::<Vec<_>>());
    says(
        Rig::from_glb(&with_json(&doc.to_string())),
        &["bones: at most"],
    );
    says(
        edited(|d| d["buffers"][0]["uri"] = serde_json::json!("hero.bin")),
        &["external file \"hero.bin\""],
    );
    // BVH.
    let b = bvh_text();
    says(Rig::from_bvh(&b[..b.len() / 2]), &["BVH"]);
    says(
        Rig::from_bvh("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 nan 0\n"),
        &["finite number"],
    );
    says(
        Rig::from_bvh("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 99999999 X\n}\n"),
        &["channel count"],
    );
    says(
        Rig::from_bvh("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\n}\n"),
        &["closes nothing"],
    );
    says(Rig::from_bvh("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT A\n {\n OFFSET 0 1 0\n CHANNELS 0\n }\n}\n"), &["two bones are named \"A\""]);
    says(Rig::from_bvh("MOTION\n"), &["HIERARCHY"]);
    let mut deep = String::from("HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 0\n");
    for i in 1..2000 {
        deep.push_str(&format!("JOINT J{i}\n{{\nOFFSET 0 1 0\nCHANNELS 0\n"));
    }
    says(Rig::from_bvh(&deep), &["bones: at most"]);
}

fn mutate(bytes: &[u8], ops: &[(u8, usize, usize, u8)]) -> Vec<u8> {
    let mut v = bytes.to_vec();
    for &(op, a, b, byte) in ops {
        if v.is_empty() {
            break;
        }
        let (a, b) = (a % v.len(), b % v.len());
        let (lo, hi) = (a.min(b), a.max(b));
        match op % 5 {
            0 => v[a] = byte,
            1 => v.truncate(a),
            2 => {
                let piece: Vec<u8> = v[lo..hi.min(lo + 64)].to_vec();
                v.splice(a..a, piece);
            }
            3 => {
                v.drain(lo..hi.min(lo + 64));
            }
            _ => v[a] ^= 1 << (byte % 8),
        }
    }
    v
}

/// Digits and signs garbled in text (numbers changed, made huge, negative, or not numbers).
fn garble_text(text: &str, ops: &[(usize, u8)]) -> String {
    let mut v: Vec<char> = text.chars().collect();
    let numberish: Vec<usize> = (0..v.len())
        .filter(|&i| v[i].is_ascii_digit() || v[i] == '-' || v[i] == '.')
        .collect();
    for &(at, c) in ops {
        if numberish.is_empty() {
            break;
        }
        let i = numberish[at % numberish.len()];
        v[i] = ['9', '0', '-', 'e', '.', '1', ' ', ']'][c as usize % 8];
    }
    v.into_iter().collect()
}

proptest! {
    #[test]
    fn mutated_glb_never_panics(ops in prop::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<u8>()), 1..6)) {
        exercise(Rig::from_glb(&mutate(glb(), &ops)));
    }

    #[test]
    fn garbled_gltf_never_panics(ops in prop::collection::vec((any::<usize>(), any::<u8>()), 1..8)) {
        let text = garble_text(gltf_text(), &ops);
        exercise(Rig::from_gltf(text.as_bytes()));
    }

    #[test]
    fn mutated_bvh_never_panics(ops in prop::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<u8>()), 1..6), garble in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6)) {
        let bytes = mutate(bvh_text().as_bytes(), &ops);
        let text = garble_text(&String::from_utf8_lossy(&bytes), &garble);
        exercise(Rig::from_bvh(&text));
    }
}
