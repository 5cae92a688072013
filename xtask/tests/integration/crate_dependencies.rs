//! ARCHITECTURE.md's rules for which workspace crate may depend on which,
//! from `cargo metadata` (the manifests as cargo reads them, not as they
//! are written): `models` on none; `analytic`, `rapier_model` and
//! `mujoco_model` on `models` only, with `compare` for their tests;
//! `compare` on `models` and `analytic` only; `xtask` on none at all, in
//! any kind, so that it compiles no engine; and nothing on the crates at the
//! ends of the diagram (`benches`, the Python module, `xtask`). The fuzz
//! crate, outside the workspace, is held to its own row: `models`, and
//! `analytic` for the reference its switch-time target checks against.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::workspace;

/// What a crate may depend on among the workspace's crates.
enum Allowed {
    /// These for building (normal and build dependencies), and these with
    /// `tests` for its tests and benches (dev-dependencies).
    Only {
        build: &'static [&'static str],
        tests: &'static [&'static str],
    },
    /// Any but the crates nothing may depend on.
    AnyButTheEnds,
}

const ENGINE: Allowed = Allowed::Only {
    build: &["models"],
    tests: &["compare"],
};

/// Every member's rule: a new crate fails this test until it has one.
const RULES: &[(&str, Allowed)] = &[
    (
        "models",
        Allowed::Only {
            build: &[],
            tests: &[],
        },
    ),
    ("analytic", ENGINE),
    ("rapier_model", ENGINE),
    ("mujoco_model", ENGINE),
    (
        "compare",
        Allowed::Only {
            build: &["models", "analytic"],
            tests: &[],
        },
    ),
    ("landfish", Allowed::AnyButTheEnds),
    ("landfish-lab", Allowed::AnyButTheEnds),
    ("benches", Allowed::AnyButTheEnds),
    ("landfish-python", Allowed::AnyButTheEnds),
    (
        "xtask",
        Allowed::Only {
            build: &[],
            tests: &[],
        },
    ),
];

/// The crates at the ends of the diagram, which no crate depends on.
const ENDS: &[&str] = &["landfish-lab", "benches", "landfish-python", "xtask"];

/// A package's dependencies on `crates`: (name, kind), kind `normal`,
/// `build` or `dev`.
fn dependencies_among(package: &Value, crates: &BTreeSet<&str>) -> Vec<(String, String)> {
    package["dependencies"]
        .as_array()
        .expect("dependencies")
        .iter()
        .filter(|d| d["path"].is_string())
        .filter_map(|d| {
            let name = d["name"].as_str().expect("a dependency's name");
            let kind = d["kind"].as_str().unwrap_or("normal");
            crates
                .contains(name)
                .then(|| (name.to_string(), kind.to_string()))
        })
        .collect()
}

fn violations(name: &str, allowed: &Allowed, deps: &[(String, String)]) -> Vec<String> {
    deps.iter()
        .filter(|(dep, kind)| match allowed {
            Allowed::Only { build, tests } => {
                let ok = build.contains(&dep.as_str())
                    || (kind == "dev" && tests.contains(&dep.as_str()));
                !ok
            }
            Allowed::AnyButTheEnds => ENDS.contains(&dep.as_str()),
        })
        .map(|(dep, kind)| format!("{name} depends on {dep} ({kind})"))
        .collect()
}

#[test]
fn each_crate_depends_only_on_the_crates_architecture_allows() {
    let members = workspace::members();
    let names: BTreeSet<&str> = members.iter().map(|p| workspace::name(p)).collect();
    let ruled: BTreeSet<&str> = RULES.iter().map(|(name, _)| *name).collect();
    assert_eq!(
        names, ruled,
        "every member has a rule here, and every rule a member"
    );
    let mut wrong = Vec::new();
    for package in &members {
        let name = workspace::name(package);
        let (_, allowed) = RULES.iter().find(|(n, _)| *n == name).expect("ruled");
        wrong.extend(violations(
            name,
            allowed,
            &dependencies_among(package, &names),
        ));
    }
    assert!(
        wrong.is_empty(),
        "dependencies ARCHITECTURE.md does not allow:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_fuzz_crate_depends_on_models_and_analytic_only() {
    let metadata = workspace::metadata_of(&workspace::root().join("fuzz").join("Cargo.toml"));
    let members: BTreeSet<&str> = workspace::members()
        .iter()
        .map(|p| workspace::name(p))
        .collect();
    let fuzz = &metadata["packages"][0];
    assert_eq!(fuzz["name"], "landfish-fuzz");
    let deps = dependencies_among(fuzz, &members);
    let allowed = Allowed::Only {
        build: &["models", "analytic"],
        tests: &[],
    };
    let wrong = violations("landfish-fuzz", &allowed, &deps);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert!(
        deps.iter().any(|(dep, _)| dep == "models"),
        "the fuzz targets read scenarios through models: {deps:?}"
    );
}

#[test]
fn a_dependency_outside_the_rules_is_named_with_its_kind() {
    let deps = [
        ("models".to_string(), "normal".to_string()),
        ("compare".to_string(), "dev".to_string()),
        ("compare".to_string(), "normal".to_string()),
        ("xtask".to_string(), "build".to_string()),
    ];
    assert_eq!(
        violations("rapier_model", &ENGINE, &deps),
        [
            "rapier_model depends on compare (normal)",
            "rapier_model depends on xtask (build)"
        ]
    );
    assert_eq!(
        violations("landfish", &Allowed::AnyButTheEnds, &deps),
        ["landfish depends on xtask (build)"]
    );
}
