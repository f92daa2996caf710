//! Aerodynamic models: the interface the generic aircraft model calls, and the polynomial and
//! lookup-table forms aircraft definitions are built from.
//!
//! An aerodynamic model returns dimensionless force and moment coefficients in the axes it
//! declares ([`CoefficientAxes`]) about the reference point it declares (datum frame). Each
//! coefficient is split into three parts,
//!
//! C = C₀(α, β, p̂, q̂, r̂, u) + C_α̇ · α̇ c̄/V + C_β̇ · β̇ b/(2V),
//!
//! so that the generic model can solve the α̇- and β̇-dependence of the force equations exactly
//! (a linear 2×2 system) instead of through an algebraic loop.
//!
//! Forces are q̄ S (CX, CY, CZ); moments are q̄ S (b Cl, c̄ Cm, b Cn).

mod polynomial;
mod program;
mod table;

pub use polynomial::{AeroVar, Monomial, PolynomialAero, PolynomialTerm};
pub use program::ProgramAero;
pub use table::{Table1, TableAero, TableError, TableTerm};

use crate::math::Vec3;
use crate::Scalar;
use core::ops::{Add, Mul};

/// The axes in which a model's coefficients are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoefficientAxes {
    /// Body axes: CX forward, CY right, CZ down; Cl, Cm, Cn about xb, yb, zb.
    Body,
    /// Stability axes: CX along xs (CD = −CX), CY right, CZ down along zs (CL = −CZ);
    /// moments about xs, ys, zs.
    Stability,
    /// Air-path (wind) axes: CX along the air velocity (CD = −CX), CY to the right of it,
    /// CZ (CL = −CZ); moments about xa, ya, za.
    AirPath,
}

/// Six force and moment coefficients (dimensionless), in the axes their context names.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coeffs6<S> {
    /// Force coefficient along x.
    pub cx: S,
    /// Force coefficient along y.
    pub cy: S,
    /// Force coefficient along z.
    pub cz: S,
    /// Rolling-moment coefficient (normalised by q̄ S b).
    pub cl: S,
    /// Pitching-moment coefficient (normalised by q̄ S c̄).
    pub cm: S,
    /// Yawing-moment coefficient (normalised by q̄ S b).
    pub cn: S,
}

impl<S: Scalar> Coeffs6<S> {
    /// All zero.
    pub const ZERO: Self = Self {
        cx: S::ZERO,
        cy: S::ZERO,
        cz: S::ZERO,
        cl: S::ZERO,
        cm: S::ZERO,
        cn: S::ZERO,
    };

    /// From `f64` constants, in the order CX, CY, CZ, Cl, Cm, Cn.
    pub fn c(v: [f64; 6]) -> Self {
        Self {
            cx: S::c(v[0]),
            cy: S::c(v[1]),
            cz: S::c(v[2]),
            cl: S::c(v[3]),
            cm: S::c(v[4]),
            cn: S::c(v[5]),
        }
    }
    /// The coefficients as an array CX, CY, CZ, Cl, Cm, Cn.
    pub fn to_array(self) -> [S; 6] {
        [self.cx, self.cy, self.cz, self.cl, self.cm, self.cn]
    }
    /// Adds `k · o` to `self` in place.
    #[inline(always)]
    pub fn add_scaled(&mut self, k: S, o: &Self) {
        self.cx += k * o.cx;
        self.cy += k * o.cy;
        self.cz += k * o.cz;
        self.cl += k * o.cl;
        self.cm += k * o.cm;
        self.cn += k * o.cn;
    }
    /// The force coefficients as a vector (CX, CY, CZ).
    pub fn force(&self) -> Vec3<S> {
        Vec3::new(self.cx, self.cy, self.cz)
    }
    /// The moment coefficients as a vector (Cl, Cm, Cn).
    pub fn moment(&self) -> Vec3<S> {
        Vec3::new(self.cl, self.cm, self.cn)
    }
    /// True when all six are finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|x| x.is_finite())
    }
}

impl<S: Scalar> Add for Coeffs6<S> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self.add_scaled(S::ONE, &o);
        self
    }
}
impl<S: Scalar> Mul<S> for Coeffs6<S> {
    type Output = Self;
    fn mul(self, k: S) -> Self {
        let mut z = Self::ZERO;
        z.add_scaled(k, &self);
        z
    }
}

