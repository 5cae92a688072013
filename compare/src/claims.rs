//! The paper's qualitative claims (Sections 4–6), each a check over runs of
//! one engine, with the numbers it measured and whether the claim holds.
//!
//! A claim that fails is a finding, not a bug of the check: the thresholds
//! below say what the words of the paper mean as numbers, and are the same
//! for every engine.

use std::collections::BTreeMap;

use models::{Scenario, Trajectory};

use crate::series::{correlation, max_abs_in, window};
use crate::torque::SERVO_SETTLING;
use models::Settle;

/// "θ̇ → 0": the final |θ̇| is below this fraction of its largest value.
pub const THETA_DOT_DECAY: f64 = 1e-3;
/// "V does not increase": its largest rise between samples where c1·J_LT > 0
/// may reach this fraction of its peak. Measured on every engine: no rise
/// at all (the largest change is a fall, −2.8e-16 of the peak on `locked`);
/// 1e-6 leaves room for rounding only.
pub const LYAPUNOV_RISE: f64 = 1e-6;
/// "V̇ agrees with eq. (12)": the largest difference between V̇ measured by
/// central differences over the samples and eq. (12) on the same samples,
/// relative to max |V̇|. Measured: 2.2e-6 on the reference (the central
/// difference over 0.01 s), 6.5e-5–2.5e-4 on rapier, 9.4e-5–4.3e-4 on
/// MuJoCo at dt = 1e-3; 1e-2 is ten times dt/(1 s), a first-order engine's
/// relative defect at that step.
pub const LYAPUNOV_RATE: f64 = 1e-2;
/// "θ oscillates opposite φ": the correlation of θ̇ with φ̇ is below this.
pub const ANTI_PHASE: f64 = -0.5;
/// "J_LT approaches a constant": over the second half of the settled
/// stretch it varies by less than this fraction of its final magnitude.
pub const STEADY: f64 = 0.01;
/// "J_RW oscillates with constant magnitude": its peak over the first and
/// the second half of the settled stretch differ by less than this fraction.
pub const STEADY_AMPLITUDE: f64 = 0.1;
/// How long the heading runs are for the claims (s). Once settled, the head
/// keeps turning slowly (φ̇ ≈ −0.03 to −0.1 rad/s on the reference), so
/// J_RW's oscillation has a period of one to several minutes: the figures'
/// 40 s show less than one period.
pub const HEADING_CLAIM_DURATION: f64 = 240.0;
/// "φ̇ → 0" for the two-step controller: the final |α| below this (rad/s).
pub const ALPHA_AT_REST: f64 = 0.02;

/// The runs the claims are judged on: built-ins, with the locked head run
/// for 120 s since its heading settles only after about 100 s (θ̇ ≈ 1e-6
/// rad/s at t = 100 s on the reference; still 0.18 rad/s at the figure's
/// 20 s), and the heading runs for [`HEADING_CLAIM_DURATION`].
pub fn claim_runs() -> Vec<(&'static str, Scenario)> {
    let mut locked_long = models::builtin("locked").expect("built-in");
    locked_long.duration = 120.0;
    locked_long.name = "locked-120s".to_string();
    let mut c1_negative_long = models::builtin("locked-c1-negative").expect("built-in");
    c1_negative_long.duration = 120.0;
    c1_negative_long.name = "locked-c1-negative-120s".to_string();
    let mut runs = vec![
        ("locked-120s", locked_long),
        ("locked-c1-negative-120s", c1_negative_long),
    ];
    for name in ["locked-c1-negative", "sine", "two-step", "two-step-20s"] {
        runs.push((name, models::builtin(name).expect("built-in")));
    }
    for (key, name) in [
        ("heading-k5-240s", "heading-k5"),
        ("heading-k10-240s", "heading-k10"),
    ] {
        let mut scenario = models::builtin(name).expect("built-in");
        scenario.duration = HEADING_CLAIM_DURATION;
        scenario.name = key.to_string();
        runs.push((key, scenario));
    }
    runs
}

/// One claim's verdict on one engine.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Verdict {
    pub id: &'static str,
    pub section: &'static str,
    pub claim: &'static str,
    pub holds: bool,
    /// The measured numbers the verdict rests on.
    pub evidence: String,
}

