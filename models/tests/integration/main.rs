//! The models crate's integration tests, in one binary to cut link time.

mod momentum_maps;
mod scenarios;
mod validation_props;
