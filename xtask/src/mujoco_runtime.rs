//! The MuJoCo runtime for mujoco-rs: found through MUJOCO_DYNAMIC_LINK_DIR or
//! fetched from the official `mujoco` wheel on PyPI, the one source of the
//! runtime that needs no hand install and no host beyond the package index.
//!
//! mujoco-rs (without its `auto-download-mujoco` feature, whose host we
//! cannot rely on) links `libmujoco.so` from the absolute directory in
//! MUJOCO_DYNAMIC_LINK_DIR. The workspace keeps that library in
//! `<root>/.mujoco/lib/` (git-ignored):
//! - `libmujoco.so.3.17.0`, the file whose SONAME the linked binaries record;
//! - `libmujoco.so`, a link to it, the name mujoco-rs's build script checks.
//!
//! `.cargo/config.toml` points MUJOCO_DYNAMIC_LINK_DIR there (its `[env]`
//! entry yields to a value the user has set) and gives every binary an
//! rpath to it relative to `$ORIGIN`, so plain `cargo build/test/run/bench`
//! and the built `landfish` need neither this module nor LD_LIBRARY_PATH.
//!
//! Where the user has set MUJOCO_DYNAMIC_LINK_DIR, that library is checked
//! and linked into `.mujoco/lib/` as well, so the rpath finds the same file
//! that was linked against.

use std::ffi::CStr;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The MuJoCo release mujoco-rs 7.0.0+mj-3.17.0 was generated against.
const VERSION: &str = "3.17.0";
/// `mj_version()` of that release (mjVERSION_HEADER).
const VERSION_NUMBER: i32 = 3017000;
/// The environment variable mujoco-rs's build script reads.
const LINK_DIR_VAR: &str = "MUJOCO_DYNAMIC_LINK_DIR";

fn versioned_name() -> String {
    format!("libmujoco.so.{VERSION}")
}

/// Makes sure the workspace can find libmujoco at build and run time.
pub fn ensure(root: &Path) -> Result<()> {
    let cache = root.join(".mujoco");
    let lib_dir = cache.join("lib");
    let versioned = lib_dir.join(versioned_name());

    // `cargo xtask` itself runs under .cargo/config.toml's [env], which sets
    // the variable to our own cache when the user has not: only a different
    // directory is the user's.
    if let Some(user_dir) = std::env::var_os(LINK_DIR_VAR).filter(|v| !v.is_empty()) {
        let user_dir = PathBuf::from(user_dir);
        if !same_dir(&user_dir, &lib_dir) {
            return adopt_user_library(&user_dir, &lib_dir);
        }
    }

    // Fast path: already fetched and loadable.
    if versioned.is_file() && check_loads(&versioned).is_ok() {
        return ensure_link(&lib_dir);
    }

    let wheel_dir = cache.join("wheel");
    let wheel = match find_wheel(&wheel_dir)? {
        Some(wheel) => wheel,
        None => download_wheel(&wheel_dir)?,
    };
    fs::create_dir_all(&lib_dir).with_context(|| format!("cannot create {}", lib_dir.display()))?;
    extract_library(&wheel, &versioned)?;
    ensure_link(&lib_dir)?;
    check_loads(&versioned)?;
    eprintln!(
        "xtask: MuJoCo {VERSION} runtime ready in {}",
        lib_dir.display()
    );
    Ok(())
}

fn same_dir(a: &Path, b: &Path) -> bool {
    a == b || matches!((fs::canonicalize(a), fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
}

/// The user's own MuJoCo: check it, then link it into the workspace cache so
/// the binaries' rpath resolves to it too.
fn adopt_user_library(user_dir: &Path, lib_dir: &Path) -> Result<()> {
    if user_dir.is_relative() {
        bail!(
            "{LINK_DIR_VAR}={} must be an absolute path (mujoco-rs requires it)",
            user_dir.display()
        );
    }
    let user_lib = user_dir.join("libmujoco.so");
    if !user_lib.is_file() {
        bail!(
            "{LINK_DIR_VAR}={} holds no libmujoco.so",
            user_dir.display()
        );
    }
    check_loads(&user_lib)?;
    fs::create_dir_all(lib_dir).with_context(|| format!("cannot create {}", lib_dir.display()))?;
    // The rpath looks for the SONAME, libmujoco.so.3.17.0; point it at the
    // user's file, replacing a fetched copy or an older link.
    let target = fs::canonicalize(&user_lib)
        .with_context(|| format!("cannot resolve {}", user_lib.display()))?;
    replace_symlink(&target, &lib_dir.join(versioned_name()))?;
    ensure_link(lib_dir)
}

/// `libmujoco.so -> libmujoco.so.3.17.0`, the name mujoco-rs checks and the
/// linker's `-lmujoco` finds.
fn ensure_link(lib_dir: &Path) -> Result<()> {
    let link = lib_dir.join("libmujoco.so");
    let wanted = PathBuf::from(versioned_name());
    if fs::read_link(&link).ok().as_deref() == Some(wanted.as_path()) {
        return Ok(());
    }
    replace_symlink(&wanted, &link)
}

fn replace_symlink(target: &Path, link: &Path) -> Result<()> {
    match fs::remove_file(link) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(e).with_context(|| format!("cannot replace {}", link.display())),
    }
    std::os::unix::fs::symlink(target, link)
        .with_context(|| format!("cannot link {} -> {}", link.display(), target.display()))
}

/// A wheel of the right version left by an earlier, interrupted setup.
fn find_wheel(wheel_dir: &Path) -> Result<Option<PathBuf>> {
    let Ok(entries) = fs::read_dir(wheel_dir) else {
        return Ok(None);
    };
    let prefix = format!("mujoco-{VERSION}-");
    let mut wheels: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&prefix) && n.ends_with(".whl"))
        })
        .collect();
    wheels.sort();
    Ok(wheels.pop())
}

