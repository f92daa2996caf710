//! Fuel as a state: the twin (`aircraft/twin.toml`) burns its fuel through its engines'
//! fuel-flow table, its mass, c.g. and inertia follow the fuel, the per-engine outputs add up to
//! the totals, a failed engine and empty tanks stop the flow, the trim holds the fuel, the
//! compiled (firmware) twin computes the host's f32 bits, and bad fuel definitions are refused
//! with file:line:column.

use dasmat_tests::{repo_root, run_dasmat, run_script, scratch_dir, Csv};

// The twin compiled for the firmware (`dasmat aircraft compile twin`), to compare its bits.
#[allow(dead_code, clippy::all)]
#[rustfmt::skip]
#[path = "../../firmware-example/src/aircraft/twin.rs"]
mod twin;

/// A gridded table of the twin's file, read from the file's text by this test itself:
/// breakpoints per dimension and values (last dimension fastest).
struct Table {
    breakpoints: Vec<Vec<f64>>,
    values: Vec<f64>,
}

fn numbers(s: &str) -> Vec<f64> {
    s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter(|t| !t.is_empty())
        .map(|t| t.parse().unwrap_or_else(|_| panic!("not a number: {t}")))
        .collect()
}

fn table_of(text: &str, name: &str) -> Table {
    let head = format!("[tables.{name}]");
    let start = text.find(&head).unwrap_or_else(|| panic!("no {head}")) + head.len();
    let body: String = text[start..]
        .lines()
        .take_while(|l| !l.starts_with('['))
        .map(|l| l.split('#').next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let bp = body.find("breakpoints").unwrap();
    let vs = body.find("values").unwrap();
    let (bp_text, values_text) = if bp < vs {
        (&body[bp + 11..vs], &body[vs + 6..])
    } else {
        (&body[bp + 11..], &body[vs + 6..bp])
    };
    let breakpoints: Vec<Vec<f64>> = bp_text.split(']').map(numbers).filter(|v| !v.is_empty()).collect();
    Table {
        breakpoints,
        values: numbers(values_text),
    }
}

/// Linear interpolation in each dimension, the end values held outside the breakpoints (the
/// format's default, `neither`).
fn lookup(t: &Table, x: &[f64]) -> f64 {
    let n = t.breakpoints.len();
    assert_eq!(x.len(), n);
    // Per dimension: the lower index and the weight of the upper point.
    let cell: Vec<(usize, f64)> = t
        .breakpoints
        .iter()
        .zip(x)
        .map(|(b, &v)| {
            let v = v.clamp(b[0], b[b.len() - 1]);
            let i = (0..b.len() - 1).rfind(|&i| b[i] <= v).unwrap_or(0);
            (i, (v - b[i]) / (b[i + 1] - b[i]))
        })
        .collect();
    let mut sum = 0.0;
    for corner in 0..1usize << n {
        let mut w = 1.0;
        let mut index = 0;
        for (d, &(i, f)) in cell.iter().enumerate() {
            let up = corner >> d & 1 == 1;
            w *= if up { f } else { 1.0 - f };
            index = index * t.breakpoints[d].len() + i + usize::from(up);
        }
        sum += w * t.values[index];
    }
    sum
}

fn twin_text() -> String {
    std::fs::read_to_string(repo_root().join("aircraft/twin.toml")).unwrap()
}

#[test]
fn fuel_burnt_is_the_integral_of_the_fuel_flow_of_the_twins_own_table() {
    let dir = scratch_dir("fuel_burn");
    // Trimmed with 150 kg, the throttle opened at 4 s (it climbs), the right engine failed at
    // 12 s; every step recorded.
    let script = dir.join("burn.rhai");
    std::fs::write(
        &script,
        "let ac = aircraft(\"twin\");\n\
         let op = ac.trim(#{ tas: 60.0, altitude: 1000.0, fuel: 150.0 });\n\
         let sim = simulation(ac, op);\n\
         sim.input(\"throttle\", step(4.0, 0.35));\n\
         sim.input(\"fail_right\", step(12.0, 1.0));\n\
         sim.integrator(\"rk4\", 0.01);\n\
         sim.record([\"throttle\", \"fail_right\", \"H\", \"fuel_kg\", \"fuel_flow\", \"fuel_flow_1\", \"fuel_flow_2\", \
         \"thrust\", \"thrust_1\", \"thrust_2\", \"running_1\", \"running_2\", \"P\", \"P_1\", \"P_2\", \"m\", \"Ix\", \"Iy\", \"Iz\", \"x_cg\"], 0.01);\n\
         sim.run(25.0).write_csv(\"burn.csv\");\n",
    )
    .unwrap();
    let (ok, out, err) = run_script(&dir, &script);
    assert!(ok, "{out}{err}");
    let csv = Csv::read(&dir.join("burn.csv"));
    let text = twin_text();
    let flow_table = table_of(&text, "fuel_flow_kg_s");
    let cg_table = table_of(&text, "fuel_cg_x_m");
    assert_eq!(flow_table.breakpoints.iter().map(Vec::len).collect::<Vec<_>>(), [5, 4]);
    let t = csv.column("t");
    let fuel = csv.column("fuel_kg");
    let n = t.len();
    assert!(
        n > 2000 && (t[n - 1] - 25.0).abs() < 1e-9,
        "{n} samples to {}",
        t[n - 1]
    );
    // The flow at each sample by hand: the table at (throttle, H) for each running engine.
    let mut hand = vec![0.0; n];
    let mut climbed = 0.0f64;
    for i in 0..n {
        let (throttle, h) = (csv.num(i, "throttle"), csv.num(i, "H"));
        climbed = climbed.max(h - 1000.0);
        let one = lookup(&flow_table, &[throttle, h]);
        let right_failed = csv.num(i, "fail_right") >= 0.5;
        hand[i] = if right_failed { one } else { 2.0 * one };
        let (f1, f2, ff) = (
            csv.num(i, "fuel_flow_1"),
            csv.num(i, "fuel_flow_2"),
            csv.num(i, "fuel_flow"),
        );
        assert!(
            (f1 - one).abs() <= 1e-12,
            "t = {}: engine 1 burns {f1}, the table {one}",
            t[i]
        );
        assert!(
            (ff - hand[i]).abs() <= 1e-12,
            "t = {}: {ff} kg/s, by hand {}",
            t[i],
            hand[i]
        );
        assert!((f1 + f2 - ff).abs() <= 1e-15);
        // Per-engine outputs sum to the totals; the failed engine gives nothing.
        let (t1, t2, tt) = (csv.num(i, "thrust_1"), csv.num(i, "thrust_2"), csv.num(i, "thrust"));
        assert!((t1 + t2 - tt).abs() <= 1e-9 * tt.abs().max(1.0));
        assert!((csv.num(i, "P_1") + csv.num(i, "P_2") - csv.num(i, "P")).abs() <= 1e-9);
        if right_failed {
            assert!(t2 == 0.0 && f2 == 0.0 && csv.num(i, "running_2") == 0.0, "t = {}", t[i]);
        } else {
            assert!(t2 > 300.0 && f2 == f1 && csv.num(i, "running_2") == 1.0, "t = {}", t[i]);
        }
        assert!(t1 > 300.0 && csv.num(i, "running_1") == 1.0);
        // Mass, c.g. and inertia follow the fuel state (the file: 1900 + m_f, 3350 + 5.76 m_f,
        // 7850 + 5.76 m_f, the c.g. table).
        let f = fuel[i];
        assert!((csv.num(i, "m") - (1900.0 + f)).abs() <= 1e-9);
        assert!((csv.num(i, "Ix") - (3350.0 + 5.76 * f)).abs() <= 1e-9);
        assert!((csv.num(i, "Iy") - 5500.0).abs() <= 1e-9);
        assert!((csv.num(i, "Iz") - (7850.0 + 5.76 * f)).abs() <= 1e-9);
        assert!((csv.num(i, "x_cg") - lookup(&cg_table, &[f])).abs() <= 1e-12);
    }
    assert!(
        climbed > 20.0,
        "the opened throttle climbs it ({climbed} m): the altitude column matters"
    );
    // Fuel burnt = ∫ fuel flow dt (trapezoids over the 10 ms samples).
    let integral: f64 = (1..n).map(|i| 0.5 * (hand[i] + hand[i - 1]) * (t[i] - t[i - 1])).sum();
    let burnt = fuel[0] - fuel[n - 1];
    println!("fuel burnt {burnt:.9} kg; integral of the table's flow {integral:.9} kg");
    assert_eq!(fuel[0], 150.0);
    // Each of the two steps in the flow (about 11.6 g/s each) costs the trapezoids at most half
    // a sample (5 ms) of its jump, 5.8e-5 kg: 1.2e-4 kg in all. A table looked up at another
    // altitude or throttle is off by grams.
    assert!(
        burnt > 0.3 && (burnt - integral).abs() < 1.2e-4,
        "burnt {burnt} kg, integral {integral} kg"
    );
}

#[test]
fn empty_tanks_stop_both_engines() {
    let dir = scratch_dir("fuel_empty");
    let script = dir.join("dry.rhai");
    std::fs::write(
        &script,
        "let ac = aircraft(\"twin\");\n\
         let op = ac.trim(#{ tas: 60.0, altitude: 1000.0, fuel: 0.05 });\n\
         let sim = simulation(ac, op);\n\
         sim.integrator(\"rk4\", 0.01);\n\
         sim.record([\"fuel_kg\", \"fuel_flow\", \"thrust\", \"thrust_1\", \"thrust_2\", \"running_1\", \"running_2\", \"m\"], 0.01);\n\
         sim.run(10.0).write_csv(\"dry.csv\");\n",
    )
    .unwrap();
    let (ok, out, err) = run_script(&dir, &script);
    assert!(ok, "{out}{err}");
    let csv = Csv::read(&dir.join("dry.csv"));
    let (t, fuel, flow) = (csv.column("t"), csv.column("fuel_kg"), csv.column("fuel_flow"));
    // About 0.0116 kg/s at the trim: empty after about 4.3 s.
    let dry = fuel.iter().position(|&f| f <= 0.0).expect("the tanks never ran dry");
    assert!((3.5..5.5).contains(&t[dry]), "dry at {} s", t[dry]);
    let step_burn = flow[0] * 0.01;
    for i in 0..t.len() {
        if fuel[i] > 0.0 {
            assert!(flow[i] > 0.0 && csv.num(i, "running_1") == 1.0 && csv.num(i, "thrust_1") > 0.0);
        } else {
            // At most one step's burn below zero (the step in which the flow stopped), and
            // nothing burns, nothing pushes from then on.
            assert!(fuel[i] >= -step_burn, "t = {}: {} kg", t[i], fuel[i]);
            assert_eq!(fuel[i], fuel[dry], "t = {}: the fuel moves on empty tanks", t[i]);
            for k in ["fuel_flow", "thrust", "thrust_1", "thrust_2", "running_1", "running_2"] {
                assert_eq!(csv.num(i, k), 0.0, "t = {}: {k} on empty tanks", t[i]);
            }
            assert!((csv.num(i, "m") - 1900.0 - fuel[i]).abs() < 1e-9);
        }
    }
}

#[test]
fn the_trim_holds_the_fuel_and_refuses_a_fuel_it_cannot_hold() {
    let dir = scratch_dir("fuel_trim");
    let trim = |extra: &[&str], ac: &str| {
        let tas = if ac == "beaver" { "45" } else { "60" };
        let mut args = vec!["trim", "--aircraft", ac, "--tas-m-s", tas, "--altitude-m", "1000"];
        args.extend_from_slice(extra);
        run_dasmat(&dir, &args)
    };
    // Held where asked (or at the file's initial_kg, 200 kg); the fuel flow printed beside.
    for (args, kg) in [(&["--fuel-kg", "123.5"][..], "123.500000"), (&[][..], "200.000000")] {
        let (ok, out, err) = trim(args, "twin");
        assert!(ok, "{err}");
        let line = out.lines().find(|l| l.trim_start().starts_with("fuel_kg")).unwrap();
        assert_eq!(line.split_whitespace().nth(1), Some(kg), "{out}");
        assert!(out.contains("the fuel state is held, not trimmed"), "{out}");
    }
    for (args, ac, want) in [
        (
            &["--fuel-kg", "400.5"][..],
            "twin",
            "the fuel on board must be between 0 and the tank's capacity",
        ),
        (
            &["--fuel-kg", "-1"][..],
            "twin",
            "the fuel on board must be between 0 and the tank's capacity",
        ),
        (&["--fuel-kg", "10"][..], "beaver", "the aircraft has no fuel state"),
        (
            &["--fuel-kg", "nan"][..],
            "twin",
            "--fuel-kg NaN: the fuel on board must be a finite number of kg",
        ),
    ] {
        let (ok, out, err) = trim(args, ac);
        assert!(!ok && err.contains(want), "{args:?}: {out}{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // The same from a script.
    let script = dir.join("bad.rhai");
    std::fs::write(
        &script,
        "let ac = aircraft(\"twin\");\nlet op = ac.trim(#{ tas: 60.0, altitude: 1000.0, fuel: 900.0 });\n",
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", script.to_str().unwrap(), "--quiet"]);
    assert!(!ok && err.contains("between 0 and the tank's capacity"), "{err}");
    assert!(err.contains("bad.rhai:2:"), "{err}");
}

#[test]
fn the_compiled_twin_computes_the_hosts_f32_bits_with_its_fuel_state() {
    let dir = scratch_dir("fuel_compile");
    // The firmware module is what `dasmat aircraft compile` writes now.
    let (ok, _, err) = run_dasmat(&dir, &["aircraft", "compile", "twin", "--rust", "twin.rs"]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("twin.rs")).unwrap(),
        std::fs::read_to_string(repo_root().join("firmware-example/src/aircraft/twin.rs")).unwrap(),
        "firmware-example/src/aircraft/twin.rs is not what `dasmat aircraft compile twin` writes now: regenerate it"
    );
    let ac = twin::aircraft();
    assert_eq!((twin::NX, twin::NU), (15, 6));
    assert_eq!(ac.state_name(14), "fuel_kg");
    // Full tanks, a few grams left, and empty: with the left engine failed.
    for fuel in ["200", "0.004", "0"] {
        let states = [
            ("V", "61"),
            ("alpha", "0.07"),
            ("beta", "0.02"),
            ("p", "0.05"),
            ("q", "0.01"),
            ("r", "0.03"),
            ("theta", "0.06"),
            ("phi", "0.1"),
            ("H", "1200"),
            ("thrust_left", "650"),
            ("thrust_right", "700"),
            ("fuel_kg", fuel),
        ];
        let controls = [("elevator", "-0.03"), ("throttle", "0.45"), ("fail_left", "1")];
        let mut args: Vec<String> = ["aircraft", "eval", "twin", "--f32", "--bits", "--rk4-step", "0.01"]
            .map(String::from)
            .to_vec();
        let mut x = [0.0f32; 15];
        for (k, v) in states {
            args.extend(["--state".into(), format!("{k}={v}")]);
            let i = (0..15).find(|&i| ac.state_name(i) == k).unwrap();
            x[i] = v.parse().unwrap();
        }
        let mut u: [f32; 6] = core::array::from_fn(|i| ac.controls[i].default);
        for (k, v) in controls {
            args.extend(["--control".into(), format!("{k}={v}")]);
            let i = ac.controls.iter().position(|c| c.name == k).unwrap();
            u[i] = v.parse().unwrap();
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, out, err) = run_dasmat(&dir, &refs);
        assert!(ok, "{err}");
        let host: Vec<&str> = out
            .lines()
            .find_map(|l| l.strip_prefix("xdot "))
            .unwrap()
            .split_whitespace()
            .collect();
        let xdot = ac.derivatives(&x, &u, &dasmat_core::wind::WindInput::CALM).unwrap();
        let board: Vec<String> = xdot.iter().map(|v| format!("{:08x}", v.to_bits())).collect();
        assert_eq!(
            host, board,
            "fuel {fuel}: the compiled twin's f32 derivatives differ from the host's"
        );
        // The fuel rate is the right engine's flow (the left one is failed), none when empty.
        if fuel == "0" {
            assert_eq!(xdot[14], 0.0);
        } else {
            assert!(xdot[14] < 0.0, "{}", xdot[14]);
        }
    }
}

/// `dasmat aircraft check` of the twin with `from` replaced by `to`: the problems it reports.
fn check_variant(name: &str, from: &str, to: &str) -> (String, String) {
    let dir = scratch_dir(&format!("fuel_bad_{name}"));
    let text = twin_text();
    assert!(text.contains(from), "{from}");
    let bad = text.replacen(from, to, 1);
    let file = dir.join("twin.toml");
    std::fs::write(&file, &bad).unwrap();
    let (ok, out, err) = run_dasmat(&dir, &["aircraft", "check", "./twin.toml"]);
    assert!(!ok, "{name}: accepted: {out}");
    assert!(!err.contains("panicked"), "{err}");
    (bad, err)
}

/// The line and column (1-based) of the first `needle` after `anchor` in `text`.
fn place(text: &str, anchor: &str, needle: &str) -> String {
    let at = text.find(anchor).unwrap();
    let off = at + text[at..].find(needle).unwrap();
    let line = text[..off].matches('\n').count() + 1;
    let col = text[..off].rsplit('\n').next().unwrap().chars().count() + 1;
    format!("./twin.toml:{line}:{col}: ")
}

#[test]
fn bad_fuel_definitions_are_refused_with_their_place() {
    // (case, text replaced, replacement, the text after which the problem lies, where it points,
    // the message)
    let cases: [(&str, &str, &str, &str, &str, &str); 8] = [
        (
            "negative_capacity",
            "capacity_kg = 400.0",
            "capacity_kg = -40.0",
            "[fuel]",
            "-40.0",
            "capacity_kg must be a positive number of kg, is -40",
        ),
        (
            "initial_above_capacity",
            "initial_kg = 200.0",
            "initial_kg = 450.0",
            "[fuel]",
            "450.0",
            "initial_kg is 450 kg; it must lie between 0 and capacity_kg (400 kg)",
        ),
        (
            "fuel_table_not_monotonic",
            "breakpoints = [[0.0, 100.0, 200.0, 300.0, 400.0]]",
            "breakpoints = [[0.0, 100.0, 300.0, 200.0, 400.0]]",
            "[tables.fuel_cg_x_m]",
            "[0.0, 100.0, 300.0",
            "table `fuel_cg_x_m`: breakpoints of dimension 1 are not strictly increasing (300 then 200)",
        ),
        (
            "flow_table_not_monotonic",
            "[0.0, 2500.0, 5000.0, 7500.0]]",
            "[0.0, 5000.0, 2500.0, 7500.0]]",
            "[tables.fuel_flow_kg_s]",
            "[0.0, 5000.0",
            "table `fuel_flow_kg_s`: breakpoints of dimension 2 are not strictly increasing (5000 then 2500)",
        ),
        (
            "flow_unknown_variable",
            "fuel_flow_kg_s = \"fuel_flow_kg_s(throttle, altitude)\"",
            "fuel_flow_kg_s = \"fuel_flow_kg_s(throttle, altitdue)\"",
            "[[propulsion.engines]]",
            "altitdue",
            "unknown variable `altitdue` (did you mean `altitude`?)",
        ),
        (
            "mass_of_an_engine_state",
            "mass_kg = \"1900.0 + fuel_kg\"",
            "mass_kg = \"1900.0 + fuel_kg + 0*thrust_left\"",
            "[mass]",
            "thrust_left",
            "`thrust_left` cannot be used here: the mass may depend on the fuel state and the controls",
        ),
        (
            "no_rigid_body_when_empty",
            "mass_kg = \"1900.0 + fuel_kg\"",
            "mass_kg = \"fuel_kg\"",
            "\n[fuel]",
            "[fuel]",
            "[mass] with the tanks empty (fuel_kg = 0 kg): m = 0",
        ),
        (
            "fuel_named_as_a_control",
            "name = \"fuel_kg\"",
            "name = \"throttle\"",
            "\n[fuel]",
            "\"throttle\"",
            "fuel state `throttle` has the name of an input, control, constant or state",
        ),
    ];
    for (name, from, to, anchor, at, message) in cases {
        let (bad, err) = check_variant(name, from, to);
        let want = format!("{}{message}", place(&bad, anchor, at));
        assert!(err.contains(&want), "{name}: expected `{want}` in:\n{err}");
    }
    // A tank no engine burns, and one without a capacity.
    let text = twin_text().replace("fuel_flow_kg_s = \"fuel_flow_kg_s(throttle, altitude)\"\n", "");
    let dir = scratch_dir("fuel_bad_no_burner");
    std::fs::write(dir.join("twin.toml"), &text).unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["aircraft", "check", "./twin.toml"]);
    let want = format!("{}[fuel]: no engine burns it", place(&text, "\n[fuel]", "[fuel]"));
    assert!(!ok && err.contains(&want), "expected `{want}` in:\n{err}");
    let (_, err) = check_variant("no_capacity", "capacity_kg = 400.0\n", "");
    assert!(err.contains("[fuel] needs `capacity_kg`"), "{err}");
}

/// The hexadecimal f32 words of the firmware's `key` line.
fn firmware_bits(text: &str, key: &str) -> Vec<u32> {
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("{key} ")))
        .unwrap_or_else(|| panic!("no `{key}` line in firmware output:\n{text}"))
        .split_whitespace()
        .map(|h| u32::from_str_radix(h, 16).expect("hex"))
        .collect()
}

