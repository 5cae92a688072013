//! Engine names as users write them: a registry name, optionally the
//! engine's settings in brackets, optionally a mutant's scaled parameters,
//! `BASE[KEY=VALUE,…]+PARAM*FACTOR…` (`mujoco[impratio=10,cone=pyramidal]`,
//! `rapier[substeps=8]+m_h*1.02`), and lists of them separated by commas.
//! The one parser of that syntax: every flag, sweep and Python argument
//! that takes an engine name goes through it, by way of the registry
//! ([`crate::engines`]), which knows which settings each engine takes.
//!
//! A name's settings are kept in the canonical form [`mujoco_settings`] and
//! [`rapier_settings`] give them: in the order of the engine's key table
//! (`defaults` first), each value in one spelling (numbers in Rust's
//! shortest round-trip form without a trailing `.0`), so that the same
//! settings make the same name wherever they are written and whatever
//! their order. A mutant's factors keep the user's spelling.
//!
//! Names become file names through [`file_stem`], which escapes the syntax's
//! characters one to one.

use compare::mutant::Param;
use mujoco_model::{Cone, TimeConstant, INTEGRATORS};
use rapier_model::SolverSettings;

/// Splits a comma-separated list of names at its top-level commas (those
/// outside brackets, so that `mujoco[a=1,b=2],rapier` is two names), each
/// trimmed; the message where a bracket is unbalanced.
pub fn split_list(list: &str) -> Result<Vec<&str>, String> {
    let mut names = Vec::new();
    let mut depth = 0usize;
    let mut start = 0;
    for (i, c) in list.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => {
                depth = depth.checked_sub(1).ok_or_else(|| {
                    format!("`{list}`: a `]` at character {} closes no `[`", i + 1)
                })?
            }
            ',' if depth == 0 => {
                names.push(list[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    if depth > 0 {
        return Err(format!("`{list}`: a `[` is not closed"));
    }
    names.push(list[start..].trim());
    Ok(names)
}

/// One `KEY=VALUE` (or a bare word such as `defaults`) of a name's
/// settings, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Setting<'a> {
    pub key: &'a str,
    pub value: Option<&'a str>,
}

/// One `+PARAM*FACTOR` of a mutant's name; `factor` as written, trimmed.
#[derive(Debug, Clone, PartialEq)]
pub struct Mutation<'a> {
    pub param: Param,
    pub scale: f64,
    pub factor: &'a str,
}

/// An engine name taken apart: what it says, not yet whether the engine
/// takes those settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed<'a> {
    /// The registry name.
    pub base: &'a str,
    /// The settings in brackets, in the order written (none without
    /// brackets, or with empty ones).
    pub settings: Vec<Setting<'a>>,
    pub mutations: Vec<Mutation<'a>>,
}

/// The registry name a name starts with: everything before its settings or
/// its first mutation.
pub fn base(name: &str) -> &str {
    let end = name.find(['[', '+']).unwrap_or(name.len());
    name[..end].trim()
}

/// Parses `BASE[SETTINGS]+PARAM*FACTOR…`; the message says what is wrong.
pub fn parse(name: &str) -> Result<Parsed<'_>, String> {
    let name = name.trim();
    let base = base(name);
    let mut rest = name[name.find(['[', '+']).unwrap_or(name.len())..].trim_start();
    let mut settings = Vec::new();
    if let Some(inner) = rest.strip_prefix('[') {
        let close = inner
            .find(']')
            .ok_or_else(|| "its `[` is not closed".to_string())?;
        let body = &inner[..close];
        if body.contains('[') {
            return Err("settings cannot be nested in brackets".to_string());
        }
        for item in body.split(',').map(str::trim) {
            if item.is_empty() {
                if body.trim().is_empty() {
                    break;
                }
                return Err("an empty setting between commas".to_string());
            }
            let setting = match item.split_once('=') {
                Some((key, value)) => Setting {
                    key: key.trim(),
                    value: Some(value.trim()),
                },
                None => Setting {
                    key: item,
                    value: None,
                },
            };
            if settings.iter().any(|s: &Setting| s.key == setting.key) {
                return Err(format!("{base}'s `{}` is given twice", setting.key));
            }
            settings.push(setting);
        }
        rest = inner[close + 1..].trim_start();
    }
    if rest.contains('[') || rest.contains(']') {
        return Err(
            "settings go in one pair of brackets right after the engine's name".to_string(),
        );
    }
    let mutations = if rest.is_empty() {
        Vec::new()
    } else {
        let rest = rest
            .strip_prefix('+')
            .ok_or_else(|| format!("`{rest}` after the settings is not +PARAM*FACTOR"))?;
        mutation_parts(rest)
            .into_iter()
            .map(mutation)
            .collect::<Result<_, _>>()?
    };
    Ok(Parsed {
        base,
        settings,
        mutations,
    })
}