type Runs = BTreeMap<String, (Scenario, Trajectory)>;
/// A claim's check: `None` when a run it needs is missing, else whether it
/// holds and the measured evidence.
type Check = fn(&Runs) -> Option<(bool, String)>;

/// Every claim judged on one engine's runs of [`claim_runs`]. A claim whose
/// runs are missing (the engine failed them) is reported as not holding.
pub fn judge(runs: &Runs) -> Vec<Verdict> {
    let claims: [(&str, &str, &str, Check); 14] = [
        ("j_lt-sign-c1", "4", "With a locked head J_LT ends with the sign of c1", j_lt_takes_sign_of_c1),
        ("theta-dot-decays", "4", "With a locked head θ̇ → 0: the heading becomes constant", theta_dot_decays),
        ("lyapunov-non-increasing", "4, eq. 11", "With a locked head V = (J_RW + c2/M·J_LT)² does not increase where c1·J_LT > 0", lyapunov_non_increasing),
        ("lyapunov-to-zero", "4, eq. 10", "With a locked head V → 0: the momenta reach the equilibrium J_RW = −c2/M·J_LT", lyapunov_to_zero),
        ("lyapunov-rate", "4, eq. 12", "With a locked head V̇ = −2c1/M·J_LT·θ̇·(J_RW + c2/M·J_LT) on the engine's own state", lyapunov_rate),
        ("locked-turns-round", "5, Figs 3–4", "`locked` starts moving backward and ends moving forward", locked_turns_round),
        ("c1-negative-backward", "4", "With c1 < 0 the landfish ends moving backward", c1_negative_ends_backward),
        ("sine-anti-phase", "5, Fig 5", "Under the sine gait θ oscillates opposite φ", sine_anti_phase),
        ("sine-momenta-grow", "5, Fig 6", "Under the sine gait both momenta grow in magnitude", sine_momenta_grow),
        ("heading-converges", "6, Figs 7–8", "Heading control drives θ to θ_d, J_LT to a constant, J_RW to an oscillation of constant magnitude", heading_converges),
        ("k10-sooner", "6, Fig 9", "k = 10 settles sooner than k = 5", k10_settles_sooner),
        ("k10-larger-momenta", "6, Fig 9", "k = 10 ends with larger momenta than k = 5", k10_larger_momenta),
        ("two-step-rest", "6, Fig 10", "Two-step control, switching once settled, reaches θ_d = 0 with φ̇ → 0", |r| two_step_rests(r, "two-step")),
        ("two-step-20s-rest", "6, Fig 10", "Two-step control, switching at a fixed 20 s, reaches θ_d = 0 with φ̇ → 0", |r| two_step_rests(r, "two-step-20s")),
    ];
    claims
        .into_iter()
        .map(|(id, section, claim, check)| {
            let (holds, evidence) =
                check(runs).unwrap_or((false, "a run it needs did not finish".to_string()));
            Verdict {
                id,
                section,
                claim,
                holds,
                evidence,
            }
        })
        .collect()
}

fn run<'a>(runs: &'a Runs, name: &str) -> Option<(&'a Scenario, &'a Trajectory)> {
    runs.get(name).map(|(s, t)| (s, t))
}

/// Forward speed v = ẋ cos θ + ẏ sin θ of the final and first samples.
fn first_and_last_speed(t: &Trajectory) -> (f64, f64) {
    (
        t.samples[0].state.forward_speed(),
        t.last().state.forward_speed(),
    )
}

fn j_lt_takes_sign_of_c1(runs: &Runs) -> Option<(bool, String)> {
    let mut holds = true;
    let mut evidence = Vec::new();
    for name in ["locked-120s", "locked-c1-negative"] {
        let (s, t) = run(runs, name)?;
        let c1 = s.params.c1(s.initial.phi);
        let j_lt = t.last().momenta.j_lt;
        holds &= c1 * j_lt > 0.0;
        evidence.push(format!(
            "{name}: c1 = {c1:.3}, J_LT0 = {:.3}, final J_LT = {j_lt:.4}",
            s.initial.j_lt
        ));
    }
    Some((holds, evidence.join("; ")))
}

