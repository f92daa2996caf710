//! A simulation's loop is closed one way: setting a second loop closer (of any kind, in either
//! order, or the same kind twice) is a script error that names what was set and what was tried;
//! nothing is dropped silently.

use dasmat_tests::{run_dasmat, scratch_dir};

const TRIM: &str = "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\n";

/// Each loop closer: the script line that sets it on `s`, and how the error names it.
const CLOSERS: [(&str, &str, &str); 5] = [
    (
        "native",
        "s.controller(controller(0.02));",
        "a native controller (sim.controller(c))",
    ),
    (
        "closure",
        "s.controller(0.02, |t, y| #{ deltae: 0.0 });",
        "a script closure (sim.controller(period, f))",
    ),
    (
        "link",
        "s.link(#{ peer: \"127.0.0.1:9\" });",
        "a flight computer on the link (sim.link(...))",
    ),
    (
        "mavlink",
        "s.mavlink(#{ peer: \"127.0.0.1:9\" });",
        "a MAVLink flight computer (sim.mavlink(...))",
    ),
    (
        "ardupilot",
        "s.ardupilot(#{ bind: \"127.0.0.1:0\" });",
        "an ArduPilot JSON SITL flight computer (sim.ardupilot(...))",
    ),
];

fn run(name: &str, source: &str) -> (bool, String, String) {
    let dir = scratch_dir(&format!("loop_closer_{name}"));
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, source).unwrap();
    run_dasmat(&dir, &["run", path.to_str().unwrap(), "--quiet"])
}

#[test]
fn every_pair_of_loop_closers_is_an_error_naming_both() {
    // One script tries every ordered pair, each on a fresh simulation, and prints what each
    // second call said (or that it was taken).
    let mut src = String::from(TRIM);
    for (a, set_a, _) in CLOSERS {
        for (b, set_b, _) in CLOSERS {
            src.push_str(&format!(
                "{{\n    let s = simulation(ac, t);\n    {set_a}\n    try {{\n        {set_b}\n        print(\"PAIR {a} {b} TAKEN\");\n    }} catch (e) {{\n        print(\"PAIR {a} {b} \" + e);\n    }}\n}}\n"
            ));
        }
    }
    let (ok, out, err) = run("pairs", &src);
    assert!(ok, "{err}");
    for (a, _, what_a) in CLOSERS {
        for (b, _, what_b) in CLOSERS {
            let tag = format!("PAIR {a} {b} ");
            let line = out
                .lines()
                .find(|l| l.starts_with(&tag))
                .unwrap_or_else(|| panic!("no result for {a} then {b}:\n{out}"));
            assert!(!line.ends_with("TAKEN"), "{a} then {b} was taken silently");
            assert!(
                line.contains(&format!("already closed by {what_a}"))
                    && line.contains(&format!("cannot also close it by {what_b}")),
                "{a} then {b}: {line}"
            );
            assert!(
                line.contains("exactly one loop closer") || line.contains("set it once"),
                "{a} then {b}: no advice: {line}"
            );
        }
    }
}

#[test]
fn the_reproduced_silent_drop_stops_the_script_where_it_happens() {
    // `sim.controller(dt, f)` then `sim.link(...)` used to drop the closure without a word.
    let src = format!(
        "{TRIM}let s = simulation(ac, t);\ns.controller(0.02, |t, y| #{{ deltae: 0.0 }});\ns.link(#{{ peer: \"127.0.0.1:9\" }});\nlet r = s.run(1.0);\n"
    );
    let (ok, _, err) = run("silent_drop", &src);
    assert!(!ok, "the second loop closer was taken");
    assert!(
        err.contains("silent_drop.rhai:5:3")
            && err.contains("already closed by a script closure")
            && err.contains("cannot also close it by a flight computer on the link"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn one_loop_closer_still_runs() {
    let src = format!(
        "{TRIM}let s = simulation(ac, t);\nlet th0 = t.get(\"theta\");\ns.controller(0.02, |t, y| #{{ deltae: 0.5 * (y.theta - th0) }});\nlet r = s.run(1.0);\nprint(\"LEN \" + r.len);\nlet n = simulation(ac, t);\nn.controller(controller(0.02));\nprint(\"NATIVE \" + n.run(1.0).len);\n"
    );
    let (ok, out, err) = run("one", &src);
    assert!(ok, "{err}");
    assert!(out.contains("LEN ") && out.contains("NATIVE "), "{out}");
}

/// A flight computer produces every control: an open-loop input beside one is refused when it
/// is set, in either order, for each protocol, with what to do; the same input on an open-loop
/// or natively controlled simulation is taken.
#[test]
fn open_loop_inputs_and_a_flight_computer_are_refused_when_set() {
    let mut src = String::from(TRIM);
    let input = "s.input(\"deltae\", step(1.0, -0.01));";
    for (name, set, _) in CLOSERS {
        for (order, first, second) in [("fc-first", set, input), ("input-first", input, set)] {
            src.push_str(&format!(
                "{{\n    let s = simulation(ac, t);\n    {first}\n    try {{\n        {second}\n        print(\"MIX {name} {order} TAKEN\");\n    }} catch (e) {{\n        print(\"MIX {name} {order} \" + e);\n    }}\n}}\n"
            ));
        }
    }
    let (ok, out, err) = run("inputs", &src);
    assert!(ok, "{err}");
    for (name, _, what) in CLOSERS {
        let flight_computer = matches!(name, "link" | "mavlink" | "ardupilot");
        for order in ["fc-first", "input-first"] {
            let tag = format!("MIX {name} {order} ");
            let line = out
                .lines()
                .find(|l| l.starts_with(&tag))
                .unwrap_or_else(|| panic!("no result for {name} {order}:\n{out}"));
            if !flight_computer {
                assert!(line.ends_with("TAKEN"), "{name} {order}: {line}");
                continue;
            }
            assert!(!line.ends_with("TAKEN"), "{name} {order} was taken");
            assert!(line.contains(what), "{name} {order}: {line}");
            assert!(line.contains("produces every control itself"), "{name} {order}: {line}");
            assert!(line.contains("scenario commands"), "{name} {order}: no advice: {line}");
        }
    }
}