/// `python3 -m pip download` of the official wheel for this machine.
fn download_wheel(wheel_dir: &Path) -> Result<PathBuf> {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_string());
    match Command::new(&python)
        .args(["-m", "pip", "--version"])
        .output()
    {
        Err(e) if e.kind() == io::ErrorKind::NotFound => bail!(
            "cannot fetch MuJoCo {VERSION}: `{python}` not found; install Python 3 with pip, \
             or set {LINK_DIR_VAR} to a directory holding libmujoco.so {VERSION}"
        ),
        Err(e) => bail!("cannot fetch MuJoCo {VERSION}: cannot run `{python}`: {e}"),
        Ok(out) if !out.status.success() => bail!(
            "cannot fetch MuJoCo {VERSION}: `{python} -m pip` is not available ({}); install pip, \
             or set {LINK_DIR_VAR} to a directory holding libmujoco.so {VERSION}",
            last_line(&out.stderr)
        ),
        Ok(_) => {}
    }
    fs::create_dir_all(wheel_dir)
        .with_context(|| format!("cannot create {}", wheel_dir.display()))?;
    eprintln!("xtask: fetching the mujoco=={VERSION} wheel from PyPI (about 26 MB)");
    let out = Command::new(&python)
        .args(["-m", "pip", "download", "--no-deps", "--only-binary=:all:"])
        .arg(format!("mujoco=={VERSION}"))
        .arg("--dest")
        .arg(wheel_dir)
        .args(["--quiet", "--disable-pip-version-check"])
        .output()
        .with_context(|| format!("cannot run `{python} -m pip download`"))?;
    if !out.status.success() {
        bail!(
            "`{python} -m pip download mujoco=={VERSION}` failed: {}",
            last_line(&out.stderr)
        );
    }
    find_wheel(wheel_dir)?.with_context(|| {
        format!(
            "`pip download` succeeded but left no mujoco-{VERSION} wheel in {}",
            wheel_dir.display()
        )
    })
}

/// The last non-empty line of a command's stderr: pip's actual complaint.
fn last_line(stderr: &[u8]) -> String {
    String::from_utf8_lossy(stderr)
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no message")
        .trim()
        .to_string()
}

/// Copies `mujoco/libmujoco.so.3.17.0` out of the wheel (a zip archive),
/// through a temporary file so an interrupted copy never looks complete.
fn extract_library(wheel: &Path, dest: &Path) -> Result<()> {
    let member = format!("mujoco/{}", versioned_name());
    let file = fs::File::open(wheel).with_context(|| format!("cannot open {}", wheel.display()))?;
    let mut archive = zip::ZipArchive::new(file)
        .with_context(|| format!("{} is not a readable wheel", wheel.display()))?;
    let mut entry = archive
        .by_name(&member)
        .with_context(|| format!("{} has no {member}", wheel.display()))?;
    let partial = dest.with_extension("partial");
    let mut out = fs::File::create(&partial)
        .with_context(|| format!("cannot create {}", partial.display()))?;
    io::copy(&mut entry, &mut out)
        .with_context(|| format!("cannot extract {member} from {}", wheel.display()))?;
    out.sync_all()?;
    drop(out);
    fs::rename(&partial, dest).with_context(|| format!("cannot write {}", dest.display()))
}

/// dlopen the library and ask it its version: catches a truncated file, a
/// wrong architecture or a different MuJoCo release.
fn check_loads(path: &Path) -> Result<()> {
    // SAFETY: loading libmujoco runs only its static initialisers, and the
    // two functions called take no arguments and return a number and a
    // static C string, as mujoco.h declares.
    unsafe {
        let lib = libloading::Library::new(path)
            .with_context(|| format!("{} does not load", path.display()))?;
        let version: libloading::Symbol<unsafe extern "C" fn() -> i32> =
            lib.get(b"mj_version\0")
                .with_context(|| format!("{} has no mj_version", path.display()))?;
        let found = version();
        if found != VERSION_NUMBER {
            let text: libloading::Symbol<unsafe extern "C" fn() -> *const std::ffi::c_char> =
                lib.get(b"mj_versionString\0")?;
            let text = CStr::from_ptr(text()).to_string_lossy().into_owned();
            bail!(
                "{} is MuJoCo {text}, but mujoco-rs 7.0.0 needs {VERSION}",
                path.display()
            );
        }
    }
    Ok(())
}
