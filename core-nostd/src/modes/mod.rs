//! Modal analysis: the eigenvalues and eigenvectors of A, with the classic aircraft modes
//! identified (short period, phugoid, Dutch roll, roll subsidence, spiral, and height, heading
//! and engine modes where present).
//!
//! For an eigenvalue λ = σ ± iω: natural frequency ωn = |λ|, damping ratio ζ = −σ/ωn, period
//! 2π/ω, time to half amplitude ln 2/(−σ) (σ < 0) or to double amplitude ln 2/σ (σ > 0); for a
//! real λ the time constant is τ = −1/λ.
//!
//! Identification: see [`analyse`]. In the decoupled longitudinal system the faster pair is the
//! short period, the slower the phugoid, the slowest real root the height mode; in the lateral
//! system the pair is the Dutch roll, the fastest real root roll subsidence, the slowest the
//! spiral.

use crate::math::eigen::{eigenvalues, eigenvector, EigenError};
use crate::math::Complex;
use crate::model::state::{ALPHA, BETA, H, P, PHI, Q, R, THETA, V};

/// The identified kind of a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// Fast, well-damped pitch oscillation (α, q).
    ShortPeriod,
    /// Slow oscillation exchanging speed and height (V, θ).
    Phugoid,
    /// Lateral-directional oscillation (β, r, p).
    DutchRoll,
    /// Fast, real roll-rate mode.
    RollSubsidence,
    /// Slow, real bank/heading mode.
    Spiral,
    /// Slow real mode of altitude (through the density gradient).
    Height,
    /// Neutral heading or position mode (λ ≈ 0).
    Neutral,
    /// An engine-state mode.
    Engine,
    /// A longitudinal real mode not otherwise named (e.g. a split short period).
    LongitudinalReal,
    /// Anything else.
    Other,
}

impl ModeKind {
    /// A readable name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::ShortPeriod => "short period",
            Self::Phugoid => "phugoid",
            Self::DutchRoll => "Dutch roll",
            Self::RollSubsidence => "roll subsidence",
            Self::Spiral => "spiral",
            Self::Height => "height",
            Self::Neutral => "neutral (heading/position)",
            Self::Engine => "engine",
            Self::LongitudinalReal => "longitudinal real",
            Self::Other => "other",
        }
    }
}

/// One mode: an eigenvalue (the one with ω ≥ 0 for a complex pair) and its properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode<const N: usize> {
    /// What it is.
    pub kind: ModeKind,
    /// The eigenvalue (1/s).
    pub eigenvalue: Complex,
    /// True for a complex pair (oscillatory).
    pub oscillatory: bool,
    /// Natural frequency ωn = |λ| (rad/s).
    pub natural_frequency: f64,
    /// Damping ratio ζ = −σ/ωn (-); for real modes +1 (stable) or −1 (unstable), 0 if neutral.
    pub damping: f64,
    /// Period 2π/ω (s), oscillatory modes only.
    pub period: Option<f64>,
    /// Time constant −1/λ (s), real modes only.
    pub time_constant: Option<f64>,
    /// Time to half amplitude (s), stable modes.
    pub time_to_half: Option<f64>,
    /// Time to double amplitude (s), unstable modes.
    pub time_to_double: Option<f64>,
    /// The eigenvector, largest component 1.
    pub eigenvector: [Complex; N],
}

/// The modes of a system matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Modes<const N: usize> {
    modes: [Option<Mode<N>>; N],
    count: usize,
}

