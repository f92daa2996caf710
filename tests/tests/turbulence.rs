//! Dryden turbulence: over long seeded runs the gusts have the prescribed σ and their power
//! spectral densities follow the Dryden shapes, for two step sizes; same seed gives the same
//! bits, different seeds independent series.

use dasmat_core::random::Rng;
use dasmat_core::turbulence::{AirspeedMode, Dryden, DrydenParameters, Intensity, Severity, Turbulence};
use std::f64::consts::PI;

const V: f64 = 45.0;
const SPAN: f64 = 14.63;
const PARAMS: DrydenParameters = DrydenParameters {
    sigma: [1.6, 1.6, 1.1],
    length: [300.0, 300.0, 150.0],
};

/// n samples of (u, v, w, p, q, r) gusts at step dt.
fn series(dt: f64, n: usize, seed: u64) -> Vec<[f64; 6]> {
    let mut d = Dryden::new(SPAN, dt, AirspeedMode::Fixed(V), Intensity::Given(PARAMS), 0.0);
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(n);
    Turbulence::<f64>::advance(&mut d, dt, V, 300.0, &mut rng);
    for _ in 0..n {
        Turbulence::<f64>::advance(&mut d, dt, V, 300.0, &mut rng);
        let (g, r) = d.gusts_now();
        out.push([g.x, g.y, g.z, r.x, r.y, r.z]);
    }
    out
}

/// In-place radix-2 FFT of (re, im).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// Welch estimate of the one-sided PSD in ω (rad/s): returns (ω, Φ) with ∫Φ dω ≈ variance.
fn welch(x: &[f64], dt: f64, seg: usize) -> (Vec<f64>, Vec<f64>) {
    let w: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / seg as f64).cos())
        .collect();
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let mut acc = vec![0.0; seg / 2];
    let mut count = 0;
    let mut start = 0;
    while start + seg <= x.len() {
        let mean = x[start..start + seg].iter().sum::<f64>() / seg as f64;
        let mut re: Vec<f64> = (0..seg).map(|i| (x[start + i] - mean) * w[i]).collect();
        let mut im = vec![0.0; seg];
        fft(&mut re, &mut im);
        for k in 1..seg / 2 {
            acc[k] += re[k] * re[k] + im[k] * im[k];
        }
        count += 1;
        start += seg / 2;
    }
    // One-sided density in Hz: 2 dt |X|²/Σw²; in rad/s divide by 2π.
    let om: Vec<f64> = (0..seg / 2).map(|k| 2.0 * PI * k as f64 / (seg as f64 * dt)).collect();
    let phi: Vec<f64> = acc
        .iter()
        .map(|a| 2.0 * dt * a / (wss * count as f64) / (2.0 * PI))
        .collect();
    (om, phi)
}

/// The Dryden one-sided temporal PSDs Φ(ω/V)/V.
fn theory(channel: usize, om: f64) -> f64 {
    let [su, sv, sw] = PARAMS.sigma;
    let [lu, lv, lw] = PARAMS.length;
    let omega = om / V;
    let second =
        |s: f64, l: f64| s * s * l / PI * (1.0 + 3.0 * (l * omega).powi(2)) / (1.0 + (l * omega).powi(2)).powi(2);
    let phi = match channel {
        0 => su * su * 2.0 * lu / PI / (1.0 + (lu * omega).powi(2)),
        1 => second(sv, lv),
        2 => second(sw, lw),
        3 => sw * sw / lw * 0.8 * (PI * lw / (4.0 * SPAN)).powf(1.0 / 3.0) / (1.0 + (4.0 * SPAN * omega / PI).powi(2)),
        4 => omega.powi(2) / (1.0 + (4.0 * SPAN * omega / PI).powi(2)) * second(sw, lw),
        _ => omega.powi(2) / (1.0 + (3.0 * SPAN * omega / PI).powi(2)) * second(sv, lv),
    };
    phi / V
}

