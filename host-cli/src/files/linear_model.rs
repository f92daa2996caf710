//! The linear-model file (`"format": "dasmat-linear-model"`, version 1) and its CSV matrices.

use super::operating_point::Named;
use crate::fileio::{num, write_csv};
use crate::model::{HostLinear, Model};
use dasmat_core::linearize::{WIND_INPUT_NAMES, WIND_INPUT_UNITS};
use dasmat_core::modes::Modes;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format name written in every linear-model file.
pub const FORMAT: &str = "dasmat-linear-model";
/// Current version.
pub const VERSION: u32 = 1;

/// One mode as stored.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct ModeRecord {
    /// Mode name (`short period`, `phugoid`, …).
    pub kind: String,
    /// Eigenvalue [re, im] (1/s); for a pair, the one with im ≥ 0.
    pub eigenvalue: [f64; 2],
    /// Natural frequency (rad/s).
    pub natural_frequency_rad_s: f64,
    /// Damping ratio (-).
    pub damping: f64,
    /// Period (s), oscillatory modes.
    pub period_s: Option<f64>,
    /// Time constant (s), real modes.
    pub time_constant_s: Option<f64>,
    /// Time to half amplitude (s).
    pub time_to_half_s: Option<f64>,
    /// Time to double amplitude (s).
    pub time_to_double_s: Option<f64>,
    /// Eigenvector magnitudes, in state order (largest 1).
    pub eigenvector_magnitude: Vec<f64>,
}

/// A linear model: δẋ = A δx + B δu, δy = C δx + D δu, where u holds the controls and then the
/// six wind inputs.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct LinearModelFile {
    /// Always `dasmat-linear-model`.
    pub format: String,
    /// Schema version.
    pub version: u32,
    /// Aircraft name.
    pub aircraft: String,
    /// The operating point: states.
    pub states: Named,
    /// The operating point: inputs (controls, then wind inputs).
    pub inputs: Named,
    /// Output names, units and operating-point values.
    pub outputs: Named,
    /// State derivatives at the operating point.
    pub xdot0: Vec<f64>,
    /// A (states × states), row-major.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// B (states × inputs).
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// C (outputs × states).
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// D (outputs × inputs).
    #[serde(rename = "D")]
    pub d: Vec<Vec<f64>>,
    /// Modes of A.
    pub modes: Vec<ModeRecord>,
    /// Where the point lies outside the aircraft's data envelope (absent inside it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope: Option<serde_json::Value>,
}

impl LinearModelFile {
    /// The file contents of a linearization of `ac`, with its modes.
    pub fn new<A: Model<N, M>, const N: usize, const M: usize>(
        ac: &A,
        hl: &HostLinear<N, M>,
        modes: &Modes<N>,
    ) -> Self {
        let l = &hl.base;
        let inputs_names: Vec<String> = ac
            .controls()
            .iter()
            .map(|c| c.name.to_string())
            .chain(WIND_INPUT_NAMES.iter().map(|s| s.to_string()))
            .collect();
        let inputs_units: Vec<String> = ac
            .controls()
            .iter()
            .map(|c| c.unit.to_string())
            .chain(WIND_INPUT_UNITS.iter().map(|s| s.to_string()))
            .collect();
        let join = |a: &[f64], b: &[f64]| a.iter().chain(b).copied().collect::<Vec<f64>>();
        // Only the used controls (an aircraft from a file may leave control slots unused).
        let m = ac.controls().len().min(M);
        Self {
            envelope: None,
            format: FORMAT.into(),
            version: VERSION,
            aircraft: ac.name().into(),
            states: Named {
                names: (0..N).map(|i| ac.state_name(i).to_string()).collect(),
                units: (0..N).map(|i| ac.state_unit(i).to_string()).collect(),
                values: l.x0.to_vec(),
            },
            inputs: Named {
                names: inputs_names,
                units: inputs_units,
                values: join(&l.u0[..m], &l.w0),
            },
            outputs: Named {
                names: hl.outputs.iter().map(|o| o.info().name.to_string()).collect(),
                units: hl.outputs.iter().map(|o| o.info().unit.to_string()).collect(),
                values: hl.y0.clone(),
            },
            xdot0: l.xdot0.to_vec(),
            a: l.a.iter().map(|r| r.to_vec()).collect(),
            b: (0..N).map(|i| join(&l.b[i][..m], &l.e[i])).collect(),
            c: hl.c.iter().map(|r| r.to_vec()).collect(),
            d: (0..hl.outputs.len()).map(|i| join(&hl.d[i][..m], &hl.f[i])).collect(),
            modes: mode_records(modes),
        }
    }

