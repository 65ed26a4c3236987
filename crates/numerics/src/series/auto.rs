//! The one policy for automatic embedding settings, used by every caller (the CLI's
//! `lyap-series`, the flight-log analysis, the Python bindings): the lag from the
//! autocorrelation (or the mutual information), the Theiler window from the mean period,
//! the dimension from false nearest neighbours (or Cao's method), the divergence curve's
//! length from the mean period. A diagnostic is computed only when it chooses a setting
//! or is asked for ([`AutoRequest::diagnostics`]).

use super::cancel::Cancel;
use super::cao::cao_cancellable;
use super::embedding::false_nearest_cancellable;
use super::rosenstein::RosensteinSettings;
use super::{Cao, SeriesError};

/// How the embedding dimension is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DimCriterion {
    /// False nearest neighbours (Kennel et al. 1992), one dimension beyond the criterion.
    #[default]
    FalseNeighbours,
    /// Cao (1997): the first `d` with `E1(d) ≥ 0.9`.
    Cao,
}

/// How the lag is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LagCriterion {
    /// Where the autocorrelation first falls below 1/e.
    #[default]
    Autocorrelation,
    /// The first minimum of the average mutual information.
    MutualInformation,
}

/// The settings a user fixed (`None`: chosen here), and how the others are chosen.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AutoRequest {
    /// Embedding dimension.
    pub dim: Option<usize>,
    /// Lag (samples).
    pub lag: Option<usize>,
    /// Theiler window (samples).
    pub theiler: Option<usize>,
    /// Length of the divergence curve (samples).
    pub trajectory_len: Option<usize>,
    /// How the dimension is chosen when not given.
    pub dim_criterion: DimCriterion,
    /// How the lag is chosen when not given.
    pub lag_criterion: LagCriterion,
    /// Compute Cao's statistics even where they choose nothing (Eckmann's dimension
    /// prefers them).
    pub cao: bool,
    /// Compute every diagnostic (both lags, false neighbours, Cao, mean period).
    pub diagnostics: bool,
}

/// The settings chosen, and the diagnostics computed on the way (`None` or empty where
/// nothing needed them).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AutoChoice {
    /// The settings.
    pub settings: RosensteinSettings,
    /// Mean period from the power spectrum (samples).
    pub mean_period: Option<f64>,
    /// False-nearest-neighbour fraction for m = 1, 2, ….
    pub fnn: Vec<f64>,
    /// Cao's statistics (on at most [`CAO_SAMPLES`] samples, up to d = 10).
    pub cao: Option<Cao>,
    /// Lag where the autocorrelation falls below 1/e (samples).
    pub lag_acf: Option<usize>,
    /// Lag at the first minimum of the mutual information (samples).
    pub lag_ami: Option<usize>,
}

impl AutoChoice {
    /// The dimension for Eckmann's local maps: Cao's where it has one, else one below the
    /// maximal-exponent dimension (spurious exponents come with every extra dimension).
    pub fn eckmann_dim(&self) -> usize {
        self.cao
            .as_ref()
            .and_then(|c| c.dim)
            .unwrap_or(self.settings.dim.saturating_sub(1).max(1))
    }
}

/// Cao's statistics use at most this many samples from the start of the series: they
/// settle long before, and ten neighbour searches over a million points would cost more
/// than the estimate itself.
pub const CAO_SAMPLES: usize = 100_000;

/// The dimension with the fewest false neighbours, plus one (see [`auto_settings`]).
fn dim_from_fnn(
    x: &[f64],
    lag: usize,
    theiler: usize,
    fnn: &mut Vec<f64>,
    cancel: &Cancel<'_>,
) -> Result<usize, SeriesError> {
    let mut best = (1, f64::INFINITY);
    for m in 1..=10 {
        if (m * lag) + 1 >= x.len() {
            break;
        }
        let f = false_nearest_cancellable(x, m, lag, theiler, 10.0, cancel)?;
        fnn.push(f);
        // Stop below 1 %, or on a plateau (no further gain once under 5 %).
        let plateau = best.1 < 0.05 && f >= 0.95 * best.1;
        if f < best.1 {
            best = (m, f);
        }
        if f < 0.01 || plateau {
            break;
        }
    }
    // One dimension beyond the criterion: over-embedding costs little on clean data,
    // while under-embedding leaves false neighbours that inflate the slope.
    Ok((best.0 + 1).min(10))
}

/// Settings for `x` as `req` asks: lag where the autocorrelation falls below 1/e (or at
/// the mutual information's first minimum), Theiler window = the mean period, dimension =
/// one more than the first with under 1 % false nearest neighbours (else than the one with
/// the fewest, up to 10, stopping on a plateau under 5 %) or Cao's, divergence curve over
/// `max(20, 1.25 × mean period)` steps. On short records the automatic lag is capped at
/// n/20 and the Theiler window and curve length at n/10, so that an estimate exists (its
/// R² and fit range say how much to trust it).
pub fn choose_embedding(x: &[f64], req: &AutoRequest) -> Result<AutoChoice, SeriesError> {
    choose_embedding_cancellable(x, req, &Cancel::never())
}

