//! `tetherlyap lyap-series`: the maximal Lyapunov exponent of a measured time series.

use crate::json_out::merge;
use crate::output_path::check_file;
use crate::plot::{Figure, Panel, Series, write_figure};
use crate::table::read_columns_warning;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use serde_json::Value;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use tetherlyap_numerics::series::{
    self, AutoChoice, AutoRequest, CAO_SAMPLES, Cao, DimCriterion, Divergence, EstimateRequest,
    LagCriterion, RosensteinSettings, SeriesError, check_series, estimate,
};

mod eckmann;

/// Estimators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Rosenstein et al. (1993): mean log divergence of nearest neighbours.
    Rosenstein,
    /// Kantz (1994): divergence averaged over ε-neighbourhoods.
    Kantz,
    /// Eckmann et al. (1986): the spectrum from local linear maps fitted to neighbours.
    Eckmann,
}

/// Embedding-dimension choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DimMethod {
    /// False nearest neighbours (Kennel et al. 1992), one dimension beyond the criterion.
    Fnn,
    /// Cao (1997): the first d with E1(d) ≥ 0.9.
    Cao,
}

/// Lag choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LagMethod {
    /// Autocorrelation first below 1/e.
    Acf,
    /// First minimum of the average mutual information.
    Ami,
}

