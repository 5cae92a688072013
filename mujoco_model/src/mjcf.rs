//! The landfish's MJCF, generated from a scenario's parameters, initial state
//! and dt.
//!
//! # The model
//! Frames and units: world z up, ground plane z = 0, SI units, radians.
//! - `tail`: a body whose origin is T, at height r (the wheel radius,
//!   [`Layout::wheel_radius`]),
//!   with the joints `x` (slide along world x), `y` (slide along world y)
//!   and `theta` (hinge about z through T), in that order, so the slides
//!   move T in world axes and θ is the tail's heading (as in
//!   [`models::State`]).
//! - `head`: a child body with the hinge `phi` about z through T and its
//!   centre of mass at distance b along its own x axis.
//! - `wheel`: a child body of the tail at (−a, 0, 0) in the tail frame with a
//!   vertical slide `wheel_z` and a spin hinge `wheel_spin` about the tail's
//!   lateral (y) axis, carrying a sphere that touches the ground. An
//!   explicit contact `<pair>` (condim 3) between the sphere and the plane is
//!   the only collision in the model: the sphere rolls forward on its spin
//!   hinge but its friction forbids sideways sliding, which is the paper's
//!   constraint (2). The normal load is a preloaded spring on `wheel_z`
//!   (gravity is off: the system is planar and nothing else is vertical).
//! - Actuators: `phi_servo` (position servo, ctrl = φ commanded) and
//!   `alpha_servo` (velocity servo on the same hinge, ctrl = α commanded).
//! - Keyframe `initial`: the scenario's t = 0 state, the wheel rolling at
//!   the matching spin and sitting at its loaded equilibrium depth, and ctrl
//!   holding the commanded φ0, α0.
//!
//! # Masses: the paper's, exactly
//! The wheel body (mass m_w, isotropic inertia I_w, centre on the spin axis)
//! would add m_w at (−a, 0) and I_w to the planar mass matrix. The tail body
//! is given mass m_t − m_w, its centre moved forward by d = a·m_w/(m_t − m_w)
//! and inertia i_t − I_w − m_w·a² − (m_t − m_w)·d², so that tail + wheel
//! have exactly mass m_t, centre T and inertia i_t about T. The wheel's
//! vertical slide is orthogonal to the planar joints and its spin axis
//! passes through its centre, so neither adds a planar coupling; the only
//! change to the paper's dynamics is the rolling inertia I_w/r² added along
//! the forward direction, kept at 1e-5·M (relative 1e-5).
//!
//! # What sets the ~3e-3 floor, and the settings that lower it
//! Measured on `locked` (20 s, dt = 1e-3) with the official Python binding
//! 3.17.0 and this crate's tests:
//! 1. **The friction rows' velocity stabilisation, solref.** MuJoCo enforces
//!    a contact's friction at the acceleration level, J·q̈ = a_ref with
//!    a_ref = −b·J·q̇ and b = 2/(d_max·timeconst) (friction rows of an
//!    elliptic cone have no position residual), with no J̇·q̇ term (MuJoCo
//!    documentation, Computation: constraint solver, primal problem). Here J̇·q̇ is never small: the wheel's lateral direction turns
//!    with the tail at θ̇, so the lateral "drift" acceleration is about
//!    v·θ̇ (m/s²). The friction then holds a steady lateral slip ≈ v·θ̇/b, a
//!    continuous-time error proportional to timeconst that no dt and no
//!    noslip iteration count removes (the noslip pass targets the same
//!    a_ref). With the default timeconst 0.02 s this gives |ΔJ_LT| ≈ 3e-3
//!    (3.14e-3 at dt = 1e-3, 3.19e-3 at dt = 5e-4: the floor);
//!    |ΔJ| and the slip scale with timeconst (0.01: 1.5e-3, 0.004: 5e-4,
//!    0.002: 2.2e-4). The smallest useful timeconst is 2·dt: MuJoCo's
//!    `refsafe` clamps below it, and at 2·dt the correction b·dt ≈ 1 is
//!    already dead-beat, removing each step's drift in the next step. So
//!    solref = "2·dt 1" here: the slip becomes O(dt) and the whole error
//!    first order in dt (locked: 2.15e-4, 1.11e-4, 5.96e-5 at dt = 1e-3,
//!    5e-4, 2.5e-4). What is left at 2·dt is MuJoCo's first-order Euler
//!    step, not slip: a 1.5× faster correction (refsafe off) cut the slip
//!    by 1.5 and left |ΔJ| unchanged. The test
//!    `the_floor_is_set_by_the_friction_timeconst_not_by_dt` keeps this.
//! 2. **The soft-constraint leak: noslip.** Without noslip a fraction
//!    R/(A+R) of the unconstrained lateral acceleration leaks into slip,
//!    with R = (1 − d)/d·A_normal/impratio. A_normal ≈ 1/m_w is the
//!    wheel's, far larger than the lateral A ≈ 1/M, so a light wheel makes
//!    the friction soft (locked, m_w = 0.1 kg: |ΔJ_LT| 2.8e-4 without
//!    noslip, 2.2e-4 with). The noslip pass solves the friction rows again
//!    without R and removes the leak; 30 iterations converge (more change nothing,
//!    as the issue found). With noslip on, impratio 1e4 and solimp
//!    d = 0.99–0.999 give the same numbers as MuJoCo's defaults at
//!    timeconst 2·dt, so both stay at their defaults: impratio 1e4 even
//!    destabilised the wheel's normal direction at timeconst 0.02 s
//!    (the wheel bounced off the ground at dt = 1e-3).
//! 3. **Wheel mass and load: the start, the depth and the cone.** The
//!    contact's solref acts on accelerations, so the depth at which the
//!    wheel carries its load grows like (load/m_w)·timeconst². A wheel
//!    started exactly at contact (distance 0, not yet an active
//!    constraint) falls freely for one step, to load·dt²/m_w, and lands
//!    with an impact whose friction impulse kicks the whole system: with
//!    load/m_w = 1e5 m/s² (1000 N on 0.01 kg, or 1e4 N on 0.1 kg) J was off
//!    by O(1), as the issue saw with its 1e-5 kg wheel (1e8 m/s²). The
//!    keyframe therefore starts the wheel at its loaded equilibrium depth
//!    (found with mj_forward, [`crate::engine`]) and already rolling. From
//!    there m_w from 1e-3 to 0.1 kg and load/m_w from 1e3 to 1e5 m/s² left
//!    |ΔJ| on locked and sine unchanged to 1e-6; at 1e6 m/s² and more the
//!    wheel sinks beyond half its radius (refused), and at m_w = 1e-5 kg
//!    with 0.1 N the cone binds on sine (it needs 0.5 N sideways) and J is
//!    off by O(1). The defaults, m_w = 0.1·min(m_t, i_t/a²) and load =
//!    1e4 m/s² × m_w (1000 N here, |f_t|/f_n ≤ 0.02), sit well inside.
//! 4. **Wheel spin inertia** only adds the rolling mass I_w/r²; 1e-9 to 1e-7
//!    kg·m² (r = 0.05 m) changed |ΔJ_LT| by < 2e-5.
//! 5. **The integrator: Euler, not implicitfast.** implicitfast (and
//!    implicit) integrate the actuators' velocity gain implicitly,
//!    q̇' = q̇ + dt·(M − dt·D)⁻¹·f, *after* the constraint solve computed the
//!    contact force for M alone; with a stiff hinge servo (kv·dt comparable
//!    to the inertia) the velocity update no longer satisfies the friction
//!    constraint and the wheel slips in step with the gait. On `sine`
//!    (5 s) the slip was 4.7e-4 m/s with kv = 632, 1.5e-3 with kv = 2000,
//!    and 9.1e-5 under Euler whatever the gains; with a servo stiff enough
//!    to track to ~1e-5 rad that is |Δθ| 2e-3 against 2e-4. RK4 is no
//!    better: the O(dt) slip of note 1 stays, and ctrl is held through the
//!    four stages, so the servo lags by ~dt·α (locked |ΔJ_LT| 3.2e-4, sine
//!    3.4e-2 with hinge error 5e-4, against Euler's 2.2e-4, 4.8e-4, 1.8e-6).

