//! Gives this crate's own tests, benches and examples an absolute rpath to
//! the MuJoCo library they link, so they run from any CARGO_TARGET_DIR. The
//! `$ORIGIN`-relative rpath in .cargo/config.toml covers the default target
//! directory, and with it the `landfish` binary.

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