/// The `PARAM*FACTOR` parts of `a*1.02+b*1e+0`: split at every `+` but
/// an exponent's sign (a `+` right after the `e` or `E` of a number).
fn mutation_parts(text: &str) -> Vec<&str> {
    let bytes = text.as_bytes();
    let mut parts = Vec::new();
    let mut start = 0;
    for (i, &b) in bytes.iter().enumerate() {
        let exponent_sign = i >= 2
            && matches!(bytes[i - 1], b'e' | b'E')
            && (bytes[i - 2].is_ascii_digit() || bytes[i - 2] == b'.');
        if b == b'+' && !exponent_sign {
            parts.push(&text[start..i]);
            start = i + 1;
        }
    }
    parts.push(&text[start..]);
    parts
}

fn mutation(part: &str) -> Result<Mutation<'_>, String> {
    let (param, factor) = part
        .split_once('*')
        .ok_or_else(|| format!("`{part}` is not PARAM*FACTOR"))?;
    let param = Param::from_name(param.trim()).ok_or_else(|| {
        let known: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
        format!(
            "unknown parameter `{}` (known: {})",
            param.trim(),
            known.join(", ")
        )
    })?;
    let factor = factor.trim();
    let scale = factor
        .parse::<f64>()
        .ok()
        .filter(|f| f.is_finite() && *f > 0.0)
        .ok_or_else(|| format!("factor `{factor}` must be a number > 0"))?;
    Ok(Mutation {
        param,
        scale,
        factor,
    })
}

impl Parsed<'_> {
    /// The name with `settings` (canonical, as [`mujoco_settings`] or
    /// [`rapier_settings`] give them) and the mutations as written.
    pub fn canonical(&self, settings: &[String]) -> String {
        let mut name = self.base.to_string();
        if !settings.is_empty() {
            name.push('[');
            name.push_str(&settings.join(","));
            name.push(']');
        }
        for m in &self.mutations {
            name.push_str(&format!("+{}*{}", m.param.name(), m.factor));
        }
        name
    }
}

/// MuJoCo's settings keys, in canonical order (`defaults` first).
pub const MUJOCO_KEYS: [&str; 14] = [
    "defaults",
    "timeconst_steps",
    "timeconst",
    "dampratio",
    "solimp",
    "impratio",
    "cone",
    "noslip_iterations",
    "noslip_tolerance",
    "integrator",
    "tolerance",
    "iterations",
    "substeps",
    "preload",
];

/// rapier's settings keys (both rapier engines), in canonical order.
pub const RAPIER_KEYS: [&str; 2] = ["substeps", "pgs_iterations"];

