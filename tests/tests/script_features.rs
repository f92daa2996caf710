//! Script API features beyond the example scripts: stop conditions, the adaptive integrator,
//! wind, the dynamic engine, files loaded back, and every control block in a closed loop.

use dasmat_tests::{run_dasmat, scratch_dir, Csv};

fn run_source(name: &str, source: &str) -> (std::path::PathBuf, String) {
    let dir = scratch_dir(&format!("script_feature_{name}"));
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, source).unwrap();
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "run",
            path.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.join("out").to_str().unwrap(),
        ],
    );
    assert!(ok, "{name}:\n{err}");
    (dir.join("out"), out)
}

/// The value printed after `key=` on its own line.
fn printed(out: &str, key: &str) -> f64 {
    out.lines()
        .find_map(|l| l.strip_prefix(&format!("{key}=")))
        .unwrap_or_else(|| panic!("no {key}= in\n{out}"))
        .trim()
        .parse()
        .unwrap()
}

const HEAD: &str = "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\n";

#[test]
fn stop_condition_integrators_and_wind() {
    let src = format!(
        "{HEAD}
let s = simulation(ac, t);
s.input(\"deltae\", step(1.0, deg(2.0)));
s.record([\"V\", \"H\"], 0.1);
s.stop_when(\"V\", \">\", 47.0);
let r = s.run(60.0);
print(`stop=${{r.last(\"t\")}}`);
print(`ended=0`);
print(r.ended);
let a = simulation(ac, t);
a.input(\"deltae\", step(1.0, deg(2.0)));
a.record([\"H\"], 0.5);
let rk = a.run(20.0);
a.integrator(\"dp54\", 0.5, 1e-9);
let dp = a.run(20.0);
print(`dh=${{rk.last(\"H\") - dp.last(\"H\")}}`);
let w = simulation(ac, t);
w.wind(10.0, deg(90.0));
w.record([\"ye\", \"xe\", \"V\"], 1.0);
let rw = w.run(10.0);
print(`ye=${{rw.last(\"ye\")}}`);
print(`v=${{rw.last(\"V\")}}`);
"
    );
    let (_, out) = run_source("stop_wind", &src);
    let stop = printed(&out, "stop");
    assert!(stop > 1.0 && stop < 30.0, "stopped at {stop}");
    assert!(out.contains("stopped at t = "), "{out}");
    assert!(printed(&out, "dh").abs() < 1e-6, "RK4 at 0.01 s and DP54 at 1e-9 agree");
    // Wind from the east (90°) blows west: 10 s drift of about −100 m plus the sideslip drift.
    let ye = printed(&out, "ye");
    assert!((ye + 100.0 + 6.6).abs() < 3.0, "ye {ye}");
    assert!(
        (printed(&out, "v") - 45.0).abs() < 1e-6,
        "a uniform wind does not disturb the airspeed"
    );
}

#[test]
fn dynamic_engine_sensors_limits_and_files() {
    let src = "
let ac = aircraft(\"beaver\", #{ engine: \"dynamic\", engine_time_constant: 0.3, atmosphere: \"fdc\", limits: #{ deltae: [-0.2, 0.2] } });
print(`states=${ac.states.len()}`);
let t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
print(`pz_engine=${t.get(\"pz_engine\") - t.get(\"pz\")}`);
t.save(\"lagged.json\");
let back = load_operating_point(ac, \"lagged.json\");
print(`same=${back.get(\"alpha\") - t.get(\"alpha\")}`);
let d = ac.derivatives(t);
print(`vdot=${d.Vdot}`);
ac.set_atmosphere(\"isa\");
let t2 = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
print(`isa_diff=${t2.get(\"alpha\") - t.get(\"alpha\")}`);
let lin = ac.linearize(t, [\"nz\"]);
lin.save(\"lin.json\");
let l2 = load_linear_model(\"lin.json\");
print(`a_rows=${l2.a.len()}`);
write_csv(\"tab.csv\", #{ t: [0.0, 1.0, 2.0], u: [0.0, 0.1, 0.0] });
let s = table_csv(\"tab.csv\", \"t\", \"u\");
print(`tab=${s.value(0.5)}`);
";
    let (out_dir, out) = run_source("engine_files", src);
    assert_eq!(printed(&out, "states"), 13.0);
    assert!(
        printed(&out, "pz_engine").abs() < 1e-9,
        "in trim the engine has the commanded pressure"
    );
    assert_eq!(printed(&out, "same"), 0.0, "bit-exact round trip through the file");
    assert!(printed(&out, "vdot").abs() < 1e-10);
    assert!(
        printed(&out, "isa_diff").abs() > 1e-7,
        "ISA differs from FDC's atmosphere"
    );
    assert_eq!(printed(&out, "a_rows"), 13.0);
    assert!((printed(&out, "tab") - 0.05).abs() < 1e-15);
    assert!(out_dir.join("lagged.json").is_file());
}

#[test]
fn every_block_runs_in_a_closed_loop() {
    let src = format!(
        "{HEAD}
let c = controller(0.02);
c.reference(\"theta_ref\", constant(t.get(\"theta\")) + step(2.0, deg(2.0)));
c.sensor(\"theta\", first_order(0.05));
c.sensor(\"q\", chain([delay(0.04), lead_lag(1.0, 0.1, 0.05)]));
c.law(\"e\", gain(1.0), #{{ theta_ref: 1.0, theta: -1.0 }});
c.law(\"shaped\", chain([tf([1.0], [0.05, 1.0]), ss([[-20.0]], [20.0], [1.0], 0.0), schedule(\"V\", [30.0, 60.0], [1.2, 0.8])]), #{{ e: 1.0 }});
c.law(\"de\", pid(-0.8, -0.2, 0.0).limits(deg(-10.0), deg(10.0)).then(rate_limit(deg(60.0))), #{{ shaped: 1.0, q: -0.5 }});
c.actuator(\"deltae\", \"de\", second_order(30.0, 0.7).limits(deg(-30.0), deg(20.0)).rate_limit(deg(50.0)));
c.law(\"da\", saturation(-0.1, 0.1), #{{ phi: 0.5 }});
c.actuator(\"deltaa\", \"da\");
let s = simulation(ac, t);
s.controller(c);
s.record([\"theta\", \"deltae\", \"phi\"], 0.1);
let r = s.run(40.0);
print(`theta_err=${{r.last(\"theta\") - t.get(\"theta\") - deg(2.0)}}`);
print(`de_rate=${{r.max(\"deltae\")}}`);
r.write_csv(\"loop.csv\");
"
    );
    let (out_dir, out) = run_source("all_blocks", &src);
    assert!(
        printed(&out, "theta_err").abs() < 0.3f64.to_radians(),
        "the loop settles on the new attitude"
    );
    let csv = Csv::read(&out_dir.join("loop.csv"));
    let th: Vec<f64> = csv.rows.iter().map(|r| r[1].parse().unwrap()).collect();
    assert!(
        th[10] < th[0] + 1e-6 && th[300] > th[0] + 1.5f64.to_radians(),
        "holds, then follows the step"
    );
}

#[test]
fn bad_controller_wiring_is_reported() {
    for (src, want) in [
        ("let c = controller(0.02);\nc.law(\"x\", gain(1.0), #{ thetaa: 1.0 });\nlet s = simulation(ac, t);\ns.controller(c);\ns.run(1.0);\n", "unknown source `thetaa`"),
        ("let c = controller(0.02);\nc.actuator(\"elevator\", \"theta\");\nlet s = simulation(ac, t);\ns.controller(c);\ns.run(1.0);\n", "unknown control `elevator`"),
        ("let c = controller(0.015);\nc.law(\"x\", gain(1.0), #{ theta: 1.0 });\nlet s = simulation(ac, t);\ns.controller(c);\ns.run(1.0);\n", "whole multiple of the step"),
        ("let c = controller(0.02);\nc.law(\"x\", delay(100.0), #{ theta: 1.0 });\nlet s = simulation(ac, t);\ns.controller(c);\ns.run(1.0);\n", "at most 1023 are possible"),
        ("let s = simulation(ac, t);\ns.controller(0.02, |t, y| #{ elevator: 0.1 });\ns.run(1.0);\n", "unknown control `elevator`"),
    ] {
        let dir = scratch_dir("bad_wiring");
        let path = dir.join("w.rhai");
        std::fs::write(&path, format!("{HEAD}{src}")).unwrap();
        let (ok, _, err) = run_dasmat(&dir, &["run", path.to_str().unwrap(), "--quiet"]);
        assert!(!ok && err.contains(want), "expected `{want}` in:\n{err}");
        assert!(err.contains("w.rhai:"), "{err}");
    }
}

#[test]
fn wind_and_turbulence_chosen_on_the_command_line() {
    let dir = scratch_dir("cli_wind");
    let path = dir.join("w.rhai");
    std::fs::write(
        &path,
        format!("{HEAD}let s = simulation(ac, t);\ns.record([\"ye\", \"uw\", \"ww\"], 0.5);\nlet r = s.run(10.0);\nprint(`ye=${{r.last(\"ye\")}}`);\nprint(`uw=${{r.rms(\"uw\")}}`);\n"),
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", path.to_str().unwrap(), "--quiet"];
        args.extend_from_slice(extra);
        let (ok, out, err) = run_dasmat(&dir, &args);
        assert!(ok, "{err}");
        out
    };
    let calm = run(&[]);
    assert_eq!(printed(&calm, "uw"), 0.0);
    let windy = run(&["--wind", "10@90"]);
    assert!(
        (printed(&windy, "ye") - printed(&calm, "ye") + 100.0).abs() < 0.5,
        "10 s of 10 m/s from the east"
    );
    let turbulent = run(&["--turbulence", "moderate:5"]);
    assert!(printed(&turbulent, "uw") > 0.3);
    let dir2 = scratch_dir("cli_wind_bad");
    let (ok, _, err) = run_dasmat(&dir2, &["run", path.to_str().unwrap(), "--turbulence", "strong"]);
    assert!(!ok && err.contains("not light, moderate or severe"), "{err}");
}