/// What an aerodynamic model sees: the flight condition and the dimensionless rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroInput<S> {
    /// True airspeed V (m/s).
    pub v: S,
    /// Angle of attack α (rad).
    pub alpha: S,
    /// Sideslip angle β (rad).
    pub beta: S,
    /// Dimensionless roll rate p̂ = p b/(2V) (air-relative p).
    pub p_hat: S,
    /// Dimensionless pitch rate q̂ = q c̄/V (air-relative q).
    pub q_hat: S,
    /// Dimensionless yaw rate r̂ = r b/(2V) (air-relative r).
    pub r_hat: S,
    /// Dynamic pressure q̄ (Pa).
    pub qdyn: S,
    /// Air density ρ (kg/m³).
    pub density: S,
    /// Mach number (-).
    pub mach: S,
    /// Altitude H (m).
    pub altitude: S,
    /// Static pressure (Pa).
    pub pressure: S,
    /// Static temperature (K).
    pub temperature: S,
    /// Speed of sound (m/s).
    pub speed_of_sound: S,
    /// The propulsion system's thrust coefficient (for slipstream effects; 0 without).
    pub thrust_coefficient: S,
    /// Longitudinal gust ug/V (-), for gust coefficients.
    pub u_gust: S,
    /// Gust angle of attack αg = wg/V (rad).
    pub alpha_gust: S,
    /// Gust sideslip βg = vg/V (rad).
    pub beta_gust: S,
    /// DASMAT's asymmetric longitudinal gust ug,asym = rg b/(2V) (-): the spanwise difference
    /// of the longitudinal gust that the yaw gust rg stands for.
    pub u_gust_asym: S,
    /// DASMAT's asymmetric gust angle of attack αg,asym = pg b/(2V) (rad): the antisymmetric
    /// vertical gust across the span that the roll gust pg stands for.
    pub alpha_gust_asym: S,
}

/// The output of an aerodynamic model: base coefficients and the α̇ and β̇ parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroCoefficients<S> {
    /// C₀: everything but the α̇ and β̇ terms.
    pub base: Coeffs6<S>,
    /// ∂C/∂(α̇ c̄/V).
    pub alpha_dot: Coeffs6<S>,
    /// ∂C/∂(β̇ b/(2V)).
    pub beta_dot: Coeffs6<S>,
    /// True when the model looked up a table outside its breakpoints.
    pub outside_data: bool,
}

/// An aerodynamic model for an aircraft with `M` control inputs.
pub trait Aerodynamics<S: Scalar, const M: usize> {
    /// False when the model has no α̇ terms: [`AeroCoefficients::alpha_dot`] is then always
    /// zero, and (through the default [`Aerodynamics::rate_terms`]) the equations of motion
    /// leave out the force and moment per unit α̇ at compile time.
    const ALPHA_DOT_TERMS: bool = true;
    /// False when the model has no β̇ terms (as [`Aerodynamics::ALPHA_DOT_TERMS`] for β̇).
    const BETA_DOT_TERMS: bool = true;
    /// Whether this model's α̇ and β̇ terms can be non-zero, what the equations of motion ask:
    /// by default the two constants above; a model whose terms are data ([`ProgramAero`],
    /// [`SumAero`]) knows it once it is built. A model that says false must return zero terms:
    /// what it returns is not read.
    #[inline(always)]
    fn rate_terms(&self) -> (bool, bool) {
        (Self::ALPHA_DOT_TERMS, Self::BETA_DOT_TERMS)
    }
    /// The axes the coefficients are given in.
    fn axes(&self) -> CoefficientAxes;
    /// The moment reference point, in the datum frame (m).
    fn reference_point(&self) -> Vec3<S>;
    /// The coefficients at this flight condition and control setting.
    fn coefficients(&self, input: &AeroInput<S>, u: &[S; M]) -> AeroCoefficients<S>;
}

/// No aerodynamic forces at all (ballistic flight, engine-only runs, tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoAerodynamics;

impl<S: Scalar, const M: usize> Aerodynamics<S, M> for NoAerodynamics {
    const ALPHA_DOT_TERMS: bool = false;
    const BETA_DOT_TERMS: bool = false;
    fn axes(&self) -> CoefficientAxes {
        CoefficientAxes::Body
    }
    fn reference_point(&self) -> Vec3<S> {
        Vec3::ZERO
    }
    fn coefficients(&self, _: &AeroInput<S>, _: &[S; M]) -> AeroCoefficients<S> {
        AeroCoefficients::default()
    }
}

/// Two aerodynamic models added term by term (e.g. a polynomial base plus tabulated increments).
/// Both must declare the same axes and reference point; [`SumAero::new`] checks that.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SumAero<A, B> {
    a: A,
    b: B,
}

impl<A, B> SumAero<A, B> {
    /// The sum of `a` and `b`, or `None` if they declare different axes or reference points.
    pub fn new<S: Scalar, const M: usize>(a: A, b: B) -> Option<Self>
    where
        A: Aerodynamics<S, M>,
        B: Aerodynamics<S, M>,
    {
        (a.axes() == b.axes() && a.reference_point() == b.reference_point()).then_some(Self { a, b })
    }
}

impl<S: Scalar, const M: usize, A: Aerodynamics<S, M>, B: Aerodynamics<S, M>> Aerodynamics<S, M> for SumAero<A, B> {
    fn axes(&self) -> CoefficientAxes {
        self.a.axes()
    }
    fn reference_point(&self) -> Vec3<S> {
        self.a.reference_point()
    }
    fn rate_terms(&self) -> (bool, bool) {
        let (a, b) = (self.a.rate_terms(), self.b.rate_terms());
        (a.0 || b.0, a.1 || b.1)
    }
    fn coefficients(&self, input: &AeroInput<S>, u: &[S; M]) -> AeroCoefficients<S> {
        let (x, y) = (self.a.coefficients(input, u), self.b.coefficients(input, u));
        AeroCoefficients {
            base: x.base + y.base,
            alpha_dot: x.alpha_dot + y.alpha_dot,
            beta_dot: x.beta_dot + y.beta_dot,
            outside_data: x.outside_data || y.outside_data,
        }
    }
}
