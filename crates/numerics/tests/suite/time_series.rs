//! Lyapunov exponents from time series against known values: Lorenz x sampled at 0.01
//! (λ1 = 0.906) and the logistic map at r = 4 (ln 2), with automatic settings.

use tetherlyap_numerics::series::{
    Embedding, auto_settings, kantz, lag_from_autocorrelation, lag_from_mutual_information,
    mutual_information, nearest_brute, nearest_kdtree, rosenstein,
};

fn lorenz_x(n: usize) -> Vec<f64> {
    tetherlyap_numerics::reference_systems::lorenz_x(n, 0.01)
}

#[test]
fn rosenstein_on_lorenz_x_is_within_10_percent() {
    let xs = lorenz_x(20_000);
    let auto = auto_settings(&xs, None, None, None, None).unwrap();
    let r = rosenstein(&xs, &auto.settings).unwrap();
    let lambda = r.per_sample / 0.01;
    eprintln!(
        "{:?} mean period {:?}, fnn {:?}: λ = {lambda}, fit {:?}, R² {}",
        auto.settings, auto.mean_period, auto.fnn, r.fit_range, r.r2
    );
    assert!((lambda / 0.906 - 1.0).abs() < 0.10, "λ = {lambda}");
}

#[test]
fn rosenstein_on_the_logistic_map_is_within_5_percent() {
    let mut v = 0.3f64;
    for _ in 0..1000 {
        v = 4.0 * v * (1.0 - v);
    }
    let xs: Vec<f64> = (0..20_000)
        .map(|_| {
            v = 4.0 * v * (1.0 - v);
            v
        })
        .collect();
    let auto = auto_settings(&xs, None, None, None, None).unwrap();
    let r = rosenstein(&xs, &auto.settings).unwrap();
    assert!(
        (r.per_sample / 2f64.ln() - 1.0).abs() < 0.05,
        "{} with {:?}",
        r.per_sample,
        auto.settings
    );
}

#[test]
fn kdtree_neighbours_agree_with_brute_force_on_an_embedding() {
    let xs = lorenz_x(3000);
    let e = Embedding::new(&xs, 3, 10).unwrap();
    let (a, b) = (
        nearest_brute(&e.points, 3, 50),
        nearest_kdtree(&e.points, 3, 50),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x.unwrap().1 - y.unwrap().1).abs() < 1e-9);
    }
}

#[test]
fn kantz_agrees_with_the_known_exponents() {
    let xs = lorenz_x(20_000);
    let auto = auto_settings(&xs, None, None, None, None).unwrap();
    let (d, eps) = kantz(&xs, &auto.settings, None).unwrap();
    let lambda = d.per_sample / 0.01;
    eprintln!(
        "Kantz Lorenz: λ = {lambda}, ε = {eps}, fit {:?}",
        d.fit_range
    );
    // Kantz's average over an ε-neighbourhood still carries the alignment transient in
    // the fitted range: it reads about 10 % high here (1.00), Rosenstein 1 % (0.91).
    assert!((lambda / 0.906 - 1.0).abs() < 0.15, "λ = {lambda}");
    let mut v = 0.3f64;
    let ls: Vec<f64> = (0..20_000)
        .map(|_| {
            v = 4.0 * v * (1.0 - v);
            v
        })
        .collect();
    let auto = auto_settings(&ls, None, None, None, None).unwrap();
    let (d, _) = kantz(&ls, &auto.settings, None).unwrap();
    assert!(
        (d.per_sample / 2f64.ln() - 1.0).abs() < 0.05,
        "{}",
        d.per_sample
    );
}

#[test]
fn mutual_information_closed_forms_and_the_lorenz_lag() {
    // Independent samples carry (almost) no information about each other; a series
    // carries ln(bins) about itself when every bin is equally filled.
    let noise = tetherlyap_numerics::reference_systems::white_noise(50_000, 9);
    assert!(mutual_information(&noise, 1, 8) < 0.01);
    let ramp: Vec<f64> = (0..8000).map(|i| (i % 800) as f64).collect();
    assert!((mutual_information(&ramp, 800, 8) - 8f64.ln()).abs() < 1e-9);
    // On Lorenz x at dt = 0.01 the first AMI minimum lies near 0.16 s (Fraser & Swinney's
    // scale), before the 1/e autocorrelation lag; the tool reports both.
    let xs = lorenz_x(20_000);
    let (acf, ami) = (
        lag_from_autocorrelation(&xs),
        lag_from_mutual_information(&xs),
    );
    eprintln!("Lorenz x: ACF lag {acf}, AMI lag {ami}");
    assert!((5..60).contains(&ami), "{ami}");
}