    /// Writes A.csv, B.csv, C.csv, D.csv into `dir`: a header of column names, each row led by
    /// its row name.
    pub fn write_csv_matrices(&self, dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
        let mut written = vec![];
        let sets = [
            ("A", &self.a, &self.states.names, &self.states.names),
            ("B", &self.b, &self.states.names, &self.inputs.names),
            ("C", &self.c, &self.outputs.names, &self.states.names),
            ("D", &self.d, &self.outputs.names, &self.inputs.names),
        ];
        for (name, m, rows, cols) in sets {
            let header: Vec<String> = std::iter::once(format!("{name}\\col"))
                .chain(cols.iter().cloned())
                .collect();
            let body: Vec<Vec<String>> = m
                .iter()
                .zip(rows)
                .map(|(r, rn)| std::iter::once(rn.clone()).chain(r.iter().map(|v| num(*v))).collect())
                .collect();
            let path = dir.join(format!("{name}.csv"));
            write_csv(&path, &header, &body)?;
            written.push(path);
        }
        Ok(written)
    }

    /// Checks a read linear model's shapes and values and recomputes its modes.
    pub fn verify(self, path: &Path) -> Result<Self, String> {
        let l = self;
        let p = path.display();
        if l.version != VERSION {
            return Err(format!(
                "{p}: version {} is not supported (this dasmat reads version {VERSION})",
                l.version
            ));
        }
        let (n, m, q) = (l.states.names.len(), l.inputs.names.len(), l.outputs.names.len());
        for (name, mat, rows, cols) in [
            ("A", &l.a, n, n),
            ("B", &l.b, n, m),
            ("C", &l.c, q, n),
            ("D", &l.d, q, m),
        ] {
            if mat.len() != rows || mat.iter().any(|r| r.len() != cols) {
                return Err(format!("{p}: matrix {name} must be {rows}×{cols}"));
            }
            if mat.iter().flatten().any(|v| !v.is_finite()) {
                return Err(format!("{p}: matrix {name} holds a value that is not a finite number"));
            }
        }
        let mut l = l;
        l.modes = modes_of(&l.a).map_err(|e| format!("{p}: {e}"))?;
        Ok(l)
    }
}

impl ModeRecord {
    /// The mode as one line, the same in every command and in scripts (`dasmat modes`,
    /// `dasmat linearize`, `lin.print_modes()`): an oscillatory mode with its eigenvalue
    /// λ = σ ± iω, natural frequency ωn = |λ|, damping ratio ζ = −σ/ωn and period 2π/ω; a real
    /// mode with λ and, when it decays, its time constant τ = −1/λ; then the time to half
    /// amplitude ln 2/(−σ), or for a mode that grows the time to double ln 2/σ. A real mode has
    /// no damping ratio, and a growing one no time constant: neither is printed for it.
    pub fn line(&self) -> String {
        let [re, im] = self.eigenvalue;
        let mut s = format!("{:<28} lambda = {re:.5}", self.kind);
        if im != 0.0 {
            s += &format!(
                " {im:+.5}i, wn {:.4} rad/s, zeta {:.4}",
                self.natural_frequency_rad_s, self.damping
            );
            if let Some(p) = self.period_s {
                s += &format!(", period {p:.3} s");
            }
        } else if let Some(t) = self.time_constant_s.filter(|t| *t > 0.0) {
            s += &format!(", time constant {t:.3} s");
        }
        if let Some(t) = self.time_to_half_s {
            s += &format!(", time to half {t:.3} s");
        } else if let Some(t) = self.time_to_double_s {
            s += &format!(", time to double {t:.3} s (unstable)");
        }
        s
    }
}