/// `settings` applied to `base`, the settings of the engine `engine`
/// (`mujoco`), in canonical order and spelling; the message names the key
/// and the engine.
pub fn mujoco_settings(
    engine: &str,
    base: mujoco_model::Settings,
    settings: &[Setting],
) -> Result<(mujoco_model::Settings, Vec<String>), String> {
    let mut s = base;
    let given = ordered(engine, &MUJOCO_KEYS, settings)?;
    if given.iter().any(|g| g.key == "timeconst")
        && given.iter().any(|g| g.key == "timeconst_steps")
    {
        return Err(format!(
            "{engine}'s `timeconst` (s) and `timeconst_steps` (physics steps) are one time constant: give one of them"
        ));
    }
    let mut canonical = Vec::new();
    for g in &given {
        let v = Value {
            engine,
            key: g.key,
            text: g.value,
        };
        let spelled = match g.key {
            "defaults" => {
                v.none()?;
                s = s.mujoco_defaults();
                canonical.push("defaults".to_string());
                continue;
            }
            "timeconst_steps" => {
                // MuJoCo raises a time constant below two physics steps to
                // two (refsafe): a smaller one would run as 2 under its name.
                let n = v.number(
                    |x| x >= 2.0,
                    "a number ≥ 2 (MuJoCo raises a smaller one to 2)",
                )?;
                s.timeconst = TimeConstant::Steps(n);
                number(n)
            }
            "timeconst" => {
                let t = v.number(|x| x > 0.0, "a number of seconds > 0")?;
                s.timeconst = TimeConstant::Seconds(t);
                number(t)
            }
            "dampratio" => {
                s.dampratio = v.number(|x| x > 0.0, "a number > 0")?;
                number(s.dampratio)
            }
            "solimp" => {
                s.solimp = v.solimp()?;
                s.solimp.map(number).join(":")
            }
            "impratio" => {
                s.impratio = v.number(|x| x > 0.0, "a number > 0")?;
                number(s.impratio)
            }
            "cone" => {
                s.cone = match v.word(&["elliptic", "pyramidal"])? {
                    "elliptic" => Cone::Elliptic,
                    _ => Cone::Pyramidal,
                };
                s.cone.name().to_string()
            }
            "noslip_iterations" => {
                s.noslip_iterations = v.whole(0)?;
                s.noslip_iterations.to_string()
            }
            "noslip_tolerance" => {
                s.noslip_tolerance = v.number(|x| x >= 0.0, "a number ≥ 0")?;
                number(s.noslip_tolerance)
            }
            "integrator" => {
                s.integrator = v.word(&INTEGRATORS)?;
                s.integrator.to_string()
            }
            "tolerance" => {
                s.tolerance = v.number(|x| x >= 0.0, "a number ≥ 0")?;
                number(s.tolerance)
            }
            "iterations" => {
                s.iterations = v.whole(1)?;
                s.iterations.to_string()
            }
            "substeps" => {
                s.substeps = v.whole(1)?;
                s.substeps.to_string()
            }
            "preload" => {
                s.load_per_wheel_mass = v.number(|x| x > 0.0, "a number of m/s² > 0")?;
                number(s.load_per_wheel_mass)
            }
            other => unreachable!("`{other}` is in MUJOCO_KEYS"),
        };
        canonical.push(format!("{}={spelled}", g.key));
    }
    Ok((s, canonical))
}

/// `settings` applied to rapier's defaults, for the engine `engine`
/// (`rapier` or `rapier-impulse`), in canonical order and spelling.
pub fn rapier_settings(
    engine: &str,
    settings: &[Setting],
) -> Result<(SolverSettings, Vec<String>), String> {
    let mut s = SolverSettings::default();
    let mut canonical = Vec::new();
    for g in ordered(engine, &RAPIER_KEYS, settings)? {
        let v = Value {
            engine,
            key: g.key,
            text: g.value,
        };
        let n: u32 = v.whole(1)?;
        match g.key {
            "substeps" => s.substeps = n as usize,
            "pgs_iterations" => s.pgs_iterations = n as usize,
            other => unreachable!("`{other}` is in RAPIER_KEYS"),
        }
        canonical.push(format!("{}={n}", g.key));
    }
    Ok((s, canonical))
}

