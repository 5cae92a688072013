//! The modelling choices that are not the paper's parameters ([`Settings`])
//! and the numbers derived from them, the parameters and dt ([`Layout`]):
//! plain arithmetic, no XML and no MuJoCo.
//!
//! Why each default is what it is, with the measurements behind it, is in
//! `docs/mujoco-model.md` (section *Settings*).

use models::Params;

use crate::error::MjcfError;

/// The modelling choices that are not the paper's parameters. The defaults
/// are the measured best (`docs/mujoco-model.md`); each is written into the
/// MJCF, so the file alone reproduces the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Wheel mass as a fraction of min(m_t, i_t/a²): 0.1 leaves the tail at
    /// least 90 % of m_t and 89 % of i_t after compensation.
    pub wheel_mass_fraction: f64,
    /// Wheel (sphere) radius as a fraction of a.
    pub wheel_radius_fraction: f64,
    /// Wheel inertia I_w (isotropic) as a fraction of M·r²: the added
    /// rolling mass I_w/r² relative to M.
    pub wheel_inertia_fraction: f64,
    /// Preload per unit wheel mass (m/s²): load = this × m_w (1000 N for
    /// the paper's parameters), far more than the friction ever needs
    /// (|f_t|/f_n ≤ 0.02 with μ = 1, measured); 1e3 to 1e5 give the same
    /// results, 1e6 sinks the wheel too deep (docs: *Wheel mass, load and
    /// start*).
    pub load_per_wheel_mass: f64,
    /// Contact friction coefficient μ (both tangent directions).
    pub friction: f64,
    /// The contact's solref time constant: 2 physics steps, MuJoCo's
    /// smallest safe value and dead-beat; MuJoCo's default 0.02 s leaves a
    /// slip floor of ~3e-3 in J whatever dt (docs: *The friction time
    /// constant*).
    pub timeconst: TimeConstant,
    /// The contact's solref damping ratio (dimensionless): 1, critical
    /// damping, MuJoCo's default.
    pub dampratio: f64,
    /// solimp of the contact, MuJoCo's five numbers (d0, d_width, width in
    /// m, midpoint, power): MuJoCo's default (docs: *Noslip*).
    pub solimp: [f64; 5],
    /// impratio (dimensionless): MuJoCo's default (docs: *Noslip*).
    pub impratio: f64,
    /// The friction cone: elliptic, friction in both tangent directions
    /// alike (MuJoCo's default is pyramidal).
    pub cone: Cone,
    /// Noslip iterations and tolerance (docs: *Noslip*).
    pub noslip_iterations: u32,
    pub noslip_tolerance: f64,
    /// Main solver tolerance and iteration cap.
    pub tolerance: f64,
    pub iterations: u32,
    /// MuJoCo's integrator, as written in the MJCF, one of [`INTEGRATORS`]:
    /// "Euler" (docs: *The integrator*).
    pub integrator: &'static str,
    /// Hinge servo gains, kv = kv_steps·I_φ/dt and kp = kp_steps·I_φ/dt²,
    /// with I_φ the hinge's effective inertia when x, y, θ are free,
    /// 1/I_φ = 1/i_t + 1/(i_h + m_h·b²·m_t/M) (the wheel's constraint only
    /// adds to it). Both gains are explicit under the Euler integrator;
    /// semi-implicit Euler on I·ë + kv·ė + kp·e = 0 is stable for
    /// kp_steps < 2·(2 − kv_steps), and 1, 0.5 give ω·dt ≤ 0.7 and damping
    /// ratio ≥ 0.7.
    pub kv_steps: f64,
    pub kp_steps: f64,
    /// MuJoCo steps per harness step: the physics step (the file's
    /// `timestep`) is dt/substeps, and solref and the servo gains follow
    /// it; the controller still runs once per harness step of dt. 4, so
    /// that MuJoCo and rapier (4 substeps) are compared at the same physics
    /// step. MuJoCo's error is first order in the physics step: on the
    /// heading run k = 3 from rest (10 s, dt = 1e-3) max |ΔJ_RW| 0.54,
    /// 0.27, 0.13, 0.067 at 1, 2, 4, 8 substeps (rapier 0.045), on `sine`
    /// 4.8e-4, 2.4e-4, 1.2e-4, 6.0e-5 (rapier 1.9e-4); shadow windows at 4:
    /// 3.5e-3 (rapier 4.0e-3) and 4.9e-3 on heading-k10 (rapier 5.8e-3).
    /// `cargo xtask measure mujoco-variants --substeps N`.
    pub substeps: u32,
    /// How the hinge command of one harness step is written to the servos
    /// over its substeps.
    pub command: SubstepCommand,
}

/// The integrators MuJoCo's MJCF names that this model can run under (the
/// `integrator` attribute of `<option>`).
pub const INTEGRATORS: [&str; 4] = ["Euler", "implicitfast", "RK4", "implicit"];

