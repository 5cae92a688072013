//! How strongly a scenario amplifies a small difference: the closed loops
//! feed the heading back into the hinge, so two engines that differ by ε
//! early can differ by A·ε later. Gates of closed-loop scenarios are scaled
//! by the measured A.

use models::Scenario;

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
pub fn amplification(scenario: &Scenario) -> Result<f64, CliError> {
    let reference = analytic::AdaptiveEngine::default();
    let mut perturbed = scenario.clone();
    perturbed.initial.theta += THETA0_PERTURBATION;
    let run = |s: &Scenario| {
        models::run(&reference, s)
            .map_err(|e| CliError::Run(format!("{}: sensitivity run failed: {e}", s.name)))
    };
    let (a, b) = (run(scenario)?, run(&perturbed)?);
    Ok(max_momentum_heading_error(&b, &a) / THETA0_PERTURBATION)
}