use std::fmt::Write as _;

use models::{Params, Scenario};

/// Why no model could be made: one line naming the cause.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjcfError {
    /// The parameters leave no positive mass or inertia for the tail once
    /// the wheel's share is taken out.
    #[error("cannot compensate the wheel: {0}")]
    Infeasible(String),
    /// The wheel's contact cannot carry its preload at a sane depth.
    #[error("the wheel cannot rest on the ground: {0}")]
    Contact(String),
    /// MuJoCo rejected the generated model.
    #[error("MuJoCo does not load the generated MJCF: {0}")]
    Load(String),
}

/// The modelling choices that are not the paper's parameters. The defaults
/// are the measured best (see the module notes); each is written into the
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
    /// results, 1e6 sinks the wheel too deep (note 3).
    pub load_per_wheel_mass: f64,
    /// Contact friction coefficient μ (both tangent directions).
    pub friction: f64,
    /// solref time constant as a multiple of dt (note 1): 2 is MuJoCo's
    /// smallest safe value and dead-beat.
    pub timeconst_steps: f64,
    /// solimp (d0, d_width, width) of the contact: MuJoCo's default (note 2).
    pub solimp: [f64; 3],
    /// impratio: MuJoCo's default (note 2).
    pub impratio: f64,
    /// Noslip iterations and tolerance (note 2).
    pub noslip_iterations: u32,
    pub noslip_tolerance: f64,
    /// Main solver tolerance and iteration cap.
    pub tolerance: f64,
    pub iterations: u32,
    /// MuJoCo's integrator, as written in the MJCF: "Euler" (note 5).
    pub integrator: &'static str,
    /// Hinge servo gains, kv = kv_steps·I_φ/dt and kp = kp_steps·I_φ/dt²,
    /// with I_φ the hinge's effective inertia when x, y, θ are free,
    /// 1/I_φ = 1/i_t + 1/(i_h + m_h·b²·m_t/M) (the wheel's constraint only
    /// adds to it). Both gains are explicit under the Euler integrator
    /// (note 5); semi-implicit Euler on I·ë + kv·ė + kp·e = 0 is stable
    /// for kp_steps < 2·(2 − kv_steps), and 1, 0.5 give ω·dt ≤ 0.7 and
    /// damping ratio ≥ 0.7.
    pub kv_steps: f64,
    pub kp_steps: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            wheel_mass_fraction: 0.1,
            wheel_radius_fraction: 0.05,
            wheel_inertia_fraction: 1e-5,
            load_per_wheel_mass: 1e4,
            friction: 1.0,
            timeconst_steps: 2.0,
            solimp: [0.9, 0.95, 0.001],
            impratio: 1.0,
            noslip_iterations: 30,
            noslip_tolerance: 1e-10,
            tolerance: 1e-12,
            iterations: 100,
            integrator: "Euler",
            kv_steps: 1.0,
            kp_steps: 0.5,
        }
    }
}