fn theta_dot_decays(runs: &Runs) -> Option<(bool, String)> {
    let (_, t) = run(runs, "locked-120s")?;
    let peak = max_abs_in(t, 0.0, f64::INFINITY, |s| s.state.theta_dot);
    let last = t.last().state.theta_dot.abs();
    Some((
        last < THETA_DOT_DECAY * peak,
        format!(
            "max |θ̇| = {peak:.3e}, |θ̇| at {:.0} s = {last:.3e} rad/s",
            t.last().state.t
        ),
    ))
}

/// V of eq. (11) and V̇ of eq. (12) at each sample of a locked-head run.
fn lyapunov_series(s: &Scenario, t: &Trajectory) -> Vec<(f64, f64, f64, f64)> {
    let p = &s.params;
    let (c1, c2, m) = (p.c1(s.initial.phi), p.c2(s.initial.phi), p.total_mass());
    t.samples
        .iter()
        .map(|x| {
            let (j_lt, j_rw) = (x.momenta.j_lt, x.momenta.j_rw);
            let v = p.lyapunov(x.momenta, s.initial.phi);
            let v_dot = -2.0 * c1 / m * j_lt * x.state.theta_dot * (j_rw + c2 / m * j_lt);
            (x.state.t, v, v_dot, c1 * j_lt)
        })
        .collect()
}

/// The locked-head runs the Lyapunov claims are judged on: both signs of
/// c1, each 120 s (at 60 s locked-c1-negative's V is still 8e-5 of its
/// peak on every engine).
const LOCKED_RUNS: [&str; 2] = ["locked-120s", "locked-c1-negative-120s"];

/// A Lyapunov check on every locked-head run: `check` gets the run's name,
/// scenario and its series of (t, V, V̇ of eq. 12, c1·J_LT) and says whether
/// the claim holds there and what it measured.
fn on_locked_runs(
    runs: &Runs,
    check: impl Fn(&str, &Scenario, &[(f64, f64, f64, f64)]) -> (bool, String),
) -> Option<(bool, String)> {
    let mut holds = true;
    let mut evidence = Vec::new();
    for name in LOCKED_RUNS {
        let (s, t) = run(runs, name)?;
        let (ok, text) = check(name, s, &lyapunov_series(s, t));
        holds &= ok;
        evidence.push(text);
    }
    Some((holds, evidence.join("; ")))
}

/// The largest V over a series.
fn peak_v(series: &[(f64, f64, f64, f64)]) -> f64 {
    series.iter().map(|x| x.1).fold(0.0, f64::max)
}

fn lyapunov_non_increasing(runs: &Runs) -> Option<(bool, String)> {
    on_locked_runs(runs, |name, _, series| {
        let peak = peak_v(series);
        // The largest rise of V between consecutive samples where
        // c1·J_LT > 0 at both, relative to V's peak.
        let rise = series
            .windows(2)
            .filter(|w| w[0].3 > 0.0 && w[1].3 > 0.0)
            .map(|w| (w[1].1 - w[0].1) / peak)
            .fold(f64::MIN, f64::max);
        (
            rise <= LYAPUNOV_RISE,
            format!(
                "{name}: largest rise of V where c1·J_LT > 0 = {rise:.2e} of its peak {peak:.3e}"
            ),
        )
    })
}

fn lyapunov_to_zero(runs: &Runs) -> Option<(bool, String)> {
    on_locked_runs(runs, |name, s, series| {
        let peak = peak_v(series);
        let last = series.last().map_or(f64::NAN, |x| x.1);
        (
            last <= THETA_DOT_DECAY * THETA_DOT_DECAY * peak,
            format!(
                "{name}: V = {last:.2e} at {:.0} s, {:.2e} of its peak",
                s.duration,
                last / peak
            ),
        )
    })
}

