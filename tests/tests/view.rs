//! `dasmat view`: the replay page, opened in a real headless Chromium (the Debian package,
//! driven by playwright-core from npm: `tests/js/view_driver.mjs`). The page of a known run is
//! loaded, stepped to given times, and what its instruments show (its own state,
//! `window.dasmatView`) and draw (screenshots: the horizon's position on the attitude
//! indicator) is checked against the run's CSV. Needs `npm ci` in `host-cli/view` (the
//! libraries the page embeds) and in `tests/js`, node and chromium: `tools/test.sh` installs
//! them; without them these tests skip with the reason (fail under CI).

use dasmat_tests::hil::{short_linked_flight, start_sil};
use dasmat_tests::{have_program, run_dasmat, scratch_dir, skip_or_fail, workspace_root, Csv};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Chromium, node and the driver's packages, or the reason they are missing.
fn browser() -> Result<PathBuf, String> {
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
        .ok_or("chromium is not installed (Debian package `chromium`)")?;
    if !have_program("node") {
        return Err("node is not installed".into());
    }
    if !workspace_root().join("tests/js/node_modules/playwright-core").is_dir() {
        return Err("playwright-core is not installed: run `npm ci` in tests/js".into());
    }
    Ok(chromium)
}

/// `dasmat view ARGS` in `dir`; None (after the skip message) when this dasmat was built
/// without the page's libraries.
fn view(dir: &Path, args: &[&str]) -> Option<String> {
    let mut all = vec!["view"];
    all.extend_from_slice(args);
    let (ok, out, err) = run_dasmat(dir, &all);
    if err.contains("built without the view's JavaScript libraries") {
        skip_or_fail("dasmat was built without the view's libraries: run `npm ci` in host-cli/view and rebuild");
        return None;
    }
    assert!(ok, "dasmat view {args:?} failed:\n{err}");
    Some(out)
}

/// Opens the page in Chromium and runs the plan; the driver's report.
fn drive(chromium: &Path, page: &Path, dir: &Path, mut plan: Value) -> Value {
    plan["chromium"] = json!(chromium);
    let plan_file = dir.join("plan.json");
    std::fs::write(&plan_file, plan.to_string()).unwrap();
    let out = std::process::Command::new("node")
        .arg(workspace_root().join("tests/js/view_driver.mjs"))
        .arg(page)
        .arg(&plan_file)
        .arg(dir)
        .output()
        .expect("run node");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the driver failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_str(stdout.lines().last().unwrap_or("")).expect("the driver's JSON line");
    let state = &report["state"];
    assert_eq!(state["error"], Value::Null, "the page failed: {}", state["error"]);
    assert_eq!(state["ready"], true);
    assert_eq!(
        report["requests"],
        json!([]),
        "the page asked the network for something"
    );
    let errors: Vec<&Value> = report["console"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| {
            m.as_str()
                .is_some_and(|s| s.starts_with("error") || s.starts_with("pageerror"))
        })
        .collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");
    report
}

/// The column at time t, interpolated linearly between samples (as the page does).
fn at(csv: &Csv, name: &str, t: f64) -> f64 {
    let (ts, v) = (csv.column("t"), csv.column(name));
    let k = ts.partition_point(|x| *x <= t).clamp(1, ts.len() - 1) - 1;
    let f = ((t - ts[k]) / (ts[k + 1] - ts[k])).clamp(0.0, 1.0);
    v[k] + f * (v[k + 1] - v[k])
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

/// Heading difference in degrees, modulo 360.
fn heading_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// A screenshot's pixels (RGB).
struct Shot {
    w: usize,
    px: Vec<u8>,
    bpp: usize,
}

impl Shot {
    fn read(path: &str) -> Shot {
        let dec = png::Decoder::new(std::fs::File::open(path).expect("the screenshot"));
        let mut r = dec.read_info().unwrap();
        let mut px = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut px).unwrap();
        let w = info.width as usize;
        Shot {
            w,
            bpp: info.line_size / w,
            px,
        }
    }
    fn rgb(&self, x: usize, y: usize) -> [i32; 3] {
        let i = (y * self.w + x) * self.bpp;
        [self.px[i] as i32, self.px[i + 1] as i32, self.px[i + 2] as i32]
    }
}

fn near(c: [i32; 3], hex: &str) -> bool {
    let h = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap();
    let want = [(h >> 16) as i32 & 255, (h >> 8) as i32 & 255, h as i32 & 255];
    c.iter().zip(want).all(|(a, b)| (a - b).abs() <= 30)
}

