//! A compiled [`Definition`] as an aircraft: the core's generic model with the program
//! aerodynamics, propulsion and constant mass, for a given number of engine states. Which size a
//! file gets, and the cache of loaded files, are the catalogue's (`crate::aircraft::load`).

use super::data_aircraft::{DataAircraft, DataAircraftOf, MAX_CONTROLS, REGISTERS};
use super::native::{Definition, Role};
use dasmat_core::aero::ProgramAero;
use dasmat_core::atmosphere::SelectableAtmosphere;
use dasmat_core::calc::Program;
use dasmat_core::mass::{MassProperties, ProgramMass};
use dasmat_core::math::Vec3;
use dasmat_core::model::{Aircraft, ControlSpec, Envelope, Geometry, NavigationAids, SensorLocations, TrimControls};
use dasmat_core::propulsion::{EngineMount, FuelTank, ProgramEngine, ProgramPropulsion};
use dasmat_core::Scalar;

fn leak(s: &str) -> &'static str {
    Box::leak(s.to_string().into_boxed_str())
}

fn v3<S: Scalar>(a: [f64; 3]) -> Vec3<S> {
    Vec3::new(S::c(a[0]), S::c(a[1]), S::c(a[2]))
}

/// The program's data in scalar type `S` (each number converted as `S::c` does), leaked.
pub fn leak_as<S: Scalar>(p: &super::compile::OwnedProgram) -> Program<'static, S> {
    Program {
        ops: p.ops.clone().leak(),
        inputs: p.inputs,
        constants: p.constants.iter().map(|&x| S::c(x)).collect::<Vec<S>>().leak(),
        first_constant: p.first_constant,
        registers: p.registers,
        numbers: p.numbers.iter().map(|&x| S::c(x)).collect::<Vec<S>>().leak(),
        breakpoints: p.breakpoints.clone().leak(),
        tables: p.tables.clone().leak(),
        pairs: p.pairs.clone().leak(),
        terms: p
            .terms
            .iter()
            .map(|&(r, x)| (r, S::c(x)))
            .collect::<Vec<(u16, S)>>()
            .leak(),
        uses: p.uses,
        native: None,
    }
}

/// The aircraft of `d` in f64 with `K` engine states, its programs compiled to machine code
/// where the code generator takes them (`DASMAT_JIT`).
pub fn build_f64<const K: usize, const N: usize>(d: &Definition) -> Result<DataAircraft<K, N>, String> {
    let mut a = build_as::<f64, K, N>(d)?;
    if super::jit::enabled() {
        // Machine code for the three programs; a program the code generator cannot take keeps
        // the interpreter (the same results, more slowly).
        for (p, outputs) in super::jit::programs_with_outputs(&mut a) {
            // A panic in the code generator (it has its own assertions) is a failed compilation.
            let made = std::panic::catch_unwind(|| super::jit::compile_for_outputs(p, &outputs))
                .unwrap_or_else(|_| Err("the code generator panicked".into()));
            match made {
                Ok(n) => p.native = Some(n),
                Err(e) if std::env::var_os("DASMAT_JIT").is_some() => {
                    eprintln!("dasmat: a program of the aircraft is interpreted: {e}")
                }
                Err(_) => {}
            }
        }
    }
    Ok(a)
}