/// Arguments of `lyap-series`.
#[derive(Debug, Clone, Args)]
pub struct LyapSeriesArgs {
    /// CSV file with a header line.
    file: PathBuf,
    /// Column holding the series [default: the file's one column besides the time].
    #[arg(long = "column", value_name = "COLUMN")]
    column_arg: Option<String>,
    /// The series' column: `--column`, or the one resolved from the header.
    #[arg(skip)]
    column: String,
    /// Compute every embedding diagnostic (both lag criteria, false neighbours, Cao's
    /// statistics, the mean period), also those that choose no setting of this run.
    #[arg(long)]
    diagnostics: bool,
    /// Column holding the time (s); the sampling interval is taken from it [default: `t`
    /// when the file has such a column].
    #[arg(long, conflicts_with = "dt")]
    time_column: Option<String>,
    /// Sampling interval (s) when there is no time column.
    #[arg(long)]
    dt: Option<f64>,
    /// Leave out rows with a NaN or infinite cell (counted and reported; the series is
    /// joined across them) instead of refusing the file.
    #[arg(long)]
    drop_non_finite: bool,
    /// Estimator.
    #[arg(long, value_enum, default_value = "rosenstein")]
    method: Method,
    /// Embedding dimension (default: from --dim-method); with --nolds, nolds's `emb_dim`.
    #[arg(long)]
    emb_dim: Option<usize>,
    /// How the embedding dimension is chosen (both are reported).
    #[arg(long, value_enum, default_value = "fnn")]
    dim_method: DimMethod,
    /// Eckmann: number of exponents (default: --emb-dim, else Cao's dimension); the step is
    /// --lag, else the automatic lag divided by d − 1.
    #[arg(long)]
    matrix_dim: Option<usize>,
    /// Eckmann: minimum number of neighbours per fit (default: min(2d, d + 4)).
    #[arg(long)]
    min_nb: Option<usize>,
    /// Eckmann as nolds's `lyap_e`: neighbours in the lag-1 window of --emb-dim samples, maps
    /// chained at every sample, step (emb_dim − 1)/(matrix_dim − 1).
    #[arg(long)]
    nolds: bool,
    /// Lag in samples (default: from --lag-method).
    #[arg(long)]
    lag: Option<usize>,
    /// How the lag is chosen: `acf` (autocorrelation below 1/e) or `ami` (first minimum of
    /// the average mutual information).
    #[arg(long, value_enum, default_value = "acf")]
    lag_method: LagMethod,
    /// Theiler window in samples (default: the mean period from the power spectrum).
    #[arg(long)]
    theiler: Option<usize>,
    /// Length of the divergence curve in samples (default: max(20, 1.25 × mean period)).
    #[arg(long)]
    trajectory_len: Option<usize>,
    /// Kantz's neighbourhood radius (default: the median nearest-neighbour distance).
    #[arg(long)]
    eps: Option<f64>,
    /// Fit range A:B in steps of the divergence curve (default: automatic).
    #[arg(long, value_name = "A:B")]
    fit_range: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Plot the divergence curve and its fit (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write the divergence curve as CSV.
    #[arg(long, value_name = "FILE.csv")]
    curve: Option<PathBuf>,
}

fn parse_range(s: &str) -> Result<(usize, usize)> {
    let (a, b) = s
        .split_once(':')
        .with_context(|| format!("--fit-range `{s}`: expected A:B"))?;
    Ok((
        a.trim()
            .parse()
            .with_context(|| format!("--fit-range `{s}`: `{a}` is not a whole number"))?,
        b.trim()
            .parse()
            .with_context(|| format!("--fit-range `{s}`: `{b}` is not a whole number"))?,
    ))
}

/// The named columns of the series file, rows with non-finite cells refused or dropped
/// (with a warning) as asked.
fn read(a: &LyapSeriesArgs, names: &[&str]) -> Result<(Vec<Vec<f64>>, usize)> {
    let r = read_columns_warning(&a.file, names, a.drop_non_finite)?;
    Ok((r.cols, r.dropped.len()))
}

/// The series and its sampling interval from the time column `tc`, which must be evenly
/// sampled.
fn from_time_column(a: &LyapSeriesArgs, tc: &str) -> Result<(Vec<f64>, f64, usize)> {
    let (cols, dropped) = read(a, &[tc, &a.column])?;
    let t = &cols[0];
    if t.len() < 3 {
        bail!("{}: too few samples", a.file.display());
    }
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let dt = steps[steps.len() / 2];
    if dt.is_nan() || dt <= 0.0 || steps.iter().any(|s| (s - dt).abs() > 0.01 * dt) {
        bail!(
            "{}: column `{tc}` is not evenly sampled (steps from {} to {} s); resample first",
            a.file.display(),
            steps[0],
            steps[steps.len() - 1]
        );
    }
    Ok((cols[1].clone(), dt, dropped))
}

/// The series' column: `--column`, else the file's only column besides the time column
/// (`--time-column`, else `t`).
fn series_column(a: &LyapSeriesArgs) -> Result<String> {
    if let Some(c) = &a.column_arg {
        return Ok(c.clone());
    }
    std::fs::File::open(&a.file).with_context(|| format!("cannot read {}", a.file.display()))?;
    let header = crate::table::header(&a.file);
    let time = a.time_column.as_deref().unwrap_or("t");
    let rest: Vec<&String> = header.iter().filter(|c| *c != time).collect();
    match rest.as_slice() {
        [one] => Ok((*one).clone()),
        [] if header.is_empty() => bail!(
            "{}: no header line (expected a CSV file whose first line names its columns)",
            a.file.display()
        ),
        _ => bail!(
            "{}: which column is the series? Give --column NAME (the file's columns: {})",
            a.file.display(),
            header.join(", ")
        ),
    }
}

/// Reads the series, its sampling interval and the number of rows dropped.
fn read_series(a: &LyapSeriesArgs) -> Result<(Vec<f64>, f64, usize)> {
    match (&a.time_column, a.dt) {
        (Some(tc), _) => from_time_column(a, tc),
        (None, Some(dt)) if dt > 0.0 => {
            let (mut cols, dropped) = read(a, &[&a.column])?;
            Ok((cols.remove(0), dt, dropped))
        }
        (None, Some(dt)) => bail!("--dt must be positive, got {dt}"),
        (None, None) => {
            // A column `t` is the time, as in flightlog's files.
            let has_t = crate::table::has_column(&a.file, "t");
            if (has_t && a.column != "t") || crate::table::header(&a.file).is_empty() {
                // (Without a header the read says so.)
                return from_time_column(a, "t");
            }
            bail!(
                "{}: no column `t`: give the sampling as --time-column NAME or --dt H",
                a.file.display()
            )
        }
    }
}

/// The embedding choices and the diagnostics computed for them.
pub(super) type Choice = AutoChoice;

/// The library's request for the flags given (its one policy chooses the rest).
fn request(a: &LyapSeriesArgs) -> Result<EstimateRequest> {
    Ok(EstimateRequest {
        method: match a.method {
            Method::Rosenstein => series::Method::Rosenstein,
            Method::Kantz => series::Method::Kantz,
            Method::Eckmann => series::Method::Eckmann,
        },
        auto: AutoRequest {
            dim: a.emb_dim,
            lag: a.lag,
            theiler: a.theiler,
            trajectory_len: a.trajectory_len,
            dim_criterion: match a.dim_method {
                DimMethod::Fnn => DimCriterion::FalseNeighbours,
                DimMethod::Cao => DimCriterion::Cao,
            },
            lag_criterion: match a.lag_method {
                LagMethod::Acf => LagCriterion::Autocorrelation,
                LagMethod::Ami => LagCriterion::MutualInformation,
            },
            cao: false,
            diagnostics: a.diagnostics,
        },
        eps: a.eps,
        fit_range: a.fit_range.as_deref().map(parse_range).transpose()?,
        matrix_dim: a.matrix_dim,
        min_nb: a.min_nb,
        nolds: a.nolds,
    })
}

fn cao_json(c: &Option<Cao>) -> Value {
    c.as_ref()
        .map(|c| json!({"e1": c.e1, "e2": c.e2, "dim": c.dim, "samples_max": CAO_SAMPLES}))
        .unwrap_or(Value::Null)
}

/// The series and embedding lines of the text output.
fn header_lines(a: &LyapSeriesArgs, n: usize, dt: f64, c: &Choice) -> String {
    format!(
        "series        {} of {} ({n} samples, dt = {} s)\n{}",
        a.column,
        a.file.display(),
        crate::human::num(dt),
        embedding_line(c)
    )
}

fn embedding_line(c: &Choice) -> String {
    let s = &c.settings;
    // Only the diagnostics that chose a setting (or all, with --diagnostics) are known.
    let mut why = Vec::new();
    if !c.fnn.is_empty() {
        let f: Vec<String> = c.fnn.iter().map(|f| format!("{f:.3}")).collect();
        why.push(format!("false neighbours [{}]", f.join(", ")));
    }
    match &c.cao {
        Some(Cao { dim: Some(d), .. }) => why.push(format!("Cao: {d}")),
        Some(_) => why.push("Cao: E1 < 0.9 throughout".into()),
        None if c.fnn.is_empty() => why.push("given".into()),
        None => {}
    }
    let mut lag_why = Vec::new();
    if let Some(l) = c.lag_acf {
        lag_why.push(format!("autocorrelation < 1/e at {l}"));
    }
    if let Some(l) = c.lag_ami {
        lag_why.push(format!("first mutual-information minimum at {l}"));
    }
    if lag_why.is_empty() {
        lag_why.push("given".into());
    }
    format!(
        "embedding     m = {} ({}), lag = {} samples ({})",
        s.dim,
        why.join("; "),
        s.lag,
        lag_why.join(", ")
    )
}

/// Runs `lyap-series`.
pub fn run(a: &LyapSeriesArgs) -> Result<()> {
    let start = Instant::now();
    let a = &LyapSeriesArgs {
        column: series_column(a)?,
        ..a.clone()
    };
    if let Some(p) = &a.curve {
        check_file(p, &["csv"], "--curve")?;
    }
    if let Some(p) = &a.plot {
        check_file(p, &["svg", "png"], "--plot")?;
    }
    let (x, dt, dropped) = read_series(a)?;
    check_series(&x).with_context(|| format!("{}: column `{}`", a.file.display(), a.column))?;
    // The settings' ranges are the library's checks; its error names the setting, shown
    // here as this command's flag.
    let est = estimate(&x, dt, &request(a)?).map_err(|e| match e {
        SeriesError::BadSetting {
            name,
            value,
            expected,
        } => anyhow::anyhow!(
            "{}: {} {value}: expected {expected}",
            a.file.display(),
            crate::table::flag(name)
        ),
        other => anyhow::Error::from(other).context(a.file.display().to_string()),
    })?;
    let choice = &est.choice;
    if let Some(e) = &est.eckmann {
        return eckmann::run(a, &x, dropped, &est, e, start);
    }
    let settings = choice.settings;
    let auto = choice;
    let d = est
        .divergence
        .as_ref()
        .expect("Rosenstein and Kantz give a curve");
    let eps = est.eps;
    let method = if eps.is_some() { "kantz" } else { "rosenstein" };
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(p) = &a.curve {
        let mut w =
            csv::Writer::from_path(p).with_context(|| format!("cannot write {}", p.display()))?;
        w.write_record(["k", "t", "mean_ln_divergence"])?;
        for (k, v) in d.curve.iter().enumerate() {
            w.write_record([
                k.to_string(),
                crate::human::num(k as f64 * dt),
                v.to_string(),
            ])?;
        }
        w.flush()?;
    }
    if let Some(p) = &a.plot {
        plot_divergence(p, a, &settings, d, dt, eps.is_some())?;
    }
    let lyapunov = est.lyapunov;
    // A periodic series' slope is its phase drift over the fit range, not chaos.
    let periodic = est.periodicity;
    if periodic.periodic {
        eprintln!(
            "warning: {}: `{}` looks periodic ({:.0} % of its power in spectral lines, period {:.1} samples): the slope measures the phase drift, not chaos",
            a.file.display(),
            a.column,
            100.0 * periodic.line_share,
            periodic.period.unwrap_or(f64::NAN)
        );
    }
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(merge(&[
                // The settings run, then the divergence curve and its fit (which replaces
                // a requested fit range with the one used).
                &settings,
                d,
                &json!({
                    "method": method, "eps": eps, "lyapunov": lyapunov, "dt": dt,
                    "lag_acf": choice.lag_acf, "lag_ami": choice.lag_ami, "samples": x.len(),
                    "mean_period": auto.mean_period, "fnn": auto.fnn, "cao": cao_json(&choice.cao),
                    "dropped_rows": dropped, "wall_s": wall_s,
                    "periodic": periodic.periodic, "line_share": periodic.line_share,
                }),
            ]))
        );
    } else {
        println!("{}", header_lines(a, x.len(), dt, choice));
        match auto.mean_period {
            Some(p) => println!(
                "Theiler       {} samples (mean period {p:.1} samples)",
                settings.theiler
            ),
            None => println!("Theiler       {} samples (given)", settings.theiler),
        }
        println!(
            "fit           steps {}:{} of {}, R² = {:.5}, {} reference points",
            d.fit_range.0, d.fit_range.1, settings.trajectory_len, d.r2, d.n
        );
        if d.sampling.bounded() {
            println!(
                "sampling      {} of {} points as reference points, evenly spaced: the delay vectors fill {:.1} dimensions at the neighbours' scale (noise), where a full search is quadratic",
                d.sampling.reference_points,
                d.sampling.usable,
                d.sampling.fill_dimension.unwrap_or(f64::NAN)
            );
        }
        if let Some(e) = eps {
            println!("Kantz ε       {e:.4e} (neighbourhood radius)");
        }
        println!(
            "λ1            {lyapunov:.6} 1/s ({:.6} per sample, {method})",
            d.per_sample
        );
        println!("wall time     {wall_s:.3} s");
    }
    Ok(())
}

