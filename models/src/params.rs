//! Physical parameters of the landfish (paper, Section 2) and the constants
//! derived from them.
//!
//! Units: masses in kg, inertias in kg·m² about a vertical axis through each
//! link's centre of mass, lengths in m.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// The six physical parameters. Construct from a scenario file or with
/// [`Params::default`], then call [`Params::validate`] before use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Tail mass m_t (kg).
    pub m_t: f64,
    /// Head mass m_h (kg).
    pub m_h: f64,
    /// Tail inertia I_t about T (kg·m²).
    pub i_t: f64,
    /// Head inertia I_h about H (kg·m²).
    pub i_h: f64,
    /// Distance a from the wheel's contact point back to T (m).
    pub a: f64,
    /// Distance b from the hinge at T to the head's centre H (m).
    pub b: f64,
}

impl Default for Params {
    /// The project's documented default. The paper's parameter sentence
    /// (Section 5) is garbled ("m_h = 2, m_t = 1, m_t = 1, and m_t = 1"); we
    /// read it as m_h = 2 and every other parameter 1.
    fn default() -> Self {
        Params {
            m_t: 1.0,
            m_h: 2.0,
            i_t: 1.0,
            i_h: 1.0,
            a: 1.0,
            b: 1.0,
        }
    }
}

impl Params {
    /// Every parameter must be finite and strictly positive.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, value) in self.named() {
            if !value.is_finite() || value <= 0.0 {
                return Err(ModelError::invalid(
                    format!("params.{name}"),
                    format!("{value} must be finite and > 0"),
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("m_t", self.m_t),
            ("m_h", self.m_h),
            ("i_t", self.i_t),
            ("i_h", self.i_h),
            ("a", self.a),
            ("b", self.b),
        ]
    }

    /// Total mass M = m_h + m_t (kg).
    pub fn total_mass(&self) -> f64 {
        self.m_h + self.m_t
    }

    /// Total inertia I = I_h + I_t (kg·m²).
    pub fn total_inertia(&self) -> f64 {
        self.i_h + self.i_t
    }

    /// c1 = aM + b·m_h·cos φ0 (eq. 9): its sign is the sign J_LT ends with
    /// for a head locked at φ0.
    pub fn c1(&self, phi0: f64) -> f64 {
        self.a * self.total_mass() + self.b * self.m_h * phi0.cos()
    }

    /// c2 = b·m_h·sin φ0 (eq. 9).
    pub fn c2(&self, phi0: f64) -> f64 {
        self.b * self.m_h * phi0.sin()
    }

    /// The denominator D(φ) of θ̇ = N/D (eq. 8); positive for every φ.
    pub fn d(&self, phi: f64) -> f64 {
        let (m, i) = (self.total_mass(), self.total_inertia());
        let (m_t, m_h, a, b) = (self.m_t, self.m_h, self.a, self.b);
        m_h * (2.0 * i + (2.0 * a * a + b * b) * m_h)
            + 2.0 * m_t * (i + (2.0 * a * a + b * b) * m_h)
            + 2.0 * a * a * m_t * m_t
            + b * m_h * (4.0 * a * m * phi.cos() + b * m_h * (2.0 * phi).cos())
    }

    /// The numerator N(J_LT, J_RW, φ, α) of θ̇ = N/D (eq. 8).
    pub fn n(&self, j_lt: f64, j_rw: f64, phi: f64, alpha: f64) -> f64 {
        let m = self.total_mass();
        let (m_t, m_h, i_h, a, b) = (self.m_t, self.m_h, self.i_h, self.a, self.b);
        let alpha_coeff = 2.0 * i_h * m
            + b * b * m_h * (m + m_t)
            + b * m_h * (2.0 * a * m * phi.cos() + b * m_h * (2.0 * phi).cos());
        2.0 * j_rw * m + 2.0 * b * j_lt * m_h * phi.sin() - alpha_coeff * alpha
    }
}