/// The aircraft of `d` in scalar type `S`, with `K` engine states.
pub fn build_as<S: Scalar, const K: usize, const N: usize>(d: &Definition) -> Result<DataAircraftOf<S, K, N>, String> {
    if d.controls.len() > MAX_CONTROLS {
        return Err(format!(
            "{}: {} controls; at most {MAX_CONTROLS} are supported",
            d.path.display(),
            d.controls.len()
        ));
    }
    let (m, cg, i) = d.mass;
    let c = S::c;
    let mass = MassProperties::new(c(m), v3(cg), c(i[0]), c(i[1]), c(i[2]), c(i[3]), c(i[4]), c(i[5]))
        .map_err(|e| format!("{}: mass: {e:?}", d.path.display()))?;
    let mut controls = [ControlSpec::<S>::UNUSED; MAX_CONTROLS];
    for (slot, k) in controls.iter_mut().zip(&d.controls) {
        *slot = ControlSpec {
            name: leak(&k.name),
            unit: leak(&k.unit),
            description: leak(&k.description),
            min: c(k.min),
            max: c(k.max),
            default: c(k.default),
            role: k.role,
        };
    }
    let role = |r: Role| d.controls.iter().position(|c| c.role == r);
    let trim_controls = match (role(Role::Pitch), role(Role::Roll), role(Role::Yaw)) {
        (Some(elevator), Some(aileron), Some(rudder)) => Some(TrimControls {
            elevator,
            aileron,
            rudder,
            power: role(Role::Throttle),
        }),
        _ => None,
    };
    let engines: Vec<ProgramEngine<S>> = d
        .engines
        .iter()
        .map(|e| ProgramEngine {
            mount: EngineMount {
                position: v3(e.position),
                toe: c(e.toe),
                tilt: c(e.tilt),
                failure_input: None,
            },
            thrust: e.thrust,
            power: e.power,
            fuel_flow: e.fuel_flow,
            running: e.running,
        })
        .collect();
    let po = d.prop_outputs;
    let mut state_derivatives = [dasmat_core::calc::NONE; K];
    state_derivatives.copy_from_slice(&d.state_derivatives);
    let engine_states: Vec<(&'static str, &'static str)> =
        d.states.iter().map(|s| (leak(&s.name), leak(&s.unit))).collect();
    let [chord, span, area] = d.geometry;
    let aero = ProgramAero {
        program: leak_as::<S>(&d.aero.0),
        outputs: d.aero.1,
        axes: d.axes,
        reference_point: v3(d.aero_reference),
        span: c(span),
        chord: c(chord),
    };
    let prop = ProgramPropulsion {
        program: leak_as::<S>(&d.prop),
        engines: engines.leak(),
        force: [po[0], po[1], po[2]],
        moment: [po[3], po[4], po[5]],
        reference_point: v3(d.prop_reference),
        coefficients: [po[6], po[7], po[8], po[9], po[10], po[11]],
        thrust_coefficient: po[12],
        power: po[13],
        state_derivatives,
        first_state: (dasmat_core::calc::CONDITION_INPUTS + d.controls.len()) as u16,
        fuel: d.fuel.as_ref().map(|f| FuelTank {
            capacity: c(f.capacity),
            initial: c(f.initial),
        }),
    };
    for (what, p) in [("aerodynamics", aero.program), ("propulsion", prop.program)] {
        p.validate::<REGISTERS>()
            .map_err(|e| format!("{}: {what}: internal compilation error {e:?}", d.path.display()))?;
    }
    let (va, aa, bm, ha) = d.envelope;
    Ok(Aircraft {
        name: leak(&d.name),
        geometry: Geometry {
            chord: c(chord),
            span: c(span),
            area: c(area),
        },
        atmosphere: if d.atmosphere == "fdc" {
            SelectableAtmosphere::fdc()
        } else {
            SelectableAtmosphere::isa()
        },
        aerodynamics: aero,
        propulsion: prop,
        mass: ProgramMass {
            program: d
                .mass_program
                .as_ref()
                .map_or(Program::empty(0), |(p, _)| leak_as::<S>(p)),
            outputs: d.mass_program.as_ref().map_or([dasmat_core::calc::NONE; 10], |m| m.1),
            constant: d.mass_program.is_none().then_some(mass),
            first_state: (dasmat_core::calc::CONDITION_INPUTS + d.controls.len()) as u16,
        },
        controls,
        engine_states: engine_states.leak(),
        envelope: Envelope {
            airspeed: (c(va[0]), c(va[1])),
            alpha: (c(aa[0]), c(aa[1])),
            beta_max: c(bm),
            altitude: (c(ha[0]), c(ha[1])),
        },
        rate_term_coupling: d.coupling,
        min_airspeed: c(d.min_airspeed),
        trim_controls,
        sensors: SensorLocations::default(),
        nav: NavigationAids::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::load;
    use crate::model::AnyAircraft;
    use crate::model::Model;
    use dasmat_core::aircraft::beaver::beaver;
    use dasmat_core::wind::WindInput;
    use std::path::Path;

    fn repo(p: &str) -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(p)
    }

    /// The Beaver's definition file against FDC's golden derivatives (≤ 1e-12, as the Rust
    /// Beaver) and against the Rust Beaver itself at points off the golden ones.
    #[test]
    fn beaver_file_reproduces_the_golden_derivatives_and_the_rust_beaver() {
        let (_, ac) = load(&repo("aircraft/beaver-file.toml")).unwrap();
        let AnyAircraft::Data0(file) = ac else {
            panic!("the Beaver file has no engine states")
        };
        let text = std::fs::read_to_string(repo("tests/data/beaver/golden_derivatives.csv")).unwrap();
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
        let col = |n: &str| header.iter().position(|h| *h == n);
        let states = [
            "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
        ];
        let inputs = ["deltae", "deltaa", "deltar", "deltaf", "n", "pz"];
        let mut rows = 0;
        let mut worst = 0.0f64;
        for line in lines {
            let f: Vec<f64> = line.split(',').map(|s| s.trim().parse().unwrap_or(f64::NAN)).collect();
            let mut x = [0.0; 12];
            for (i, s) in states.iter().enumerate() {
                if let Some(c) = col(s) {
                    x[i] = f[c];
                }
            }
            let mut u = [0.0; MAX_CONTROLS];
            for (i, s) in inputs.iter().enumerate() {
                u[i] = f[col(s).unwrap()];
            }
            let xdot = file.derivatives(&x, &u, &WindInput::CALM).unwrap();
            for (i, s) in states.iter().enumerate() {
                let want = f[col(&format!("{s}dot")).unwrap()];
                let err = (xdot[i] - want).abs();
                worst = worst.max(err);
                assert!(
                    err <= 1e-12,
                    "{s}dot = {:.17e}, FDC {want:.17e}, error {err:.3e}",
                    xdot[i]
                );
            }
            rows += 1;
        }
        assert!(rows >= 4);
        println!("file Beaver: worst absolute error against FDC over {rows} rows {worst:.3e}");
        // Off the golden points, in wind and rotation: the same as the Rust Beaver.
        let rust = beaver::<f64>();
        let x = [48.0, 0.12, 0.03, 0.1, -0.05, 0.08, 0.3, 0.1, 0.2, 10.0, 5.0, 1500.0];
        let u6 = [-0.05, 0.02, -0.03, 0.1, 1900.0, 22.0];
        let mut u = [0.0; MAX_CONTROLS];
        u[..6].copy_from_slice(&u6);
        let a = rust.derivatives(&x, &u6, &WindInput::CALM).unwrap();
        let b = file.derivatives(&x, &u, &WindInput::CALM).unwrap();
        for i in 0..12 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0),
                "state {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
        assert_eq!(Model::controls(file.as_ref()).len(), 6);
        assert_eq!(file.trim_controls, rust.trim_controls);
    }
}

