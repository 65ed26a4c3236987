//! The analysis as data: how [`Analysis`] and [`WindowResult`] serialise. The field names
//! are those of `tetherlyap analyze --json` and `reproduce`'s `results.json`, an interface
//! kept stable (the schema's version is the CLI's `schema_version`); the trajectory is not
//! part of it (the CLI writes it as CSV).

use super::{AirborneEnd, Analysis, WindowResult, delta_gamma};
use serde::ser::{Serialize, SerializeMap, Serializer};
use std::collections::BTreeMap;

/// What the channel exponents are, printed wherever they are.
pub const CHANNEL_NOTE: &str = "channel exponents: Gram–Schmidt exponents from the identity frame labelled by state (docs/numerics.md); basis-dependent finite-time quantities, not properties of the channels";

impl Serialize for WindowResult {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut m = ser.serialize_map(None)?;
        window_entries(self, &mut m)?;
        m.end()
    }
}

/// A window's entries: its bounds and note, and with a spectrum the exponents (`spectrum`,
/// sorted; 1/s), their standard errors, the channel exponents by name and in state order,
/// their sum, the mean trace, the residual and the Kaplan–Yorke dimension.
fn window_entries<M: SerializeMap>(w: &WindowResult, m: &mut M) -> Result<(), M::Error> {
    m.serialize_entry("name", &w.name)?;
    m.serialize_entry("start", &w.start)?;
    m.serialize_entry("end", &w.end)?;
    m.serialize_entry("requested_start", &w.requested.0)?;
    m.serialize_entry("requested_end", &w.requested.1)?;
    m.serialize_entry("note", &w.note)?;
    if let (Some(s), Some(c)) = (&w.spectrum, w.channel_spectrum()) {
        let channels: BTreeMap<&str, f64> = w.named_channels().into_iter().collect();
        m.serialize_entry("spectrum", &s.exponents)?;
        m.serialize_entry("stderr", &s.stderr)?;
        m.serialize_entry("frame", &s.frame)?;
        m.serialize_entry("channels", &channels)?;
        m.serialize_entry("channels_all", &c.unsorted)?;
        if !w.named_states.is_empty() {
            let winch: BTreeMap<&str, f64> = w.named_state_exponents().into_iter().collect();
            m.serialize_entry("winch_exponents", &winch)?;
        }
        m.serialize_entry("sum", &s.sum)?;
        m.serialize_entry("mean_trace", &s.mean_trace)?;
        m.serialize_entry("residual", &s.residual)?;
        m.serialize_entry("kaplan_yorke", &s.kaplan_yorke)?;
        m.serialize_entry("tangents", &s.tangents)?;
        m.serialize_entry("pieces", &s.pieces)?;
    }
    Ok(())
}

/// Δγ (%, docs/numerics.md) between two windows, per channel and per spectrum index.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DeltaGamma {
    /// The first window's name.
    pub i: String,
    /// The second window's name.
    pub j: String,
    /// Per channel, by name (%).
    pub channels_percent: BTreeMap<String, f64>,
    /// Per index of the sorted spectrum (%).
    pub spectrum_percent: Vec<f64>,
}

impl DeltaGamma {
    /// Δγ from window `a` to window `b`, if both have a spectrum.
    pub fn between(a: &WindowResult, b: &WindowResult) -> Option<Self> {
        let (sa, sb) = (a.spectrum.as_ref()?, b.spectrum.as_ref()?);
        // With `K < 6` exponents only the first `K` channels exist.
        let channels_percent = a
            .named_channels()
            .into_iter()
            .zip(b.named_channels())
            .map(|((k, x), (_, y))| (k.to_string(), delta_gamma(x, y)))
            .collect();
        let spectrum_percent = sa
            .exponents
            .iter()
            .zip(&sb.exponents)
            .map(|(x, y)| delta_gamma(*x, *y))
            .collect();
        Some(Self {
            i: a.name.clone(),
            j: b.name.clone(),
            channels_percent,
            spectrum_percent,
        })
    }
}

impl Analysis {
    /// Δγ between every pair of phases `(i, j)`, `i < j`, that both have a spectrum.
    pub fn delta_gammas(&self) -> Vec<DeltaGamma> {
        let p = &self.phases;
        let mut out = Vec::new();
        for i in 0..p.len() {
            for j in (i + 1)..p.len() {
                out.extend(DeltaGamma::between(&p[i], &p[j]));
            }
        }
        out
    }
}

impl Serialize for Analysis {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Airborne {
            lift_off: f64,
            touchdown: Option<f64>,
            end: f64,
            end_reason: AirborneEnd,
        }
        let mut m = ser.serialize_map(None)?;
        window_entries(&self.flight, &mut m)?;
        let touchdown = (self.airborne_end == AirborneEnd::Touchdown).then_some(self.airborne.1);
        m.serialize_entry(
            "airborne",
            &Airborne {
                lift_off: self.airborne.0,
                touchdown,
                end: self.airborne.1,
                end_reason: self.airborne_end,
            },
        )?;
        m.serialize_entry("phases", &self.phases)?;
        m.serialize_entry("delta_gamma", &self.delta_gammas())?;
        m.serialize_entry("channel_note", CHANNEL_NOTE)?;
        m.end()
    }
}
