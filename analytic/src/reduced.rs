//! The reduced equations of motion (8) with the reconstruction of x, y, θ.
//!
//! The state vector is [x, y, θ, φ, α, J_LT, J_RW] (units as in
//! [`models::state`] and [`models::momentum`]); the hinge acceleration α̇
//! comes from the control law of the current segment evaluated on this
//! state. Integrators set the law at the start of each segment between
//! switch times, so that a step ending exactly on a switch still uses the
//! law of the stage it belongs to (evaluating `Control` at the step's end
//! would apply the next stage's law there: an O(dt) error).

use models::{Law, Momenta, Params, State};
use nalgebra::SVector;

/// The ODE state [x, y, θ, φ, α, J_LT, J_RW].
pub type Reduced = SVector<f64, 7>;

/// The right-hand side of eq. (8) for one parameter set and control law.
///
/// The φ-independent parts of N and D and the products of parameters are
/// computed once here, and each evaluation takes sin φ, cos φ once and
/// cos 2φ = 2cos²φ − 1 from them: trigonometry was two thirds of an RK4
/// step's instructions when `Params::theta_dot` computed it again for N and
/// for D. Callgrind on `landfish run --engine analytic --scenario sine`,
/// per step including the CSV output: 4,817 instructions before, 3,819
/// after; the largest change of the run's output is at rounding level. Of
/// the 2,017 instructions a bare step now takes (benches' `profile`
/// target), 40 % is glibc's sincos for φ and θ and 14 % the sine law's own
/// sin(ωt), over RK4's four evaluations.
#[derive(Debug, Clone, Copy)]
pub struct ReducedSystem {
    pub params: Params,
    pub law: Law,
    coefficients: Coefficients,
}

/// Constant factors of eq. (8) for one parameter set.
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    /// M.
    m: f64,
    /// b·m_h.
    bm: f64,
    /// a·M.
    am: f64,
    /// D without its φ terms: m_h(2I + (2a² + b²)m_h) + 2m_t(I + (2a² + b²)m_h) + 2a²m_t².
    d0: f64,
    /// The α coefficient of N without its φ terms: 2I_h·M + b²m_h(M + m_t).
    n0: f64,
}

impl Coefficients {
    fn of(p: &Params) -> Coefficients {
        let (m, i) = (p.total_mass(), p.total_inertia());
        let (m_t, m_h, a, b) = (p.m_t, p.m_h, p.a, p.b);
        Coefficients {
            m,
            bm: b * m_h,
            am: a * m,
            d0: m_h * (2.0 * i + (2.0 * a * a + b * b) * m_h)
                + 2.0 * m_t * (i + (2.0 * a * a + b * b) * m_h)
                + 2.0 * a * a * m_t * m_t,
            n0: 2.0 * p.i_h * m + b * b * m_h * (m + m_t),
        }
    }
}

impl ReducedSystem {
    pub fn new(params: Params, law: Law) -> ReducedSystem {
        ReducedSystem {
            params,
            law,
            coefficients: Coefficients::of(&params),
        }
    }

    /// dy/dt at time `t` (s).
    pub fn derivative(&self, t: f64, y: &Reduced) -> Reduced {
        let c = &self.coefficients;
        let (theta, phi, alpha, j_lt, j_rw) = (y[2], y[3], y[4], y[5], y[6]);
        let (sin_phi, cos_phi) = phi.sin_cos();
        let cos_2phi = 2.0 * cos_phi * cos_phi - 1.0;
        // θ̇ = N/D (eq. 8), with the φ terms shared by N and D.
        let phi_terms = c.bm * (2.0 * c.am * cos_phi + c.bm * cos_2phi);
        let d = c.d0 + c.bm * (4.0 * c.am * cos_phi + c.bm * cos_2phi);
        let n = 2.0 * j_rw * c.m + 2.0 * c.bm * j_lt * sin_phi - (c.n0 + phi_terms) * alpha;
        let theta_dot = n / d;
        let psi_dot = theta_dot + alpha;
        // M·v, the forward momentum of the whole system: J_LT + b·m_h·sin φ·(θ̇ + α).
        let forward_momentum = j_lt + c.bm * sin_phi * psi_dot;
        let v = forward_momentum / c.m;
        // aMθ̇ + b·m_h·cos φ·(θ̇ + α), the factor shared by J̇_LT and J̇_RW.
        let turning = c.am * theta_dot + c.bm * cos_phi * psi_dot;
        let (sin_theta, cos_theta) = theta.sin_cos();
        let w = self.params.a * theta_dot;
        Reduced::from([
            v * cos_theta - w * sin_theta,
            v * sin_theta + w * cos_theta,
            theta_dot,
            alpha,
            self.law.alpha_dot(t, theta),
            theta_dot * turning,
            -turning * v,
        ])
    }
}

/// The ODE vector of a state on the constraint surface.
pub fn pack(params: &Params, s: &State) -> Reduced {
    let j = params.momenta(s);
    Reduced::from([s.x, s.y, s.theta, s.phi, s.alpha, j.j_lt, j.j_rw])
}

/// The full state at time `t` from the ODE vector.
pub fn unpack(params: &Params, t: f64, y: &Reduced) -> State {
    let j = Momenta {
        j_lt: y[5],
        j_rw: y[6],
    };
    let v = params.tail_velocity(j, y[2], y[3], y[4]);
    State {
        t,
        x: y[0],
        y: y[1],
        theta: y[2],
        phi: y[3],
        alpha: y[4],
        x_dot: v.x_dot,
        y_dot: v.y_dot,
        theta_dot: v.theta_dot,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached form agrees with eq. (8) written from `Params` directly.
    #[test]
    fn derivative_matches_the_params_formulas() {
        let params = Params {
            m_t: 1.3,
            m_h: 2.1,
            i_t: 0.7,
            i_h: 1.1,
            a: 0.9,
            b: 1.4,
        };
        let system = ReducedSystem::new(
            params,
            Law::Proportional {
                k: 3.0,
                theta_d: 0.2,
            },
        );
        for i in 0..50 {
            let x = i as f64 * 0.37;
            let y = Reduced::from([
                0.1,
                -0.2,
                x.sin() * 3.0,
                x * 1.7 - 4.0,
                x.cos(),
                1.5 - x * 0.1,
                x.sin(),
            ]);
            let dy = system.derivative(0.3, &y);
            let j = Momenta {
                j_lt: y[5],
                j_rw: y[6],
            };
            let theta_dot = params.theta_dot(j, y[3], y[4]);
            let v = params.forward_speed(j.j_lt, y[3], y[4], theta_dot);
            let m = params.total_mass();
            let turning =
                params.a * m * theta_dot + params.b * params.m_h * y[3].cos() * (theta_dot + y[4]);
            let expected = [theta_dot, theta_dot * turning, -turning * v];
            for (got, want) in [dy[2], dy[5], dy[6]].into_iter().zip(expected) {
                assert!(
                    (got - want).abs() <= 1e-13 * (1.0 + want.abs()),
                    "{got} vs {want}"
                );
            }
        }
    }
}
