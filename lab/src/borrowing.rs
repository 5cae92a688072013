//! `borrowing`: how far a mutant's refinement borrowed from its unmutated
//! engine ([`compare::borrowed`]) lands from the mutant's own, on the
//! calibration set: per engine that states an order and mutants of
//! 0.01 %, 0.5 % and 2 % (parameter and sign drawn per seed, engine and
//! size), the mutant's own refinement beside the borrowed one, and
//! k = (|Δ model error| + 3 |Δ uncertainty|) / (3 ρ max|c|), the multiple
//! of ρ × the step correction the uncertainty must be widened by for a
//! failure on borrowed runs to imply one on the mutant's own.
//! [`compare::borrowed::SPREAD`] is set from its largest value here; the
//! lines "caught borrowed, passes its own" count where it would not hold.

use clap::Args;
use compare::comparison::{Context, EngineUnderTest, Settings};
use compare::gates::Quantity;
use compare::mutant::{Mutant, Param};
use compare::store::Storage;
use compare::verdict::Verdict;
use landfish::commands::calibrate::SetArg;
use landfish::engines::{self, Role};
use landfish::error::CliError;
use models::family;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

#[derive(Debug, Args)]
pub struct BorrowingArgs {
    /// The seed set: calibration to measure the spread borrowing widens by
    /// (compare::borrowed::SPREAD), validation to hold it on seeds it was
    /// not set on.
    #[arg(long, value_enum, default_value = "calibration")]
    pub set: SetArg,
    /// The set's first COUNT seeds.
    #[arg(long, default_value_t = 30)]
    pub count: u64,
    /// Comma-separated engines.
    #[arg(long, default_value = "rapier,rapier-impulse,mujoco")]
    pub engines: String,
}

const SIZES: [f64; 3] = [1e-4, 5e-3, 2e-2];

pub fn run(args: &BorrowingArgs) -> Result<(), CliError> {
    let names: Vec<String> = args.engines.split(',').map(str::to_string).collect();
    for n in &names {
        engines::by_name("--engines", n)?;
    }
    println!("seed engine size param sign rho c model_own model_borrowed u_own u_borrowed k caught_borrowed verdict_own");
    let lines: Vec<Vec<(String, f64, bool, bool)>> = (0..args.count)
        .into_par_iter()
        .map(|i| one_seed(args.set.set().seed(i), &names))
        .collect::<Result<_, CliError>>()?;
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut unsafe_count = 0;
    let mut caught = 0;
    let mut cases = 0;
    for (engine, k, caught_borrowed, own_caught) in lines.into_iter().flatten() {
        cases += 1;
        caught += usize::from(caught_borrowed);
        if caught_borrowed && !own_caught {
            unsafe_count += 1;
        }
        match worst.iter_mut().find(|w| w.0 == engine) {
            Some(w) => w.1 = w.1.max(k),
            None => worst.push((engine, k)),
        }
    }
    for (engine, k) in worst {
        println!("largest k on {engine}: {k:.3}");
    }
    println!(
        "{cases} mutants; {caught} caught on borrowed runs; caught borrowed, passes its own: {unsafe_count}"
    );
    Ok(())
}

fn one_seed(seed: u64, names: &[String]) -> Result<Vec<(String, f64, bool, bool)>, CliError> {
    let scenario = family::draw(seed);
    let context = match Context::new(&scenario, Storage::Auto) {
        Ok(c) => c,
        Err(compare::CompareError::Reference { .. }) => return Ok(Vec::new()),
        Err(e) => return Err(e.into()),
    };
    let settings = Settings::default();
    let mut out = Vec::new();
    for (e, name) in names.iter().enumerate() {
        let chosen = engines::by_name("--engines", name)?;
        let Role::Compared(accuracy) = chosen.entry.role else {
            continue;
        };
        let Some(order) = accuracy.convergence.map(|c| c.order) else {
            continue;
        };
        let build = || engines::by_name("--engines", name).expect("checked").engine;
        let unmutated = context.judge(
            &EngineUnderTest {
                engine: build(),
                accuracy,
            },
            &settings,
        )?;
        let Some(levels) = unmutated.levels.clone() else {
            continue;
        };
        for (s, &size) in SIZES.iter().enumerate() {
            let mut rng = ChaCha8Rng::seed_from_u64(seed * 1009 + e as u64 * 31 + s as u64);
            let param = Param::ALL[rng.gen_range(0..Param::ALL.len())];
            let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let mutant = || EngineUnderTest {
                engine: Box::new(Mutant::new(build(), vec![(param, 1.0 + sign * size)], None)),
                accuracy,
            };
            let own = context.judge(&mutant(), &settings)?;
            let (Some(own_levels), Some(own_refinement)) = (&own.levels, &own.refinement) else {
                continue;
            };
            let at_dt = &own_levels.runs[own_levels.levels.at_dt()];
            let (b, borrowed) =
                compare::borrowed::model_error(&levels, at_dt, &context.reference, order);
            let m = &own_refinement.trajectory;
            let (Some(me_own), Some(me_b)) = (m.model_error, b.model_error) else {
                continue;
            };
            // The model-error gate fails where the value exceeds the stated
            // limit + 3 u + 1e-3 × the step error; the last term's change is
            // 1e-3 of the others' and left out.
            let k = ((me_own - me_b).abs() + 3.0 * (m.uncertainty - b.uncertainty).abs())
                / (3.0 * borrowed.relative_effect * borrowed.step_correction);
            let tried = context.judge_mutant(&mutant(), &unmutated, &settings, &|_| false)?;
            let caught_borrowed = tried
                .refinement
                .as_ref()
                .is_some_and(|r| r.borrowed.is_some());
            let own_caught = own.verdict() == Verdict::Disagrees
                && own
                    .gates
                    .iter()
                    .any(|g| g.quantity() == Quantity::ModelError && g.exceeded());
            println!(
                "{seed} {name} {size} {} {sign} {:.3e} {:.3e} {me_own:.4e} {me_b:.4e} {:.3e} {:.3e} {k:.3} {caught_borrowed} {:?}",
                param.name(),
                borrowed.relative_effect,
                borrowed.step_correction,
                m.uncertainty,
                b.uncertainty,
                own.verdict(),
            );
            out.push((
                name.clone(),
                k,
                caught_borrowed,
                own_caught || own.verdict() == Verdict::RunFailed,
            ));
        }
    }
    Ok(out)
}
