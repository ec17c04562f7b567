//! The truth a proof frame's error is measured against: a frame of the scene at MSAA 1 and
//! the object seen through each pixel ([`crate::compare::budget_error`]'s statistic) — by
//! default the product's analytic ray-caster's ([`Truth::of`]); a judge that shares no code
//! with the renderer gives its own ([`Truth::new`], `examples/budget_proof.rs`).

use crate::compare::{BudgetError, budget_error};
use crate::output::Frame;
use crate::reference::{object_ids, raycast};
use crate::scene::Scene;

/// Error of `frame` against the truth of `scene` (MSAA 1).
pub struct Truth {
    frame: Frame,
    ids: Vec<u32>,
}

impl Truth {
    /// A truth from elsewhere: its frame (at MSAA 1) and, per pixel, the object seen through
    /// its centre (`u32::MAX` for none), row-major.
    pub fn new(frame: Frame, ids: Vec<u32>) -> Self {
        Self { frame, ids }
    }

    /// The ray-cast truth of `scene` at MSAA 1.
    pub fn of(scene: &Scene) -> Self {
        let mut s = scene.clone();
        s.output.msaa = 1;
        Self { frame: raycast(&s), ids: object_ids(&s) }
    }

    /// The ray-caster's frame.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The budget statistic of `frame`.
    pub fn error(&self, frame: &Frame) -> BudgetError {
        budget_error(frame, &self.frame, &self.ids)
    }

    /// The statistic restricted to object `i`'s pixels.
    pub fn object_error(&self, frame: &Frame, i: usize) -> BudgetError {
        let ids: Vec<u32> = self.ids.iter().map(|&id| if id == i as u32 { 0 } else { 1 }).collect();
        let mut masked = frame.clone();
        let mut truth = self.frame.clone();
        // Other objects' pixels count as background in both: out of the covered mask.
        for ((p, t), &id) in masked.pixels.iter_mut().zip(&mut truth.pixels).zip(&ids) {
            if id != 0 {
                *p = [0.0; 4];
                *t = [0.0; 4];
            }
        }
        budget_error(&masked, &truth, &self.ids)
    }
}
