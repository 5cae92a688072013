//! The analytic crate's integration tests, in one binary to cut link time.

mod common;
mod full_coordinates;
mod integrators;
mod switch_times;
