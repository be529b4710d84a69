//! A similarity transform (uniform scale, rotation, translation): the rest transform of a
//! rig's bone. Rigs with shear or non-uniform scale on their bones are refused when read.

use glam::{DMat4, DQuat, DVec3};

/// Largest magnitude of a translation, in the file's unit (a kilometre in centimetres, with
/// room): larger values are corrupt data, not a character.
pub(crate) const MAX_TRANSLATION: f64 = 1.0e6;

/// Smallest and largest uniform scale a bone or its node's parents may have.
pub(crate) const SCALE_RANGE: (f64, f64) = (1.0e-6, 1.0e6);

/// `p -> translation + rotation * (scale * p)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Similarity {
    /// Translation, in the outer frame's units.
    pub translation: DVec3,
    /// Rotation (unit quaternion).
    pub rotation: DQuat,
    /// Uniform scale, positive.
    pub scale: f64,
}

impl Default for Similarity {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Similarity {
    /// The identity.
    pub const IDENTITY: Self = Self {
        translation: DVec3::ZERO,
        rotation: DQuat::IDENTITY,
        scale: 1.0,
    };

    /// `self` after `inner`: the transform of a child frame `inner` given in `self`'s frame.
    pub fn then(&self, inner: &Similarity) -> Similarity {
        Similarity {
            translation: self.apply(inner.translation),
            rotation: (self.rotation * inner.rotation).normalize(),
            scale: self.scale * inner.scale,
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Similarity {
        let rotation = self.rotation.conjugate();
        let scale = 1.0 / self.scale;
        Similarity {
            translation: -(rotation * self.translation) * scale,
            rotation,
            scale,
        }
    }

    /// The image of point `p`.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.translation + self.rotation * (p * self.scale)
    }

    /// The 4x4 matrix of the transform.
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_scale_rotation_translation(
            DVec3::splat(self.scale),
            self.rotation,
            self.translation,
        )
    }

    /// `Ok` if every number is finite and in range, else what is allowed.
    pub(crate) fn check(&self) -> Result<(), &'static str> {
        let t_ok =
            self.translation.is_finite() && self.translation.abs().max_element() <= MAX_TRANSLATION;
        let q = self.rotation;
        let r_ok = q.is_finite() && (q.length() - 1.0).abs() < 1.0e-6;
        let s_ok = self.scale.is_finite() && (SCALE_RANGE.0..=SCALE_RANGE.1).contains(&self.scale);
        if !t_ok {
            Err("a finite translation within 1e6 units")
        } else if !r_ok {
            Err("a finite unit rotation")
        } else if !s_ok {
            Err("a finite uniform scale in [1e-6, 1e6]")
        } else {
            Ok(())
        }
    }
}
