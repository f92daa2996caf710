//! Atmosphere models against published values: the U.S. Standard Atmosphere 1976 tables
//! (geometric altitude; T to 0.001 K, p and ρ to 5 significant figures), and the FDC formulas.

use dasmat_core::atmosphere::{Atmosphere, AtmosphereError, FdcAtmosphere, Isa1976};

/// (H m, T K, p Pa, ρ kg/m³) from the U.S. Standard Atmosphere 1976, Table I (SI), covering
/// every layer from the troposphere to the upper mesosphere.
const US76: [(f64, f64, f64, f64); 13] = [
    (-2000.0, 301.154, 1.2778e5, 1.4782),
    (0.0, 288.150, 1.01325e5, 1.2250),
    (1000.0, 281.651, 8.9876e4, 1.1117),
    (5000.0, 255.676, 5.4048e4, 7.3643e-1),
    (10000.0, 223.252, 2.6500e4, 4.1351e-1),
    (15000.0, 216.650, 1.2112e4, 1.9476e-1),
    (20000.0, 216.650, 5.5293e3, 8.8910e-2),
    (25000.0, 221.552, 2.5492e3, 4.0084e-2),
    (30000.0, 226.509, 1.1970e3, 1.8410e-2),
    (40000.0, 250.350, 2.8714e2, 3.9957e-3),
    (50000.0, 270.650, 7.9779e1, 1.0269e-3),
    (60000.0, 247.021, 2.1958e1, 3.0968e-4),
    (70000.0, 219.585, 5.2209, 8.2829e-5),
];

#[test]
fn isa_matches_us76_table_in_every_layer() {
    let isa = Isa1976::new();
    for (h, t, p, rho) in US76 {
        let s = isa.at(h).unwrap();
        assert!((s.temperature - t).abs() < 1.5e-3, "T({h}) = {} vs {t}", s.temperature);
        // The table prints 5 significant figures: allow half a unit in the last place.
        assert!((s.pressure / p - 1.0).abs() < 6e-5, "p({h}) = {} vs {p}", s.pressure);
        assert!(
            (s.density / rho - 1.0).abs() < 6e-5,
            "rho({h}) = {} vs {rho}",
            s.density
        );
    }
}

/// Layer bases (geopotential altitude m, T K, p Pa) of ISA / US76.
const BASES: [(f64, f64, f64); 7] = [
    (0.0, 288.15, 101325.0),
    (11000.0, 216.65, 22632.1),
    (20000.0, 216.65, 5474.89),
    (32000.0, 228.65, 868.019),
    (47000.0, 270.65, 110.906),
    (51000.0, 270.65, 66.9389),
    (71000.0, 214.65, 3.95642),
];

#[test]
fn isa_layer_bases() {
    let isa = Isa1976::new();
    let r0 = 6_356_766.0;
    for (hg, t, p) in BASES {
        let h = r0 * hg / (r0 - hg); // geometric altitude of the geopotential base
        let s = isa.at(h).unwrap();
        assert!((s.temperature - t).abs() < 1e-6, "T at {hg} = {}", s.temperature);
        assert!((s.pressure / p - 1.0).abs() < 5e-6, "p at {hg} = {} vs {p}", s.pressure);
    }
}

#[test]
fn isa_sea_level_derived_quantities() {
    let s = Atmosphere::<f64>::at(&Isa1976::new(), 0.0).unwrap();
    assert!((s.speed_of_sound - 340.294).abs() < 1e-3, "a0 = {}", s.speed_of_sound);
    assert!((s.viscosity - 1.7894e-5).abs() < 1e-9, "mu0 = {}", s.viscosity);
    assert_eq!(s.gravity, 9.80665);
    // 11 km: tropopause, T = 216.65 K at geopotential 11 km (geometric 11019 m).
    let s = Atmosphere::<f64>::at(&Isa1976::new(), 11_019.1).unwrap();
    assert!((s.temperature - 216.65).abs() < 1e-3);
}

#[test]
fn fdc_atmosphere_follows_its_formulas() {
    for h in [0.0, 609.6, 1828.8, 3000.0] {
        let s = Atmosphere::<f64>::at(&FdcAtmosphere, h).unwrap();
        let t = 288.15 - 0.0065 * h;
        let g = 9.80665 * (6371020.0f64 / (6371020.0 + h)).powi(2);
        let p = 101325.0 * (t / 288.15f64).powf(g / 1.86584);
        assert!((s.temperature - t).abs() < 1e-12);
        assert!((s.gravity - g).abs() < 1e-12);
        assert!((s.pressure / p - 1.0).abs() < 1e-14);
        assert!((s.density - p / (287.053 * t)).abs() < 1e-14);
        assert!((s.viscosity - 1.458e-6 * t.powf(1.5) / (t + 110.4)).abs() < 1e-18);
        assert!((s.speed_of_sound - (401.8742 * t).sqrt()).abs() < 1e-4);
    }
    // FDC's variant differs slightly from ISA (local g in the exponent).
    let (f, i) = (
        Atmosphere::<f64>::at(&FdcAtmosphere, 3000.0).unwrap(),
        Isa1976::new().at(3000.0).unwrap(),
    );
    assert!((f.pressure - i.pressure).abs() > 1.0 && (f.pressure / i.pressure - 1.0).abs() < 1e-3);
}

