//! The certified trapping regions of a forced basin: the parallelogram membership test the
//! kernels apply at every strobe. Found and certified by [`super::trap`].

use super::affine::{State, add_up, det_lower, mul_up, ulp};

/// Safety factor below |det| in the membership test.
const INSIDE: f64 = 1.0 - 1e-9;

/// A certified parallelogram centre + B0 r, |r|_inf <= 1, at the strobe phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    centre: [f64; 2],
    /// adj(B0): B0^-1 = adj(B0) / det(B0).
    adj: [[f64; 2]; 2],
    /// A rigorous lower bound of |det B0|, times [`INSIDE`].
    limit: f64,
    /// Period of the response, in wave periods.
    pub period: usize,
    /// Periods p k after which the region maps into itself.
    pub periods: usize,
    /// Half-width scale of the region (rad, in the normalised eigenbasis).
    pub delta: f64,
}

impl Region {
    pub(super) fn new(centre: [f64; 2], b0: [[f64; 2]; 2]) -> Option<Region> {
        let det = det_lower(b0);
        (det > 0.0).then(|| Region {
            centre,
            adj: [[b0[1][1], -b0[0][1]], [-b0[1][0], b0[0][0]]],
            limit: (det * INSIDE).next_down(),
            period: 0,
            periods: 0,
            delta: 0.0,
        })
    }

    /// Upper bounds of |adj_j (p - centre)| for a point p, j = 0, 1, with the rounding of the
    /// differences and products.
    #[inline]
    fn offset_bounds(&self, x: f64, v: f64) -> [f64; 2] {
        let dx = x - self.centre[0];
        let dv = v - self.centre[1];
        let (ex, ev) = (ulp(dx), ulp(dv));
        let mut out = [0.0; 2];
        for j in 0..2 {
            let p = self.adj[j][0] * dx;
            let q = self.adj[j][1] * dv;
            let u = p + q;
            let round = add_up(add_up(ulp(p), ulp(q)), ulp(u));
            let diff = add_up(
                mul_up(self.adj[j][0].abs(), ex),
                mul_up(self.adj[j][1].abs(), ev),
            );
            out[j] = add_up(add_up(u.abs(), round), diff);
        }
        out
    }

    /// Whether the state (x, v) is certainly inside the region.
    #[inline]
    pub fn contains(&self, x: f64, v: f64) -> bool {
        // Most states tested are far outside: |adj_j (p - centre)| as computed is at most the
        // rigorous upper bound of `offset_bounds` (the same operations), so a state whose
        // computed value already exceeds the limit is outside by that test too.
        let (dx, dv) = (x - self.centre[0], v - self.centre[1]);
        let near = |j: usize| (self.adj[j][0] * dx + self.adj[j][1] * dv).abs() <= self.limit;
        if !(near(0) && near(1)) {
            return false;
        }
        let b = self.offset_bounds(x, v);
        b[0] <= self.limit && b[1] <= self.limit
    }

    /// The state centre + B0 r (as computed; for tests that sample the region).
    #[cfg(test)]
    pub(super) fn point(&self, r: [f64; 2]) -> (f64, f64) {
        // B0 = [[adj11, -adj01], [-adj10, adj00]], exactly (negations).
        let b0 = [
            [self.adj[1][1], -self.adj[0][1]],
            [-self.adj[1][0], self.adj[0][0]],
        ];
        (
            self.centre[0] + (b0[0][0] * r[0] + b0[0][1] * r[1]),
            self.centre[1] + (b0[1][0] * r[0] + b0[1][1] * r[1]),
        )
    }

    /// Whether every state of the set is certainly inside the region.
    pub(super) fn contains_set(&self, s: &State) -> bool {
        let off = self.offset_bounds(s.x.c, s.v.c);
        let b = s.matrix();
        (0..2).all(|j| {
            let mut bound = off[j];
            for c in 0..2 {
                let p = self.adj[j][0] * b[0][c];
                let q = self.adj[j][1] * b[1][c];
                let z = p + q;
                let round = add_up(add_up(ulp(p), ulp(q)), ulp(z));
                bound = add_up(bound, add_up(z.abs(), round));
            }
            let rem = add_up(
                mul_up(self.adj[j][0].abs(), s.x.e),
                mul_up(self.adj[j][1].abs(), s.v.e),
            );
            add_up(bound, rem) <= self.limit
        })
    }
}

/// The certified regions of one basin, tested at every strobe (step index a multiple of
/// `strobe`, the steps of one wave period).
#[derive(Debug, Clone, PartialEq)]
pub struct Traps {
    /// Steps per wave period.
    pub strobe: usize,
    /// The regions.
    pub regions: Vec<Region>,
    /// RK4 point-steps spent by the probes (counted in the basin's work).
    pub probe_steps: u64,
}

impl Traps {
    /// Whether the strobe state (x, v) lies in a certified region.
    #[inline]
    pub fn contains(&self, x: f64, v: f64) -> bool {
        self.regions.iter().any(|r| r.contains(x, v))
    }
}
