//! `cargo xtask test-slurm`: the sweep's job-array script run on a real,
//! single-node Slurm. Meant for CI and disposable machines: where Slurm or
//! MUNGE is missing it installs Debian's `slurm-wlm` and `munge` with
//! apt-get (as root). It then starts its own munged, slurmctld and slurmd
//! on this host, with every file under target/slurm-check and ports 16817
//! and 16818 (not Slurm's defaults, so a Slurm already on the machine is
//! left alone); submits `contrib/slurm/sweep.sbatch` as a three-task array
//! for a small spec and `contrib/slurm/merge.sbatch` after it; runs the same
//! spec unsharded; requires the merged `cells.csv` and `cells.json` to be
//! byte-identical to the unsharded ones; does the same for
//! `contrib/slurm/calibrate.sbatch` (a small calibration study, whose
//! pooled summary must equal an unsharded run's); and stops the daemons it
//! started, by their PIDs, whatever happened.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};

/// Small enough for CI's shared time: 16 gait cells of 3 cycles on the
/// reference, rapier and MuJoCo, about 4 s of one core.
const SPEC: &str = "gaits-small";
const ENGINES: &str = "rapier,mujoco";
const TASKS: usize = 3;
/// Longest wait for the node to come up, and for each job.
const NODE_WAIT: Duration = Duration::from_secs(60);
const JOB_WAIT: Duration = Duration::from_secs(600);
const DAEMONS: [&str; 6] = ["munged", "munge", "slurmctld", "slurmd", "sbatch", "sinfo"];

