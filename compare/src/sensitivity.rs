//! How strongly a scenario amplifies a small difference: the closed loops
//! feed the heading back into the hinge, so two engines that differ by ε
//! early can differ by A·ε later. Gates of closed-loop scenarios are scaled
//! by the measured A.

use models::{Scenario, Trajectory};

use crate::error::CliError;
use crate::metrics::max_momentum_heading_error;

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
pub fn amplification(scenario: &Scenario, reference: &Trajectory) -> Result<f64, CliError> {
    let mut perturbed = scenario.clone();
    perturbed.initial.theta += THETA0_PERTURBATION;
    let run = models::run(&analytic::AdaptiveEngine::default(), &perturbed)
        .map_err(|e| CliError::Run(format!("{}: sensitivity run failed: {e}", scenario.name)))?;
    Ok(max_momentum_heading_error(&run, reference) / THETA0_PERTURBATION)
}
