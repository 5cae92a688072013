//! The comparison can tell a wrong landfish from a right one: both rapier
//! engines at their defaults pass every gate, and the same engines with one
//! parameter 2 % off (`compare::mutant`) fail one, on every built-in and on
//! random scenarios of every control kind. What catches the closed-loop
//! mutants are the model-error gates (runs at dt, dt/2 and dt/4 over
//! windows restarted at the reference's state), since pointwise agreement
//! there cannot fail.

use compare::gates::Quantity;
use compare::mutant::{Mutant, Param};
use compare::{comparison, EngineUnderTest, Settings, Verdict};
use models::Scenario;
use rapier_model::{RapierEngine, RapierImpulseEngine, IMPULSE_ACCURACY, MULTIBODY_ACCURACY};

use crate::common::{
    builtins, engines, random_closed_loop, random_open_loop, random_two_step, EXCESS_BAND,
};

/// The relative parameter error every mutant carries.
const FACTOR: f64 = 1.02;

/// Both engines, each with every parameter scaled by [`FACTOR`] in turn.
fn mutants() -> Vec<EngineUnderTest> {
    let mut out = Vec::new();
    for param in Param::ALL {
        out.push(EngineUnderTest {
            engine: Box::new(Mutant::new(
                Box::new(RapierEngine::default()),
                vec![(param, FACTOR)],
                None,
            )),
            accuracy: MULTIBODY_ACCURACY,
        });
        out.push(EngineUnderTest {
            engine: Box::new(Mutant::new(
                Box::new(RapierImpulseEngine::default()),
                vec![(param, FACTOR)],
                None,
            )),
            accuracy: IMPULSE_ACCURACY,
        });
    }
    out
}

/// The names of the engines of `engines` that pass every gate on
/// `scenario`, printing each engine's failed gates.
fn passing(scenario: &Scenario, engines: &[EngineUnderTest]) -> Vec<String> {
    let c = comparison::run(scenario, engines, &Settings::default())
        .unwrap_or_else(|e| panic!("{}: {e}", scenario.name));
    c.engines
        .iter()
        .filter_map(|e| {
            let failed: Vec<String> = e
                .gates
                .iter()
                .filter(|g| g.binding() && g.exceeded())
                .map(|g| format!("{:?} {:.2e} > {:.2e}", g.quantity(), g.value(), g.limit()))
                .collect();
            println!("{} {}: {failed:?}", scenario.name, e.engine);
            assert!(e.failure.is_none(), "{}: {:?}", e.engine, e.failure);
            (e.verdict() == Verdict::Agrees).then(|| e.engine.clone())
        })
        .collect()
}

#[test]
fn both_engines_pass_every_gate_on_every_builtin() {
    for s in builtins() {
        assert_eq!(passing(&s, &engines()).len(), 2, "{}", s.name);
    }
}

/// Measured at dt = 1e-3: every 2 % mutant fails on every built-in. (With
/// whole runs, rapier-impulse's mutant of i_t on two-step-20s escaped the
/// largest window's extrapolation, its runs at dt, dt/2, dt/4 parting, and
/// was caught by the median window's alone.)
#[test]
fn two_percent_mutants_fail_on_every_builtin() {
    for s in builtins() {
        let undetected = passing(&s, &mutants());
        assert!(undetected.is_empty(), "{}: {undetected:?}", s.name);
    }
}

/// The 2 % error of one sign rapier-impulse's correctness checks do not
/// see on two-step-20s when the loop is refined over whole runs
/// (`Steps::Halving`), pinned as measured: b × 0.98, whose other sign is
/// caught at 0.03 %. The whole runs at dt, dt/2, dt/4 part after the
/// switch. Refined over windows restarted at the reference's state (the
/// default), the same mutant fails its model error hundreds of times over
/// its limit.
#[test]
fn the_two_step_miss_of_whole_runs_is_caught_over_restarted_windows() {
    let s = builtins()
        .into_iter()
        .find(|s| s.name == "two-step-20s")
        .expect("a built-in");
    let known = || {
        [EngineUnderTest {
            engine: Box::new(Mutant::new(
                Box::new(RapierImpulseEngine::default()),
                vec![(Param::B, 0.98)],
                None,
            )),
            accuracy: IMPULSE_ACCURACY,
        }]
    };
    let whole = Settings {
        steps: compare::Steps::Halving,
        ..Settings::default()
    };
    let c = comparison::run(&s, &known(), &whole).expect("it runs");
    assert_eq!(c.engines[0].verdict(), Verdict::Agrees);
    let c = comparison::run(&s, &known(), &Settings::default()).expect("it runs");
    let e = &c.engines[0];
    assert_eq!(e.verdict(), Verdict::Disagrees);
    let model = e
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::ModelError)
        .expect("a model-error check");
    // Measured 812 × its limit.
    assert!(model.exceeded() && model.ratio() > 100.0, "{model:?}");
}

/// On random scenarios of every control kind (locked, sine, heading,
/// two-step) both engines agree at their defaults (every binding check
/// passes) and every 2 % mutant disagrees. The accuracy figures decide
/// nothing, but the one known to exceed what rapier states is pinned as
/// measured: the closed-loop agreement (the absolute target × A), which
/// does not carry over, on random-closed-22-0 over 10 s (A = 38).
#[test]
fn on_random_scenarios_the_defaults_agree_and_the_mutants_do_not() {
    let mut scenarios = random_open_loop(21, 2, 1e-3);
    scenarios.extend(random_closed_loop(22, 2, 1e-3, 0.8));
    for s in &mut scenarios {
        s.duration = 10.0;
    }
    // Two-step runs keep their 20 s: the switch is at 10 s.
    scenarios.extend(random_two_step(23, 2, 1e-3));
    for s in scenarios {
        let c = comparison::run(&s, &engines(), &Settings::default())
            .unwrap_or_else(|e| panic!("{}: {e}", s.name));
        for e in &c.engines {
            for g in &e.gates {
                println!(
                    "{} {}: {:?} {:.3e} (limit {:.3e}, ratio {:.4})",
                    s.name,
                    e.engine,
                    g.quantity(),
                    g.value(),
                    g.limit(),
                    g.ratio()
                );
                assert!(
                    !(g.binding() && g.exceeded()),
                    "{} {}: {g:?}",
                    s.name,
                    e.engine
                );
            }
            assert_eq!(e.verdict(), Verdict::Agrees, "{} {}", s.name, e.engine);
            if s.name == "random-closed-22-0" && e.engine == "rapier" {
                let agreement = e
                    .gates
                    .iter()
                    .find(|g| g.quantity() == Quantity::MomentumHeadingError)
                    .expect("closed loops have the absolute agreement figure");
                let measured = KNOWN_CLOSED_LOOP_EXCESS;
                assert!(
                    (agreement.ratio() / measured - 1.0).abs() <= EXCESS_BAND,
                    "random-closed-22-0 rapier: agreement at {:.4} of its figure, measured {measured}",
                    agreement.ratio()
                );
            }
        }
        let undetected = passing(&s, &mutants());
        assert!(undetected.is_empty(), "{}: {undetected:?}", s.name);
    }
}

/// rapier's closed-loop agreement on random-closed-22-0 (10 s, A = 38) as a
/// fraction of the figure rapier states (1e-3 × A): beyond it, as measured
/// (4.789e-2 against 3.819e-2), held within [`EXCESS_BAND`] like every
/// known excess.
const KNOWN_CLOSED_LOOP_EXCESS: f64 = 1.2542;
