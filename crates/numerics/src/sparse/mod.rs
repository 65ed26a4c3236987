//! Sparse Jacobians for the implicit stepper: a system that knows which `∂f_i/∂x_j` can
//! be non-zero ([`Sparsity`], from [`Flow::sparsity`](crate::Flow::sparsity)) gets its
//! Jacobian by coloured dual passes ([`ColouredJacobian`]: columns that share no row are
//! seeded together) and its Newton matrix factored as a band ([`BandLu`]) in the order the
//! system names (a lumped-mass cable: node after node along the chain, the vehicle last),
//! or, where the system names second-order states (`ṗ = v`), reduced to the other states
//! and factored block-tridiagonally ([`ReducedLu`]).

mod band;
mod block_tridiagonal;
mod coloured;
mod pattern;
mod reduced;

pub use band::BandLu;
pub use block_tridiagonal::{BlockTridiagonal, Entry};
pub use coloured::ColouredJacobian;
pub use pattern::{Pattern, Sparsity};
pub use reduced::ReducedLu;