/// [`choose_embedding`], stopping when `cancel` asks.
pub(crate) fn choose_embedding_cancellable(
    x: &[f64],
    req: &AutoRequest,
    cancel: &Cancel<'_>,
) -> Result<AutoChoice, SeriesError> {
    super::check_series(x)?;
    let all = req.diagnostics;
    let cap = (x.len() / 10).max(1);
    let lag_acf = (all
        || (req.lag.is_none() && req.lag_criterion == LagCriterion::Autocorrelation))
        .then(|| super::lag_from_autocorrelation(x));
    let lag_ami = (all
        || (req.lag.is_none() && req.lag_criterion == LagCriterion::MutualInformation))
        .then(|| super::lag_from_mutual_information(x));
    let lag = req.lag.unwrap_or_else(|| {
        let chosen = match req.lag_criterion {
            LagCriterion::Autocorrelation => lag_acf,
            LagCriterion::MutualInformation => lag_ami,
        };
        chosen.unwrap_or(1).min((x.len() / 20).max(1))
    });
    let mean_period = (all || req.theiler.is_none() || req.trajectory_len.is_none())
        .then(|| super::mean_period(x));
    let period = mean_period.unwrap_or(f64::NAN);
    let theiler = req
        .theiler
        .unwrap_or_else(|| (period.round() as usize).min(cap));
    let mut fnn = Vec::new();
    let fnn_dim =
        if all || (req.dim.is_none() && req.dim_criterion == DimCriterion::FalseNeighbours) {
            Some(dim_from_fnn(x, lag, theiler, &mut fnn, cancel)?)
        } else {
            None
        };
    let xc = &x[..x.len().min(CAO_SAMPLES)];
    let d_max = (1..=10)
        .rev()
        .find(|d| (d + 1) * lag + 2 * theiler + 3 < xc.len());
    let cao = (all || req.cao || (req.dim.is_none() && req.dim_criterion == DimCriterion::Cao))
        .then(|| d_max.map(|d| cao_cancellable(xc, d, lag, theiler, 0.9, cancel)))
        .flatten()
        .transpose()
        .or_else(|e| match e {
            SeriesError::Interrupted => Err(e),
            _ => Ok(None),
        })?;
    let dim = match (req.dim, req.dim_criterion) {
        (Some(m), _) => m,
        (None, DimCriterion::FalseNeighbours) => fnn_dim.unwrap_or(1),
        (None, DimCriterion::Cao) => {
            cao.as_ref()
                .and_then(|c| c.dim)
                .ok_or(SeriesError::CaoNoDimension {
                    d_max: d_max.unwrap_or(0),
                })?
        }
    };
    let trajectory_len = req
        .trajectory_len
        .unwrap_or_else(|| ((1.25 * period).round() as usize).max(20).min(cap.max(20)));
    Ok(AutoChoice {
        settings: RosensteinSettings {
            dim,
            lag,
            theiler,
            trajectory_len,
            fit_range: None,
        },
        mean_period,
        fnn,
        cao,
        lag_acf,
        lag_ami,
    })
}

/// [`choose_embedding`] with the default criteria (false neighbours, autocorrelation);
/// any argument given overrides its choice.
pub fn auto_settings(
    x: &[f64],
    dim: Option<usize>,
    lag: Option<usize>,
    theiler: Option<usize>,
    trajectory_len: Option<usize>,
) -> Result<AutoChoice, SeriesError> {
    choose_embedding(
        x,
        &AutoRequest {
            dim,
            lag,
            theiler,
            trajectory_len,
            ..Default::default()
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lorenz() -> Vec<f64> {
        crate::reference_systems::lorenz_x(6000, 0.01)
    }

    #[test]
    fn given_settings_compute_no_diagnostics() {
        let x = lorenz();
        let req = AutoRequest {
            dim: Some(5),
            lag: Some(10),
            theiler: Some(100),
            trajectory_len: Some(300),
            ..Default::default()
        };
        let c = choose_embedding(&x, &req).unwrap();
        assert_eq!(
            (c.settings.dim, c.settings.lag, c.settings.theiler),
            (5, 10, 100)
        );
        assert_eq!(c.settings.trajectory_len, 300);
        assert!(c.fnn.is_empty() && c.cao.is_none() && c.mean_period.is_none());
        assert!(c.lag_acf.is_none() && c.lag_ami.is_none());
        // Asked for, every diagnostic is there, and the settings are the same.
        let d = choose_embedding(
            &x,
            &AutoRequest {
                diagnostics: true,
                ..req
            },
        )
        .unwrap();
        assert_eq!(d.settings, c.settings);
        assert!(!d.fnn.is_empty() && d.cao.is_some() && d.mean_period.is_some());
        assert!(d.lag_acf.is_some() && d.lag_ami.is_some());
    }

    #[test]
    fn criteria_choose_from_their_own_statistic() {
        let x = lorenz();
        let acf = choose_embedding(&x, &AutoRequest::default()).unwrap();
        assert_eq!(Some(acf.settings.lag), acf.lag_acf);
        assert!(acf.lag_ami.is_none() && acf.cao.is_none());
        // The chosen dimension is one beyond the first under 1 % false neighbours (or
        // the best on a plateau): consistent with the fractions it reports.
        let best = acf
            .fnn
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0
            + 1;
        assert_eq!(acf.settings.dim, (best + 1).min(10));
        let req = AutoRequest {
            dim_criterion: DimCriterion::Cao,
            lag_criterion: LagCriterion::MutualInformation,
            ..Default::default()
        };
        let c = choose_embedding(&x, &req).unwrap();
        assert_eq!(Some(c.settings.lag), c.lag_ami);
        assert_eq!(Some(c.settings.dim), c.cao.as_ref().unwrap().dim);
        assert!(c.fnn.is_empty());
    }

    #[test]
    fn short_records_cap_the_automatic_scales() {
        // 200 samples of a slow sine: its autocorrelation lag (~60) and mean period (~250)
        // exceed the record's n/20 and n/10.
        let x: Vec<f64> = (0..200).map(|i| (0.025 * i as f64).sin()).collect();
        let c = auto_settings(&x, Some(2), None, None, None).unwrap();
        assert_eq!(c.settings.lag, 10);
        assert_eq!(c.settings.theiler, 20);
        assert_eq!(c.settings.trajectory_len, 20);
    }
}
