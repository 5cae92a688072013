//! How strongly a scenario amplifies a small difference: the closed loops
//! feed the heading back into the hinge, so two engines that differ by ε
//! early can differ by A·ε later. The one definition of A, with one
//! perturbation, used by the gates and by every engine's tests.

use models::{Scenario, Trajectory};

use crate::difference::max_momentum_heading_error;
use crate::error::CompareError;
use crate::reference;

/// The change of θ0 (rad) whose growth is measured. Measured on the
/// built-ins with the default parameters, the growth is linear from 1e-8 to
/// 1e-6 (A = 2.844e4 for heading-k10 and 3.537e4 for two-step at both), so
/// 1e-8 is small enough to stay linear and large enough to stand clear of
/// the reference's 1e-12 tolerance by four orders.
pub const THETA0_PERTURBATION: f64 = 1e-8;

/// A = max over the run of |ΔJ_LT|, |ΔJ_RW|, |Δθ| on the reference, per unit
/// change of θ0. Dimensionless for θ; per radian for the momenta.
/// `reference` is the reference run of `scenario` itself, which the caller
/// already has; only the perturbed run is made here.
pub fn amplification(scenario: &Scenario, reference: &Trajectory) -> Result<f64, CompareError> {
    let mut perturbed = scenario.clone();
    perturbed.initial.theta += THETA0_PERTURBATION;
    let run = reference::run(&perturbed)?;
    Ok(max_momentum_heading_error(&run, reference) / THETA0_PERTURBATION)
}
