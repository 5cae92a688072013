//! The directions in parameter space no run can see, derived from the
//! equations (docs/fit.md, "What a run can identify").
//!
//! The Lagrangian (1) with H = T + b·e(ψ) expands to
//!
//! ```text
//! L = ½M|v_T|² + m_h·b·(v_T·e⊥(ψ))·ψ̇ + ½(I_h + m_h·b²)·ψ̇² + ½I_t·θ̇²
//! ```
//!
//! so the equations, the constraint (through a) and the hinge torque
//! (∂L/∂ψ̇ and ∂L/∂ψ) hold the six parameters only through five
//! coefficients: M = m_t + m_h, B = m_h·b, K = I_h + m_h·b², I_t and a.
//! The data (T's position, θ, φ, the velocities, τ) never see b and m_h
//! apart: moving them at fixed M, B and K is unseen in every run (the head
//! split). Every control prescribes α̇, so scaling M, B, K and I_t together
//! changes no motion, only τ: unseen without τ (the mass scale). With the
//! head locked (α ≡ 0) the landfish is one rigid body on a skate, whose
//! motion sees only a, the centre of mass (B/M) and the inertia about it
//! over M, (I_t + K)/M − (B/M)²: trading I_t against I_h at fixed sum is
//! unseen too without τ. With τ: the wheel's force is the only horizontal
//! force, so the centre of mass accelerates along the wheel's axle and
//! θ̈ ∝ that force; T's acceleration across the head's axis then has no
//! θ̇² part, and τ = K·θ̈ + B·(e⊥·a_T) = M·(K/M − γ)·θ̈ with
//! γ = (B/M)² + (B/M)·κ·cos φ0 / (a + (B/M)·cos φ0), κ the inertia about the
//! centre of mass over M: one number more, so one direction stays unseen
//! beside the head split (the locked scale).

use models::{Control, Params, Scenario};
use nalgebra::DVector;

use crate::mutant::Param;

/// One derived unseen direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Symmetry {
    pub name: &'static str,
    /// The direction in log-factors, one entry per [`Param::ALL`].
    pub direction: [f64; 6],
}

/// The mass scale's name.
pub const MASS_SCALE: &str =
    "the common scale of m_t, m_h, i_t, i_h: scaling them together changes no motion, only τ";
/// The head split's name.
pub const HEAD_SPLIT: &str = "the split of the head between m_h and b at fixed m_t + m_h, m_h·b and i_h + m_h·b²: only these enter the equations";
/// The inertia trade's name.
pub const INERTIA_TRADE: &str =
    "i_t against i_h at fixed i_t + i_h: a locked head turns with the tail";

/// The locked scale's name.
pub const LOCKED_SCALE: &str = "the mass scale against the head's share of the inertia at fixed a, m_h·b/M, the inertia about the centre of mass over M, and the locked torque per unit θ̈";

/// Whether the head stays locked over the whole run.
pub fn head_locked(scenario: &Scenario) -> bool {
    matches!(scenario.control, Control::Locked) && scenario.initial.alpha == 0.0
}

/// The unseen directions at parameters `p` of a run of `scenario`, with or
/// without τ among the columns.
pub fn symmetries(scenario: &Scenario, p: &Params, torque: bool) -> Vec<Symmetry> {
    let mut out = vec![Symmetry {
        name: HEAD_SPLIT,
        // d(m_h·b) = 0: q_m_h = −q_b; dM = 0: m_t·q_m_t = −m_h·q_m_h;
        // dK = 0: i_h·q_i_h = −m_h·b²·(q_m_h + 2·q_b).
        direction: [
            p.m_h / p.m_t,
            -1.0,
            0.0,
            -p.m_h * p.b * p.b / p.i_h,
            0.0,
            1.0,
        ],
    }];
    if !torque {
        out.push(Symmetry {
            name: MASS_SCALE,
            direction: [1.0, 1.0, 1.0, 1.0, 0.0, 0.0],
        });
        if head_locked(scenario) {
            out.push(Symmetry {
                name: INERTIA_TRADE,
                direction: [0.0, 0.0, 1.0 / p.i_t, -1.0 / p.i_h, 0.0, 0.0],
            });
        }
    } else if head_locked(scenario) {
        // M and m_h·b scale by 1 + ε with b fixed; K/M moves by
        // −(K/M − γ)·ε so that M·(K/M − γ) stays; I_t/M moves back so that
        // κ stays.
        let m = p.total_mass();
        let gamma = locked_gamma(p, scenario.initial.phi);
        let k_h = (p.i_h + p.m_h * p.b * p.b) / m;
        out.push(Symmetry {
            name: LOCKED_SCALE,
            direction: [
                1.0,
                1.0,
                (m * (k_h - gamma) + p.i_t) / p.i_t,
                (m * gamma - p.m_h * p.b * p.b) / p.i_h,
                0.0,
                0.0,
            ],
        });
    }
    out
}