fn henon_x(n: usize) -> Vec<f64> {
    let (mut x, mut y) = (0.1f64, 0.1f64);
    let mut out = Vec::with_capacity(n);
    for i in 0..n + 1000 {
        (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
        if i >= 1000 {
            out.push(x);
        }
    }
    out
}

#[test]
fn eckmann_recovers_the_henon_spectrum_and_ln2() {
    use tetherlyap_numerics::series::{EckmannSettings, eckmann};
    // Hénon x is an exact two-dimensional delay map: λ = 0.41922, −1.62319 (sum ln 0.3).
    // The curvature bias of the local linear fits shrinks with N (λ2 −1.578 at 20k).
    let r = eckmann(&henon_x(200_000), &EckmannSettings::new(2, 1, 0)).unwrap();
    eprintln!("Hénon: {r:?}");
    assert!((r.per_sample[0] - 0.4192).abs() < 0.01, "{r:?}");
    assert!((r.per_sample[1] + 1.6232).abs() < 0.03, "{r:?}");
    assert!(((r.per_sample[0] + r.per_sample[1]) - 0.3f64.ln()).abs() < 0.03);
    // The logistic map at r = 4: one exponent, ln 2.
    let mut v = 0.3f64;
    let xs: Vec<f64> = (0..20_000)
        .map(|_| {
            v = 4.0 * v * (1.0 - v);
            v
        })
        .collect();
    let r = eckmann(&xs, &EckmannSettings::new(1, 1, 0)).unwrap();
    assert!((r.per_sample[0] / 2f64.ln() - 1.0).abs() < 0.05, "{r:?}");
}

#[test]
fn eckmann_on_lorenz_x_finds_the_largest_exponent() {
    use tetherlyap_numerics::series::{EckmannSettings, eckmann};
    // Three exponents (0.906, 0, −14.57); from x alone, λ1 comes out, the others are rough.
    let xs = lorenz_x(20_000);
    let r = eckmann(&xs, &EckmannSettings::new(3, 5, 100)).unwrap();
    let l: Vec<f64> = r.per_sample.iter().map(|v| v / 0.01).collect();
    eprintln!(
        "Lorenz: {l:?} ({} fits, {:.1} neighbours)",
        r.n, r.mean_neighbours
    );
    assert!((l[0] / 0.906 - 1.0).abs() < 0.2, "{l:?}");
    assert!(l[2] < -1.0, "{l:?}");
}

#[test]
fn cao_finds_the_dimension_and_tells_noise_from_chaos() {
    use tetherlyap_numerics::series::cao;
    let h = cao(&henon_x(20_000), 8, 1, 0, 0.9).unwrap();
    let l = cao(&lorenz_x(20_000), 8, 10, 100, 0.9).unwrap();
    let noise = tetherlyap_numerics::reference_systems::white_noise(5_000, 7);
    let r = cao(&noise, 8, 1, 0, 0.9).unwrap();
    eprintln!("Hénon {h:?}\nLorenz {l:?}\nnoise {r:?}");
    assert_eq!(h.dim, Some(2), "{h:?}");
    assert!(matches!(l.dim, Some(2..=4)), "{l:?}");
    // E2 = 1 on noise at every d; a deterministic map sits well below 1 at d = 1.
    assert!(r.e2.iter().all(|v| (v - 1.0).abs() < 0.05), "{r:?}");
    assert!(h.e2[0] < 0.7, "{h:?}");
}

/// The divergence curve and the neighbour search run in parallel blocks: the numbers must
/// be the same, bit for bit, on one thread or several.
#[test]
fn rosenstein_is_identical_on_any_number_of_threads() {
    let xs = tetherlyap_numerics::reference_systems::lorenz_x(9000, 0.01);
    let s = tetherlyap_numerics::series::RosensteinSettings {
        dim: 5,
        lag: 11,
        theiler: 100,
        trajectory_len: 150,
        fit_range: None,
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| rosenstein(&xs, &s).unwrap())
    };
    let one = on(1);
    for threads in [2, 3, 7] {
        let many = on(threads);
        assert_eq!(one.curve, many.curve, "{threads} threads");
        assert_eq!(one.per_sample.to_bits(), many.per_sample.to_bits());
    }
}

