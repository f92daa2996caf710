//! The Beaver's aerodynamic equations, written out as straight-line code
//! (`aircraft/beaver/aero.rs`), against FDC's coefficient table as the reference README prints
//! it (`tests/data/beaver/README.md`), evaluated term by term by the generic polynomial model:
//! the same bits at any flight condition, in f64 and f32, in the coefficients and in the
//! derivatives of the whole aircraft.

use dasmat_core::aero::{AeroInput, AeroVar, Aerodynamics, CoefficientAxes, Coeffs6, Monomial, PolynomialAero};
use dasmat_core::aircraft::beaver::inputs::{DELTA_A, DELTA_E, DELTA_F, DELTA_R};
use dasmat_core::aircraft::beaver::{beaver, fdc_cruise_trim, BeaverAero, NU, NX};
use dasmat_core::math::Vec3;
use dasmat_core::model::state::{ALPHA, BETA};
use dasmat_core::model::Evaluation;
use dasmat_core::random::Rng;
use dasmat_core::wind::WindInput;
use dasmat_core::Scalar;
use dasmat_tests::reference_dir;

/// The number of terms in FDC's table, the β̇ row apart.
const TERMS: usize = 18;

/// A reference table's term name as a monomial.
fn monomial(term: &str) -> Monomial {
    let v = |s: &str| match s {
        "α" => AeroVar::Alpha,
        "β" => AeroVar::Beta,
        "pb/2V" => AeroVar::PHat,
        "qc̄/V" => AeroVar::QHat,
        "rb/2V" => AeroVar::RHat,
        "δe" => AeroVar::Input(DELTA_E),
        "δa" => AeroVar::Input(DELTA_A),
        "δr" => AeroVar::Input(DELTA_R),
        "δf" => AeroVar::Input(DELTA_F),
        _ => panic!("unknown variable {s:?} in the reference table"),
    };
    if term == "1" {
        return Monomial::ONE;
    }
    let mut m: Option<Monomial> = None;
    for factor in term.split(' ') {
        let (name, e) = match factor.strip_suffix('²').or_else(|| factor.strip_suffix('³')) {
            Some(n) => (n, if factor.ends_with('²') { 2 } else { 3 }),
            None => (factor, 1),
        };
        m = Some(match m {
            None => Monomial::pow(v(name), e),
            Some(m) => m.times(v(name), e),
        });
    }
    m.unwrap_or(Monomial::ONE)
}

/// FDC's table from the reference README: (monomial, [CX, CY, CZ, Cl, Cm, Cn]) per term, and the
/// β̇ row. A blank is 0; the README writes minus signs as U+2212.
fn reference_table() -> ([(Monomial, [f64; 6]); TERMS], [f64; 6]) {
    let path = reference_dir().join("beaver/README.md");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let start = text.find("| term | CX |").expect("the aerodynamic table");
    let mut rows = vec![];
    let mut beta_dot = None;
    for line in text[start..].lines().skip(2).take_while(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        assert_eq!(cells.len(), 7, "{line}");
        let c: [f64; 6] = core::array::from_fn(|i| {
            let s = cells[i + 1].replace('−', "-");
            if s.is_empty() {
                0.0
            } else {
                s.parse().unwrap_or_else(|e| panic!("{s:?} in {line}: {e}"))
            }
        });
        if cells[0] == "β̇ b/(2V)" {
            beta_dot = Some(c);
        } else {
            rows.push((monomial(cells[0]), c));
        }
    }
    let rows: [(Monomial, [f64; 6]); TERMS] = rows.try_into().expect("18 terms");
    (rows, beta_dot.expect("the β̇ row"))
}

/// Flight conditions: every variable at +0, at −0, and each alone at ±0 with the rest at FDC's
/// cruise trim (where a sum of zero products decides the sign of a zero), then random ones over
/// the data's range and beyond: |α| to 0.5 rad, |β| to 0.4, the dimensionless rates to ±0.2,
/// the deflections to ±0.6 rad.
fn conditions<S: Scalar>(n: usize) -> Vec<(AeroInput<S>, [S; NU])> {
    let (x, u) = fdc_cruise_trim::<S>();
    let trim = [x[ALPHA], x[BETA], S::ZERO, S::ZERO, S::ZERO, u[0], u[1], u[2], u[3]];
    let at = |v: [S; 9]| {
        let x = AeroInput {
            alpha: v[0],
            beta: v[1],
            p_hat: v[2],
            q_hat: v[3],
            r_hat: v[4],
            ..AeroInput::default()
        };
        (x, [v[5], v[6], v[7], v[8], S::c(1800.0), S::c(20.0)])
    };
    let mut fixed = vec![at([S::ZERO; 9]), at([-S::ZERO; 9]), at(trim)];
    for k in 0..9 {
        for z in [S::ZERO, -S::ZERO] {
            let mut v = trim;
            v[k] = z;
            fixed.push(at(v));
        }
    }
    let mut rng = Rng::new(7);
    let mut r = |a: f64| S::c(rng.uniform_in(-a, a));
    fixed.extend((0..n).map(|_| {
        let x = AeroInput {
            alpha: r(0.5),
            beta: r(0.4),
            p_hat: r(0.2),
            q_hat: r(0.2),
            r_hat: r(0.2),
            ..AeroInput::default()
        };
        let u = [r(0.6), r(0.6), r(0.6), r(0.6), S::c(1800.0), S::c(20.0)];
        (x, u)
    }));
    fixed
}

