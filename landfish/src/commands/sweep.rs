//! `landfish sweep`: a grid of scenarios on several engines, written as
//! `cells.csv` and `cells.json`; `landfish sweep merge` joins shards.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::engines::{self, Role};
use crate::error::CliError;
use crate::sweep::{self, Shard, SweepEngines};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub merge: Option<MergeCommand>,
    /// A built-in sweep's name (see --list) or a spec file (TOML).
    #[arg(long, required_unless_present_any = ["list"])]
    pub spec: Option<String>,
    /// The directory to write `cells.csv` and `cells.json` into.
    #[arg(long, required_unless_present_any = ["list"])]
    pub out: Option<PathBuf>,
    /// Comma-separated engines besides the reference, which always runs
    /// (default: every physics engine: rapier, rapier-impulse, mujoco).
    #[arg(long)]
    pub engines: Option<String>,
    /// Run only the cells whose index ≡ I (mod N), I from 0; join the
    /// shards with `landfish sweep merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Continue the sweep already in --out from its journal (the same spec,
    /// engines and shard), running only the cells it has not finished.
    #[arg(long)]
    pub resume: bool,
    /// Threads to run cells on (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// List the built-in sweeps.
    #[arg(long, exclusive = true)]
    pub list: bool,
}

#[derive(Debug, Subcommand)]
pub enum MergeCommand {
    /// Join finished shards into the files one unsharded sweep writes.
    Merge {
        /// The shards' directories.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The directory to write the merged sweep into.
        #[arg(long)]
        out: PathBuf,
    },
}

pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    if let Some(MergeCommand::Merge { shards, out }) = &args.merge {
        sweep::merge(shards, out)?;
        eprintln!(
            "{} shards merged into {}",
            shards.len(),
            out.join("cells.csv").display()
        );
        return Ok(());
    }
    if args.list {
        let mut text = String::new();
        for (name, description) in models::sweep::builtin_sweeps() {
            text.push_str(&format!("{name:<22} {description}\n"));
        }
        return crate::output::to_stdout(text.as_bytes());
    }
    let (Some(spec), Some(out)) = (&args.spec, &args.out) else {
        unreachable!("clap requires --spec and --out without --list");
    };
    let threads = match args.threads {
        Some(0) => return Err(CliError::Input("--threads: must be at least 1".into())),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let sweep = models::Sweep::resolve(spec)?;
    let map = map_engines(spec, &sweep, args.engines.as_deref())?;
    let (reference, others) = if map.is_empty() {
        sweep_engines(args.engines.as_deref())?
    } else {
        ((engines::reference().build)(), Vec::new())
    };
    let engines = SweepEngines {
        reference: reference.as_ref(),
        others: others.iter().map(AsRef::as_ref).collect(),
        map: &map,
    };
    let bar = crate::report::progress_bar("cells");
    let result = sweep::run(&sweep, &engines, out, shard, args.resume, threads, &bar);
    bar.finish_and_clear();
    result?;
    eprintln!(
        "sweep `{}` written to {}",
        sweep.name,
        out.join("cells.csv").display()
    );
    Ok(())
}

/// A settings map's engines, each name read by the one engine-name parser
/// before anything runs, a bad one refused naming its place in the spec;
/// none for a sweep whose spec lists no engines. `--engines` is refused
/// beside a spec that lists its own.
pub fn map_engines(
    spec: &str,
    sweep: &models::Sweep,
    flag: Option<&str>,
) -> Result<Vec<compare::EngineUnderTest>, CliError> {
    if sweep.engines.is_empty() {
        return Ok(Vec::new());
    }
    if flag.is_some() {
        return Err(CliError::Input(format!(
            "--engines: the spec {spec} lists its own engines (its axis `engine`); drop --engines or the spec's list"
        )));
    }
    sweep
        .engines
        .iter()
        .enumerate()
        .map(|(i, name)| engines::under_test(&format!("{spec}: engines[{i}]"), name))
        .collect()
}

/// The reference and the engines named (by default every physics engine:
/// the RK4 engine solves the reference's own equations and adds nothing to
/// a map of what the engines do). Any engine may be swept, mutants too.
type Engines = (Box<dyn models::Engine>, Vec<Box<dyn models::Engine>>);

fn sweep_engines(list: Option<&str>) -> Result<Engines, CliError> {
    let reference = (engines::reference().build)();
    let others = match list {
        Some(list) => engines::split("--engines", list)?
            .iter()
            .map(|name| {
                let chosen = engines::by_name("--engines", name)?;
                if chosen.entry.role == Role::Reference {
                    return Err(CliError::Input(format!(
                        "--engines: `{}` is the reference, which every sweep runs first",
                        chosen.engine.name()
                    )));
                }
                Ok(chosen.engine)
            })
            .collect::<Result<Vec<_>, _>>()?,
        None => ["rapier", "rapier-impulse", "mujoco"]
            .into_iter()
            .map(|name| Ok(engines::by_name("--engines", name)?.engine))
            .collect::<Result<Vec<_>, CliError>>()?,
    };
    Ok((reference, others))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_engine_of_the_builtin_settings_maps_is_a_known_engine() {
        let mut maps = 0;
        for (name, _) in models::sweep::builtin_sweeps() {
            let sweep = models::Sweep::resolve(name).unwrap();
            let engines = map_engines(name, &sweep, None).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(engines.len(), sweep.engines.len(), "{name}");
            maps += usize::from(!engines.is_empty());
        }
        assert_eq!(maps, 2, "mujoco-settings and rapier-settings");
    }
}