fn check(dt: f64, seconds: f64, seg_seconds: f64) {
    let n = (seconds / dt) as usize;
    let data = series(dt, n, 7);
    for (c, name) in ["u", "v", "w"].iter().enumerate() {
        let x: Vec<f64> = data.iter().map(|s| s[c]).collect();
        let var = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
        let sigma = var.sqrt();
        // The variance estimate of a process with correlation time τ = L/V over T has relative
        // standard deviation about √(2τ/T); σ half that. Allow four of those.
        let tau = PARAMS.length[c] / V;
        let tol = 4.0 * 0.5 * (2.0 * tau / seconds).sqrt();
        println!(
            "dt {dt}: σ{name} = {sigma:.4} (prescribed {}, tolerance {:.1} %)",
            PARAMS.sigma[c],
            100.0 * tol
        );
        assert!(
            (sigma / PARAMS.sigma[c] - 1.0).abs() < tol,
            "σ{name} {sigma} vs {}",
            PARAMS.sigma[c]
        );
    }
    let seg = ((seg_seconds / dt) as usize).next_power_of_two();
    // Bands from 0.1 to 5 rad/s (resolved by the segments, far below the Nyquist frequency).
    let edges: Vec<f64> = (0..=8).map(|i| 0.1 * 50f64.powf(i as f64 / 8.0)).collect();
    for c in 0..6 {
        let x: Vec<f64> = data.iter().map(|s| s[c]).collect();
        let (om, phi) = welch(&x, dt, seg);
        for b in edges.windows(2) {
            let (mut est, mut th, mut k) = (0.0, 0.0, 0);
            for (o, p) in om.iter().zip(&phi) {
                if *o >= b[0] && *o < b[1] {
                    est += p;
                    th += theory(c, *o);
                    k += 1;
                }
            }
            assert!(k >= 3, "band too narrow");
            let ratio = est / th;
            // Each Welch bin averages `segments` periodograms (50 % overlap, Hann: about 0.9
            // independent each); a band averages k bins: relative standard deviation
            // 1/√(0.9 · segments · k). Allow four, and 3 % for the spectrum's slope in a band.
            let segments = (2 * x.len() / seg - 1) as f64;
            let tol = 4.0 / (0.9 * segments * k as f64).sqrt() + 0.03;
            assert!(
                (ratio - 1.0).abs() < tol,
                "dt {dt} channel {c} band {:.2}–{:.2} rad/s: PSD/Dryden = {ratio:.3} (tolerance {tol:.3})",
                b[0],
                b[1]
            );
        }
    }
}

#[test]
fn sigma_and_spectra_at_dt_0_01() {
    check(0.01, 16_000.0, 400.0);
}

#[test]
fn sigma_and_spectra_at_dt_0_05() {
    check(0.05, 32_000.0, 400.0);
}

#[test]
fn same_seed_same_bits_different_seed_independent() {
    let (a, b, c) = (
        series(0.02, 50_000, 11),
        series(0.02, 50_000, 11),
        series(0.02, 50_000, 12),
    );
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())));
    // Cross-correlation at lag 0 of u from two seeds: |ρ| below 4/√(effective samples).
    let n = a.len() as f64;
    let (su, sv): (Vec<f64>, Vec<f64>) = (a.iter().map(|s| s[0]).collect(), c.iter().map(|s| s[0]).collect());
    let dot: f64 = su.iter().zip(&sv).map(|(x, y)| x * y).sum::<f64>() / n;
    let rho =
        dot / ((su.iter().map(|x| x * x).sum::<f64>() / n).sqrt() * (sv.iter().map(|x| x * x).sum::<f64>() / n).sqrt());
    let effective = 1000.0 / (2.0 * PARAMS.length[0] / V);
    assert!(rho.abs() < 4.0 / effective.sqrt(), "ρ = {rho}");
    assert!(a.iter().zip(&c).any(|(x, y)| x[0] != y[0]));
}

#[test]
fn specification_intensities_and_scales() {
    // Low altitude, moderate: σw = 0.1 W20 = 3 kt·0.514 = 1.543 m/s; Lw = h.
    let p = DrydenParameters::at_altitude(100.0 * 0.3048, Severity::Moderate, None);
    assert!((p.sigma[2] - 0.1 * 30.0 * 1852.0 / 3600.0).abs() < 1e-12);
    assert!((p.length[2] - 100.0 * 0.3048).abs() < 1e-9);
    let k = 0.177 + 0.000823 * 100.0f64;
    assert!((p.sigma[0] / p.sigma[2] - 1.0 / k.powf(0.4)).abs() < 1e-12);
    assert!((p.length[0] - 100.0 / k.powf(1.2) * 0.3048).abs() < 1e-9);
    // Medium altitude (3750 ft), severe: 23.0 ft/s, L = 1750 ft.
    let p = DrydenParameters::at_altitude(3750.0 * 0.3048, Severity::Severe, None);
    assert!((p.sigma[1] - 23.0 * 0.3048).abs() < 1e-9 && (p.length[2] - 1750.0 * 0.3048).abs() < 1e-9);
    // Between 1000 and 2000 ft: between the two.
    let (lo, hi, mid) = (
        DrydenParameters::at_altitude(1000.0 * 0.3048, Severity::Light, None),
        DrydenParameters::at_altitude(2000.0 * 0.3048, Severity::Light, None),
        DrydenParameters::at_altitude(1500.0 * 0.3048, Severity::Light, None),
    );
    assert!((mid.sigma[2] - 0.5 * (lo.sigma[2] + hi.sigma[2])).abs() < 1e-9);
}