/// The pitch the screenshot's attitude indicator shows (deg): the sky-to-ground edge along a
/// column dx px beside its centre, with the roll φ (deg) taken out: y − cy = −dx tan φ +
/// k θ / cos φ. The first of the columns dx = ±105, ±62 px (clear of the pitch ladder, inside
/// the dial; ±62 px reaches ±19° but crosses the aircraft symbol) where the edge is clean.
fn pitch_from_screenshot(report: &Value, shot: &Shot, roll_deg: f64) -> f64 {
    let s = &report["state"];
    let (adi, pfd) = (&s["adi"], &s["pfd"]);
    let (cx, cy, r, k) = (num(adi, "cx"), num(adi, "cy"), num(adi, "r"), num(adi, "pxPerDeg"));
    let sky = adi["skyColor"].as_str().unwrap();
    let ground = adi["groundColor"].as_str().unwrap();
    let phi = roll_deg.to_radians();
    let mut tried = vec![];
    for dx in [105.0, -105.0, 62.0, -62.0_f64] {
        let x = (num(pfd, "x") + cx + dx).round() as usize;
        let half = (r * r - dx * dx).sqrt() - 4.0;
        let (top, bottom) = (
            (num(pfd, "y") + cy - half) as usize,
            (num(pfd, "y") + cy + half) as usize,
        );
        let last_sky = (top..bottom).filter(|&y| near(shot.rgb(x, y), sky)).max();
        let first_ground = (top..bottom).filter(|&y| near(shot.rgb(x, y), ground)).min();
        tried.push((dx, last_sky, first_ground));
        let (Some(a), Some(b)) = (last_sky, first_ground) else {
            continue;
        };
        if a >= b || b - a > 6 {
            continue;
        }
        // The edge: the middle of the white horizon line between them (+0.5: pixel centres).
        let y = (a + b) as f64 / 2.0 + 0.5 - num(pfd, "y") - cy;
        return (y + dx * phi.tan()) * phi.cos() / k;
    }
    panic!("no clean horizon edge in the attitude indicator (dx, last sky row, first ground row): {tried:?}")
}