fn check<S: Scalar + core::fmt::Debug>(bits: impl Fn(S) -> u64) {
    let (rows, beta_dot) = reference_table();
    let table: PolynomialAero<S, TERMS> =
        PolynomialAero::from_table(CoefficientAxes::Body, Vec3::ZERO, &rows, [0.0; 6], beta_dot);
    let same = |a: &Coeffs6<S>, b: &Coeffs6<S>| a.to_array().iter().zip(b.to_array()).all(|(x, y)| bits(*x) == bits(y));
    for (x, u) in conditions::<S>(20_000) {
        let want = Aerodynamics::<S, NU>::coefficients(&table, &x, &u);
        let got = Aerodynamics::<S, NU>::coefficients(&BeaverAero, &x, &u);
        assert!(
            same(&got.base, &want.base),
            "at {x:?}, {u:?}:\n equations {:?}\n table     {:?}",
            got.base,
            want.base
        );
        assert!(same(&got.alpha_dot, &want.alpha_dot) && same(&got.beta_dot, &want.beta_dot));
        assert!(!got.outside_data);
    }
    assert_eq!(Aerodynamics::<S, NU>::axes(&BeaverAero), CoefficientAxes::Body);
    assert_eq!(Aerodynamics::<S, NU>::reference_point(&BeaverAero), Vec3::ZERO);
}

/// The whole Beaver with the table's generic polynomial in place of its equations: the
/// equations of motion take their general path there (α̇ terms solved for, since a table may
/// have them) and the Beaver's own path without them (`ALPHA_DOT_TERMS = false`); both must
/// give the same derivatives.
fn check_derivatives<S: Scalar + core::fmt::Debug>(bits: impl Fn(S) -> u64) {
    let (rows, beta_dot) = reference_table();
    let b = beaver::<S>();
    let generic = b.with_aerodynamics(PolynomialAero::<S, TERMS>::from_table(
        CoefficientAxes::Body,
        Vec3::ZERO,
        &rows,
        [0.0; 6],
        beta_dot,
    ));
    // FDC's trim, then the same with no sideslip and the lateral controls at +0 and −0 (the
    // lateral loads' sums then start at zero), then random states.
    let (x_trim, u_trim) = fdc_cruise_trim::<S>();
    let mut states = vec![(x_trim, u_trim)];
    for z in [S::ZERO, -S::ZERO] {
        let (mut x, mut u) = (x_trim, u_trim);
        x[BETA] = z;
        u[1] = z;
        u[2] = z;
        states.push((x, u));
    }
    let mut rng = Rng::new(11);
    let mut r = |lo: f64, hi: f64| S::c(rng.uniform_in(lo, hi));
    states.extend((0..5_000).map(|_| {
        let x: [S; NX] = [
            r(35.0, 55.0),
            r(-0.2, 0.3),
            r(-0.2, 0.2),
            r(-0.5, 0.5),
            r(-0.5, 0.5),
            r(-0.5, 0.5),
            r(-3.0, 3.0),
            r(-0.5, 0.5),
            r(-1.0, 1.0),
            r(-1e4, 1e4),
            r(-1e4, 1e4),
            r(0.0, 4000.0),
        ];
        let u = [
            r(-0.3, 0.3),
            r(-0.3, 0.3),
            r(-0.3, 0.3),
            r(0.0, 0.6),
            r(1600.0, 2300.0),
            r(10.0, 30.0),
        ];
        (x, u)
    }));
    for (x, u) in states {
        let wind = WindInput::CALM;
        let (want, got) = (generic.derivatives(&x, &u, &wind), b.derivatives(&x, &u, &wind));
        let (want, got) = (want.expect("the table's Beaver"), got.expect("the Beaver"));
        let same = |w: &[S], g: &[S]| w.iter().zip(g).all(|(w, g)| bits(*w) == bits(*g));
        assert!(
            same(&want, &got),
            "at x = {x:?}, u = {u:?}:\n Beaver {got:?}\n table  {want:?}"
        );
        // And the outputs the evaluation adds: the loads with their β̇ part, the coefficients.
        let (want, got) = (generic.evaluate(&x, &u, &wind), b.evaluate(&x, &u, &wind));
        let (want, got) = (want.expect("the table's Beaver"), got.expect("the Beaver"));
        let loads = |e: &Evaluation<S, NX>| {
            let (f, m) = (e.aero_force, e.aero_moment);
            let mut v = vec![f.x, f.y, f.z, m.x, m.y, m.z];
            v.extend(e.aero_coefficients.to_array());
            v.extend(e.xdot);
            v
        };
        assert!(
            same(&loads(&want), &loads(&got)),
            "at x = {x:?}, u = {u:?}:\n Beaver {:?}\n table  {:?}",
            loads(&got),
            loads(&want)
        );
    }
}

#[test]
fn the_beaver_equations_are_the_reference_table_bit_for_bit_f64() {
    check::<f64>(f64::to_bits);
    check_derivatives::<f64>(f64::to_bits);
}

#[test]
fn the_beaver_equations_are_the_reference_table_bit_for_bit_f32() {
    check::<f32>(|x| u64::from(x.to_bits()));
    check_derivatives::<f32>(|x| u64::from(x.to_bits()));
}
