//! Mutant engines: an engine run with some of the landfish's parameters
//! deliberately wrong, to measure whether the comparison would notice a
//! model that is slightly off.
//!
//! A mutant runs its engine on the scenario with the chosen parameters
//! scaled, exactly as if the user had typed the scaled numbers into the
//! scenario file: its initial velocities and its reported momenta go
//! through its own parameters. It is measured against the reference of the
//! unscaled scenario.

use models::{Engine, EngineError, Params, Scenario, Simulation};

/// A parameter of [`Params`] a mutant can scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Param {
    MT,
    MH,
    IT,
    IH,
    A,
    B,
}

impl Param {
    pub const ALL: [Param; 6] = [
        Param::MT,
        Param::MH,
        Param::IT,
        Param::IH,
        Param::A,
        Param::B,
    ];

    /// The scenario file's name of the parameter.
    pub fn name(&self) -> &'static str {
        match self {
            Param::MT => "m_t",
            Param::MH => "m_h",
            Param::IT => "i_t",
            Param::IH => "i_h",
            Param::A => "a",
            Param::B => "b",
        }
    }

    pub fn from_name(name: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The parameter's value in `p`.
    pub fn value(&self, p: &Params) -> f64 {
        let mut p = *p;
        *self.value_mut(&mut p)
    }

    /// Scales the parameter in `p` by `factor`.
    pub fn scale(&self, p: &mut Params, factor: f64) {
        *self.value_mut(p) *= factor;
    }

    fn value_mut<'a>(&self, p: &'a mut Params) -> &'a mut f64 {
        match self {
            Param::MT => &mut p.m_t,
            Param::MH => &mut p.m_h,
            Param::IT => &mut p.i_t,
            Param::IH => &mut p.i_h,
            Param::A => &mut p.a,
            Param::B => &mut p.b,
        }
    }
}

/// A parameter is written by its scenario file's name.
impl serde::Serialize for Param {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// An engine with scaled parameters.
pub struct Mutant {
    inner: Box<dyn Engine>,
    scales: Vec<(Param, f64)>,
    name: String,
}

impl Mutant {
    /// `inner` with each `(param, factor)` applied in turn; named
    /// `ENGINE+PARAM*FACTOR+…`, or `name` when given (to keep the user's
    /// spelling of the factors).
    pub fn new(inner: Box<dyn Engine>, scales: Vec<(Param, f64)>, name: Option<String>) -> Mutant {
        let name = name.unwrap_or_else(|| {
            let mut n = inner.name().to_string();
            for (p, f) in &scales {
                n.push_str(&format!("+{}*{f}", p.name()));
            }
            n
        });
        Mutant {
            inner,
            scales,
            name,
        }
    }

    /// The scenario's parameters with the mutant's factors applied.
    pub fn scaled(&self, params: &Params) -> Params {
        let mut p = *params;
        for (param, factor) in &self.scales {
            param.scale(&mut p, *factor);
        }
        p
    }
}

impl Engine for Mutant {
    fn name(&self) -> &str {
        &self.name
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let mut mutated = scenario.clone();
        mutated.params = self.scaled(&scenario.params);
        mutated.validate().map_err(|e| EngineError::Failed {
            engine: self.name.clone(),
            reason: format!("the scaled scenario is not valid: {e}"),
        })?;
        self.inner.start(&mutated)
    }

    fn model_params(&self, scenario: &Scenario) -> Params {
        self.scaled(&scenario.params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mutant_reports_momenta_through_its_own_parameters() {
        let s = models::builtin("sine").unwrap();
        let m = Mutant::new(Box::new(analytic::Rk4Engine), vec![(Param::IH, 1.02)], None);
        assert_eq!(m.name(), "analytic+i_h*1.02");
        let run = models::run(
            &m,
            &Scenario {
                duration: 0.1,
                ..s.clone()
            },
        )
        .unwrap();
        // At t = 0 the mutant starts from the scenario's momenta, through
        // its own map: the same J, other velocities.
        let first = &run.samples[0];
        assert!((first.momenta.j_lt - s.initial.j_lt).abs() < 1e-12);
        let truth = s.initial.state(&s.params);
        assert!((first.state.theta_dot - truth.theta_dot).abs() > 1e-6);
    }
}
