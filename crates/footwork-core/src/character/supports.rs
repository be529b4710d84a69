//! Stage 1, the supports: a stance foot on a plank keeps its contact point fixed in the
//! plank's frame; the planks the feet stand on are copied once per step for the solves.

use glam::DVec3;

use super::state::{FootContact, SupportBody};
use super::{Character, StepContext};
use crate::body::RigidBody;

/// The ground as a support: static.
static STATIC_SUPPORT: RigidBody = RigidBody::STATIC;

/// Local copies of the (at most two) bodies the feet stand on, with the ground static.
/// A slot holds a body once its plank is fetched (empty slots cost no copying per step).
pub(super) struct Supports {
    /// The plank of each slot (`None`: empty).
    pub(super) ids: [Option<usize>; 2],
    /// The plank bodies as the contact solver sees them.
    bodies: [Option<RigidBody>; 2],
}

impl Supports {
    /// No plank fetched yet.
    pub(super) fn new() -> Self {
        Self {
            ids: [None; 2],
            bodies: [None, None],
        }
    }

    /// The slot of `support`, fetching the plank from the bridge on first use (as the
    /// contact solver must see it: see [`Bridge::contact_body`]).
    #[inline(always)]
    pub(super) fn slot(&mut self, support: SupportBody, ctx: &StepContext) -> Option<usize> {
        match support {
            SupportBody::Plank(k) => self.plank_slot(k, ctx),
            SupportBody::Ground => None,
        }
    }

    /// [`Self::slot`] of plank `k`.
    #[inline(never)]
    fn plank_slot(&mut self, k: usize, ctx: &StepContext) -> Option<usize> {
        if let Some(i) = self.ids.iter().position(|id| *id == Some(k)) {
            return Some(i);
        }
        let i = self.ids.iter().position(|id| id.is_none())?;
        self.ids[i] = Some(k);
        self.bodies[i] = Some(
            ctx.surface
                .bridge
                .map_or(RigidBody::STATIC, |b| b.contact_body(k, ctx.dt_s, ctx.g)),
        );
        Some(i)
    }

    /// The body in `slot`, or the static ground.
    pub(super) fn body(&self, slot: Option<usize>) -> &RigidBody {
        slot.and_then(|i| self.bodies[i].as_ref())
            .unwrap_or(&STATIC_SUPPORT)
    }

    /// The body in slot `i` (a slot from [`Self::slot`]), to apply an impulse to.
    pub(super) fn body_mut(&mut self, i: usize) -> &mut RigidBody {
        self.bodies[i].get_or_insert(RigidBody::STATIC)
    }
}

impl Character {
    /// Stage 1: a stance foot on a plank keeps its contact point fixed in the plank's frame.
    pub(super) fn follow_supports(&mut self, ctx: &StepContext, supports: &mut Supports) {
        for f in &mut self.state.feet {
            if f.contact != FootContact::Stance {
                continue;
            }
            if let SupportBody::Plank(_) = f.support {
                let slot = supports.slot(f.support, ctx);
                let pb = supports.body(slot);
                f.pos_world = pb.pos + pb.orientation * f.anchor_local;
                f.surface_normal = pb.orientation * DVec3::Y;
            }
        }
    }
}