impl<const N: usize> Modes<N> {
    /// The modes, complex pairs once each.
    pub fn iter(&self) -> impl Iterator<Item = &Mode<N>> {
        self.modes.iter().take(self.count).flatten()
    }
    /// The first mode of a kind.
    pub fn find(&self, kind: ModeKind) -> Option<&Mode<N>> {
        self.iter().find(|m| m.kind == kind)
    }
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.count
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// States that do not feed back into any derivative (their column of A is zero once the
/// other such states are removed): positions always, heading in still air. Each gives an exact
/// zero eigenvalue; leaving them in would make Jordan blocks at 0 that spoil the eigenvectors of
/// the slow modes.
fn pure_integrators<const N: usize>(a: &[[f64; N]; N], tiny: f64) -> [bool; N] {
    let mut removed = [false; N];
    loop {
        let mut changed = false;
        for j in 0..N {
            if !removed[j] && (0..N).all(|i| removed[i] || a[i][j].abs() <= tiny) {
                removed[j] = true;
                changed = true;
            }
        }
        if !changed {
            return removed;
        }
    }
}

/// `a` with every row and column outside `keep` set to zero.
fn masked<const N: usize>(a: &[[f64; N]; N], keep: &[bool; N]) -> [[f64; N]; N] {
    core::array::from_fn(|i| core::array::from_fn(|j| if keep[i] && keep[j] { a[i][j] } else { 0.0 }))
}

/// Kinds of the eigenvalues of a decoupled (longitudinal or lateral) system.
fn classify_decoupled<const N: usize>(
    ev: &[Complex; N],
    keep: &[bool; N],
    longitudinal: bool,
) -> [(Complex, ModeKind); N] {
    let active = keep.iter().filter(|k| **k).count();
    // The masked-out states contribute exact zeros: drop that many of the smallest |λ|.
    let mut order: [usize; N] = core::array::from_fn(|i| i);
    let ev_at = |i: usize| ev.get(i).copied().unwrap_or_default();
    order.sort_unstable_by(|&x, &y| ev_at(x).abs().total_cmp(&ev_at(y).abs()));
    let mut use_it = [false; N];
    for &i in order.iter().skip(N - active) {
        if let Some(u) = use_it.get_mut(i) {
            *u = true;
        }
    }
    let mut out = [(Complex::ZERO, ModeKind::Other); N];
    let (mut osc, mut real) = ([0usize; N], [0usize; N]);
    let (mut no, mut nr) = (0, 0);
    for (i, (e, &used)) in ev.iter().zip(&use_it).enumerate() {
        if used {
            if e.im > 0.0 {
                if let Some(o) = osc.get_mut(no) {
                    *o = i;
                }
                no += 1;
            } else if e.im == 0.0 {
                if let Some(r) = real.get_mut(nr) {
                    *r = i;
                }
                nr += 1;
            }
        }
    }
    // At most N of each (one per eigenvalue).
    let (osc, real) = (
        osc.get_mut(..no).unwrap_or(&mut []),
        real.get_mut(..nr).unwrap_or(&mut []),
    );
    // Fastest first.
    osc.sort_unstable_by(|&x, &y| ev_at(y).abs().total_cmp(&ev_at(x).abs()));
    real.sort_unstable_by(|&x, &y| ev_at(y).abs().total_cmp(&ev_at(x).abs()));
    let mut k = 0;
    let mut put = |l: Complex, kind: ModeKind| {
        if k < N {
            out[k] = (l, kind);
            k += 1;
        }
    };
    for (rank, &i) in osc.iter().enumerate() {
        let kind = match (longitudinal, rank) {
            (true, 0) => ModeKind::ShortPeriod,
            (true, 1) => ModeKind::Phugoid,
            (false, 0) => ModeKind::DutchRoll,
            _ => ModeKind::Other,
        };
        put(ev_at(i), kind);
    }
    for (rank, &i) in real.iter().enumerate() {
        let kind = if longitudinal {
            // The slowest real longitudinal root is the height mode; faster ones are a split
            // short period or phugoid.
            if rank + 1 == nr {
                ModeKind::Height
            } else {
                ModeKind::LongitudinalReal
            }
        } else if rank == 0 {
            ModeKind::RollSubsidence
        } else if rank + 1 == nr {
            ModeKind::Spiral
        } else {
            ModeKind::Other
        };
        put(ev_at(i), kind);
    }
    out
}

/// Modes of the N×N system matrix `a` (f64), whose first 12 states are the rigid-body states
/// in the standard order (engine states after them).
///
/// Positions (and heading, when nothing depends on it) are pure integrators: they are taken out
/// before the eigen-decomposition and reported as neutral modes with λ = 0. The classic modes
/// are named by matching each eigenvalue to the nearest eigenvalue of the decoupled
/// longitudinal (V, α, θ, q, H) and lateral (β, φ, p, r) systems, which are classified by their
/// structure; a mode far from all of them is an engine mode when the aircraft has engine states.
pub fn analyse<const N: usize>(a: &[[f64; N]; N]) -> Result<Modes<N>, EigenError> {
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let removed = pure_integrators(a, 1e-14 * scale);
    let keep: [bool; N] = core::array::from_fn(|i| !removed[i]);
    let reduced = masked(a, &keep);
    let ev = eigenvalues(&reduced)?;
    let in_group = |states: &[usize]| -> [bool; N] { core::array::from_fn(|i| keep[i] && states.contains(&i)) };
    let long_keep = in_group(&[V, ALPHA, THETA, Q, H]);
    let lat_keep = in_group(&[BETA, PHI, P, R]);
    let long = classify_decoupled(&eigenvalues(&masked(a, &long_keep))?, &long_keep, true);
    let lat = classify_decoupled(&eigenvalues(&masked(a, &lat_keep))?, &lat_keep, false);
    let n_long = long_keep.iter().filter(|k| **k).count();
    let n_lat = lat_keep.iter().filter(|k| **k).count();

    let mut modes: [Option<Mode<N>>; N] = [None; N];
    let mut count = 0;
    let mut taken_long = [false; N];
    let mut taken_lat = [false; N];
    let ln2 = core::f64::consts::LN_2;
    // The masked states' exact zeros: one neutral mode per removed state.
    let mut zeros_left = removed.iter().filter(|r| **r).count();
    let mut order: [usize; N] = core::array::from_fn(|i| i);
    let ev_at = |i: usize| ev.get(i).copied().unwrap_or_default();
    order.sort_unstable_by(|&x, &y| ev_at(x).abs().total_cmp(&ev_at(y).abs()));
    for &idx in order.iter() {
        let l = ev_at(idx);
        if l.im < 0.0 {
            continue; // the conjugate of a pair taken with its partner
        }
        let oscillatory = l.im > 0.0;
        let (kind, v) = if zeros_left > 0 && !oscillatory && l.abs() <= 1e-12 * scale {
            zeros_left -= 1;
            let j = (0..N)
                .filter(|&j| removed[j])
                .nth(removed.iter().filter(|r| **r).count() - zeros_left - 1)
                .unwrap_or(0);
            let mut v = [Complex::ZERO; N];
            if let Some(c) = v.get_mut(j) {
                *c = Complex::new(1.0, 0.0);
            }
            (ModeKind::Neutral, v)
        } else {
            let v = eigenvector(&reduced, l).unwrap_or([Complex::ZERO; N]);
            // Nearest decoupled eigenvalue not yet taken.
            let rel = |c: Complex| (c - l).abs() / l.abs().max(c.abs()).max(1e-9);
            let mut best: Option<(f64, bool, usize)> = None;
            for (is_long, set, taken, n) in [(true, &long, &taken_long, n_long), (false, &lat, &taken_lat, n_lat)] {
                for (i, (c, _)) in set.iter().enumerate().take(n) {
                    if !taken[i] && (c.im > 0.0) == oscillatory && best.is_none_or(|b| rel(*c) < b.0) {
                        best = Some((rel(*c), is_long, i));
                    }
                }
            }
            let kind = match best {
                Some((d, is_long, i)) if d < 0.5 => {
                    if is_long {
                        taken_long[i] = true;
                        long[i].1
                    } else {
                        taken_lat[i] = true;
                        lat[i].1
                    }
                }
                _ if N > 12 && (12..N).any(|j| v[j].abs() > 0.5) => ModeKind::Engine,
                _ => ModeKind::Other,
            };
            (kind, v)
        };
        let wn = l.abs();
        let neutral = kind == ModeKind::Neutral;
        if let Some(slot) = modes.get_mut(count) {
            *slot = Some(Mode {
                kind,
                eigenvalue: l,
                oscillatory,
                natural_frequency: wn,
                damping: if neutral {
                    0.0
                } else if oscillatory && wn > 0.0 {
                    -l.re / wn
                } else if l.re < 0.0 {
                    1.0
                } else {
                    -1.0
                },
                period: oscillatory.then(|| 2.0 * core::f64::consts::PI / l.im),
                time_constant: (!oscillatory && !neutral).then(|| -1.0 / l.re),
                time_to_half: (l.re < 0.0 && !neutral).then(|| ln2 / -l.re),
                time_to_double: (l.re > 0.0 && !neutral).then(|| ln2 / l.re),
                eigenvector: v,
            });
            count += 1;
        }
    }
    // Fastest first, neutral modes last.
    modes
        .get_mut(..count)
        .unwrap_or(&mut [])
        .sort_unstable_by(|x, y| match (x, y) {
            (Some(x), Some(y)) => ((y.kind != ModeKind::Neutral), y.natural_frequency)
                .partial_cmp(&((x.kind != ModeKind::Neutral), x.natural_frequency))
                .unwrap_or(core::cmp::Ordering::Equal),
            _ => core::cmp::Ordering::Equal,
        });
    Ok(Modes { modes, count })
}