/// `settings` in the order of `keys`, each key known to `engine`.
fn ordered<'a>(
    engine: &str,
    keys: &[&str],
    settings: &[Setting<'a>],
) -> Result<Vec<Setting<'a>>, String> {
    if let Some(unknown) = settings.iter().find(|s| !keys.contains(&s.key)) {
        let owner = if MUJOCO_KEYS.contains(&unknown.key) && !keys.contains(&unknown.key) {
            "; it is a setting of mujoco".to_string()
        } else if RAPIER_KEYS.contains(&unknown.key) {
            "; it is a setting of rapier and rapier-impulse".to_string()
        } else {
            String::new()
        };
        return Err(format!(
            "{engine} has no setting `{}` (its settings: {}){owner}",
            unknown.key,
            keys.join(", ")
        ));
    }
    let mut given = settings.to_vec();
    given.sort_by_key(|s| keys.iter().position(|k| *k == s.key));
    Ok(given)
}

/// A setting's value, read for one key of one engine.
struct Value<'a> {
    engine: &'a str,
    key: &'a str,
    text: Option<&'a str>,
}

impl<'a> Value<'a> {
    fn bad(&self, wanted: &str) -> String {
        match self.text {
            Some(text) => format!(
                "{}'s `{}` must be {wanted}, not `{text}`",
                self.engine, self.key
            ),
            None => format!(
                "{}'s `{}` needs a value: `{}=VALUE`, VALUE {wanted}",
                self.engine, self.key, self.key
            ),
        }
    }

    fn none(&self) -> Result<(), String> {
        match self.text {
            None => Ok(()),
            Some(text) => Err(format!(
                "{}'s `{}` takes no value (`{}`, not `{}={text}`)",
                self.engine, self.key, self.key, self.key
            )),
        }
    }

    fn number(&self, ok: impl Fn(f64) -> bool, wanted: &str) -> Result<f64, String> {
        self.text
            .and_then(|t| t.parse::<f64>().ok())
            .filter(|x| x.is_finite() && ok(*x))
            .ok_or_else(|| self.bad(wanted))
    }

    fn whole(&self, least: u32) -> Result<u32, String> {
        let wanted = format!("a whole number ≥ {least}");
        self.text
            .filter(|t| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|t| t.parse::<u32>().ok())
            .filter(|n| *n >= least)
            .ok_or_else(|| self.bad(&wanted))
    }

