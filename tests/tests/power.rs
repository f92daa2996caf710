//! The core's f64 power for x > 0 (`math::power::pow_positive`, table-driven ln and exp, the
//! atmospheres' pressure) against the exact xʸ of `tests/data/power/reference.txt` (Python's
//! decimal at 50 digits): within 3 + 3 |y ln x| ulp everywhere (the rounding of ln x and of
//! y ln x to doubles alone can cost up to 3 |y ln x| ulp: a relative error of xʸ of
//! |δ(y ln x)| ≤ |y| |ln x| 2⁻⁵² + |y ln x| 2⁻⁵³); on the atmospheres' ranges and near x = 1,
//! the largest error of the set at most half an ulp above that of libm's e^(y ln x), what it
//! replaced; its logarithm within 1 ulp of the exact ln x, its exponential within 0.75 of eʷ;
//! libm's result, bit for bit, where
//! it falls back (x not positive and normal, |y ln x| > 700, NaN).

use dasmat_core::math::power::{exp, ln, pow_positive};
use dasmat_tests::reference_dir;

/// What it replaced: libm's e^(y ln x).
fn libm_exp_ln(x: f64, y: f64) -> f64 {
    libm::exp(y * libm::log(x))
}

/// (got − exact)/ulp(exact), the exact value as hi + lo (hi the nearest double).
fn ulps(got: f64, hi: f64, lo: f64) -> f64 {
    let ulp = f64::from_bits(hi.abs().to_bits() + 1) - hi.abs();
    ((got - hi) - lo) / ulp
}

/// The reference: (label, x, y, hi, lo).
fn reference() -> Vec<(String, f64, f64, f64, f64)> {
    let path = reference_dir().join("power/reference.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .enumerate()
        .map(|(n, line)| {
            let f: Vec<&str> = line.split_whitespace().collect();
            assert_eq!(f.len(), 5, "{}:{}: expected 5 fields", path.display(), n + 1);
            let d = |s: &str| {
                f64::from_bits(
                    u64::from_str_radix(s, 16).unwrap_or_else(|e| panic!("{}:{}: {e}", path.display(), n + 1)),
                )
            };
            (f[0].to_string(), d(f[1]), d(f[2]), d(f[3]), d(f[4]))
        })
        .collect()
}

#[test]
fn as_accurate_as_libms_exp_of_y_ln_x() {
    let points = reference();
    for (label, near_libm) in [
        ("fdc", true),
        ("isa", true),
        ("near1", true),
        ("near1-wide", false),
        ("wide", false),
    ] {
        let set: Vec<_> = points.iter().filter(|p| p.0 == label).collect();
        assert!(set.len() >= 500, "{label}: {} points", set.len());
        let (mut ours, mut theirs, mut sum) = (0.0f64, 0.0f64, 0.0f64);
        for &&(_, x, y, hi, lo) in &set {
            let e = ulps(pow_positive(x, y), hi, lo).abs();
            let w = (y * libm::log(x)).abs();
            assert!(e <= 3.0 + 3.0 * w, "{label}: x = {x:e}, y = {y:e}: {e} ulp");
            ours = ours.max(e);
            sum += e;
            theirs = theirs.max(ulps(libm_exp_ln(x, y), hi, lo).abs());
        }
        println!(
            "{label}: {} points, largest error {ours:.3} ulp (mean {:.3}); libm's e^(y ln x) {theirs:.3} ulp",
            set.len(),
            sum / set.len() as f64
        );
        if near_libm {
            assert!(ours <= theirs + 0.5, "{label}: {ours} ulp, libm's e^(y ln x) {theirs}");
        }
    }
}

/// Checks one of the power's two functions alone against the reference's set `label` (the
/// exact value of f at each point's x): every point within `bound` ulp; prints the largest
/// error beside libm's.
fn alone(label: &str, f: fn(f64) -> f64, libm_f: fn(f64) -> f64, bound: f64) {
    let set: Vec<_> = reference().into_iter().filter(|p| p.0 == label).collect();
    assert!(set.len() >= 2000, "{label}: {} points", set.len());
    let (mut ours, mut theirs) = (0.0f64, 0.0f64);
    for &(_, x, _, hi, lo) in &set {
        let e = ulps(f(x), hi, lo).abs();
        assert!(e <= bound, "{label} {x:e} (bits {:016x}): {e} ulp", x.to_bits());
        ours = ours.max(e);
        theirs = theirs.max(ulps(libm_f(x), hi, lo).abs());
    }
    println!(
        "{label}: {} points, largest error {ours:.3} ulp; libm's {theirs:.3} ulp",
        set.len()
    );
}

#[test]
fn its_logarithm_is_within_an_ulp() {
    alone("ln", ln, libm::log, 1.0);
}

#[test]
fn its_exponential_is_within_three_quarters_of_an_ulp() {
    // The method's error is about half an ulp (the table's tail alone is worth up to half an
    // ulp more).
    alone("exp", exp, libm::exp, 0.75);
}

#[test]
fn falls_back_to_libm_outside_its_range() {
    let xs = [
        0.0,
        -0.0,
        f64::from_bits(1),
        1e-310,
        -1.0,
        -2.5,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let ys = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        2.5,
        5.2559,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1e300,
    ];
    for &x in &xs {
        for &y in &ys {
            let (got, want) = (pow_positive(x, y), libm_exp_ln(x, y));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "x = {x:e}, y = {y:e}: {got:e}, libm {want:e}"
            );
        }
    }
    // Normal x with |y ln x| beyond 700 (over- and underflow, or near them), or y not finite.
    let e = std::f64::consts::E;
    for (x, y) in [
        (e, 700.5),
        (e, -700.5),
        (e, 710.0),
        (e, -745.0),
        (1e300, 3.0),
        (1e-300, 3.0),
        (2.0, f64::INFINITY),
        (0.5, f64::INFINITY),
        (2.0, f64::NAN),
        (f64::MAX, 1.0),
        (f64::MIN_POSITIVE, -1.0),
    ] {
        let (got, want) = (pow_positive(x, y), libm_exp_ln(x, y));
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "x = {x:e}, y = {y:e}: {got:e}, libm {want:e}"
        );
    }
}

