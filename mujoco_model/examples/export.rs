//! Writes a scenario's MJCF to stdout, as `landfish export-mjcf` will:
//! `cargo run --release -p mujoco_model --example export -- locked > locked.xml`

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "locked".to_string());
    let scenario = models::Scenario::resolve(&name).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    match mujoco_model::export_mjcf(&scenario) {
        Ok(text) => print!("{text}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1)
        }
    }
}