#[test]
fn the_twin_with_its_fuel_state_steps_on_the_board_bit_identical_to_the_host() {
    use dasmat_tests::qemu::{firmware_available, firmware_for, Board, Qemu, Serial};
    use std::time::Duration;
    if !firmware_available(true) {
        return;
    }
    let elf = firmware_for(Board::Mps2An386, "step_check_twin");
    let (status, text) = Qemu::boot_on(Board::Mps2An386, &elf, Serial::Stdio, false).finish(Duration::from_secs(60));
    assert_eq!(status, Some(0), "firmware did not exit cleanly; it printed:\n{text}");
    let (_, counted) = Qemu::boot_on(Board::Mps2An386, &elf, Serial::Stdio, true).finish(Duration::from_secs(60));
    // The same point on the host through the same compiled module, in f32 (the point of
    // firmware-example/src/bin/step_check_twin.rs).
    let ac = twin::aircraft();
    let x0: [f32; 15] = [
        60.0, 0.068, 0.0, 0.0, 0.0, 0.0, 0.0, 0.068, 0.0, 0.0, 0.0, 1000.0, 736.0, 736.0, 200.0,
    ];
    let u0: [f32; 6] = [-0.0204, 0.0, 0.0, 0.265, 0.0, 0.0];
    let calm = dasmat_core::wind::WindInput::CALM;
    let mut f = |_t: f32, x: &[f32; 15]| ac.derivatives(x, &u0, &calm);
    let xdot = f(0.0, &x0).unwrap();
    let x1 = dasmat_core::integrators::rk4_step(&mut f, 0.0, &x0, 0.01).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
    assert_eq!(
        firmware_bits(&text, "xdot"),
        bits(&xdot),
        "ẋ on the board differs from the host's f32"
    );
    assert_eq!(
        firmware_bits(&text, "x1"),
        bits(&x1),
        "the RK4 step on the board differs from the host's f32"
    );
    // The step burnt fuel: both engines' flow for 10 ms.
    assert!(x1[14] < 200.0 && x1[14] > 199.999, "fuel after one step {}", x1[14]);
    let w: Vec<f64> = counted
        .lines()
        .find_map(|l| l.strip_prefix("rk4_bench "))
        .unwrap_or_else(|| panic!("no rk4_bench line in:\n{counted}"))
        .split_whitespace()
        .filter_map(|s| s.parse().ok())
        .collect();
    let peak = text.lines().find_map(|l| l.strip_prefix("stack peak ")).unwrap_or("?");
    println!(
        "firmware on mps2-an386: twin (aircraft/twin.toml, fuel state) f32 RK4 step = {:.0} guest instructions; stack peak {peak}",
        w[1] * 1e9 / w[2] / w[0]
    );
}
