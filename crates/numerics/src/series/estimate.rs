//! One call from a series to its exponents: the settings by [`choose_embedding`]'s policy,
//! then Rosenstein's, Kantz's or Eckmann's method, and the periodicity check that says
//! when a slope is a phase drift rather than chaos. The CLI's `lyap-series` and the Python
//! bindings' `lyap_series` both come through here.

use super::auto::choose_embedding_cancellable;
use super::{
    AutoChoice, AutoRequest, Cancel, Divergence, EckmannResult, EckmannSettings, Periodicity,
    SeriesError, check_series, eckmann_cancellable, kantz_cancellable, periodicity,
    rosenstein_cancellable,
};

/// Estimators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Rosenstein et al. (1993): mean log divergence of nearest neighbours.
    #[default]
    Rosenstein,
    /// Kantz (1994): divergence averaged over ε-neighbourhoods.
    Kantz,
    /// Eckmann et al. (1986): the spectrum from local linear maps fitted to neighbours.
    Eckmann,
}

impl Method {
    /// By its lower-case name; `None` for another name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "rosenstein" => Some(Self::Rosenstein),
            "kantz" => Some(Self::Kantz),
            "eckmann" => Some(Self::Eckmann),
            _ => None,
        }
    }
}

/// What to estimate and the settings fixed by the user (`None`: automatic).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EstimateRequest {
    /// Estimator.
    pub method: Method,
    /// Embedding settings given and how the others are chosen.
    pub auto: AutoRequest,
    /// Kantz's neighbourhood radius (default: the median nearest-neighbour distance).
    pub eps: Option<f64>,
    /// Fit range `[a, b)` in steps of the divergence curve.
    pub fit_range: Option<(usize, usize)>,
    /// Eckmann: number of exponents (default: the embedding dimension given, else Cao's).
    pub matrix_dim: Option<usize>,
    /// Eckmann: minimum neighbours per fit (default `min(2d, d + 4)`).
    pub min_nb: Option<usize>,
    /// Eckmann as nolds's `lyap_e` (needs the embedding dimension).
    pub nolds: bool,
}

/// Eckmann's settings and result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EckmannEstimate {
    /// The settings run.
    pub settings: EckmannSettings,
    /// The fit.
    pub result: EckmannResult,
}

/// An estimate with everything that chose and qualifies it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// Estimator.
    pub method: Method,
    /// Sampling interval (s).
    pub dt: f64,
    /// Samples in the series.
    pub samples: usize,
    /// Embedding settings and the diagnostics that chose them.
    pub choice: AutoChoice,
    /// Rosenstein's or Kantz's divergence curve and fit.
    pub divergence: Option<Divergence>,
    /// Kantz's radius used.
    pub eps: Option<f64>,
    /// Eckmann's settings and fit.
    pub eckmann: Option<EckmannEstimate>,
    /// Exponents (1/s), largest first: one for Rosenstein and Kantz.
    pub exponents: Vec<f64>,
    /// The largest exponent (1/s).
    pub lyapunov: f64,
    /// The periodicity check: a periodic series' slope is its phase drift, not chaos.
    pub periodicity: Periodicity,
}

fn bad(name: &'static str, value: impl ToString, expected: impl Into<String>) -> SeriesError {
    SeriesError::BadSetting {
        name,
        value: value.to_string(),
        expected: expected.into(),
    }
}

/// The Eckmann settings for a request and an embedding choice: nolds's, or `d` exponents
/// (the request's, else the given dimension, else [`AutoChoice::eckmann_dim`]) with a step
/// of the given lag or of the automatic lag over `d − 1`.
pub fn eckmann_settings(
    req: &EstimateRequest,
    c: &AutoChoice,
) -> Result<EckmannSettings, SeriesError> {
    let s = &c.settings;
    let d = req
        .matrix_dim
        .or(req.auto.dim)
        .unwrap_or_else(|| c.eckmann_dim());
    let mut settings = if req.nolds {
        let emb = req
            .auto
            .dim
            .ok_or_else(|| bad("emb_dim", "none", "given for nolds's lyap_e"))?;
        EckmannSettings::nolds(emb, req.matrix_dim.unwrap_or(4), req.min_nb, s.theiler)?
    } else if req.auto.lag.is_some() {
        EckmannSettings::new(d, s.lag, s.theiler)
    } else {
        EckmannSettings::automatic(d, s.lag, s.theiler)
    };
    if let Some(k) = req.min_nb {
        settings.min_nb = k;
    }
    Ok(settings)
}

/// Estimates the exponents of `x`, sampled every `dt` seconds, as `req` asks.
pub fn estimate(x: &[f64], dt: f64, req: &EstimateRequest) -> Result<Estimate, SeriesError> {
    estimate_cancellable(x, dt, req, &Cancel::never())
}

/// [`estimate`], stopping with [`SeriesError::Interrupted`] when `cancel` asks (it is
/// asked every few dozen neighbour queries of every search).
pub fn estimate_cancellable(
    x: &[f64],
    dt: f64,
    req: &EstimateRequest,
    cancel: &Cancel<'_>,
) -> Result<Estimate, SeriesError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(bad("dt", dt, "a positive sampling interval in seconds"));
    }
    if x.is_empty() {
        return Err(bad(
            "data",
            "an empty series",
            "at least a few hundred samples",
        ));
    }
    check_series(x)?;
    if let Some(k) = req.auto.trajectory_len
        && k < 2
    {
        return Err(bad("trajectory_len", k, "at least 2 steps"));
    }
    if let Some(w) = req.auto.theiler
        && 2 * w + 2 >= x.len()
    {
        return Err(bad(
            "theiler",
            w,
            format!("a window well under half the series' {} samples", x.len()),
        ));
    }
    if let Some(e) = req.eps
        && !(e > 0.0 && e.is_finite())
    {
        return Err(SeriesError::BadRadius { eps: e });
    }
    let mut auto = req.auto.clone();
    // Eckmann's dimension prefers Cao's statistics when nothing fixes it.
    auto.cao |= req.method == Method::Eckmann && req.matrix_dim.is_none() && auto.dim.is_none();
    let mut choice = choose_embedding_cancellable(x, &auto, cancel)?;
    if let Some(r) = req.fit_range {
        choice.settings.fit_range = Some(r);
    }
    let periodicity = periodicity(x);
    let (divergence, eps, eckmann_est, exponents) = match req.method {
        Method::Rosenstein => {
            let d = rosenstein_cancellable(x, &choice.settings, cancel)?;
            let l = d.per_sample / dt;
            (Some(d), None, None, vec![l])
        }
        Method::Kantz => {
            let (d, e) = kantz_cancellable(x, &choice.settings, req.eps, cancel)?;
            let l = d.per_sample / dt;
            (Some(d), Some(e), None, vec![l])
        }
        Method::Eckmann => {
            let settings = eckmann_settings(req, &choice)?;
            let result = eckmann_cancellable(x, &settings, cancel)?;
            let ex = result.per_sample.iter().map(|v| v / dt).collect();
            (None, None, Some(EckmannEstimate { settings, result }), ex)
        }
    };
    Ok(Estimate {
        method: req.method,
        dt,
        samples: x.len(),
        choice,
        divergence,
        eps,
        eckmann: eckmann_est,
        lyapunov: exponents[0],
        exponents,
        periodicity,
    })
}