#[test]
fn out_of_range_and_nan_are_errors() {
    assert_eq!(
        Atmosphere::<f64>::at(&Isa1976::new(), f64::NAN),
        Err(AtmosphereError::NotFinite)
    );
    assert_eq!(
        Atmosphere::<f64>::at(&Isa1976::new(), 90_000.0),
        Err(AtmosphereError::OutOfRange)
    );
    assert_eq!(
        Atmosphere::<f64>::at(&FdcAtmosphere, 12_000.0),
        Err(AtmosphereError::OutOfRange)
    );
    // Just outside the range that FDC's f64 pressure table covers, at either end.
    for h in [-1000.0f64, 11_000.0] {
        let outside = f64::from_bits(h.abs().to_bits() + 1).copysign(h);
        assert_eq!(
            Atmosphere::<f64>::at(&FdcAtmosphere, outside),
            Err(AtmosphereError::OutOfRange),
            "{outside:e}"
        );
        assert!(Atmosphere::<f64>::at(&FdcAtmosphere, h).is_ok());
    }
    assert_eq!(
        Atmosphere::<f32>::at(&FdcAtmosphere, f32::INFINITY),
        Err(AtmosphereError::NotFinite)
    );
}

#[test]
fn f32_atmosphere_agrees_with_f64() {
    for h in [0.0, 5000.0, 20000.0, 50000.0, 80000.0] {
        let a = Isa1976::new().at(h).unwrap();
        let b = Atmosphere::<f32>::at(&Isa1976::new(), h as f32).unwrap();
        assert!((b.pressure as f64 / a.pressure - 1.0).abs() < 2e-6, "h {h}");
        assert!((b.temperature as f64 - a.temperature).abs() < 1e-4);
    }
}

/// (h, exact ps as hi + lo) of `tests/data/atmosphere/fdc_pressure.txt` (FDC's formula in
/// Python's decimal at 50 digits, `tools/fdc_pressure_reference.py`).
fn fdc_pressure_reference() -> Vec<(f64, f64, f64)> {
    let path = dasmat_tests::reference_dir().join("atmosphere/fdc_pressure.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .enumerate()
        .map(|(n, line)| {
            let f: Vec<f64> = line
                .split_whitespace()
                .map(|s| {
                    f64::from_bits(
                        u64::from_str_radix(s, 16).unwrap_or_else(|e| panic!("{}:{}: {e}", path.display(), n + 1)),
                    )
                })
                .collect();
            assert_eq!(f.len(), 3, "{}:{}: expected 3 fields", path.display(), n + 1);
            (f[0], f[1], f[2])
        })
        .collect()
}

/// FDC's pressure in f64 (tabulated polynomials of h, `atmosphere/fdc.rs`) within its bound,
/// 0.61 ulp, of the exact ps(h) at every reference altitude: the range's ends, the rows'
/// centres and the altitudes half-way between rows and next to them, tiny and subnormal ones,
/// the rows' edges where the error is largest, an independent review's worst three (0.60) and
/// 3,000 random ones; more accurate than the power p₀ e^(y ln(T/T₀)) it replaced. f32 keeps
/// that power: within 8 f32 ulp.
#[test]
fn fdc_pressure_within_0_61_ulp_of_its_formula() {
    let points = fdc_pressure_reference();
    assert!(points.len() >= 3000, "{} points", points.len());
    let ulp = |x: f64| f64::from_bits(x.abs().to_bits() + 1) - x.abs();
    let (mut worst, mut worst_power, mut worst_f32) = (0.0f64, 0.0f64, 0.0f64);
    for &(h, hi, lo) in &points {
        let ps = Atmosphere::<f64>::at(&FdcAtmosphere, h).unwrap().pressure;
        let e = ((ps - hi) - lo).abs() / ulp(hi);
        assert!(e <= 0.61, "h = {h:e} m: ps = {ps:e}, exact {hi:e} + {lo:e}: {e} ulp");
        worst = worst.max(e);
        let t = 288.15 - 0.0065 * h;
        let g = 9.80665 * (6371020.0f64 / (6371020.0 + h)).powi(2);
        let power = 101325.0 * dasmat_core::math::power::pow_positive(t / 288.15, g / 1.86584);
        worst_power = worst_power.max(((power - hi) - lo).abs() / ulp(hi));
        let h32 = (h as f32) as f64;
        let p32 = Atmosphere::<f32>::at(&FdcAtmosphere, h32 as f32).unwrap().pressure;
        let g32 = 9.80665 * (6371020.0f64 / (6371020.0 + h32)).powi(2);
        let exact32 = 101325.0 * ((288.15 - 0.0065 * h32) / 288.15).powf(g32 / 1.86584);
        let e32 = (p32 as f64 - exact32).abs() / (f32::EPSILON as f64 * exact32);
        assert!(e32 <= 8.0, "f32, h = {h:e} m: ps = {p32:e}, {e32} ulp");
        worst_f32 = worst_f32.max(e32);
    }
    println!(
        "{} altitudes: largest error {worst:.3} ulp (the power it replaced {worst_power:.3}); f32 {worst_f32:.2} ulp",
        points.len()
    );
    assert!(worst <= worst_power, "{worst} ulp, the power {worst_power}");
}