/// The divergence curve and its fit against time along the divergence (s), so that the
/// slope reads in the text's 1/s.
fn plot_divergence(
    p: &std::path::Path,
    a: &LyapSeriesArgs,
    settings: &RosensteinSettings,
    d: &Divergence,
    dt: f64,
    kantz: bool,
) -> Result<()> {
    let curve = d
        .curve
        .iter()
        .enumerate()
        .map(|(k, v)| (k as f64 * dt, *v))
        .collect();
    let fit = (d.fit_range.0..d.fit_range.1)
        .map(|k| (k as f64 * dt, d.intercept + d.per_sample * k as f64))
        .collect();
    let name = if kantz { "Kantz" } else { "Rosenstein" };
    write_figure(
        p,
        &Figure {
            title: &format!(
                "{name} divergence: {} (m = {}, lag = {}, Theiler = {} samples)",
                a.column, settings.dim, settings.lag, settings.theiler
            ),
            x_label: "time along the divergence, k·dt (s)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels: vec![Panel {
                y_label: "⟨ln d⟩".into(),
                series: vec![
                    Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: "divergence".into(),
                        points: curve,
                    },
                    Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: format!(
                            "fit on steps {}:{}: λ = {:.4} 1/s ({:.4} per sample), R² {:.4}",
                            d.fit_range.0,
                            d.fit_range.1,
                            d.per_sample / dt,
                            d.per_sample,
                            d.r2
                        ),
                        points: fit,
                    },
                ],
                band: None,
            }],
        },
    )
}