/// The stored form of modes.
pub fn mode_records<const N: usize>(modes: &Modes<N>) -> Vec<ModeRecord> {
    modes
        .iter()
        .map(|m| ModeRecord {
            kind: m.kind.name().into(),
            eigenvalue: [m.eigenvalue.re, m.eigenvalue.im],
            natural_frequency_rad_s: m.natural_frequency,
            damping: m.damping,
            period_s: m.period,
            time_constant_s: m.time_constant,
            time_to_half_s: m.time_to_half,
            time_to_double_s: m.time_to_double,
            eigenvector_magnitude: m.eigenvector.iter().map(|c| c.abs()).collect(),
        })
        .collect()
}

/// The modes of a square A (12 to 16 states: the rigid body and up to four engine states),
/// recomputed from the matrix: a file's `modes` are derived data, and A is their source.
pub fn modes_of(a: &[Vec<f64>]) -> Result<Vec<ModeRecord>, String> {
    fn fixed<const N: usize>(a: &[Vec<f64>]) -> Result<Vec<ModeRecord>, String> {
        let m: [[f64; N]; N] = core::array::from_fn(|i| core::array::from_fn(|j| a[i][j]));
        let modes = dasmat_core::modes::analyse(&m).map_err(|e| format!("the eigenvalues of A failed: {e:?}"))?;
        Ok(mode_records(&modes))
    }
    match a.len() {
        12 => fixed::<12>(a),
        13 => fixed::<13>(a),
        14 => fixed::<14>(a),
        15 => fixed::<15>(a),
        16 => fixed::<16>(a),
        n => Err(format!(
            "A is {n}×{n}; modes are analysed for models of 12 to 16 states"
        )),
    }
}

#[cfg(test)]
mod mode_line_tests {
    use super::ModeRecord;

    fn mode(kind: &str, re: f64, im: f64) -> ModeRecord {
        let modes = super::modes_of(&{
            // A 12-state A with one block holding the eigenvalue(s); the rest −1.
            let mut a = vec![vec![0.0; 12]; 12];
            for (i, row) in a.iter_mut().enumerate() {
                row[i] = -1.0 - i as f64;
            }
            a[0][0] = re;
            a[1][1] = re;
            a[0][1] = im;
            a[1][0] = -im;
            a
        })
        .unwrap();
        let mut m = modes
            .into_iter()
            .find(|m| (m.eigenvalue[0] - re).abs() < 1e-12 && (m.eigenvalue[1] - im.abs()).abs() < 1e-12)
            .unwrap();
        m.kind = kind.into();
        m
    }

    /// One layout for every mode (issue 38, item 11): a growing real mode has its time to
    /// double, and neither ζ = −1 nor a negative time constant; a decaying one its time
    /// constant and time to half; an oscillatory one ωn, ζ, its period and its time to half
    /// or to double.
    #[test]
    fn a_mode_line_says_what_the_mode_does() {
        let spiral = mode("spiral", 0.01, 0.0).line();
        assert!(spiral.contains("time to double 69.315 s (unstable)"), "{spiral}");
        assert!(
            !spiral.contains("zeta") && !spiral.contains("time constant"),
            "{spiral}"
        );
        let roll = mode("roll", -2.0, 0.0).line();
        assert!(roll.contains("time constant 0.500 s, time to half 0.347 s"), "{roll}");
        let dutch = mode("Dutch roll", 0.05, 2.0).line();
        assert!(dutch.contains("+2.00000i, wn 2.0006 rad/s, zeta -0.0250"), "{dutch}");
        assert!(
            dutch.contains("period 3.142 s, time to double 13.863 s (unstable)"),
            "{dutch}"
        );
    }
}
