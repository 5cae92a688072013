//! Where the extension module finds libmujoco at import time, in order:
//! - `$ORIGIN/../mujoco`: the official `mujoco` wheel's own copy, installed
//!   beside this package in the same site-packages (the package depends on
//!   that wheel at the version mujoco-rs links);
//! - the directory it was linked against (MUJOCO_DYNAMIC_LINK_DIR, the
//!   workspace's `.mujoco/lib` that `cargo xtask setup` fills), for a build
//!   used where it was made.
//!
//! Both are the same release; the dynamic loader takes the first it finds.

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,$ORIGIN/../mujoco");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,{dir}");
    }
}
