//! Why no model could be made.

/// Why no model could be made: one line naming the cause.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjcfError {
    /// The parameters leave no positive mass or inertia for the tail once
    /// the wheel's share is taken out ([`crate::layout::Layout::new`]).
    #[error("cannot compensate the wheel: {0}")]
    Infeasible(String),
    /// The wheel's contact cannot carry its preload at a sane depth
    /// ([`crate::compile::build`]).
    #[error("the wheel cannot rest on the ground: {0}")]
    Contact(String),
    /// MuJoCo rejected the generated model.
    #[error("MuJoCo does not load the generated MJCF: {0}")]
    Load(String),
}