/// FDC's open-loop example (3° blocks on all three surfaces): at given times the attitude
/// indicator's pitch within 0.5° of θ (from the page's state and from the screenshot), the
/// roll, airspeed, altitude, heading and vertical speed against the CSV; the 3-D view shows the
/// aircraft where the CSV has it; play advances the time.
#[test]
fn open_loop_run_instruments_show_the_csv() {
    let chromium = match browser() {
        Ok(c) => c,
        Err(e) => return skip_or_fail(&e),
    };
    let dir = scratch_dir("view_open_loop");
    let script = workspace_root().join("scripts/fdc_open_loop.rhai");
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(ok, "{err}");
    let Some(out) = view(
        &dir,
        &["fdc_open_loop.csv", "-o", "view.html", "--signals", "theta,phi,V,H"],
    ) else {
        return;
    };
    assert!(out.contains("1 run, 1201 samples"), "{out}");
    let times = [0.0, 2.5, 5.0, 12.34, 60.0, 120.0];
    let steps: Vec<Value> = times.iter().map(|t| json!({ "t": t, "screenshot": true })).collect();
    let report = drive(
        &chromium,
        &dir.join("view.html"),
        &dir,
        json!({ "steps": steps, "play": 10 }),
    );
    let csv = Csv::read(&dir.join("fdc_open_loop.csv"));
    let s = &report["state"];
    assert_eq!(s["samples"], 1201);
    assert_eq!(s["signals"], json!(["theta", "phi", "V", "H"]));
    assert_eq!(s["plots"], 4);
    assert_eq!(
        s["webgl"], true,
        "the 3-D view needs WebGL (SwiftShader in headless Chromium)"
    );
    for step in report["steps"].as_array().unwrap() {
        let t = num(step, "t");
        let i = &step["instruments"];
        let theta = at(&csv, "theta", t).to_degrees();
        let phi = at(&csv, "phi", t).to_degrees();
        assert!(
            (num(i, "pitch_deg") - theta).abs() < 0.5,
            "t {t}: pitch {} vs θ {theta}",
            i["pitch_deg"]
        );
        assert!(
            (num(i, "pitch_deg") - theta).abs() < 1e-6,
            "t {t}: the pitch is θ interpolated"
        );
        assert!((num(i, "roll_deg") - phi).abs() < 1e-6, "t {t}: roll");
        assert!(
            (num(i, "airspeed_m_s") - at(&csv, "V", t)).abs() < 1e-6,
            "t {t}: airspeed"
        );
        assert_eq!(i["airspeed_kind"], "TAS");
        assert!(
            (num(i, "altitude_m") - at(&csv, "H", t)).abs() < 1e-6,
            "t {t}: altitude"
        );
        let psi = at(&csv, "psi", t).to_degrees();
        assert!(heading_error(num(i, "heading_deg"), psi) < 1e-6, "t {t}: heading");
        // No Hdot recorded: the vertical speed is the altitude's slope over the sample span.
        let (ts, h) = (csv.column("t"), csv.column("H"));
        let k = ts.partition_point(|x| *x <= t).clamp(1, ts.len() - 1) - 1;
        let vs = (h[k + 1] - h[k]) / (ts[k + 1] - ts[k]);
        assert!(
            (num(i, "vertical_speed_m_s") - vs).abs() < 1e-6,
            "t {t}: vertical speed"
        );
        assert_eq!(i["loc_dots"], Value::Null, "no ILS deviations in this run");
        // The 3-D view's aircraft: where and how the CSV has it.
        let euler = &step["scene"]["euler_rad"];
        for (n, name) in ["psi", "theta", "phi"].iter().enumerate() {
            assert!(
                (euler[n].as_f64().unwrap() - at(&csv, name, t)).abs() < 1e-9,
                "t {t}: the 3-D {name}"
            );
        }
        let surfaces = &step["scene"]["surfaces_rad"];
        for name in ["deltae", "deltaa", "deltar"] {
            assert!(
                (num(surfaces, name) - at(&csv, name, t)).abs() < 1e-9,
                "t {t}: the 3-D {name}"
            );
        }
        let pos = &step["scene"]["position_m"];
        for (n, name) in ["xe", "ye", "H"].iter().enumerate() {
            assert!(
                (pos[n].as_f64().unwrap() - at(&csv, name, t)).abs() < 1e-6,
                "t {t}: {name}"
            );
        }
        // The screenshot: the horizon where θ puts it.
        let shot = Shot::read(step["screenshot"].as_str().unwrap());
        let seen = pitch_from_screenshot(&report, &shot, num(i, "roll_deg"));
        println!("t = {t:6.2} s: θ = {theta:7.3}°, φ = {phi:7.3}°, horizon in the screenshot says {seen:7.3}°");
        assert!(
            (seen - theta).abs() < 0.5,
            "t {t}: the screenshot's horizon says {seen}°, θ is {theta}°"
        );
        // The chase view has the aircraft (white and yellow) at its centre over green ground.
        let sc = &s["scene"];
        let (x0, y0) = (
            (num(sc, "x") + num(sc, "w") / 2.0) as usize,
            (num(sc, "y") + num(sc, "h") / 2.0) as usize,
        );
        let bright = (x0 - 40..x0 + 40)
            .flat_map(|x| (y0 - 30..y0 + 30).map(move |y| (x, y)))
            .filter(|&(x, y)| shot.rgb(x, y).iter().all(|c| *c > 200))
            .count();
        assert!(
            bright > 30,
            "t {t}: no aircraft at the centre of the 3-D view ({bright} bright pixels)"
        );
    }
    // Play at 10×: the time advances (0.8 s of wall clock: several seconds of flight).
    let played = &report["played"];
    assert!(num(played, "t") > 2.0 && played["playing"] == false, "{played}");
    println!(
        "page {:.2} MB, ready {} ms after navigation",
        std::fs::metadata(dir.join("view.html")).unwrap().len() as f64 / 1e6,
        report["readyMs"]
    );
}