/// The derived numbers that go into the file (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    pub wheel_mass: f64,
    pub wheel_radius: f64,
    pub wheel_inertia: f64,
    pub load: f64,
    /// Tail body after compensation: mass, forward offset of its centre
    /// from T, inertia about its own centre (z).
    pub tail_mass: f64,
    pub tail_com: f64,
    pub tail_inertia: f64,
    pub kp: f64,
    pub kv: f64,
    pub timeconst: f64,
}

impl Layout {
    pub fn new(params: &Params, dt: f64, s: &Settings) -> Result<Layout, MjcfError> {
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
        Ok(Layout {
            wheel_mass,
            wheel_radius,
            wheel_inertia,
            load: s.load_per_wheel_mass * wheel_mass,
            tail_mass,
            tail_com,
            tail_inertia,
            kp: s.kp_steps * i_hinge / (dt * dt),
            kv: s.kv_steps * i_hinge / dt,
            timeconst: s.timeconst_steps * dt,
        })
    }
}

/// The keyframe's values: qpos (x, y, θ, φ, wheel_z, wheel_spin), qvel
/// (ẋ, ẏ, θ̇, α, wheel_z rate, spin rate), ctrl (φ, α commanded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keyframe {
    pub qpos: [f64; 6],
    pub qvel: [f64; 6],
    pub ctrl: [f64; 2],
}