#[cfg(test)]
mod profile {
    use super::*;
    use crate::aircraft::load;
    use crate::model::AnyAircraft;
    use dasmat_core::aircraft::beaver::{beaver, fdc_cruise_trim};
    use dasmat_core::wind::WindInput;
    use std::path::Path;

    /// A loop for profilers (`cargo test --release -p dasmat profile_loop -- --ignored`):
    /// `DASMAT_PROFILE` = `rust` (the hand-written Beaver), `rust-opaque` (the same behind a
    /// reference the compiler cannot see through), `rust-rk4` (its RK4 steps) or a built-in
    /// file's name,
    /// `DASMAT_PROFILE_N` evaluations (default 20 million).
    #[test]
    #[ignore]
    fn profile_loop() {
        let which = std::env::var("DASMAT_PROFILE").unwrap_or_else(|_| "beaver-file".into());
        let n: u64 = std::env::var("DASMAT_PROFILE_N")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(20_000_000);
        let (x, u6) = fdc_cruise_trim::<f64>();
        let mut u = [0.0; MAX_CONTROLS];
        u[..6].copy_from_slice(&u6);
        // `rust-opaque`: the hand-written Beaver behind an opaque reference, as a simulation
        // holds it (its parameters not known to the compiler).
        let rust_owned = beaver::<f64>();
        let rust = if which == "rust-opaque" {
            std::hint::black_box(&rust_owned)
        } else {
            &rust_owned
        };
        let file = (!which.starts_with("rust")).then(|| {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../aircraft")
                .join(format!("{which}.toml"));
            match load(&path).unwrap().1 {
                AnyAircraft::Data0(a) => a,
                _ => panic!("{which}: expected no engine states"),
            }
        });
        if which == "rust-rk4" {
            // RK4 steps of 0.01 s, restarted every 10,000, as `dasmat bench` steps them.
            let t = std::time::Instant::now();
            let mut xk = std::hint::black_box(x);
            for k in 0..n {
                if k % 10_000 == 0 {
                    xk = std::hint::black_box(x);
                }
                let mut f = |_t: f64, s: &[f64; 12]| rust.derivatives(s, &u6, &WindInput::CALM);
                xk = dasmat_core::integrators::rk4_step(&mut f, 0.0, &xk, 0.01).unwrap_or(x);
            }
            println!(
                "{which}: {:.1} ns per RK4 step ({})",
                t.elapsed().as_secs_f64() / n as f64 * 1e9,
                xk[0]
            );
            return;
        }
        let mut acc = 0.0;
        let t = std::time::Instant::now();
        for i in 0..n {
            let mut xi = std::hint::black_box(x);
            xi[4] = (i & 7) as f64 * 1e-4;
            let d = match &file {
                Some(a) => a.derivatives(&xi, &u, &WindInput::CALM),
                None => rust.derivatives(&xi, &u6, &WindInput::CALM),
            };
            if let Ok(d) = d {
                acc += d[0];
            }
        }
        println!(
            "{which}: {:.1} ns per evaluation ({acc})",
            t.elapsed().as_secs_f64() / n as f64 * 1e9
        );
    }
}