/// γ of the locked torque τ = M·(K/M − γ)·θ̈ for a head locked at `phi0`.
fn locked_gamma(p: &Params, phi0: f64) -> f64 {
    let m = p.total_mass();
    let beta = p.m_h * p.b / m;
    let kappa = (p.i_t + p.i_h + p.m_h * p.b * p.b) / m - beta * beta;
    beta * beta + beta * kappa * phi0.cos() / (p.a + beta * phi0.cos())
}

/// A combination of parameters a run identifies (the complement of its
/// symmetries), in its own units.
#[derive(Debug, Clone, Copy)]
pub struct Coefficient {
    pub name: &'static str,
    /// Its value at some parameters, for a head locked at φ0 where that
    /// matters.
    pub value: fn(&Params, f64) -> f64,
}

fn m(p: &Params, _: f64) -> f64 {
    p.total_mass()
}
fn a(p: &Params, _: f64) -> f64 {
    p.a
}
fn first_moment(p: &Params, _: f64) -> f64 {
    p.m_h * p.b
}
fn head_inertia(p: &Params, _: f64) -> f64 {
    p.i_h + p.m_h * p.b * p.b
}
fn tail_inertia(p: &Params, _: f64) -> f64 {
    p.i_t
}
fn per_mass(f: fn(&Params, f64) -> f64) -> impl Fn(&Params, f64) -> f64 {
    move |p, phi| f(p, phi) / p.total_mass()
}

/// The combinations a run of `scenario` identifies, with or without τ
/// (docs/fit.md's table): as many as the parameters less the symmetries.
pub fn coefficients(scenario: &Scenario, torque: bool) -> Vec<Coefficient> {
    let locked = head_locked(scenario);
    let mut out = vec![Coefficient {
        name: "a",
        value: a,
    }];
    match (locked, torque) {
        (false, false) => out.extend([
            Coefficient {
                name: "m_h·b/M",
                value: |p, phi| per_mass(first_moment)(p, phi),
            },
            Coefficient {
                name: "(i_h + m_h·b²)/M",
                value: |p, phi| per_mass(head_inertia)(p, phi),
            },
            Coefficient {
                name: "i_t/M",
                value: |p, phi| per_mass(tail_inertia)(p, phi),
            },
        ]),
        (false, true) => out.extend([
            Coefficient {
                name: "M",
                value: m,
            },
            Coefficient {
                name: "m_h·b",
                value: first_moment,
            },
            Coefficient {
                name: "i_h + m_h·b²",
                value: head_inertia,
            },
            Coefficient {
                name: "i_t",
                value: tail_inertia,
            },
        ]),
        (true, _) => {
            out.extend([
                Coefficient {
                    name: "m_h·b/M",
                    value: |p, phi| per_mass(first_moment)(p, phi),
                },
                Coefficient {
                    name: "(i_t + i_h + m_h·b²)/M − (m_h·b/M)²",
                    value: |p, _| {
                        let beta = p.m_h * p.b / p.total_mass();
                        (p.i_t + p.i_h + p.m_h * p.b * p.b) / p.total_mass() - beta * beta
                    },
                },
            ]);
            if torque {
                out.push(Coefficient {
                    name: "M·((i_h + m_h·b²)/M − γ), the locked torque per unit θ̈",
                    value: |p, phi| {
                        p.total_mass()
                            * (head_inertia(p, phi) / p.total_mass() - locked_gamma(p, phi))
                    },
                });
            }
        }
    }
    out
}

/// `symmetry`'s direction restricted to `free`, unit length; `None` where
/// it moves a parameter that is not free (then it is no symmetry of the
/// fit: the held parameter pins it).
pub fn restricted(symmetry: &Symmetry, free: &[Param]) -> Option<DVector<f64>> {
    let moves_fixed = Param::ALL
        .iter()
        .zip(symmetry.direction)
        .any(|(p, w)| w != 0.0 && !free.contains(p));
    if moves_fixed {
        return None;
    }
    let v = DVector::from_iterator(
        free.len(),
        free.iter()
            .map(|p| symmetry.direction[Param::ALL.iter().position(|q| q == p).unwrap()]),
    );
    Some(v.normalize())
}
