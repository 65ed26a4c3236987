//! The reference workload as a plain program (for profilers):
//! `cargo run --release -p tetherlyap-numerics --example lorenz_spectrum [TAU]`
//! (re-orthonormalisation interval, default 0.1).
use tetherlyap_numerics::reference_systems::Lorenz;
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig, flow_spectrum};

fn main() {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 1e4,
        tau: std::env::args()
            .nth(1)
            .map_or(0.1, |a| a.parse().expect("tau")),
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let s = flow_spectrum(
        &Lorenz::default(),
        0.0,
        &[1.0, 1.0, 1.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .expect("Lorenz run");
    println!("{:?} in {:.3} s", s.exponents, t0.elapsed().as_secs_f64());
}