/// The contact's solref time constant, in physics steps (so that it
/// follows dt and the substeps) or in seconds (as MuJoCo's own default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeConstant {
    /// A multiple of the physics step dt/substeps.
    Steps(f64),
    /// Seconds, whatever the step.
    Seconds(f64),
}

/// MuJoCo's friction cone (`<option cone>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cone {
    Elliptic,
    Pyramidal,
}

impl Cone {
    /// The MJCF keyword.
    pub fn name(self) -> &'static str {
        match self {
            Cone::Elliptic => "elliptic",
            Cone::Pyramidal => "pyramidal",
        }
    }
}

/// The servos' ctrl over the substeps of one harness step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SubstepCommand {
    /// The command at the harness step's start, held over every substep.
    /// With gains scaled to the substep the hinge then lags a whole
    /// harness step: at 4 substeps max |ΔJ_RW| 4.7 on the k = 3 run and
    /// 0.21 in J_LT on `sine`, against 0.13 and 1.2e-4 interpolated.
    Hold,
    /// The command at each substep's start: α_c linear over the harness
    /// step, φ_c its integral (what [`models::HingeCommand`]'s rules
    /// integrate exactly).
    Interpolate,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            wheel_mass_fraction: 0.1,
            wheel_radius_fraction: 0.05,
            wheel_inertia_fraction: 1e-5,
            load_per_wheel_mass: 1e4,
            friction: 1.0,
            timeconst: TimeConstant::Steps(2.0),
            dampratio: 1.0,
            solimp: MUJOCO_SOLIMP,
            impratio: 1.0,
            cone: Cone::Elliptic,
            noslip_iterations: 30,
            noslip_tolerance: 1e-10,
            tolerance: 1e-12,
            iterations: 100,
            integrator: "Euler",
            kv_steps: 1.0,
            kp_steps: 0.5,
            substeps: 4,
            command: SubstepCommand::Interpolate,
        }
    }
}

/// MuJoCo's default solimp (d0, d_width, width in m, midpoint, power).
const MUJOCO_SOLIMP: [f64; 5] = [0.9, 0.95, 0.001, 0.5, 2.0];

impl Settings {
    /// These settings with MuJoCo's own defaults for every option the MJCF
    /// writes, as MuJoCo 3.17.0 compiles a file that leaves them out
    /// (`mj_defaultOption` and `mj_defaultSolRefImp`; the test
    /// `mujoco_defaults_are_what_mujoco_compiles_without_them` holds them to
    /// the library): solref 0.02 s and damping ratio 1, solimp 0.9 0.95
    /// 0.001 0.5 2, impratio 1, the pyramidal cone, no noslip pass (tolerance
    /// 1e-6), the Euler integrator, solver tolerance 1e-8 and 100
    /// iterations. What is not a MuJoCo option stays (the wheel, the
    /// servos, the substeps, the Newton solver, MuJoCo's default too) but
    /// the preload: under the soft default contact the wheel's depth grows
    /// with load/m_w, and 1e4 m/s² sinks it beyond half its radius (3e3 is
    /// the most carried, measured on `locked`), so it is 1e3 m/s² here,
    /// where |f_t|/f_n stays ≤ 0.2 with μ = 1 (docs: *Settings*).
    pub fn mujoco_defaults(self) -> Settings {
        Settings {
            load_per_wheel_mass: 1e3,
            timeconst: TimeConstant::Seconds(0.02),
            dampratio: 1.0,
            solimp: MUJOCO_SOLIMP,
            impratio: 1.0,
            cone: Cone::Pyramidal,
            noslip_iterations: 0,
            noslip_tolerance: 1e-6,
            tolerance: 1e-8,
            iterations: 100,
            integrator: "Euler",
            ..self
        }
    }
}

/// Stretch of the preload spring (m): the spring's rest position sits this
/// far below the ground, so that the load varies by only depth/stretch
/// (< 1e-3) as the wheel settles.
pub const SPRING_STRETCH: f64 = 1.0;

/// The derived numbers that go into the file (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    pub wheel_mass: f64,
    pub wheel_radius: f64,
    pub wheel_inertia: f64,
    /// The wheel's preload (N).
    pub load: f64,
    /// The preload spring on `wheel_z`: stiffness (N/m) and rest position
    /// (m), load/[`SPRING_STRETCH`] and −[`SPRING_STRETCH`].
    pub spring_stiffness: f64,
    pub spring_rest: f64,
    /// Tail body after compensation: mass, forward offset of its centre
    /// from T, inertia about its own centre (z).
    pub tail_mass: f64,
    pub tail_com: f64,
    pub tail_inertia: f64,
    pub kp: f64,
    pub kv: f64,
    /// The contact's solref time constant (s).
    pub timeconst: f64,
    /// MuJoCo's step (s): the harness step over the substeps.
    pub timestep: f64,
}

