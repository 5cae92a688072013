//! Where the extension module finds libmujoco at import time. The package
//! imports `mujoco` first, so the official wheel's `libmujoco.so.3.17.0` is
//! already loaded and is shared by its SONAME wherever pip installed it.
//! For an import of the extension alone this adds runpath entries:
//! - `$ORIGIN/../mujoco`: that wheel's copy, when it is installed beside
//!   this package in the same site-packages (the package depends on it at
//!   the version mujoco-rs links);
//! - the directory it was linked against (MUJOCO_DYNAMIC_LINK_DIR, the
//!   workspace's `.mujoco/lib` that `cargo xtask setup` fills), for a build
//!   used where it was made.
//!
//! `.cargo/config.toml`'s `$ORIGIN`-relative entries for the workspace's
//! binaries come first in the runpath and find nothing from site-packages.
//! The build reads MUJOCO_DYNAMIC_LINK_DIR from that config, so it must run
//! inside the checkout (`pip install ./python` builds in place).

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,$ORIGIN/../mujoco");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,{dir}");
    }
}