pub fn run(root: &Path) -> Result<()> {
    ensure_installed()?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/slurm-check");
    if dir.exists() {
        fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    for sub in ["munge", "state", "spool", "out"] {
        fs::create_dir_all(dir.join(sub))?;
    }
    let mut cluster = Cluster::default();
    let result = cluster
        .start(&dir)
        .and_then(|()| check(root, &dir, &landfish));
    cluster.stop();
    if result.is_err() {
        for log in ["slurmctld.log", "slurmd.log", "munged.log"] {
            eprintln!("xtask: test-slurm: the {log} is in {}", dir.display());
        }
    }
    result
}

fn ensure_installed() -> Result<()> {
    let missing: Vec<&str> = DAEMONS.into_iter().filter(|d| find(d).is_none()).collect();
    if missing.is_empty() {
        return Ok(());
    }
    eprintln!(
        "xtask: test-slurm: {} missing; installing Debian's slurm-wlm and munge",
        missing.join(", ")
    );
    crate::apt::install(&["slurm-wlm", "munge"])
}

/// `name` on PATH or in /usr/sbin (not on every user's PATH).
fn find(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/sbin"), PathBuf::from("/sbin")])
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn tool(name: &str) -> Result<PathBuf> {
    find(name).with_context(|| format!("`{name}` not found"))
}

/// The daemons this check started.
#[derive(Default)]
struct Cluster {
    daemons: Vec<(&'static str, Child)>,
    conf: PathBuf,
}

impl Cluster {
    fn start(&mut self, dir: &Path) -> Result<()> {
        let munge = dir.join("munge");
        let key: Vec<u8> = {
            use std::io::Read;
            let mut key = vec![0; 1024];
            fs::File::open("/dev/urandom")?.read_exact(&mut key)?;
            key
        };
        fs::write(munge.join("munge.key"), key)?;
        chmod(&munge.join("munge.key"), 0o600)?;
        chmod(&munge, 0o711)?;
        let socket = munge.join("munge.socket");
        let arg = |flag: &str, p: PathBuf| format!("--{flag}={}", p.display());
        self.spawn(
            "munged",
            Command::new(tool("munged")?).args([
                "--foreground".to_string(),
                "--force".to_string(),
                arg("key-file", munge.join("munge.key")),
                arg("socket", socket.clone()),
                arg("log-file", dir.join("munged.log")),
                arg("pid-file", munge.join("munged.pid")),
                arg("seed-file", munge.join("munged.seed")),
            ]),
            dir,
        )?;
        wait_for(Duration::from_secs(10), "munged's socket", || {
            Ok(socket.exists())
        })?;
        self.conf = dir.join("slurm.conf");
        fs::write(&self.conf, slurm_conf(dir, &socket)?)?;
        let conf = self.conf.display().to_string();
        self.spawn(
            "slurmctld",
            Command::new(tool("slurmctld")?).args(["-D", "-f", &conf]),
            dir,
        )?;
        self.spawn(
            "slurmd",
            Command::new(tool("slurmd")?).args(["-D", "-f", &conf]),
            dir,
        )?;
        let sinfo = tool("sinfo")?;
        let conf_path = self.conf.clone();
        wait_for(NODE_WAIT, "the Slurm node to be idle", || {
            self.check_alive()?;
            let out = Command::new(&sinfo)
                .args(["-h", "-o", "%T"])
                .env("SLURM_CONF", &conf_path)
                .stderr(Stdio::null())
                .output()?;
            Ok(String::from_utf8_lossy(&out.stdout).trim() == "idle")
        })
    }

    fn spawn(&mut self, name: &'static str, command: &mut Command, dir: &Path) -> Result<()> {
        let log = fs::File::create(dir.join(format!("{name}.out")))?;
        let child = command
            .stdout(log.try_clone()?)
            .stderr(log)
            .env("SLURM_CONF", &self.conf)
            .spawn()
            .with_context(|| format!("cannot start {name}"))?;
        self.daemons.push((name, child));
        Ok(())
    }

    fn check_alive(&mut self) -> Result<()> {
        for (name, child) in &mut self.daemons {
            if let Some(status) = child.try_wait()? {
                bail!("{name} exited ({status}) before the check ended");
            }
        }
        Ok(())
    }

    /// SIGTERM to each daemon by its PID, SIGKILL to any still there after
    /// 10 s; slurmd first, munged last.
    fn stop(&mut self) {
        for (name, mut child) in self.daemons.drain(..).rev() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            let deadline = Instant::now() + Duration::from_secs(10);
            while Instant::now() < deadline && matches!(child.try_wait(), Ok(None)) {
                std::thread::sleep(Duration::from_millis(100));
            }
            if matches!(child.try_wait(), Ok(None)) {
                eprintln!("xtask: test-slurm: {name} ignored SIGTERM; killing it");
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

fn chmod(path: &Path, mode: u32) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    fs::set_permissions(path, fs::Permissions::from_mode(mode))
        .with_context(|| format!("cannot chmod {}", path.display()))
}

fn slurm_conf(dir: &Path, socket: &Path) -> Result<String> {
    let out = Command::new("hostname").arg("-s").output()?;
    let host = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if host.is_empty() {
        bail!("`hostname -s` gave no name for the Slurm node");
    }
    let cpus = std::thread::available_parallelism().map_or(1, usize::from);
    let d = dir.display();
    Ok(format!(
        "# Written by cargo xtask test-slurm: a single-node cluster for one check.
ClusterName=landfish-check
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={socket}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN
PartitionName=landfish Nodes={host} Default=YES MaxTime=INFINITE State=UP
",
        socket = socket.display()
    ))
}

fn wait_for(limit: Duration, what: &str, mut ready: impl FnMut() -> Result<bool>) -> Result<()> {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if ready()? {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    bail!("gave up waiting {} s for {what}", limit.as_secs())
}

/// The array job, the merge job, the unsharded run, and the comparison.
fn check(root: &Path, dir: &Path, landfish: &Path) -> Result<()> {
    let out = dir.join("out");
    let script = |name: &str| root.join("contrib/slurm").join(name);
    let array = format!("--array=0-{}", TASKS - 1);
    let tasks = format!("--output={}/task-%a.out", dir.display());
    let started = Instant::now();
    submit(
        dir,
        landfish,
        &[&array, &tasks],
        &script("sweep.sbatch"),
        &[SPEC, &out.display().to_string(), "--engines", ENGINES],
    )?;
    let merge_log = format!("--output={}/merge.out", dir.display());
    submit(
        dir,
        landfish,
        &[&merge_log],
        &script("merge.sbatch"),
        &[&out.display().to_string()],
    )?;
    let on_slurm = started.elapsed().as_secs_f64();
    let whole = dir.join("whole");
    let status = Command::new(landfish)
        .args(["sweep", "--spec", SPEC, "--engines", ENGINES, "--out"])
        .arg(&whole)
        .status()?;
    if !status.success() {
        bail!("the unsharded sweep failed ({status})");
    }
    for file in ["cells.csv", "cells.json"] {
        let merged = fs::read(out.join("merged").join(file))
            .with_context(|| format!("the merge job wrote no {file}"))?;
        let one = fs::read(whole.join(file))?;
        if merged != one {
            bail!(
                "the merged {file} differs from the unsharded run's ({} and {})",
                out.join("merged").join(file).display(),
                whole.join(file).display()
            );
        }
    }
    eprintln!(
        "xtask: test-slurm: {TASKS} array tasks and the merge ran on Slurm in {on_slurm:.1} s; \
         merged cells.csv and cells.json are byte-identical to the unsharded sweep's"
    );
    calibration(dir, landfish, &script("calibrate.sbatch"), &array, &tasks)
}

/// The calibration study's array script: [`TASKS`] shards of a small
/// validation study into one directory, whose pooled summary must equal
/// an unsharded run's (wall times aside).
fn calibration(dir: &Path, landfish: &Path, script: &Path, array: &str, tasks: &str) -> Result<()> {
    let study = ["--no-mutants", "--engines", "rapier-impulse"];
    let sharded = dir.join("calibration-sharded");
    let started = Instant::now();
    let mut args = vec!["validation", CALIBRATION_COUNT, sharded.to_str().unwrap()];
    args.extend(study);
    submit(dir, landfish, &[array, tasks], script, &args)?;
    let on_slurm = started.elapsed().as_secs_f64();
    let summary = |out: &Path, run: bool| -> Result<serde_json::Value> {
        let mut cmd = Command::new(landfish);
        cmd.args([
            "calibrate",
            "--set",
            "validation",
            "--count",
            CALIBRATION_COUNT,
            "--json",
        ]);
        cmd.args(study).arg("--out").arg(out);
        if !run {
            cmd.arg("--summarize");
        }
        let o = cmd.output()?;
        if !o.status.success() {
            bail!(
                "landfish calibrate into {} failed ({}): {}",
                out.display(),
                o.status,
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout)?;
        let c = &mut v["calibration"];
        for key in ["wall_time", "wall_time_per_scenario"] {
            c.as_object_mut().map(|m| m.remove(key));
        }
        Ok(c.clone())
    };
    let pooled = summary(&sharded, false)?;
    let whole = summary(&dir.join("calibration-whole"), true)?;
    if pooled != whole {
        bail!("the sharded calibration study's summary differs from the unsharded one's:\n{pooled}\n{whole}");
    }
    let journals = fs::read_dir(&sharded)?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("records-"))
        .count();
    if journals != TASKS {
        bail!(
            "{journals} shard journals in {}, not {TASKS}",
            sharded.display()
        );
    }
    eprintln!(
        "xtask: test-slurm: {TASKS} calibration shards ran on Slurm in {on_slurm:.1} s; \
         their pooled summary equals the unsharded study's"
    );
    Ok(())
}

/// Scenarios of the Slurm check's calibration study.
const CALIBRATION_COUNT: &str = "6";

/// `sbatch --wait` with a deadline: the job's exit code, or an error.
fn submit(
    dir: &Path,
    landfish: &Path,
    options: &[&str],
    script: &Path,
    args: &[&str],
) -> Result<()> {
    let mut child = Command::new(tool("sbatch")?)
        .arg("--wait")
        .arg(format!("--chdir={}", dir.display()))
        .args(options)
        .arg(script)
        .args(args)
        .env("SLURM_CONF", dir.join("slurm.conf"))
        .env("LANDFISH", landfish)
        .spawn()
        .context("cannot start sbatch")?;
    let deadline = Instant::now() + JOB_WAIT;
    loop {
        if let Some(status) = child.try_wait()? {
            if !status.success() {
                bail!(
                    "{} failed on Slurm ({status}); its output is in {}",
                    script.display(),
                    dir.display()
                );
            }
            return Ok(());
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            bail!(
                "{} did not finish within {} s",
                script.display(),
                JOB_WAIT.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}