impl Layout {
    /// The numbers for `params` at the harness step `dt` (s) under `s`;
    /// refused when the wheel's compensation leaves the tail no positive
    /// mass or inertia.
    pub fn new(params: &Params, dt: f64, s: &Settings) -> Result<Layout, MjcfError> {
        if s.substeps == 0 {
            return Err(MjcfError::Infeasible(
                "substeps must be at least 1".to_string(),
            ));
        }
        let dt = dt / f64::from(s.substeps);
        let (m_t, i_t, a) = (params.m_t, params.i_t, params.a);
        let wheel_mass = s.wheel_mass_fraction * m_t.min(i_t / (a * a));
        let wheel_radius = s.wheel_radius_fraction * a;
        let wheel_inertia = s.wheel_inertia_fraction * params.total_mass() * wheel_radius.powi(2);
        let tail_mass = m_t - wheel_mass;
        let tail_com = a * wheel_mass / tail_mass;
        let tail_inertia =
            i_t - wheel_inertia - wheel_mass * a * a - tail_mass * tail_com * tail_com;
        if !(tail_mass > 0.0 && tail_inertia > 0.0) {
            return Err(MjcfError::Infeasible(format!(
                "tail mass {tail_mass} kg and inertia {tail_inertia} kg·m² must stay > 0 \
                 (wheel {wheel_mass} kg at a = {a} m)"
            )));
        }
        let i_head_free = params.i_h + params.m_h * params.b * params.b * m_t / params.total_mass();
        let i_hinge = 1.0 / (1.0 / i_t + 1.0 / i_head_free);
        let load = s.load_per_wheel_mass * wheel_mass;
        Ok(Layout {
            wheel_mass,
            wheel_radius,
            wheel_inertia,
            load,
            spring_stiffness: load / SPRING_STRETCH,
            spring_rest: -SPRING_STRETCH,
            tail_mass,
            tail_com,
            tail_inertia,
            kp: s.kp_steps * i_hinge / (dt * dt),
            kv: s.kv_steps * i_hinge / dt,
            timeconst: match s.timeconst {
                TimeConstant::Steps(n) => n * dt,
                TimeConstant::Seconds(t) => t,
            },
            timestep: dt,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Params {
        models::builtin("locked").expect("built-in").params
    }

    /// Tail + wheel must be the paper's tail: mass m_t, centre at T and
    /// inertia i_t about T.
    #[test]
    fn tail_and_wheel_together_are_the_papers_tail() {
        let p = paper();
        let l = Layout::new(&p, 1e-3, &Settings::default()).unwrap();
        let a = p.a;
        let mass = l.tail_mass + l.wheel_mass;
        let moment = l.tail_mass * l.tail_com - l.wheel_mass * a;
        let inertia = l.tail_inertia
            + l.tail_mass * l.tail_com * l.tail_com
            + l.wheel_inertia
            + l.wheel_mass * a * a;
        assert!((mass - p.m_t).abs() <= 1e-15 * p.m_t, "mass {mass}");
        assert!(moment.abs() <= 1e-15, "first moment {moment}");
        assert!(
            (inertia - p.i_t).abs() <= 1e-15 * p.i_t,
            "inertia {inertia}"
        );
    }

    #[test]
    fn gains_and_time_constant_scale_with_the_physics_step() {
        let p = paper();
        let s = Settings::default();
        let coarse = Layout::new(&p, 2e-3, &s).unwrap();
        let fine = Layout::new(&p, 1e-3, &s).unwrap();
        assert!((fine.kp / coarse.kp - 4.0).abs() < 1e-12);
        assert!((fine.kv / coarse.kv - 2.0).abs() < 1e-12);
        let h = 1e-3 / f64::from(s.substeps);
        assert_eq!(fine.timestep, h);
        assert_eq!(s.timeconst, TimeConstant::Steps(2.0));
        assert_eq!(fine.timeconst, 2.0 * h);
        let seconds = Settings {
            timeconst: TimeConstant::Seconds(0.02),
            ..s
        };
        assert_eq!(Layout::new(&p, 1e-3, &seconds).unwrap().timeconst, 0.02);
        let one = Settings { substeps: 1, ..s };
        let single = Layout::new(&p, 1e-3, &one).unwrap();
        let n = f64::from(s.substeps);
        assert!((fine.kp / single.kp - n * n).abs() < 1e-9);
        assert!(Layout::new(&p, 1e-3, &Settings { substeps: 0, ..s }).is_err());
        assert_eq!(fine.spring_stiffness, fine.load);
        assert_eq!(fine.spring_rest, -SPRING_STRETCH);
    }

    #[test]
    fn a_wheel_as_heavy_as_the_tail_is_refused() {
        let s = Settings {
            wheel_mass_fraction: 1.0,
            ..Default::default()
        };
        let err = Layout::new(&paper(), 1e-3, &s).unwrap_err();
        assert!(matches!(err, MjcfError::Infeasible(_)), "{err:?}");
    }
}
