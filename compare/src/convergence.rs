//! Error against dt: each engine run at several steps, measured against the
//! reference at common sample times, with the observed order of accuracy
//! and the dt below which an engine stops converging.

use std::time::Duration;

use models::{Engine, Scenario, Trajectory};
use serde::Serialize;

use crate::difference::max_momentum_heading_error;
use crate::error::CompareError;
use crate::metrics::{timed_run, TimedRun};
use crate::reference;
use crate::shadow;
use crate::store::{Kept, Storage};

/// The dts of a convergence study unless the user gives others (s). Each
/// divides the built-ins' sample interval of 0.01 s, so a study samples
/// where a comparison does, and can take a comparison's runs at dt, dt/2
/// and dt/4 ([`Known`]) instead of making them again.
pub const DEFAULT_DTS: [f64; 5] = [5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];
/// An engine "stops converging" where halving dt shrinks its error by less
/// than this factor (order below 0.5); first order gives 2, RK4 16.
pub const STALL_RATIO: f64 = std::f64::consts::SQRT_2;

/// One engine at one dt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    pub dt: f64,
    /// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| over the run; `None` if the run failed.
    pub error: Option<f64>,
    /// Observed order between the previous (larger) dt and this one.
    pub order: Option<f64>,
    /// Wall time per simulated second (s/s).
    pub cost: Option<f64>,
    /// The largest shadow-window error (windows of about 1 s, a whole
    /// number of samples), and its observed order from the previous dt.
    pub shadow: Option<f64>,
    pub shadow_order: Option<f64>,
    pub failure: Option<String>,
}

/// One engine's convergence study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Study {
    pub engine: String,
    pub points: Vec<Point>,
    /// Least-squares order over the points that still converge.
    pub fitted_order: Option<f64>,
    /// The first dt at which halving stopped paying (error ratio below
    /// √2): the engine's floor sets in at or below it.
    pub floor_dt: Option<f64>,
    pub floor_error: Option<f64>,
}

/// A sample interval that is a whole number of steps of every dt and at
/// least `wanted` (s) — `wanted` itself where it is one already — or an
/// error naming a dt that is not a whole number of nanoseconds.
pub fn common_sample(dts: &[f64], wanted: f64) -> Result<f64, CompareError> {
    const UNIT: f64 = 1e-9;
    let mut lcm: u64 = 1;
    for &dt in dts {
        let units = (dt / UNIT).round();
        if !(dt > 0.0 && dt.is_finite()) || units < 1.0 || ((units * UNIT - dt) / dt).abs() > 1e-9 {
            return Err(CompareError::Steps(format!(
                "{dt} must be a positive whole number of nanoseconds"
            )));
        }
        let units = units as u64;
        lcm = lcm / gcd(lcm, units) * units;
    }
    let wanted_units = (wanted / UNIT).round();
    if wanted_units >= 1.0
        && ((wanted_units * UNIT - wanted) / wanted).abs() <= 1e-9
        && (wanted_units as u64).is_multiple_of(lcm)
    {
        return Ok(wanted);
    }
    let step = lcm as f64 * UNIT;
    Ok((wanted / step).ceil().max(1.0) * step)
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// A run made already (by a comparison), offered to a study: used where
/// its scenario is exactly the one the study would run at that dt.
pub struct Known<'a> {
    pub scenario: &'a Scenario,
    pub trajectory: &'a Trajectory,
    /// The run's wall time, for the study's cost per simulated second.
    pub wall_time: Duration,
}

/// Runs `engine` at every dt of `dts` (largest first) on `scenario`.
pub fn study(engine: &dyn Engine, scenario: &Scenario, dts: &[f64]) -> Result<Study, CompareError> {
    study_reusing(engine, scenario, dts, &[])
}

/// [`study`], taking from `known` every run it would otherwise make again.
pub fn study_reusing(
    engine: &dyn Engine,
    scenario: &Scenario,
    dts: &[f64],
    known: &[Known],
) -> Result<Study, CompareError> {
    if dts.len() < 2 {
        return Err(CompareError::Steps(
            "give at least two steps to see convergence".to_string(),
        ));
    }
    let sample = common_sample(dts, scenario.sample)?;
    let at = |dt: f64| -> Result<Scenario, CompareError> {
        let mut s = scenario.clone();
        s.dt = dt;
        s.sample = sample;
        s.validate()?;
        Ok(s)
    };
    let reference = reference::record(&at(dts[0])?, Storage::Auto)?;
    let window = (shadow::DEFAULT_WINDOW / sample).round().max(1.0) * sample;
    let mut points: Vec<Point> = Vec::new();
    for &dt in dts {
        let s = at(dt)?;
        let run = match known.iter().find(|k| *k.scenario == s) {
            Some(k) => TimedRun {
                result: Ok(Kept::Memory(k.trajectory.clone())),
                wall_time: k.wall_time,
            },
            None => timed_run(engine, &s, Storage::Auto)?,
        };
        let point = match run.result {
            Ok(trajectory) => {
                let error = max_momentum_heading_error(&trajectory, &reference);
                let shadow = shadow::shadow(&s, &trajectory, window)?.max;
                trajectory.check()?;
                reference.check()?;
                let previous = points.last();
                Point {
                    dt,
                    error: Some(error),
                    order: previous.and_then(|p| p.error.map(|e| order(e, error, p.dt, dt))),
                    cost: Some(run.wall_time.as_secs_f64() / s.duration),
                    shadow: Some(shadow),
                    shadow_order: previous
                        .and_then(|p| p.shadow.map(|e| order(e, shadow, p.dt, dt))),
                    failure: None,
                }
            }
            Err(e) => Point {
                dt,
                error: None,
                order: None,
                cost: None,
                shadow: None,
                shadow_order: None,
                failure: Some(e.to_string()),
            },
        };
        points.push(point);
    }
    Ok(summarize(engine.name(), points))
}

