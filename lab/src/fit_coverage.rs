//! `fit-coverage`: whether `landfish fit`'s estimates at dt → 0 land on the
//! truth and inside their 95 % intervals, on mutants whose factors are
//! known: the named mutants and random ones (up to three parameters at
//! 0.5–5 %, either sign) on the open-loop built-ins, and random mutants on
//! random scenarios of every kind of the paper's family.
//!
//! The truth of each identified combination is its value at the mutant's
//! parameters over its value at the scenario's: the combinations are the
//! same whatever the fit holds, so no held parameter enters the judgement.

use clap::Args;
use compare::fit::{symmetry, Options};
use compare::mutant::Param;
use landfish::commands::fit::{of_engine, Outcome};
use landfish::error::CliError;
use models::family::{self, Family, SeedSet};
use models::Scenario;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How far from the truth an estimate at dt → 0 may be (the fit's target).
const WITHIN: f64 = 1e-3;

#[derive(Debug, Args)]
pub struct FitCoverageArgs {
    /// Random mutants per open-loop built-in, besides the named three.
    #[arg(long, default_value_t = 5)]
    pub builtin_mutants: usize,
    /// Random scenarios per control kind of the family.
    #[arg(long, default_value_t = 2)]
    pub scenarios: u64,
    /// Random mutants per random scenario.
    #[arg(long, default_value_t = 2)]
    pub mutants: usize,
    /// The seed set the random scenarios come from.
    #[arg(long, default_value = "calibration")]
    pub set: String,
    /// Fit without τ.
    #[arg(long)]
    pub no_torque: bool,
}

/// The engines random mutants rotate through.
const ENGINES: [&str; 3] = ["rapier-impulse", "rapier", "mujoco"];

struct Case {
    kind: String,
    scenario: Scenario,
    engine: String,
    scales: Vec<(Param, f64)>,
}

fn random_scales(rng: &mut ChaCha8Rng) -> Vec<(Param, f64)> {
    let count = rng.gen_range(1..=3);
    let mut params = Param::ALL.to_vec();
    let mut scales = Vec::new();
    for _ in 0..count {
        let p = params.remove(rng.gen_range(0..params.len()));
        let size: f64 = rng.gen_range(0.005..=0.05);
        let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        scales.push((p, 1.0 + sign * size));
    }
    scales
}

fn name(engine: &str, scales: &[(Param, f64)]) -> String {
    let mut n = engine.to_string();
    for (p, f) in scales {
        n.push_str(&format!("+{}*{f}", p.name()));
    }
    n
}

pub fn run(args: &FitCoverageArgs) -> Result<(), CliError> {
    let set = match args.set.as_str() {
        "calibration" => SeedSet::Calibration,
        "validation" => SeedSet::Validation,
        other => {
            return Err(CliError::Input(format!(
                "--set: `{other}` is not calibration or validation"
            )))
        }
    };
    let mut cases = Vec::new();
    let named = [
        ("rapier", vec![(Param::MH, 1.013)]),
        ("mujoco", vec![(Param::B, 0.991)]),
        ("rapier-impulse", vec![(Param::IT, 1.02), (Param::A, 0.99)]),
    ];
    for builtin in ["sine", "locked", "locked-c1-negative"] {
        let scenario = models::builtin(builtin).expect("a built-in");
        let mut rng = ChaCha8Rng::seed_from_u64(builtin.len() as u64);
        for (engine, scales) in named.iter().cloned() {
            cases.push(Case {
                kind: format!("built-in {builtin}"),
                scenario: scenario.clone(),
                engine: engine.to_string(),
                scales,
            });
        }
        for i in 0..args.builtin_mutants {
            cases.push(Case {
                kind: format!("built-in {builtin}"),
                scenario: scenario.clone(),
                engine: ENGINES[i % ENGINES.len()].to_string(),
                scales: random_scales(&mut rng),
            });
        }
    }
    let kinds = Family::ALL.len() as u64;
    for index in 0..args.scenarios * kinds {
        let seed = set.seed(index);
        let scenario = family::draw(seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x05ee_df17);
        for i in 0..args.mutants {
            cases.push(Case {
                kind: Family::of_seed(seed).name().to_string(),
                scenario: scenario.clone(),
                engine: ENGINES[(index as usize + i) % ENGINES.len()].to_string(),
                scales: random_scales(&mut rng),
            });
        }
    }
    // Per kind: cases, combinations judged, within WITHIN, inside the
    // interval, cases that could not be fitted.
    let mut tally: Vec<(String, [usize; 5])> = Vec::new();
    for case in &cases {
        let engine_name = name(&case.engine, &case.scales);
        let engine = landfish::engines::under_test("--engine", &engine_name)?;
        let options = Options {
            params: Param::ALL.to_vec(),
            window: compare::shadow::DEFAULT_WINDOW,
            torque: !args.no_torque,
            max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
        };
        // Per kind, and per engine across kinds.
        let mut rows = Vec::new();
        for key in [case.kind.clone(), format!("engine {}", case.engine)] {
            let row = match tally.iter().position(|(k, _)| *k == key) {
                Some(i) => i,
                None => {
                    tally.push((key, [0; 5]));
                    tally.len() - 1
                }
            };
            tally[row].1[0] += 1;
            rows.push(row);
        }
        let outcome = match of_engine(&engine, &case.scenario, &options, true) {
            Ok(o) => o,
            Err(e) => {
                println!("{} {engine_name}: not fitted: {e}", case.scenario.name);
                rows.iter().for_each(|&r| tally[r].1[4] += 1);
                continue;
            }
        };
        let Outcome::Refined(refined) = &outcome else {
            unreachable!("every engine here states its order")
        };
        if refined.coefficients.is_empty() {
            println!(
                "{} {engine_name}: no combination to judge: {}",
                case.scenario.name,
                refined
                    .not_extrapolated
                    .as_deref()
                    .unwrap_or("the finest fit identifies none")
            );
        }
        let torque = outcome
            .finest()
            .columns
            .contains(&compare::fit::Column::Tau);
        let mut mutated = case.scenario.params;
        for (p, f) in &case.scales {
            p.scale(&mut mutated, *f);
        }
        let phi0 = case.scenario.initial.phi;
        for c in symmetry::coefficients(&case.scenario, torque) {
            let Some(estimate) = refined.coefficients.iter().find(|e| e.name == c.name) else {
                continue;
            };
            let truth = (c.value)(&mutated, phi0) / (c.value)(&case.scenario.params, phi0);
            let within = (estimate.factor - truth).abs() <= WITHIN;
            let inside = estimate
                .interval
                .is_some_and(|[lo, hi]| lo <= truth && truth <= hi);
            for &r in &rows {
                tally[r].1[1] += 1;
                tally[r].1[2] += usize::from(within);
                tally[r].1[3] += usize::from(inside);
            }
            if !(within && inside) {
                println!(
                    "{} {engine_name}: {} estimated {:.6} {:?}, truth {truth:.6}{}",
                    case.scenario.name,
                    c.name,
                    estimate.factor,
                    estimate.interval,
                    if estimate.extrapolated {
                        ""
                    } else {
                        " (not extrapolated)"
                    }
                );
            }
        }
    }
    println!("| kind | cases | combinations | within {WITHIN:e} | inside the 95 % interval | not fitted |");
    println!("|---|---|---|---|---|---|");
    for (kind, [n, judged, within, inside, failed]) in &tally {
        println!(
            "| {kind} | {n} | {judged} | {within} ({:.1} %) | {inside} ({:.1} %) | {failed} |",
            100.0 * *within as f64 / (*judged).max(1) as f64,
            100.0 * *inside as f64 / (*judged).max(1) as f64
        );
    }
    Ok(())
}
