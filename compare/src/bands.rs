//! Bands that give the paper's words a number, shared by the metrics, the
//! gates and the claims so that "settled" means the same everywhere.

/// |θ − θ_d| below this (rad) counts as "at the heading": a run has settled
/// from the first sample after which it stays inside. 0.02 rad (1.1°) is
/// about 1 % of the 0.5–0.8 rad the paper's closed loops start away from
/// their target, and two orders above the engines' final heading
/// differences at dt = 1e-3 (≤ 8.6e-3 rad).
pub const HEADING_BAND: f64 = 0.02;