/// An ILS approach (the Beaver on a 3° descent toward the core's default runway, 40 m right of
/// the centre line and above the glide path): the runway is drawn, the deviations shown in
/// dots from `loc_dev`/`gs_dev`, the airspeed is the CAS and the vertical speed `Hdot` when
/// they are recorded.
#[test]
fn approach_shows_ils_deviations_and_the_runway() {
    let chromium = match browser() {
        Ok(c) => c,
        Err(e) => return skip_or_fail(&e),
    };
    let dir = scratch_dir("view_approach");
    std::fs::write(
        dir.join("approach.rhai"),
        r#"let ac = aircraft("beaver");
let op = ac.trim(#{ tas: 45.0, altitude: 185.0, gamma: deg(-3.0), heading: 0.0, controls: #{ n: 1800.0 } });
op.set("xe", -3000.0);
op.set("ye", 40.0);
op.set("H", 185.0);
let sim = simulation(ac, op);
sim.record(["V", "Vc", "Hdot", "theta", "phi", "psi", "H", "xe", "ye", "loc_dev", "gs_dev", "deltae"], 0.1);
let r = sim.run(40.0);
r.write_csv("approach.csv");
"#,
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(
        &dir,
        &["run", "approach.rhai", "--quiet", "--out", dir.to_str().unwrap()],
    );
    assert!(ok, "{err}");
    if view(&dir, &["approach.csv", "-o", "approach.html"]).is_none() {
        return;
    }
    let html = std::fs::read_to_string(dir.join("approach.html")).unwrap();
    assert!(html.contains("\"runway\":{"), "the page carries the runway");
    let steps = [5.0, 20.0, 33.3].map(|t| json!({ "t": t, "screenshot": false }));
    let report = drive(&chromium, &dir.join("approach.html"), &dir, json!({ "steps": steps }));
    let csv = Csv::read(&dir.join("approach.csv"));
    for step in report["steps"].as_array().unwrap() {
        let (t, i) = (num(step, "t"), &step["instruments"]);
        let loc = at(&csv, "loc_dev", t).to_degrees() / 1.25;
        let gs = at(&csv, "gs_dev", t).to_degrees() / 0.35;
        assert!(
            (num(i, "loc_dots") - loc).abs() < 1e-6,
            "t {t}: loc {} vs {loc}",
            i["loc_dots"]
        );
        assert!(
            (num(i, "gs_dots") - gs).abs() < 1e-6,
            "t {t}: gs {} vs {gs}",
            i["gs_dots"]
        );
        assert!(
            num(i, "loc_dots") > 0.0 && num(i, "gs_dots") > 0.0,
            "right of and above the path"
        );
        assert_eq!(i["airspeed_kind"], "CAS");
        assert!((num(i, "airspeed_m_s") - at(&csv, "Vc", t)).abs() < 1e-6);
        assert!((num(i, "vertical_speed_m_s") - at(&csv, "Hdot", t)).abs() < 1e-6);
        println!(
            "t = {t}: loc {loc:.3} dots, gs {gs:.3} dots, Vc {:.2} m/s",
            i["airspeed_m_s"]
        );
    }
    // Deviations recorded in dots (`loc_dev_dots`, `gs_dev_dots`) are shown as they are; the
    // runway can be switched off.
    let mut dots = String::from("t [s],theta [rad],loc_dev_dots [-],gs_dev_dots [-]\n");
    for k in 0..=100 {
        let t = f64::from(k) * 0.1;
        dots.push_str(&format!("{t:?},0.05,{:?},{:?}\n", 0.1 * t - 0.3, 1.5 - 0.2 * t));
    }
    std::fs::write(dir.join("dots.csv"), dots).unwrap();
    view(&dir, &["dots.csv", "-o", "dots.html"]);
    view(&dir, &["dots.csv", "-o", "plain.html", "--no-runway"]);
    assert!(std::fs::read_to_string(dir.join("dots.html"))
        .unwrap()
        .contains("\"runway\":{"));
    assert!(std::fs::read_to_string(dir.join("plain.html"))
        .unwrap()
        .contains("\"runway\":null"));
    let report = drive(
        &chromium,
        &dir.join("dots.html"),
        &dir,
        json!({ "steps": [{ "t": 7.25, "screenshot": false }] }),
    );
    let i = &report["steps"][0]["instruments"];
    assert_eq!(i["ils_source"], "dots");
    assert!((num(i, "loc_dots") - (0.1 * 7.25 - 0.3)).abs() < 1e-9, "{i}");
    assert!((num(i, "gs_dots") - (1.5 - 0.2 * 7.25)).abs() < 1e-9, "{i}");
}

/// A `.hil` recording is viewed through the replay's code path: the page's samples are the
/// flight's, bit for bit (the CSV the linked run wrote).
#[test]
fn hil_recording_is_replayed_into_the_page() {
    let chromium = match browser() {
        Ok(c) => c,
        Err(e) => return skip_or_fail(&e),
    };
    let (mut sil, addr) = start_sil(&[]);
    let dir = scratch_dir("view_hil");
    let (ok, _, err) = short_linked_flight(&dir, &addr, 6.0, "");
    let _ = sil.wait();
    assert!(ok, "{err}");
    let Some(out) = view(&dir, &["flight.hil", "-o", "flight.html"]) else {
        return;
    };
    let csv = Csv::read(&dir.join("flight.csv"));
    assert!(out.contains(&format!("{} samples", csv.rows.len())), "{out}");
    let steps = [1.0, 3.05, 5.9].map(|t| json!({ "t": t, "screenshot": false }));
    let report = drive(&chromium, &dir.join("flight.html"), &dir, json!({ "steps": steps }));
    for step in report["steps"].as_array().unwrap() {
        let (t, i) = (num(step, "t"), &step["instruments"]);
        assert_eq!(num(i, "pitch_deg"), at(&csv, "theta", t).to_degrees(), "t {t}");
        assert_eq!(num(i, "altitude_m"), at(&csv, "H", t), "t {t}");
        assert_eq!(num(i, "airspeed_m_s"), at(&csv, "V", t), "t {t}");
        // φ and ψ were not recorded: the page says so and shows wings level, north.
        assert_eq!(i["missing"], json!(["phi", "psi"]));
    }
}

/// A Monte Carlo batch with its runs recorded (`b.record_runs`): the page holds every run with
/// its parameters and metrics from the batch table, and a picked run replays its own CSV.
#[test]
fn batch_runs_are_listed_and_one_is_picked() {
    let chromium = match browser() {
        Ok(c) => c,
        Err(e) => return skip_or_fail(&e),
    };
    let dir = scratch_dir("view_batch");
    std::fs::write(
        dir.join("mc.rhai"),
        r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
sim.integrator("rk4", 0.02);
sim.record(["H", "phi", "V", "theta", "psi", "xe", "ye"], 0.2);
let b = batch(sim);
b.monte_carlo(4, 7);
b.vary("x0.phi", "normal", 0.0, deg(5.0));
b.metric("max_abs", "phi");
b.record_runs("runs");
let r = b.run(10.0);
r.write_csv("mc.csv");
"#,
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "mc.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    let Some(out) = view(&dir, &["mc.csv", "runs", "-o", "batch.html"]) else {
        return;
    };
    assert!(out.contains("4 runs"), "{out}");
    let steps = [json!({ "t": 10.0, "screenshot": false })];
    let report = drive(
        &chromium,
        &dir.join("batch.html"),
        &dir,
        json!({ "steps": steps, "pick": [0, 3] }),
    );
    let runs = report["state"]["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    let table = std::fs::read_to_string(dir.join("mc.csv")).unwrap();
    for (j, r) in runs.iter().enumerate() {
        assert_eq!(r["label"], format!("job {j}"));
        let row: Vec<&str> = table.lines().nth(j + 1).unwrap().split(',').collect();
        assert_eq!(r["info"][0], json!(["x0.phi", row[1]]), "job {j}'s parameter");
    }
    for step in report["steps"].as_array().unwrap() {
        let job = step["run"].as_u64().unwrap();
        let csv = Csv::read(&dir.join(format!("runs/job-{job:05}.csv")));
        let i = &step["instruments"];
        assert!(
            (num(i, "roll_deg") - at(&csv, "phi", 10.0).to_degrees()).abs() < 1e-9,
            "job {job}"
        );
        assert!((num(i, "altitude_m") - at(&csv, "H", 10.0)).abs() < 1e-9, "job {job}");
    }
}

/// A 10,000 s run at 0.1 s (100,001 samples): every sample is in the page (the instruments
/// read the exact CSV values at any time), the lines are drawn through at most a few thousand
/// samples each. Prints the page's size and load time.
#[test]
fn ten_thousand_second_run_keeps_every_sample_and_draws_few() {
    let chromium = match browser() {
        Ok(c) => c,
        Err(e) => return skip_or_fail(&e),
    };
    let dir = scratch_dir("view_long");
    let mut text = String::from("t [s],theta [rad],phi [rad],psi [rad],V [m/s],H [m],xe [m],ye [m]\n");
    for k in 0..=100_000u32 {
        let t = f64::from(k) * 0.1;
        let spike = if k == 54_321 { 500.0 } else { 0.0 };
        text.push_str(&format!(
            "{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
            0.1 * (0.01 * t).sin(),
            0.3 * (0.003 * t).sin(),
            0.0005 * t,
            45.0 + (0.02 * t).sin(),
            1000.0 + 100.0 * (0.001 * t).sin() + spike,
            45.0 * t,
            1000.0 * (0.0005 * t).sin()
        ));
    }
    std::fs::write(dir.join("long.csv"), &text).unwrap();
    let start = std::time::Instant::now();
    let Some(out) = view(&dir, &["long.csv", "-o", "long.html"]) else {
        return;
    };
    let write_s = start.elapsed().as_secs_f64();
    assert!(out.contains("100001 samples"), "{out}");
    let steps = [
        json!({ "t": 5432.1, "screenshot": false }),
        json!({ "t": 9876.54, "screenshot": true }),
    ];
    let report = drive(&chromium, &dir.join("long.html"), &dir, json!({ "steps": steps }));
    let s = &report["state"];
    assert_eq!(s["samples"], 100_001);
    let traj = s["drawn"]["trajectory"].as_u64().unwrap();
    assert!(traj <= 1500 * 8, "trajectory drawn through {traj} samples");
    for (name, n) in s["drawn"]["plots"].as_object().unwrap() {
        assert!(n.as_u64().unwrap() <= 1500 * 4, "{name} drawn through {n} samples");
    }
    let csv = Csv::read(&dir.join("long.csv"));
    for step in report["steps"].as_array().unwrap() {
        let (t, i) = (num(step, "t"), &step["instruments"]);
        assert!(
            (num(i, "pitch_deg") - at(&csv, "theta", t).to_degrees()).abs() < 1e-9,
            "t {t}"
        );
        assert!((num(i, "altitude_m") - at(&csv, "H", t)).abs() < 1e-9, "t {t}");
    }
    // The one-sample spike at t = 5432.1 s is in the data the instruments read.
    assert!((num(&report["steps"][0]["instruments"], "altitude_m") - at(&csv, "H", 5432.1)).abs() < 1e-9);
    assert!(num(&report["steps"][0]["instruments"], "altitude_m") > 1400.0);
    let shot = Shot::read(report["steps"][1]["screenshot"].as_str().unwrap());
    let theta = at(&csv, "theta", 9876.54).to_degrees();
    let seen = pitch_from_screenshot(&report, &shot, num(&report["steps"][1]["instruments"], "roll_deg"));
    assert!((seen - theta).abs() < 0.5, "screenshot {seen}° vs θ {theta}°");
    println!(
        "10,000 s, 100,001 samples × 7 columns: CSV {:.1} MB, page {:.1} MB written in {write_s:.2} s; Chromium: load event {} ms, page ready {} ms (its own decoding and first drawing {:.0} ms); drawn: trajectory {traj} samples, plots {}",
        text.len() as f64 / 1e6,
        std::fs::metadata(dir.join("long.html")).unwrap().len() as f64 / 1e6,
        report["loadEventMs"],
        report["readyMs"],
        num(s, "loadMs"),
        s["drawn"]["plots"]
    );
}

/// Bad input gets a message that says what is wrong and what to do; nothing is written.
#[test]
fn bad_inputs_are_refused_clearly() {
    let dir = scratch_dir("view_bad");
    std::fs::write(dir.join("notes.txt"), "hello\nworld\n").unwrap();
    std::fs::write(dir.join("run.csv"), "t [s],theta [rad]\n0,0.1\n0.1,0.2\n").unwrap();
    std::fs::write(dir.join("bad.csv"), "t [s],theta [rad]\n0,0.1\n0.1,zero\n").unwrap();
    std::fs::write(dir.join("table.csv"), "job,x0.phi,max:H,status\n0,0.1,1000,\"ok\"\n").unwrap();
    std::fs::write(dir.join("binary.csv"), [0xff, 0xfe, 0x00, 0x12]).unwrap();
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["missing.csv"], "cannot read missing.csv"),
        (&["notes.txt"], "not the time `t [s]`"),
        (&["bad.csv"], "bad.csv:3: field 2 `zero` is not a number"),
        (&["binary.csv"], "not a text file"),
        (&["table.csv"], "no trajectory: give the runs' CSV files too"),
        (&["empty"], "holds no run"),
        (&["run.csv", "--signals", "thetta"], "`thetta` is not a column"),
        (&["run.csv", "--draw-points", "0"], "--draw-points 0"),
    ];
    for (args, want) in cases {
        let mut all = vec!["view"];
        all.extend_from_slice(args);
        let (ok, _, err) = run_dasmat(&dir, &all);
        if err.contains("built without the view's JavaScript libraries") {
            return skip_or_fail(
                "dasmat was built without the view's libraries: run `npm ci` in host-cli/view and rebuild",
            );
        }
        assert!(!ok, "{args:?} succeeded");
        assert!(err.contains(want), "{args:?}: expected `{want}` in:\n{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!dir.join("run.html").exists() && !dir.join("notes.html").exists());
}
