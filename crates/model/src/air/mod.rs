//! The air around the vehicle (docs/model.md §5): wind `W = diag(k) V(t)` in E, with
//! `V(t)` = steady + discrete 1-cosine gust + Dryden turbulence.

mod dryden;
mod wind;

pub use dryden::{Dryden, DrydenSpec};
pub use wind::{Gust, Wind};
