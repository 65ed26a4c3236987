//! Sparse Jacobians for the implicit stepper: a system that knows which `∂f_i/∂x_j` can
//! be non-zero ([`Sparsity`], from [`Flow::sparsity`](crate::Flow::sparsity)) gets its
//! Jacobian by coloured dual passes ([`ColouredJacobian`]: columns that share no row are
//! seeded together) and its Newton matrix factored as a band ([`BandLu`]) in the order the
//! system names (a lumped-mass cable: node after node along the chain, the vehicle last).

mod band;
mod coloured;
mod pattern;

pub use band::BandLu;
pub use coloured::ColouredJacobian;
pub use pattern::{Pattern, Sparsity};
