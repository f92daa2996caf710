//! Input signals and unit helpers: `step`, `block`, `doublet`, `s3211`, `ramp`, `sine`, `sweep`,
//! `constant`, `table`, sums and scaling; `deg`, `to_deg`, `knots`, `feet`.

use super::convert::{fail, finite, lift, numbers, R};
use crate::sim::signal::HostSignal;
use dasmat_core::signals::{Signal, SweepKind};
use rhai::{Dynamic, Engine};

fn basic(s: Signal<f64>) -> R<HostSignal> {
    s.validate().map_err(|e| e.to_string())?;
    Ok(HostSignal::Basic(s))
}

/// Registers the signal API.
pub fn register(e: &mut Engine) {
    e.register_type_with_name::<HostSignal>("Signal");
    e.register_fn("deg", |d: Dynamic| -> R<f64> { Ok(finite(&d, "deg(x)")?.to_radians()) });
    e.register_fn("to_deg", |r: Dynamic| -> R<f64> {
        Ok(finite(&r, "to_deg(x)")?.to_degrees())
    });
    e.register_fn("knots", |k: Dynamic| -> R<f64> {
        Ok(finite(&k, "knots(x)")? * 1852.0 / 3600.0)
    });
    e.register_fn("feet", |f: Dynamic| -> R<f64> { Ok(finite(&f, "feet(x)")? * 0.3048) });
    e.register_fn("constant", |v: Dynamic| -> R<HostSignal> {
        basic(Signal::Constant {
            value: finite(&v, "constant: value")?,
        })
    });
    e.register_fn("step", |t0: Dynamic, a: Dynamic| -> R<HostSignal> {
        basic(Signal::Step {
            t0: finite(&t0, "step: t0")?,
            amplitude: finite(&a, "step: amplitude")?,
        })
    });
    e.register_fn("block", |t0: Dynamic, w: Dynamic, a: Dynamic| -> R<HostSignal> {
        basic(Signal::Block {
            t0: finite(&t0, "block: t0")?,
            width: finite(&w, "block: width")?,
            amplitude: finite(&a, "block: amplitude")?,
        })
    });
    e.register_fn("doublet", |t0: Dynamic, w: Dynamic, a: Dynamic| -> R<HostSignal> {
        basic(Signal::Doublet {
            t0: finite(&t0, "doublet: t0")?,
            width: finite(&w, "doublet: width")?,
            amplitude: finite(&a, "doublet: amplitude")?,
        })
    });
    e.register_fn("s3211", |t0: Dynamic, unit: Dynamic, a: Dynamic| -> R<HostSignal> {
        basic(Signal::Multistep3211 {
            t0: finite(&t0, "s3211: t0")?,
            unit: finite(&unit, "s3211: unit")?,
            amplitude: finite(&a, "s3211: amplitude")?,
        })
    });
    e.register_fn("ramp", |t0: Dynamic, t1: Dynamic, a: Dynamic| -> R<HostSignal> {
        basic(Signal::Ramp {
            t0: finite(&t0, "ramp: t0")?,
            t1: finite(&t1, "ramp: t1")?,
            amplitude: finite(&a, "ramp: amplitude")?,
        })
    });
    let sine = |t0: Dynamic, d: Dynamic, a: Dynamic, f: Dynamic, ph: f64| -> R<HostSignal> {
        basic(Signal::Sine {
            t0: finite(&t0, "sine: t0")?,
            duration: finite(&d, "sine: duration")?,
            amplitude: finite(&a, "sine: amplitude")?,
            frequency: finite(&f, "sine: frequency (Hz)")?,
            phase: ph,
        })
    };
    e.register_fn("sine", move |t0: Dynamic, d: Dynamic, a: Dynamic, f: Dynamic| {
        sine(t0, d, a, f, 0.0)
    });
    e.register_fn(
        "sine",
        move |t0: Dynamic, d: Dynamic, a: Dynamic, f: Dynamic, ph: Dynamic| -> R<HostSignal> {
            sine(t0, d, a, f, finite(&ph, "sine: phase (rad)")?)
        },
    );
    let sweep = |t0: Dynamic, d: Dynamic, a: Dynamic, f0: Dynamic, f1: Dynamic, kind: &str| -> R<HostSignal> {
        let kind = match kind {
            "linear" => SweepKind::Linear,
            "log" | "logarithmic" => SweepKind::Logarithmic,
            other => return fail(format!("sweep: kind must be \"linear\" or \"log\", got \"{other}\"")),
        };
        basic(Signal::Sweep {
            t0: finite(&t0, "sweep: t0")?,
            duration: finite(&d, "sweep: duration")?,
            amplitude: finite(&a, "sweep: amplitude")?,
            f0: finite(&f0, "sweep: f0 (Hz)")?,
            f1: finite(&f1, "sweep: f1 (Hz)")?,
            kind,
        })
    };
    e.register_fn(
        "sweep",
        move |t0: Dynamic, d: Dynamic, a: Dynamic, f0: Dynamic, f1: Dynamic| sweep(t0, d, a, f0, f1, "log"),
    );
    e.register_fn(
        "sweep",
        move |t0: Dynamic, d: Dynamic, a: Dynamic, f0: Dynamic, f1: Dynamic, k: &str| sweep(t0, d, a, f0, f1, k),
    );
    e.register_fn("table", |t: Dynamic, u: Dynamic| -> R<HostSignal> {
        lift(HostSignal::table(
            numbers(&t, "table: times")?,
            numbers(&u, "table: values")?,
        ))
    });
    e.register_fn("+", |a: HostSignal, b: HostSignal| HostSignal::Sum(vec![a, b]));
    e.register_fn("-", |a: HostSignal, b: HostSignal| {
        HostSignal::Sum(vec![a, HostSignal::Scaled(-1.0, Box::new(b))])
    });
    e.register_fn("+", |a: HostSignal, b: Dynamic| -> R<HostSignal> {
        Ok(HostSignal::Sum(vec![
            a,
            HostSignal::Basic(Signal::Constant {
                value: finite(&b, "signal + number")?,
            }),
        ]))
    });
    e.register_fn("+", |b: Dynamic, a: HostSignal| -> R<HostSignal> {
        Ok(HostSignal::Sum(vec![
            HostSignal::Basic(Signal::Constant {
                value: finite(&b, "number + signal")?,
            }),
            a,
        ]))
    });
    e.register_fn("*", |a: HostSignal, k: Dynamic| -> R<HostSignal> {
        Ok(HostSignal::Scaled(finite(&k, "signal * number")?, Box::new(a)))
    });
    e.register_fn("*", |k: Dynamic, a: HostSignal| -> R<HostSignal> {
        Ok(HostSignal::Scaled(finite(&k, "number * signal")?, Box::new(a)))
    });
    e.register_fn("-", |a: HostSignal| HostSignal::Scaled(-1.0, Box::new(a)));
    e.register_fn("value", |s: &mut HostSignal, t: Dynamic| -> R<f64> {
        Ok(s.value(finite(&t, "value(t)")?))
    });
    e.register_fn("to_string", |s: &mut HostSignal| format!("{s:?}"));
}
