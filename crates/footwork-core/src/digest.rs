//! A digest of the world state: FNV-1a over the bit patterns of every state number, in a
//! fixed order. Equal digests mean bit-identical states (determinism tests, golden values).

use crate::world::World;

/// 64-bit FNV-1a hasher over f64 bit patterns.
#[derive(Debug, Clone, Copy)]
pub struct Fnv64(u64);

impl Default for Fnv64 {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv64 {
    /// Feeds the 8 bytes of `x`'s bit pattern.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    /// Feeds 8 bytes.
    pub fn u64(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The digest so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// Digest of the whole world state: time, every character's body and feet and counters,
/// every plank and box.
pub fn world_digest(world: &World) -> u64 {
    let mut h = Fnv64::default();
    h.f64(world.time_s());
    for c in world.characters() {
        let s = &c.state;
        let b = &s.body;
        for v in [b.pos, b.vel, b.ang_vel] {
            h.f64(v.x);
            h.f64(v.y);
            h.f64(v.z);
        }
        for q in b.orientation.to_array() {
            h.f64(q);
        }
        for f in &s.feet {
            h.f64(f.pos_world.x);
            h.f64(f.pos_world.y);
            h.f64(f.pos_world.z);
            h.u64(f.contact as u64);
        }
        h.u64(s.steps as u64);
        h.u64(s.slips as u64);
        h.f64(s.fall_time_s.unwrap_or(-1.0));
    }
    for p in world.planks() {
        for v in [p.body.pos, p.body.vel, p.body.ang_vel] {
            h.f64(v.x);
            h.f64(v.y);
            h.f64(v.z);
        }
    }
    for b in world.boxes() {
        h.f64(b.pos.x);
        h.f64(b.pos.z);
    }
    h.finish()
}
