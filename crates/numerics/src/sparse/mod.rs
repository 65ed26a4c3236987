//! Sparse Jacobians for the implicit stepper: a system that knows which `∂f_i/∂x_j` can
//! be non-zero ([`Sparsity`], from [`Flow::sparsity`](crate::Flow::sparsity)) gets its
//! Jacobian by coloured dual passes ([`ColouredJacobian`]: columns that share no row are
//! seeded together) and its Newton matrix factored as a band ([`BandLu`]) in the order the
//! system names (a lumped-mass cable: node after node along the chain, the vehicle last),
//! or, where the system names second-order states (`ṗ = v`), reduced to the other states
//! and factored block-tridiagonally ([`ReducedLu`]). The tangents' `J·Q` goes by diagonals
//! where the rows form runs of equal offsets ([`Diagonals`]: a band, or a periodic one).

mod band;
mod block_tridiagonal;
mod coloured;
mod diagonals;
mod pattern;
mod reduced;

pub use band::BandLu;
pub use block_tridiagonal::{BlockTridiagonal, Entry};
pub use coloured::ColouredJacobian;
pub use diagonals::Diagonals;
pub use pattern::{Pattern, Sparsity};
pub use reduced::ReducedLu;