/// Rosenstein's mean curve from every reference point's exact nearest neighbour (the
/// definition, written out: the oracle of the bounded search).
fn full_curve(x: &[f64], m: usize, lag: usize, theiler: usize, steps: usize) -> Vec<f64> {
    let e = Embedding::new(x, m, lag).unwrap();
    let usable = e.count() - steps + 1;
    let nn = nearest_kdtree(&e.points[..usable * m], m, theiler);
    (0..steps)
        .map(|k| {
            let (mut sum, mut count) = (0.0, 0usize);
            for (i, j) in nn.iter().enumerate() {
                let Some((j, _)) = j else { continue };
                let d2: f64 = (0..m)
                    .map(|c| (x[i + k + c * lag] - x[j + k + c * lag]).powi(2))
                    .sum();
                if d2 > 0.0 {
                    sum += 0.5 * d2.ln();
                    count += 1;
                }
            }
            sum / count as f64
        })
        .collect()
}

#[test]
fn item_6_on_noise_the_search_is_bounded_and_its_curve_is_the_full_ones() {
    use tetherlyap_numerics::series::{FILL_DIMENSION, NOISE_REFERENCES, RosensteinSettings};
    let s = RosensteinSettings {
        dim: 10,
        lag: 1,
        theiler: 10,
        trajectory_len: 20,
        fit_range: Some((0, 20)),
    };
    let noise = tetherlyap_numerics::reference_systems::white_noise(40_000, 11);
    let r = rosenstein(&noise, &s).unwrap();
    // White noise fills the 10 dimensions: 20,000 evenly spaced reference points.
    assert_eq!(r.sampling.reference_points, NOISE_REFERENCES);
    assert_eq!(r.sampling.usable, 40_000 - 9 - 19);
    let fill = r.sampling.fill_dimension.unwrap();
    assert!((7.0..=11.0).contains(&fill), "{fill}");
    // The bounded curve estimates the full one: the mean of ln d over 20,000 of the 39,972
    // points (its s.d. is about 0.3, so a standard error of 0.002 per step).
    let full = full_curve(&noise, 10, 1, 10, 20);
    let worst = r
        .curve
        .iter()
        .zip(&full)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("bounded against full curve: largest difference {worst:.2e}");
    for (k, (a, b)) in r.curve.iter().zip(&full).enumerate() {
        assert!((a - b).abs() < 0.01, "step {k}: {a} vs {b}");
    }
    // Lorenz fills about its correlation dimension (2.06, Grassberger and Procaccia 1983):
    // every point is searched, and the curve is the definition's to rounding.
    let xs = lorenz_x(40_000);
    let s = RosensteinSettings { lag: 10, ..s };
    let r = rosenstein(&xs, &s).unwrap();
    assert_eq!(r.sampling.reference_points, r.sampling.usable);
    let fill = r.sampling.fill_dimension.unwrap();
    assert!(
        (1.6..2.6).contains(&fill) && fill < FILL_DIMENSION,
        "{fill}"
    );
    for (a, b) in r.curve.iter().zip(full_curve(&xs, 10, 10, 10, 20)) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}

#[test]
fn item_6_a_long_estimate_stops_when_asked() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use tetherlyap_numerics::series::{
        Cancel, EstimateRequest, RosensteinSettings, SeriesError, estimate_cancellable,
        rosenstein_cancellable,
    };
    let noise = tetherlyap_numerics::reference_systems::white_noise(200_000, 5);
    let s = RosensteinSettings {
        dim: 10,
        lag: 1,
        theiler: 10,
        trajectory_len: 20,
        fit_range: None,
    };
    // Asked often (every few dozen queries), and stopped at the third question.
    let asks = AtomicUsize::new(0);
    let ask = || asks.fetch_add(1, Ordering::Relaxed) >= 2;
    let r = rosenstein_cancellable(&noise, &s, &Cancel::new(&ask));
    assert_eq!(r.unwrap_err(), SeriesError::Interrupted);
    // The workers stop at once: a few more questions at most, not the thousands of a
    // whole search (20,000 queries, one question per 32).
    assert!(
        asks.load(Ordering::Relaxed) < 40,
        "{}",
        asks.load(Ordering::Relaxed)
    );
    // The automatic estimate (false neighbours, then Rosenstein) stops too.
    let asks = AtomicUsize::new(0);
    let ask = || asks.fetch_add(1, Ordering::Relaxed) >= 5;
    let r = estimate_cancellable(
        &noise,
        0.01,
        &EstimateRequest::default(),
        &Cancel::new(&ask),
    );
    assert_eq!(r.unwrap_err(), SeriesError::Interrupted);
}