fn lyapunov_rate(runs: &Runs) -> Option<(bool, String)> {
    on_locked_runs(runs, |name, _, series| {
        let scale = series.iter().map(|x| x.2.abs()).fold(0.0, f64::max);
        // V̇ measured by central differences of V between samples, against
        // eq. (12) at the middle sample; outside the servos' settling after
        // the start, as the torque check is. A servo without torque
        // feed-forward starts from zero torque where a locked head needs
        // its full torque at once, so the head moves a little in the first
        // steps and the momenta jump by an amount of order dt (rapier-impulse
        // on locked-c1-negative: 8.3e-5 in J_RW at dt = 1e-3, 4.3e-5 at
        // 5e-4, 2.1e-5 at 2.5e-4): a first-order step error, which the
        // model-error check sees converge, but one made within a step, so
        // a difference quotient across it reads it as a rate. The settling's
        // largest difference is reported apart, never dropped.
        let differences = |settling: bool| {
            series
                .windows(3)
                .filter(|w| (w[0].0 < SERVO_SETTLING) == settling)
                .map(|w| {
                    let measured = (w[2].1 - w[0].1) / (w[2].0 - w[0].0);
                    (measured - w[1].2).abs() / scale
                })
                .fold(0.0, f64::max)
        };
        let (worst, settling) = (differences(false), differences(true));
        (
            worst <= LYAPUNOV_RATE,
            format!(
                "{name}: max |V̇ measured − eq. (12)| = {worst:.2e} of max |V̇| {scale:.3e} ({settling:.2e} within the servos' settling, the first {SERVO_SETTLING} s)"
            ),
        )
    })
}

fn locked_turns_round(runs: &Runs) -> Option<(bool, String)> {
    let (_, t) = run(runs, "locked-120s")?;
    let (v0, v1) = first_and_last_speed(t);
    Some((
        v0 < 0.0 && v1 > 0.0,
        format!("forward speed {v0:.4} m/s at t = 0, {v1:.4} m/s at the end"),
    ))
}

fn c1_negative_ends_backward(runs: &Runs) -> Option<(bool, String)> {
    let (s, t) = run(runs, "locked-c1-negative")?;
    let c1 = s.params.c1(s.initial.phi);
    let (v0, v1) = first_and_last_speed(t);
    let j_lt = t.last().momenta.j_lt;
    Some((
        c1 < 0.0 && v1 < 0.0 && j_lt < 0.0,
        format!("c1 = {c1:.3}; forward speed {v0:.4} → {v1:.4} m/s; final J_LT = {j_lt:.4}"),
    ))
}

fn sine_anti_phase(runs: &Runs) -> Option<(bool, String)> {
    let (_, t) = run(runs, "sine")?;
    let r = correlation(t, |s| s.state.theta_dot, |s| s.state.alpha);
    Some((r < ANTI_PHASE, format!("correlation of θ̇ with φ̇ = {r:.3}")))
}

fn sine_momenta_grow(runs: &Runs) -> Option<(bool, String)> {
    let (s, t) = run(runs, "sine")?;
    let quarter = s.duration / 4.0;
    let first = |f: fn(&models::Sample) -> f64| max_abs_in(t, 0.0, quarter, f);
    let last = |f: fn(&models::Sample) -> f64| max_abs_in(t, s.duration - quarter, s.duration, f);
    let (lt0, lt1) = (first(|s| s.momenta.j_lt), last(|s| s.momenta.j_lt));
    let (rw0, rw1) = (first(|s| s.momenta.j_rw), last(|s| s.momenta.j_rw));
    Some((
        lt1 > lt0 && rw1 > rw0,
        format!("peak |J_LT| {lt0:.3} in the first quarter, {lt1:.3} in the last; peak |J_RW| {rw0:.3} → {rw1:.3}"),
    ))
}

/// The heading a claim's closed-loop run finally aims for.
fn theta_d_of(s: &Scenario) -> f64 {
    s.control
        .final_theta_d()
        .expect("heading claims are judged on closed-loop runs")
}

