//! The landfish as a rapier2d (f64) multibody whose no-slip wheel is a joint solved by rapier (issue: rapier engine). Not built yet.