/// Names shared by the generator and the engine.
pub mod names {
    pub const JOINTS: [&str; 4] = ["x", "y", "theta", "phi"];
    pub const WHEEL_Z: &str = "wheel_z";
    pub const KEYFRAME: &str = "initial";
}

/// Stretch of the preload spring (m): the spring's rest position sits this
/// far below the ground, so that the load varies by only depth/stretch
/// (< 1e-3) as the wheel settles.
const SPRING_STRETCH: f64 = 1.0;

/// The keyframe for a scenario with the wheel at depth `wheel_z` (m, ≤ 0).
pub fn keyframe(scenario: &Scenario, layout: &Layout, wheel_z: f64) -> Keyframe {
    let s = scenario.initial.state(&scenario.params);
    // Rolling without slip: the spin rate about +y that gives the contact
    // point zero forward velocity, ω = v/r, with v the forward speed of
    // the wheel's centre (equal to T's, both on the tail's axis).
    let spin = s.forward_speed() / layout.wheel_radius;
    Keyframe {
        qpos: [s.x, s.y, s.theta, s.phi, wheel_z, 0.0],
        qvel: [s.x_dot, s.y_dot, s.theta_dot, s.alpha, 0.0, spin],
        ctrl: [s.phi, s.alpha],
    }
}

