//! How strongly a scenario amplifies a small difference: the closed loops
//! feed the heading back into the hinge, so two engines that differ by ε
//! early can differ by A·ε later. The one definition of A, with one
//! perturbation, used by the gates and by every engine's tests; and the
//! growth of a change in any initial value, for studies of where A comes
//! from.

use models::{Initial, Recorded, Scenario};

use crate::difference::{Differences, PerQuantity};
use crate::error::CompareError;
use crate::reference;
use crate::store::Storage;

/// The change of θ0 (rad) whose growth is measured. Measured on the
/// built-ins with the default parameters, the growth is linear from 1e-8 to
/// 1e-6 (A = 2.844e4 for heading-k10 and 3.537e4 for two-step at both), so
/// 1e-8 is small enough to stay linear and large enough to stand clear of
/// the reference's 1e-12 tolerance by four orders.
pub const THETA0_PERTURBATION: f64 = 1e-8;

/// An initial value that can be perturbed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Theta,
    Phi,
    Alpha,
    JLt,
    JRw,
}

impl Direction {
    pub const ALL: [Direction; 5] = [
        Direction::Theta,
        Direction::Phi,
        Direction::Alpha,
        Direction::JLt,
        Direction::JRw,
    ];

    /// The scenario file's name of the initial value.
    pub fn name(&self) -> &'static str {
        match self {
            Direction::Theta => "theta",
            Direction::Phi => "phi",
            Direction::Alpha => "alpha",
            Direction::JLt => "j_lt",
            Direction::JRw => "j_rw",
        }
    }

    fn perturb(&self, initial: &mut Initial, delta: f64) {
        match self {
            Direction::Theta => initial.theta += delta,
            Direction::Phi => initial.phi += delta,
            Direction::Alpha => initial.alpha += delta,
            Direction::JLt => initial.j_lt += delta,
            Direction::JRw => initial.j_rw += delta,
        }
    }
}

/// Per quantity, max over the run of |q(x0 + δ) − q(x0)| / δ on the
/// reference, for a change δ of one initial value; `reference` is the
/// reference run of `scenario` itself. `Ok(None)` where the perturbed
/// scenario is not valid (a locked head must keep α = 0).
pub fn growth(
    scenario: &Scenario,
    reference: &dyn Recorded,
    direction: Direction,
    delta: f64,
) -> Result<Option<PerQuantity>, CompareError> {
    let mut perturbed = scenario.clone();
    direction.perturb(&mut perturbed.initial, delta);
    if perturbed.validate().is_err() {
        return Ok(None);
    }
    let run = reference::record(&perturbed, Storage::Auto)?;
    let max = Differences::of(&run, reference).summary().max;
    run.check()?;
    Ok(Some(PerQuantity {
        j_lt: max.j_lt / delta,
        j_rw: max.j_rw / delta,
        theta: max.theta / delta,
        x: max.x / delta,
        y: max.y / delta,
        phi: max.phi / delta,
    }))
}

/// A = max over the run of |ΔJ_LT|, |ΔJ_RW|, |Δθ| on the reference, per unit
/// change of θ0 ([`THETA0_PERTURBATION`]). Dimensionless for θ; per radian
/// for the momenta. `reference` is the reference run of `scenario` itself,
/// which the caller already has; only the perturbed run is made here.
pub fn amplification(scenario: &Scenario, reference: &dyn Recorded) -> Result<f64, CompareError> {
    let g = growth(scenario, reference, Direction::Theta, THETA0_PERTURBATION)?
        .expect("a change of θ0 keeps a valid scenario valid");
    Ok(g.momentum_heading())
}