    fn word(&self, words: &[&'static str]) -> Result<&'static str, String> {
        let wanted = format!("one of {}", words.join(", "));
        self.text
            .and_then(|t| words.iter().find(|w| **w == t).copied())
            .ok_or_else(|| self.bad(&wanted))
    }

    /// MuJoCo's five solimp numbers, colon-separated: d0, d_width and the
    /// midpoint in (0, 1), the width (m) > 0, the power ≥ 1.
    fn solimp(&self) -> Result<[f64; 5], String> {
        let wanted = "five numbers D0:DWIDTH:WIDTH:MIDPOINT:POWER, \
                      D0, DWIDTH, MIDPOINT in (0, 1), WIDTH (m) > 0, POWER ≥ 1";
        let numbers: Vec<f64> = self
            .text
            .map(|t| t.split(':').map(|x| x.trim().parse::<f64>()).collect())
            .and_then(|r: Result<Vec<f64>, _>| r.ok())
            .ok_or_else(|| self.bad(wanted))?;
        let unit = |x: f64| x > 0.0 && x < 1.0;
        match numbers[..] {
            [d0, dwidth, width, midpoint, power]
                if unit(d0)
                    && unit(dwidth)
                    && unit(midpoint)
                    && width > 0.0
                    && width.is_finite()
                    && power >= 1.0
                    && power.is_finite() =>
            {
                Ok([d0, dwidth, width, midpoint, power])
            }
            _ => Err(self.bad(wanted)),
        }
    }
}

/// A number in one spelling: Rust's shortest round-trip form, without the
/// `.0` of a whole number (`10`, `0.001`, `1e-8`).
fn number(x: f64) -> String {
    let text = format!("{x:?}");
    text.strip_suffix(".0").map(str::to_string).unwrap_or(text)
}

/// A name as a file name (no extension): letters, digits, `.`, `_` and `-`
/// stay, and every other character becomes `~` and a letter (`[` `~b`,
/// `]` `~d`, `=` `~e`, `,` `~c`, `:` `~k`, `+` `~p`, `*` `~x`, `~` `~~`) or,
/// for anything else, `~u` and its code point in six hex digits. The escapes
/// are a prefix code, so two different names never give the same file name;
/// a plain registry name is its own file name.
pub fn file_stem(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        match c {
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') => out.push(c),
            '[' => out.push_str("~b"),
            ']' => out.push_str("~d"),
            '=' => out.push_str("~e"),
            ',' => out.push_str("~c"),
            ':' => out.push_str("~k"),
            '+' => out.push_str("~p"),
            '*' => out.push_str("~x"),
            '~' => out.push_str("~~"),
            c => out.push_str(&format!("~u{:06x}", u32::from(c))),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_split_at_top_level_commas_only() {
        assert_eq!(
            split_list("mujoco[a=1,b=2], rapier ,rapier+m_h*1e+0").unwrap(),
            ["mujoco[a=1,b=2]", "rapier", "rapier+m_h*1e+0"]
        );
        assert_eq!(split_list("mujoco").unwrap(), ["mujoco"]);
        assert!(split_list("mujoco[a=1,rapier").is_err());
        assert!(split_list("mujoco]a=1[").is_err());
    }

    #[test]
    fn names_are_taken_apart() {
        let p = parse("mujoco[impratio=10, cone=pyramidal]+m_h*1e+0+a*2").unwrap();
        assert_eq!(p.base, "mujoco");
        assert_eq!(
            p.settings,
            [
                Setting {
                    key: "impratio",
                    value: Some("10")
                },
                Setting {
                    key: "cone",
                    value: Some("pyramidal")
                }
            ]
        );
        let scales: Vec<(Param, f64)> = p.mutations.iter().map(|m| (m.param, m.scale)).collect();
        assert_eq!(scales, [(Param::MH, 1.0), (Param::A, 2.0)]);
        assert_eq!(parse("rapier-impulse").unwrap().base, "rapier-impulse");
        assert_eq!(parse("mujoco[]").unwrap().settings, []);
        let defaults = parse("mujoco[defaults]").unwrap();
        assert_eq!(defaults.settings[0].value, None);
        for (bad, needle) in [
            ("mujoco[a=1,a=2]", "mujoco's `a` is given twice"),
            ("mujoco[a=1", "not closed"),
            ("mujoco[a=1]x", "not +PARAM*FACTOR"),
            ("mujoco[a=1][b=2]", "one pair of brackets"),
            ("mujoco[a=1,,b=2]", "empty setting"),
            ("rapier+m_h*1e+", "factor `1e+`"),
        ] {
            let e = parse(bad).err().unwrap_or_else(|| panic!("{bad} parsed"));
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn the_same_settings_make_the_same_name() {
        let name = |text: &str| {
            let p = parse(text).unwrap();
            let (_, canonical) =
                mujoco_settings("mujoco", mujoco_model::Settings::default(), &p.settings).unwrap();
            p.canonical(&canonical)
        };
        let a = name("mujoco[impratio=10.0,cone=pyramidal]+m_h*1.02");
        assert_eq!(a, "mujoco[impratio=10,cone=pyramidal]+m_h*1.02");
        assert_eq!(name("mujoco[cone=pyramidal, impratio=1e1]+m_h*1.02"), a);
        assert_eq!(
            name("mujoco[tolerance=1e-8,defaults,solimp=0.9:0.95:1e-3:0.5:2]"),
            "mujoco[defaults,solimp=0.9:0.95:0.001:0.5:2,tolerance=1e-8]"
        );
        assert_eq!(name("mujoco[]"), "mujoco");
        // A canonical name reads back as itself.
        for canonical in [
            a,
            name("mujoco[defaults,solimp=0.9:0.95:1e-3:0.5:2,timeconst=2e-2]"),
        ] {
            assert_eq!(name(&canonical), canonical);
        }
    }

    #[test]
    fn mujoco_settings_are_applied_and_checked() {
        let apply = |text: &str| {
            let p = parse(text).unwrap();
            mujoco_settings("mujoco", mujoco_model::Settings::default(), &p.settings)
                .map(|(s, _)| s)
        };
        let s = apply("mujoco[impratio=10,noslip_iterations=0,cone=pyramidal,integrator=RK4,timeconst=0.01,dampratio=0.5,iterations=7,tolerance=0,substeps=2]").unwrap();
        assert_eq!(s.impratio, 10.0);
        assert_eq!(s.noslip_iterations, 0);
        assert_eq!(s.cone, Cone::Pyramidal);
        assert_eq!(s.integrator, "RK4");
        assert_eq!(s.timeconst, TimeConstant::Seconds(0.01));
        assert_eq!((s.dampratio, s.iterations, s.tolerance), (0.5, 7, 0.0));
        assert_eq!(s.substeps, 2);
        let d = apply("mujoco[defaults,timeconst_steps=3]").unwrap();
        assert_eq!(d.timeconst, TimeConstant::Steps(3.0));
        assert_eq!(d.cone, Cone::Pyramidal);
        assert_eq!(d.kp_steps, mujoco_model::Settings::default().kp_steps);
        for (bad, needle) in [
            ("mujoco[foo=1]", "mujoco has no setting `foo`"),
            ("mujoco[pgs_iterations=1]", "setting of rapier"),
            (
                "mujoco[impratio=-1]",
                "mujoco's `impratio` must be a number > 0, not `-1`",
            ),
            ("mujoco[impratio=x]", "`impratio`"),
            ("mujoco[impratio]", "`impratio` needs a value"),
            ("mujoco[cone=round]", "one of elliptic, pyramidal"),
            ("mujoco[integrator=euler]", "one of Euler"),
            ("mujoco[noslip_iterations=1.5]", "whole number ≥ 0"),
            ("mujoco[iterations=0]", "whole number ≥ 1"),
            ("mujoco[substeps=-1]", "`substeps`"),
            ("mujoco[timeconst_steps=1]", "≥ 2"),
            (
                "mujoco[timeconst=0.02,timeconst_steps=2]",
                "give one of them",
            ),
            ("mujoco[solimp=0.9:0.95:0.001]", "five numbers"),
            ("mujoco[solimp=0.9:1.5:0.001:0.5:2]", "`solimp`"),
            ("mujoco[defaults=1]", "takes no value"),
        ] {
            let e = apply(bad).err().unwrap_or_else(|| panic!("{bad} accepted"));
            assert!(e.contains(needle), "{bad}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn rapier_settings_are_applied_and_checked() {
        let p = parse("rapier[pgs_iterations=2,substeps=8]").unwrap();
        let (s, canonical) = rapier_settings("rapier", &p.settings).unwrap();
        assert_eq!((s.substeps, s.pgs_iterations), (8, 2));
        assert_eq!(canonical, ["substeps=8", "pgs_iterations=2"]);
        for (bad, needle) in [
            ("rapier[impratio=1]", "rapier has no setting `impratio`"),
            (
                "rapier[substeps=0]",
                "rapier's `substeps` must be a whole number ≥ 1",
            ),
            ("rapier[defaults]", "no setting `defaults`"),
        ] {
            let p = parse(bad).unwrap();
            let e = rapier_settings("rapier", &p.settings).unwrap_err();
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn file_stems_escape_one_to_one() {
        assert_eq!(file_stem("rapier-impulse"), "rapier-impulse");
        assert_eq!(
            file_stem("mujoco[impratio=10,cone=pyramidal]+m_h*1.02"),
            "mujoco~bimpratio~e10~ccone~epyramidal~d~pm_h~x1.02"
        );
        // Names that a naive replacement would merge stay apart.
        let names = [
            "a[b=c]",
            "a~bb~ec~d",
            "a(b=c)",
            "a[b=c,d=e]",
            "a[b=c]+d*e",
            "a[b=c+d*e]",
            "a~",
            "a~~",
            "a/b",
            "a~u00002f",
        ];
        let stems: std::collections::BTreeSet<String> =
            names.iter().map(|n| file_stem(n)).collect();
        assert_eq!(stems.len(), names.len(), "{stems:?}");
    }
}