fn order(e_coarse: f64, e_fine: f64, dt_coarse: f64, dt_fine: f64) -> f64 {
    (e_coarse / e_fine).ln() / (dt_coarse / dt_fine).ln()
}

fn summarize(engine: &str, points: Vec<Point>) -> Study {
    // The floor: the first point whose error fell by less than STALL_RATIO
    // per halving of dt, judged from the previous point.
    let floor = points
        .windows(2)
        .find_map(|w| match (w[0].error, w[1].error) {
            (Some(a), Some(b)) => {
                let halvings = (w[0].dt / w[1].dt).log2();
                (a / b < STALL_RATIO.powf(halvings)).then_some(&w[0])
            }
            _ => None,
        });
    let converging: Vec<(f64, f64)> = points
        .iter()
        .take_while(|p| floor.is_none_or(|f| p.dt >= f.dt))
        .filter_map(|p| p.error.filter(|e| *e > 0.0).map(|e| (p.dt.ln(), e.ln())))
        .collect();
    Study {
        engine: engine.to_string(),
        fitted_order: fit_slope(&converging),
        floor_dt: floor.map(|p| p.dt),
        floor_error: floor.and_then(|p| p.error),
        points,
    }
}

/// Least-squares slope of y against x, for at least two points.
fn fit_slope(xy: &[(f64, f64)]) -> Option<f64> {
    if xy.len() < 2 {
        return None;
    }
    let n = xy.len() as f64;
    let mx = xy.iter().map(|p| p.0).sum::<f64>() / n;
    let my = xy.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_sample_is_a_multiple_of_every_dt() {
        // The built-ins' own sample, exactly: a study shares their runs.
        assert_eq!(common_sample(&DEFAULT_DTS, 0.01).unwrap(), 0.01);
        assert_eq!(common_sample(&[1e-3], 0.01).unwrap(), 0.01);
        let s = common_sample(&[4e-3, 2e-3, 1e-3], 0.01).unwrap();
        assert!((s - 0.012).abs() < 1e-15, "{s}");
        let s = common_sample(&[3e-3], 0.01).unwrap();
        assert!((s - 0.012).abs() < 1e-15, "{s}");
        assert!(common_sample(&[1e-3, 1.5e-12], 0.01).is_err());
    }

    #[test]
    fn a_study_takes_a_known_run_only_of_its_own_scenario() {
        let mut scenario = models::builtin("sine").unwrap();
        scenario.duration = 1.0;
        let dts = [2e-3, 1e-3];
        let engine = analytic::Rk4Engine;
        let fresh = study(&engine, &scenario, &dts).unwrap();
        // A run that is not the engine's own (the reference's), offered as
        // the run at 1e-3: taken where its scenario is the study's, so the
        // error there changes; ignored where it is sampled otherwise.
        let at_1e3 = Scenario {
            dt: 1e-3,
            ..scenario.clone()
        };
        let other = reference::run(&at_1e3).unwrap();
        let offered = |s: &Scenario| {
            let known = [Known {
                scenario: s,
                trajectory: &other,
                wall_time: Duration::ZERO,
            }];
            study_reusing(&engine, &scenario, &dts, &known).unwrap()
        };
        let taken = offered(&at_1e3);
        assert_eq!(taken.points[0].error, fresh.points[0].error);
        assert_ne!(taken.points[1].error, fresh.points[1].error);
        assert_eq!(taken.points[1].cost, Some(0.0));
        let resampled = Scenario {
            sample: 0.02,
            ..at_1e3.clone()
        };
        let ignored = offered(&resampled);
        assert_eq!(ignored.points[1].error, fresh.points[1].error);
    }

    fn point(dt: f64, error: f64) -> Point {
        Point {
            dt,
            error: Some(error),
            order: None,
            cost: None,
            shadow: None,
            shadow_order: None,
            failure: None,
        }
    }

    #[test]
    fn a_floor_is_found_where_halving_stops_paying() {
        // Halving from 1e-3 to 5e-4 gains only 1.1×: the floor sets in below 1e-3.
        let s = summarize(
            "x",
            vec![
                point(4e-3, 4e-3),
                point(2e-3, 2e-3),
                point(1e-3, 1e-3),
                point(5e-4, 0.9e-3),
            ],
        );
        assert_eq!(s.floor_dt, Some(1e-3));
        assert!((s.fitted_order.unwrap() - 1.0).abs() < 1e-12);
        let s = summarize("y", vec![point(2e-3, 16e-8), point(1e-3, 1e-8)]);
        assert_eq!(s.floor_dt, None);
        assert!((s.fitted_order.unwrap() - 4.0).abs() < 1e-12);
    }
}
