//! `landfish-lab NAME`: the lab measurements behind numbers the docs quote
//! that no user-facing command prints, run as `cargo xtask measure NAME`.
//! Apart from the `landfish` binary, so that the product ships none of them
//! and only this binary reaches into rapier_model's and mujoco_model's
//! variants (the multibody workarounds, substep commands).
//!
//! - `sensitivity`: how a change of each initial value grows on the
//!   reference (the closed loop's amplification in all five directions);
//! - `rapier-variants`: the rapier engines with other solver settings, or
//!   without the two workarounds of rapier's multibody defects, compared
//!   with the reference like `landfish compare`;
//! - `mujoco-variants`: the MuJoCo engine with other substeps, command rule
//!   or integrator, beside rapier;
//! - `fit-coverage`: whether `landfish fit` recovers known mutants at
//!   dt → 0 and its intervals cover them;
//! - `borrowing`: how far a mutant's refinement borrowed from its
//!   unmutated engine lands from its own.

mod borrowing;
mod fit_coverage;

use clap::{Args, Subcommand};
use compare::amplification::{growth, Direction};
use compare::EngineUnderTest;
use rapier_model::{MultibodyFixes, MultibodyRoot, RapierEngine, RapierImpulseEngine};

use landfish::commands::compare as compare_command;
use landfish::error::CliError;

/// The lab measurements behind numbers the docs quote.
#[derive(Debug, clap::Parser)]
#[command(name = "landfish-lab")]
pub struct MeasureArgs {
    #[command(subcommand)]
    pub measurement: Measurement,
}