#[test]
fn exact_where_the_power_is_exact() {
    // x⁰ = 1 and 1ʸ = 1 on the fast path; 2ᵏ within 3 + 3 |k ln 2| ulp (see above), 4^½
    // within 3.
    for x in [f64::MIN_POSITIVE, 1e-300, 0.3, 1.0, 7.5, 1e300, f64::MAX] {
        assert_eq!(pow_positive(x, 0.0), 1.0, "{x:e}⁰");
    }
    for y in [-600.0, -5.2559, -1.0, 0.5, 1.0, 5.2559, 600.0] {
        assert_eq!(pow_positive(1.0, y), 1.0, "1^{y}");
    }
    for k in -1000..=1000 {
        let want = libm::ldexp(1.0, k);
        let got = pow_positive(2.0, k as f64);
        let bound = (3.0 + 3.0 * (k as f64 * std::f64::consts::LN_2).abs()) * f64::EPSILON;
        assert!((got / want - 1.0).abs() <= bound, "2^{k}: {got:e}");
    }
    assert!((pow_positive(4.0, 0.5) - 2.0).abs() <= 3.0 * f64::EPSILON);
    // The edges of the fast path, the smallest normal and the largest finite x: √x within
    // 3 + 3 |ln x|/2 ulp.
    for x in [f64::MIN_POSITIVE, f64::MAX] {
        let bound = (3.0 + 1.5 * libm::log(x).abs()) * f64::EPSILON;
        assert!((pow_positive(x, 0.5) / libm::sqrt(x) - 1.0).abs() <= bound, "√{x:e}");
    }
}
