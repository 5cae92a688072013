//! Gives the benches an absolute rpath to the MuJoCo library they link, so
//! they run from any CARGO_TARGET_DIR (as mujoco_model's build script does
//! for its own targets; the `$ORIGIN`-relative rpath of .cargo/config.toml
//! only covers the default target directory).

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