/// The MJCF text. Every number is written with Rust's shortest round-trip
/// formatting, so MuJoCo reads back exactly the f64 computed here and the
/// same input always gives the same bytes.
pub fn generate(
    scenario: &Scenario,
    settings: &Settings,
    layout: &Layout,
    key: &Keyframe,
) -> String {
    let p = &scenario.params;
    let l = layout;
    let s = settings;
    let n = |v: f64| format!("{v:?}");
    let list = |v: &[f64]| v.iter().map(|x| n(*x)).collect::<Vec<_>>().join(" ");
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, "<!-- landfish, scenario `{}`: generated by mujoco_model (landfish); the settings are explained in mujoco_model/src/mjcf.rs -->", xml_escape(&scenario.name));
    let _ = writeln!(w, "<mujoco model=\"landfish\">");
    let _ = writeln!(
        w,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>"
    );
    let _ = writeln!(
        w,
        "  <option timestep=\"{}\" integrator=\"{}\" cone=\"elliptic\" impratio=\"{}\" \
         noslip_iterations=\"{}\" noslip_tolerance=\"{}\" solver=\"Newton\" tolerance=\"{}\" \
         iterations=\"{}\" gravity=\"0 0 0\"/>",
        n(scenario.dt),
        s.integrator,
        n(s.impratio),
        s.noslip_iterations,
        n(s.noslip_tolerance),
        n(s.tolerance),
        s.iterations
    );
    let _ = writeln!(
        w,
        "  <visual><global offwidth=\"1280\" offheight=\"720\"/></visual>"
    );
    let _ = writeln!(w, "  <worldbody>");
    let _ = writeln!(
        w,
        "    <light pos=\"0 0 10\" dir=\"0 0 -1\" directional=\"true\"/>"
    );
    // Geoms carry no mass (explicit inertials) and collide with nothing;
    // the one contact is the <pair> below.
    let _ = writeln!(w, "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.8 0.8 1\"/>");
    let _ = writeln!(
        w,
        "    <body name=\"tail\" pos=\"0 0 {}\">",
        n(l.wheel_radius)
    );
    let _ = writeln!(w, "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>");
    let _ = writeln!(w, "      <joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>");
    let _ = writeln!(
        w,
        "      <joint name=\"theta\" type=\"hinge\" axis=\"0 0 1\"/>"
    );
    let ti = n(l.tail_inertia);
    let _ = writeln!(
        w,
        "      <inertial pos=\"{} 0 0\" mass=\"{}\" diaginertia=\"{ti} {ti} {ti}\"/>",
        n(l.tail_com),
        n(l.tail_mass)
    );
    let _ = writeln!(
        w,
        "      <geom name=\"tail\" type=\"capsule\" fromto=\"{} 0 0 0 0 0\" size=\"{}\" contype=\"0\" conaffinity=\"0\" rgba=\"0.2 0.4 0.8 1\"/>",
        n(-p.a),
        n(0.5 * l.wheel_radius)
    );
    let _ = writeln!(w, "      <body name=\"head\">");
    let _ = writeln!(
        w,
        "        <joint name=\"phi\" type=\"hinge\" axis=\"0 0 1\"/>"
    );
    let hi = n(p.i_h);
    let _ = writeln!(
        w,
        "        <inertial pos=\"{} 0 0\" mass=\"{}\" diaginertia=\"{hi} {hi} {hi}\"/>",
        n(p.b),
        n(p.m_h)
    );
    let _ = writeln!(
        w,
        "        <geom name=\"head\" type=\"capsule\" fromto=\"0 0 0 {} 0 0\" size=\"{}\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.4 0.2 1\"/>",
        n(p.b),
        n(0.5 * l.wheel_radius)
    );
    let _ = writeln!(w, "      </body>");
    let _ = writeln!(w, "      <body name=\"wheel\" pos=\"{} 0 0\">", n(-p.a));
    let _ = writeln!(
        w,
        "        <joint name=\"wheel_z\" type=\"slide\" axis=\"0 0 1\" stiffness=\"{}\" springref=\"{}\"/>",
        n(l.load / SPRING_STRETCH),
        n(-SPRING_STRETCH)
    );
    let _ = writeln!(
        w,
        "        <joint name=\"wheel_spin\" type=\"hinge\" axis=\"0 1 0\"/>"
    );
    let wi = n(l.wheel_inertia);
    let _ = writeln!(
        w,
        "        <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{wi} {wi} {wi}\"/>",
        n(l.wheel_mass)
    );
    let _ = writeln!(
        w,
        "        <geom name=\"wheel\" type=\"sphere\" size=\"{}\" contype=\"0\" conaffinity=\"0\" rgba=\"0.1 0.1 0.1 1\"/>",
        n(l.wheel_radius)
    );
    let _ = writeln!(w, "      </body>");
    let _ = writeln!(w, "    </body>");
    let _ = writeln!(w, "  </worldbody>");
    let _ = writeln!(w, "  <contact>");
    let _ = writeln!(
        w,
        "    <pair name=\"wheel_ground\" geom1=\"wheel\" geom2=\"ground\" condim=\"3\" friction=\"{mu} {mu} 0 0 0\" solref=\"{} 1\" solimp=\"{}\"/>",
        n(l.timeconst),
        list(&s.solimp),
        mu = n(s.friction)
    );
    let _ = writeln!(w, "  </contact>");
    let _ = writeln!(w, "  <actuator>");
    let _ = writeln!(
        w,
        "    <position name=\"phi_servo\" joint=\"phi\" kp=\"{}\"/>",
        n(l.kp)
    );
    let _ = writeln!(
        w,
        "    <velocity name=\"alpha_servo\" joint=\"phi\" kv=\"{}\"/>",
        n(l.kv)
    );
    let _ = writeln!(w, "  </actuator>");
    let _ = writeln!(w, "  <keyframe>");
    let _ = writeln!(
        w,
        "    <key name=\"{}\" time=\"0\" qpos=\"{}\" qvel=\"{}\" ctrl=\"{}\"/>",
        names::KEYFRAME,
        list(&key.qpos),
        list(&key.qvel),
        list(&key.ctrl)
    );
    let _ = writeln!(w, "  </keyframe>");
    let _ = writeln!(w, "</mujoco>");
    x
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace("--", "- -")
}

/// The scenario's MJCF with the default [`Settings`]: what
/// `landfish export-mjcf` writes. Needs the MuJoCo library, which finds the
/// wheel's loaded equilibrium depth for the keyframe.
pub fn export_mjcf(scenario: &Scenario) -> Result<String, MjcfError> {
    crate::engine::build(scenario, &Settings::default()).map(|built| built.mjcf)
}