fn heading_converges(runs: &Runs) -> Option<(bool, String)> {
    let mut holds = true;
    let mut evidence = Vec::new();
    for name in ["heading-k5-240s", "heading-k10-240s"] {
        let (s, t) = run(runs, name)?;
        let end = s.duration;
        let Some(settle) = Settle::DEFAULT.settling_time(&t.samples, theta_d_of(s)) else {
            holds = false;
            evidence.push(format!("{name}: θ never settles on θ_d"));
            continue;
        };
        let mid = 0.5 * (settle + end);
        let j_lt_end = t.last().momenta.j_lt;
        let late: Vec<f64> = window(t, mid, end).map(|s| s.momenta.j_lt).collect();
        let j_lt_range = late.iter().copied().fold(f64::MIN, f64::max)
            - late.iter().copied().fold(f64::MAX, f64::min);
        let rw_early = max_abs_in(t, settle, mid, |s| s.momenta.j_rw);
        let rw_late = max_abs_in(t, mid, end, |s| s.momenta.j_rw);
        let amplitude_change = (rw_late - rw_early).abs() / rw_early.max(f64::MIN_POSITIVE);
        holds &= j_lt_range < STEADY * j_lt_end.abs() && amplitude_change < STEADY_AMPLITUDE;
        evidence.push(format!(
            "{name}: settles at {settle:.2} s; J_LT varies {j_lt_range:.2e} over [{mid:.0}, {end:.0}] s (final {j_lt_end:.3}); peak |J_RW| {rw_early:.3} before {mid:.0} s, {rw_late:.3} after",
        ));
    }
    Some((holds, evidence.join("; ")))
}

fn k10_settles_sooner(runs: &Runs) -> Option<(bool, String)> {
    let (s5, t5) = run(runs, "heading-k5-240s")?;
    let (s10, t10) = run(runs, "heading-k10-240s")?;
    let a = Settle::DEFAULT.settling_time(&t5.samples, theta_d_of(s5));
    let b = Settle::DEFAULT.settling_time(&t10.samples, theta_d_of(s10));
    let show = |x: Option<f64>| x.map_or("never".to_string(), |t| format!("{t:.2} s"));
    let holds = matches!((a, b), (Some(a), Some(b)) if b < a);
    Some((
        holds,
        format!("k = 5 settles at {}, k = 10 at {}", show(a), show(b)),
    ))
}

fn k10_larger_momenta(runs: &Runs) -> Option<(bool, String)> {
    let (s5, t5) = run(runs, "heading-k5-240s")?;
    let (s10, t10) = run(runs, "heading-k10-240s")?;
    let lt = |t: &Trajectory| t.last().momenta.j_lt.abs();
    // Peak |J_RW| over the second half, where both have settled.
    let rw = |s: &Scenario, t: &Trajectory| {
        max_abs_in(t, 0.5 * s.duration, s.duration, |x| x.momenta.j_rw)
    };
    let (lt5, lt10, rw5, rw10) = (lt(t5), lt(t10), rw(s5, t5), rw(s10, t10));
    Some((
        lt10 > lt5 && rw10 > rw5,
        format!("final |J_LT| {lt5:.3} (k = 5) vs {lt10:.3} (k = 10); peak |J_RW| after settling {rw5:.3} vs {rw10:.3}"),
    ))
}

/// "switched at 23.49 s (settled); " where a stage ended when settled.
fn switch_note(s: &Scenario, t: &Trajectory) -> String {
    if !s.control.ends_when_settled() {
        return String::new();
    }
    t.switches
        .iter()
        .map(|w| {
            let cause = w.cause.describe();
            format!("switched at {:.3} s ({cause}); ", w.step as f64 * s.dt)
        })
        .collect()
}

fn two_step_rests(runs: &Runs, name: &str) -> Option<(bool, String)> {
    let (s, t) = run(runs, name)?;
    let last = t.last().state;
    let theta_d = theta_d_of(s);
    let settle = Settle::DEFAULT.settling_time(&t.samples, theta_d);
    let settled = Settle::DEFAULT.settled_at_end(&t.samples, theta_d);
    Some((
        settled && last.alpha.abs() < ALPHA_AT_REST,
        format!(
            "{}at {:.0} s: θ = {:.4} (θ_d = {theta_d}), φ̇ = {:.4} rad/s; settled at the end: {settled}; first settles: {}",
            switch_note(s, t),
            last.t,
            last.theta,
            last.alpha,
            settle.map_or("never".to_string(), |t| format!("{t:.2} s"))
        ),
    ))
}