/// One line on stderr and the CLI's exit codes, as `landfish` fails.
fn main() -> std::process::ExitCode {
    use clap::Parser;
    match run(&MeasureArgs::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("landfish-lab: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum Measurement {
    /// G_q = max_t |q(x0 + δ) − q(x0)| / δ for q = J_LT, J_RW, θ on the
    /// reference, for each initial value perturbed in turn.
    Sensitivity(SensitivityArgs),
    /// The rapier engines with other solver settings or without the
    /// multibody workarounds, against the reference.
    RapierVariants(RapierVariantsArgs),
    /// Each engine's model error: its runs at dt, dt/2, dt/4 extrapolated to
    /// dt → 0 and compared with the reference.
    ModelError(ModelErrorArgs),
    /// The MuJoCo engine with other substeps, command rule or integrator,
    /// beside rapier, against the reference.
    MujocoVariants(MujocoVariantsArgs),
    /// Whether `landfish fit` recovers known mutants at dt → 0 within 1e-3
    /// and inside its 95 % intervals, per control kind.
    FitCoverage(fit_coverage::FitCoverageArgs),
    /// How far a mutant's refinement borrowed from its unmutated engine
    /// lands from its own, on a seed set.
    Borrowing(borrowing::BorrowingArgs),
}

#[derive(Debug, Args)]
pub struct MujocoVariantsArgs {
    /// Scenarios (built-in names or files); default: every built-in.
    #[arg(long = "scenario")]
    pub scenarios: Vec<String>,
    /// Engine step (s), overriding each scenario's.
    #[arg(long)]
    pub dt: Option<f64>,
    /// MuJoCo steps per harness step.
    #[arg(long, default_value_t = 1)]
    pub substeps: u32,
    /// The command over the substeps: `hold` or `interpolate`.
    #[arg(long, default_value = "hold")]
    pub command: String,
    /// MuJoCo's integrator: `Euler`, `implicitfast`, `RK4` or `implicit`.
    #[arg(long, default_value = "Euler")]
    pub integrator: String,
    /// Noslip iterations (0: no noslip pass, as in the `mjx` export).
    #[arg(long)]
    pub noslip: Option<u32>,
    /// Skip the runs at dt/2 and dt/4.
    #[arg(long)]
    pub no_refine: bool,
}

#[derive(Debug, Args)]
pub struct ModelErrorArgs {
    /// Scenarios (built-in names or files); default: every built-in.
    #[arg(long = "scenario")]
    pub scenarios: Vec<String>,
    /// Comma-separated engines, mutants included (default: every engine but
    /// the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// The order the extrapolation assumes.
    #[arg(long, default_value_t = 1)]
    pub order: u32,
}

#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Scenarios (built-in names or files); default: every built-in.
    #[arg(long = "scenario")]
    pub scenarios: Vec<String>,
    /// Changes δ to try, comma-separated (default 1e-8,1e-6: linear growth
    /// gives the same G at both).
    #[arg(long, default_value = "1e-8,1e-6")]
    pub deltas: String,
}

#[derive(Debug, Args)]
pub struct RapierVariantsArgs {
    /// Scenarios (built-in names or files); default: every built-in.
    #[arg(long = "scenario")]
    pub scenarios: Vec<String>,
    /// Engine step (s), overriding each scenario's.
    #[arg(long)]
    pub dt: Option<f64>,
    /// rapier substeps per step.
    #[arg(long)]
    pub substeps: Option<usize>,
    /// PGS sweeps per substep.
    #[arg(long)]
    pub pgs: Option<usize>,
    /// The multibody without its two workarounds (root angle seeded, joint
    /// damping zeroed).
    #[arg(long)]
    pub naive: bool,
    /// The multibody hung from a fixed ground chain instead of a free root.
    #[arg(long)]
    pub chain: bool,
}

pub fn run(args: &MeasureArgs) -> Result<(), CliError> {
    match &args.measurement {
        Measurement::Sensitivity(a) => sensitivity(a),
        Measurement::RapierVariants(a) => rapier_variants(a),
        Measurement::ModelError(a) => model_error(a),
        Measurement::MujocoVariants(a) => mujoco_variants(a),
        Measurement::FitCoverage(a) => fit_coverage::run(a),
        Measurement::Borrowing(a) => borrowing::run(a),
    }
}

fn mujoco_variants(args: &MujocoVariantsArgs) -> Result<(), CliError> {
    let mut settings = mujoco_model::Settings {
        substeps: args.substeps,
        ..Default::default()
    };
    settings.command = match args.command.as_str() {
        "hold" => mujoco_model::SubstepCommand::Hold,
        "interpolate" => mujoco_model::SubstepCommand::Interpolate,
        other => {
            return Err(CliError::Input(format!(
                "--command: `{other}` is not `hold` or `interpolate`"
            )))
        }
    };
    settings.integrator = mujoco_model::INTEGRATORS
        .into_iter()
        .find(|i| *i == args.integrator)
        .ok_or_else(|| {
            CliError::Input(format!(
                "--integrator: `{}` is not one of {}",
                args.integrator,
                mujoco_model::INTEGRATORS.join(", ")
            ))
        })?;
    if let Some(n) = args.noslip {
        settings.noslip_iterations = n;
    }
    if args.substeps == 0 {
        return Err(CliError::Input(
            "--substeps: must be at least 1".to_string(),
        ));
    }
    let engines = [
        EngineUnderTest {
            engine: Box::new(RapierEngine::default()),
            accuracy: rapier_model::MULTIBODY_ACCURACY,
        },
        EngineUnderTest {
            engine: Box::new(mujoco_model::MujocoEngine { settings }),
            accuracy: mujoco_model::ACCURACY,
        },
    ];
    println!("{settings:?}");
    for mut scenario in scenarios(&args.scenarios)? {
        if let Some(dt) = args.dt {
            scenario.dt = dt;
            scenario.validate()?;
        }
        let result = compare::comparison::run(
            &scenario,
            &engines,
            &compare::Settings {
                refine: !args.no_refine,
                ..Default::default()
            },
        )?;
        print!("{}", compare_command::text(&result));
    }
    Ok(())
}

fn scenarios(names: &[String]) -> Result<Vec<models::Scenario>, CliError> {
    let names: Vec<String> = if names.is_empty() {
        models::builtin_names()
            .into_iter()
            .map(str::to_string)
            .collect()
    } else {
        names.to_vec()
    };
    names
        .iter()
        .map(|n| Ok(models::Scenario::resolve(n)?))
        .collect()
}

fn sensitivity(args: &SensitivityArgs) -> Result<(), CliError> {
    let deltas = landfish::commands::positive_list("--deltas", &args.deltas, "")?;
    println!("scenario direction delta G_J_LT G_J_RW G_theta");
    for scenario in scenarios(&args.scenarios)? {
        let reference = compare::reference::run(&scenario)?;
        for &delta in &deltas {
            let mut worst = [0.0f64; 3];
            for direction in Direction::ALL {
                let Some(g) = growth(&scenario, &reference, direction, delta)? else {
                    continue;
                };
                println!(
                    "{} {} {delta:e} {:.3e} {:.3e} {:.3e}",
                    scenario.name,
                    direction.name(),
                    g.j_lt,
                    g.j_rw,
                    g.theta
                );
                for (w, v) in worst.iter_mut().zip([g.j_lt, g.j_rw, g.theta]) {
                    *w = w.max(v);
                }
            }
            println!(
                "{} max {delta:e} {:.3e} {:.3e} {:.3e}",
                scenario.name, worst[0], worst[1], worst[2]
            );
        }
    }
    Ok(())
}

fn rapier_variants(args: &RapierVariantsArgs) -> Result<(), CliError> {
    let mut multibody = RapierEngine::default();
    let mut impulse = RapierImpulseEngine::default();
    if args.naive {
        multibody.fixes = MultibodyFixes {
            seed_root_angle: false,
            zero_joint_damping: false,
        };
    }
    if args.chain {
        multibody.root = MultibodyRoot::GroundChain;
    }
    for settings in [&mut multibody.settings, &mut impulse.settings] {
        if let Some(p) = args.pgs {
            settings.pgs_iterations = p;
        }
        if let Some(s) = args.substeps {
            settings.substeps = s;
        }
    }
    let engines = [
        EngineUnderTest {
            engine: Box::new(multibody),
            accuracy: rapier_model::MULTIBODY_ACCURACY,
        },
        EngineUnderTest {
            engine: Box::new(impulse),
            accuracy: rapier_model::IMPULSE_ACCURACY,
        },
    ];
    println!("{multibody:?}\n{impulse:?}");
    for mut scenario in scenarios(&args.scenarios)? {
        if let Some(dt) = args.dt {
            scenario.dt = dt;
            scenario.validate()?;
        }
        let result = compare::comparison::run(&scenario, &engines, &compare::Settings::default())?;
        print!("{}", compare_command::text(&result));
    }
    Ok(())
}

fn model_error(args: &ModelErrorArgs) -> Result<(), CliError> {
    let engines = landfish::engines::selected(args.engines.as_deref())?;
    println!(
        "scenario engine ratio asymptotic step_error model_error uncertainty shadow(dt) shadow(dt/2) shadow(dt/4)"
    );
    for scenario in scenarios(&args.scenarios)? {
        let reference = compare::reference::run(&scenario)?;
        for e in &engines {
            let engine = e.engine.as_ref();
            let mut runs = Vec::new();
            let mut shadows = Vec::new();
            for divisor in [1.0, 2.0, 4.0] {
                let s = compare::extrapolation::at(&scenario, scenario.dt / divisor)?;
                let run = models::run(engine, &s)?;
                let w = compare::shadow::shadow(&s, &run, compare::shadow::DEFAULT_WINDOW)?;
                shadows.push(format!("{:.3e}", w.max));
                runs.push(run);
            }
            let m = compare::extrapolation::model_error(
                compare::extrapolation::Levels::HALVING,
                [&runs[0], &runs[1], &runs[2]],
                &reference,
                args.order,
            );
            println!(
                "{} {} {:.3} {} {:.3e} {} {:.3e} {}",
                scenario.name,
                engine.name(),
                m.ratio,
                m.asymptotic,
                m.step_error,
                m.model_error
                    .map_or("-".to_string(), |v| format!("{v:.3e}")),
                m.uncertainty,
                shadows.join(" ")
            );
        }
    }
    Ok(())
}
