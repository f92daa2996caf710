//! Radio navigation (`dasmat_core::nav`) against geometry: ILS deviations zero on the beams
//! and full scale at the standard angles, checked off the beams against the angles computed
//! here; flags at the coverage limits; VOR radials in the four quadrants and over the station;
//! DME range; bad stations refused. Then the approach autopilot (APILOT2) flown by the
//! `ils_approach.rhai` script, in process and with `dasmat fc-sil` over UDP, against the bands
//! of issue 16; and a VOR-NAV leg (APILOT3).

use dasmat_core::math::Vec3;
use dasmat_core::nav::ils::NM;
use dasmat_core::nav::{dme, ils, vor, Bends, Dme, NavError, Runway, ToFrom, Vor};
use dasmat_tests::{run_dasmat, scratch_dir, workspace_root};

fn rw() -> Runway<f64> {
    // Runway 24 at 10 m elevation, 1600 m long, 3°.
    Runway::new(
        Vec3::new(2000.0, -1000.0, 10.0),
        240f64.to_radians(),
        3f64.to_radians(),
        1600.0,
    )
    .unwrap()
}

/// A point `d` m before the threshold along the approach, `y` m right of the centre line, at
/// height `h` above the threshold.
fn at(r: &Runway<f64>, d: f64, y: f64, h: f64) -> Vec3<f64> {
    let (s, c) = r.heading.sin_cos();
    Vec3::new(
        r.threshold.x - d * c - y * s,
        r.threshold.y - d * s + y * c,
        r.threshold.z + h,
    )
}

#[test]
fn localizer_is_zero_on_the_course_and_full_scale_at_the_half_width() {
    let r = rw();
    let none = Bends::none();
    // On the centre line at any distance and height inside coverage: exactly zero.
    for (d, h) in [(500.0, 100.0), (5000.0, 300.0), (15000.0, 800.0), (40000.0, 1500.0)] {
        let i = ils(&r, at(&r, d, 0.0, h), &none);
        assert!(i.loc_valid, "{d}");
        assert!(
            i.loc_ddm.abs() < 1e-12 && i.loc_dots.abs() < 1e-12,
            "{d}: {}",
            i.loc_ddm
        );
    }
    // Full scale (DDM 0.155, 150 µA, 2 dots) at the half-width: here 3°, the most ICAO
    // allows (105 m at the threshold would be 3.16° for a localizer 1900 m from it).
    assert!((r.course_half_width - 3f64.to_radians()).abs() < 1e-15);
    let i = ils(&r, at(&r, 0.0, 1900.0 * 3f64.to_radians().tan(), 30.0), &none);
    assert!((i.loc_ddm - 0.155).abs() < 1e-9, "{}", i.loc_ddm);
    assert!((i.loc_ua - 150.0).abs() < 1e-6 && (i.loc_dots - 2.0).abs() < 1e-8);
    // A 3000 m runway: full scale 105 m either side of the centre line at the threshold.
    let long = Runway::new(Vec3::new(0.0, 0.0, 0.0), 0.3, 3f64.to_radians(), 3000.0).unwrap();
    for y in [105.0, -105.0] {
        let i = ils(&long, at(&long, 0.0, y, 30.0), &none);
        assert!((i.loc_ddm - 0.155 * y.signum()).abs() < 1e-9, "{}", i.loc_ddm);
    }
    // Off the beam: the angle seen from the localizer antenna, computed here.
    let d_loc = 1600.0 + 300.0;
    for (d, y) in [(3000.0, 40.0), (9000.0, -250.0), (20000.0, 600.0)] {
        let i = ils(&r, at(&r, d, y, 500.0), &none);
        let theta = f64::atan2(y, d + d_loc);
        let fs = 3f64.to_radians();
        assert!((i.loc_angle - theta).abs() < 1e-12, "{d} {y}");
        let ddm = (0.155 * theta / fs).clamp(-0.18, 0.18);
        assert!((i.loc_ddm - ddm).abs() < 1e-12, "{d} {y}: {} vs {ddm}", i.loc_ddm);
        assert!((i.loc_offset - y).abs() < 1e-9);
    }
    // Beyond the linear sector the clearance signal: 0.180 to 10°, 0.155 to 35°.
    let far = 10000.0 + d_loc;
    let i = ils(&r, at(&r, 10000.0, far * 8f64.to_radians().tan(), 500.0), &none);
    assert!((i.loc_ddm - 0.18).abs() < 1e-12 && i.loc_valid);
    let i = ils(&r, at(&r, 10000.0, -far * 20f64.to_radians().tan(), 500.0), &none);
    assert!((i.loc_ddm + 0.155).abs() < 1e-12 && i.loc_valid);
}

#[test]
fn localizer_flag_drops_at_its_coverage_limits() {
    let r = rw();
    let none = Bends::none();
    let d_loc = 1900.0;
    // ±10° to 25 NM: inside at 24.9 NM, outside at 25.1 NM (distances from the antenna).
    let on = |nm: f64, deg: f64| {
        let rr = nm * NM;
        let a = deg.to_radians();
        ils(&r, at(&r, rr * a.cos() - d_loc, rr * a.sin(), 800.0), &none)
    };
    assert!(on(24.9, 9.9).loc_valid);
    assert!(!on(25.1, 9.9).loc_valid);
    // ±35° to 17 NM.
    assert!(on(16.9, 34.9).loc_valid);
    assert!(!on(17.1, 20.0).loc_valid);
    assert!(!on(10.0, 35.1).loc_valid);
    // Above 7° from the antenna.
    let rr = 5000.0;
    assert!(ils(&r, at(&r, rr - d_loc, 0.0, rr * 6.9f64.to_radians().tan()), &none).loc_valid);
    assert!(!ils(&r, at(&r, rr - d_loc, 0.0, rr * 7.1f64.to_radians().tan()), &none).loc_valid);
    // Flag down: the receiver's outputs are 0, never NaN.
    let i = on(30.0, 0.0);
    assert!(i.loc_ddm == 0.0 && i.loc_dots == 0.0 && i.loc_ua == 0.0);
}

#[test]
fn glideslope_is_zero_on_the_path_and_full_scale_at_0_24_theta() {
    let r = rw();
    let none = Bends::none();
    let gp = r.glide_path;
    let setback = 15.0 / gp.tan();
    // On the path: the elevation from the antenna equals the glide-path angle.
    for d in [1000.0, 5000.0, 15000.0] {
        let rr = d + setback;
        let i = ils(&r, at(&r, d, 0.0, rr * gp.tan()), &none);
        assert!(i.gs_valid, "{d}");
        assert!(i.gs_ddm.abs() < 1e-12 && i.gs_angle.abs() < 1e-12, "{d}: {}", i.gs_ddm);
        assert!(i.gs_offset.abs() < 1e-9);
    }
    // The path crosses the threshold at 15 m.
    let i = ils(&r, at(&r, 0.0, 0.0, 15.0), &none);
    assert!(i.gs_angle.abs() < 1e-12);
    // Full scale (DDM 0.175, 150 µA, 2 dots) at 0.24 θ above; half at 0.12 θ below.
    let rr = 8000.0 + setback;
    let i = ils(&r, at(&r, 8000.0, 0.0, rr * (1.24 * gp).tan()), &none);
    assert!((i.gs_ddm - 0.175).abs() < 1e-9 && (i.gs_ua - 150.0).abs() < 1e-6 && (i.gs_dots - 2.0).abs() < 1e-8);
    let i = ils(&r, at(&r, 8000.0, 0.0, rr * (0.88 * gp).tan()), &none);
    assert!((i.gs_ddm + 0.0875).abs() < 1e-9 && (i.gs_dots + 1.0).abs() < 1e-8);
    // Held at 0.22 beyond.
    let i = ils(&r, at(&r, 8000.0, 0.0, rr * (0.5 * gp).tan()), &none);
    assert!((i.gs_ddm + 0.22).abs() < 1e-12, "{}", i.gs_ddm);
    // Off the path, against geometry.
    for (d, h) in [(3000.0, 120.0), (7000.0, 420.0)] {
        let i = ils(&r, at(&r, d, 30.0, h), &none);
        let eps = f64::atan2(h, ((d + setback).powi(2) + 30f64.powi(2)).sqrt());
        assert!((i.gs_angle - (eps - gp)).abs() < 1e-12);
        let ddm = (0.0875 * (eps - gp) / (0.12 * gp)).clamp(-0.22, 0.22);
        assert!((i.gs_ddm - ddm).abs() < 1e-12);
    }
}

#[test]
fn glideslope_flag_drops_at_its_coverage_limits() {
    let r = rw();
    let none = Bends::none();
    let gp = r.glide_path;
    let setback = 15.0 / gp.tan();
    let el = |d: f64, k: f64, y: f64| {
        let rr = ((d + setback).powi(2) + y * y).sqrt();
        ils(&r, at(&r, d, y, rr * (k * gp).tan()), &none)
    };
    assert!(el(5000.0, 0.46, 0.0).gs_valid && !el(5000.0, 0.44, 0.0).gs_valid);
    assert!(el(5000.0, 1.74, 0.0).gs_valid && !el(5000.0, 1.76, 0.0).gs_valid);
    // 10 NM from the antenna.
    assert!(el(9.9 * NM - setback, 1.0, 0.0).gs_valid && !el(10.1 * NM - setback, 1.0, 0.0).gs_valid);
    // ±8° about the centre line.
    let d = 6000.0;
    let y7 = (d + setback) * 7.9f64.to_radians().tan();
    let y9 = (d + setback) * 8.1f64.to_radians().tan();
    assert!(el(d, 1.0, y7).gs_valid && !el(d, 1.0, -y9).gs_valid);
    // At cruise altitude over the field (the old 1.36 rad reading): flag down, outputs 0.
    let i = ils(&r, at(&r, 300.0, 0.0, 1828.0), &none);
    assert!(!i.gs_valid && i.gs_ddm == 0.0 && i.gs_dots == 0.0);
}

#[test]
fn beam_bends_are_seeded_bounded_and_only_where_valid() {
    let r = rw();
    let b = Bends::seeded(7, 0.031, 0.035);
    assert_eq!(b, Bends::seeded(7, 0.031, 0.035));
    assert_ne!(b, Bends::seeded(8, 0.031, 0.035));
    let gp = r.glide_path;
    let setback = 15.0 / gp.tan();
    let mut max = (0.0f64, 0.0f64);
    for k in 0..400 {
        let d = 500.0 + 30.0 * k as f64;
        let i = ils(&r, at(&r, d, 0.0, (d + setback) * gp.tan()), &b);
        max = (max.0.max(i.loc_ddm.abs()), max.1.max(i.gs_ddm.abs()));
    }
    assert!(max.0 > 0.01 && max.0 <= 0.031 + 1e-12, "{max:?}");
    assert!(max.1 > 0.01 && max.1 <= 0.035 + 1e-12, "{max:?}");
}

#[test]
fn vor_radials_in_the_four_quadrants_and_at_the_station() {
    let decl = 2f64.to_radians();
    let v = Vor::new(Vec3::new(1000.0, 2000.0, 50.0), decl, 200.0 * NM).unwrap();
    let deg = |x: f64| x.to_radians();
    for (brg, course, tf) in [
        (45.0, 45.0, ToFrom::From),
        (135.0, 315.0, ToFrom::To),
        (225.0, 225.0, ToFrom::From),
        (315.0, 135.0, ToFrom::To),
        (0.0, 0.0, ToFrom::From),
        (90.0, 270.0, ToFrom::To),
    ] {
        let b: f64 = deg(brg);
        let p = Vec3::new(1000.0 + 20_000.0 * b.cos(), 2000.0 + 20_000.0 * b.sin(), 1500.0);
        let mag_course = (deg(course) - decl).rem_euclid(std::f64::consts::TAU);
        let rd = vor(&v, p, mag_course);
        assert!(rd.valid, "{brg}");
        let want = (b - decl).rem_euclid(std::f64::consts::TAU);
        assert!((rd.radial - want).abs() < 1e-12, "{brg}: {} vs {want}", rd.radial);
        assert!(((rd.bearing_to - rd.radial).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(rd.to_from, tf, "{brg}");
        assert!(rd.deviation.abs() < 1e-9, "{brg}: {}", rd.deviation);
    }
    // Right of the course: positive deviation, 5 dots at 10°.
    let p = Vec3::new(
        1000.0 + 20_000.0 * deg(5.0).cos(),
        2000.0 + 20_000.0 * deg(5.0).sin(),
        1500.0,
    );
    let rd = vor(&v, p, (0.0 - decl).rem_euclid(std::f64::consts::TAU));
    assert!(
        (rd.deviation - deg(5.0)).abs() < 1e-9 && (rd.dots - 2.5).abs() < 1e-7,
        "{}",
        rd.deviation
    );
    // Over the station: the cone of confusion (above 40°) drops the flag.
    assert!(!vor(&v, Vec3::new(1000.0, 2000.0, 1500.0), 0.0).valid);
    assert!(!vor(&v, Vec3::new(1500.0, 2000.0, 1500.0), 0.0).valid);
    assert!(vor(&v, Vec3::new(3000.0, 2000.0, 1500.0), 0.0).valid);
    // Abeam: TO/FROM off.
    let p = Vec3::new(1000.0, 2000.0 + 20_000.0, 1500.0);
    assert_eq!(
        vor(&v, p, (-decl).rem_euclid(std::f64::consts::TAU)).to_from,
        ToFrom::Off
    );
    // Beyond the radio horizon (about 4124 m·(√1450) = 157 km at 1450 m above the antenna).
    assert!(vor(&v, Vec3::new(1000.0 + 150_000.0, 2000.0, 1500.0), 0.0).valid);
    assert!(!vor(&v, Vec3::new(1000.0 + 165_000.0, 2000.0, 1500.0), 0.0).valid);
}

#[test]
fn dme_is_the_slant_range_within_its_coverage() {
    let d = Dme::new(Vec3::new(100.0, -200.0, 20.0), 50_000.0).unwrap();
    let p = Vec3::new(3100.0, 3800.0, 1220.0);
    let r = dme(&d, p);
    assert!((r.range - (3000f64.powi(2) + 4000f64.powi(2) + 1200f64.powi(2)).sqrt()).abs() < 1e-9);
    assert!(r.valid);
    assert!(!dme(&d, Vec3::new(60_100.0, -200.0, 3000.0)).valid);
}

#[test]
fn bad_stations_are_clear_errors() {
    let p = Vec3::new(0.0, 0.0, 0.0);
    let d3 = 3f64.to_radians();
    assert_eq!(
        Runway::new(Vec3::new(f64::NAN, 0.0, 0.0), 0.0, d3, 1000.0),
        Err(NavError::NotFinite("the threshold position"))
    );
    assert_eq!(Runway::new(p, 0.0, 0.0, 1000.0), Err(NavError::GlidePath));
    assert_eq!(
        Runway::new(p, 0.0, std::f64::consts::FRAC_PI_2, 1000.0),
        Err(NavError::GlidePath)
    );
    assert_eq!(Runway::new(p, -0.1, d3, 1000.0), Err(NavError::Heading));
    assert_eq!(Runway::new(p, 7.0, d3, 1000.0), Err(NavError::Heading));
    assert_eq!(
        Runway::new(p, f64::NAN, d3, 1000.0),
        Err(NavError::NotFinite("the heading"))
    );
    assert_eq!(
        Runway::new(p, 0.0, d3, 0.0),
        Err(NavError::NotPositive("the runway length"))
    );
    assert!(Runway::new(p, 0.0, d3, 1000.0)
        .unwrap()
        .with_antennas(Vec3::new(-500.0, 0.0, 0.0), p)
        .is_err());
    assert!(Vor::new(Vec3::new(0.0, f64::INFINITY, 0.0), 0.0, 1000.0).is_err());
    assert_eq!(Vor::new(p, 4.0, 1000.0), Err(NavError::Declination));
    assert!(Dme::new(p, -1.0).is_err());
    // A receiver fed a position that is not finite: flags down, zeros, never NaN.
    let r = Runway::new(p, 0.0, d3, 1000.0).unwrap();
    let i = ils(&r, Vec3::new(f64::NAN, 0.0, 100.0), &Bends::none());
    assert!(!i.loc_valid && !i.gs_valid && i.loc_dots == 0.0 && i.gs_dots == 0.0);
}

fn approach_lines(out: &str) -> Vec<(String, [f64; 2], [f64; 2])> {
    // "NAME: LOC capture t=.. s (dev D dot), ..., G/S capture t=.. s (dev D dot), ... max |loc| L dot, max |gs| G dot"
    out.lines()
        .filter(|l| l.contains("max |loc|"))
        .map(|l| {
            let name = l.split(':').next().unwrap().to_string();
            let num_after = |key: &str| -> f64 {
                let s = &l[l.find(key).unwrap_or_else(|| panic!("{key} in {l}")) + key.len()..];
                s.trim_start().split([' ', ',', ')']).next().unwrap().parse().unwrap()
            };
            let devs: Vec<f64> = l
                .match_indices("(dev ")
                .map(|(i, _)| l[i + 5..].split(' ').next().unwrap().parse().unwrap())
                .collect();
            (
                name,
                [num_after("max |loc|"), num_after("max |gs|")],
                [devs[0], devs[1]],
            )
        })
        .collect()
}

fn check_bands(out: &str, flights: usize) {
    let lines = approach_lines(out);
    assert_eq!(lines.len(), flights, "{out}");
    for (name, [loc, gs], [loc_cap, gs_cap]) in lines {
        println!("{name}: max |loc| {loc:.3} dot, max |gs| {gs:.3} dot; captured at {loc_cap:.2} / {gs_cap:.2} dot");
        let (bl, bg) = if name == "calm" { (0.1, 0.2) } else { (1.0, 1.0) };
        assert!(loc < bl && gs < bg, "{name}: {loc} {gs} dot, bands {bl} {bg}");
        // Captured at the documented criteria (1.5 and 0.4 dot; the status frames report the
        // mode within a second, so the deviation there has moved on a little). In turbulence
        // the receiver noise (σ 0.026 and 0.046 dot) is on what the flight computer saw, not
        // on the recorded (noise-free) deviation.
        let slack = if name == "turbulence" { 0.12 } else { 0.0 };
        assert!(
            (1.2..=1.5 + slack).contains(&loc_cap.abs()),
            "{name}: LOC capture at {loc_cap} dot"
        );
        assert!(
            (0.25..=0.4 + slack).contains(&gs_cap.abs()),
            "{name}: G/S capture at {gs_cap} dot"
        );
    }
    assert!(
        !out.contains("FC flag t=-1"),
        "the flight computer's DH flag reaches a status frame:\n{out}"
    );
}

#[test]
fn ils_approach_script_flies_the_bands_in_calm_air_crosswind_and_turbulence() {
    let dir = scratch_dir("nav_ils_internal");
    let s = workspace_root().join("scripts/ils_approach.rhai");
    let (ok, out, err) = run_dasmat(
        &dir,
        &["run", s.to_str().unwrap(), "--quiet", "--out", dir.to_str().unwrap()],
    );
    assert!(ok, "{err}\n{out}");
    check_bands(&out, 3);
    for f in [
        "ils_calm.csv",
        "ils_crosswind.csv",
        "ils_turbulence.csv",
        "ils_deviations.png",
        "ils_track.png",
        "ils_profile.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
}

#[test]
fn ils_approach_with_fc_sil_over_udp_flies_the_same_bands() {
    let s = workspace_root().join("scripts/ils_approach.rhai");
    // fc-sil stops at the end of its session: one process per flight.
    for case in ["calm", "crosswind", "turbulence"] {
        let (mut sil, addr) = dasmat_tests::hil::start_sil(&[]);
        let dir = scratch_dir(&format!("nav_ils_sil_{case}"));
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "run",
                s.to_str().unwrap(),
                "--quiet",
                "--out",
                dir.to_str().unwrap(),
                "--",
                &addr,
                case,
            ],
        );
        let _ = sil.kill();
        let _ = sil.wait();
        assert!(ok, "{err}\n{out}");
        check_bands(&out, 1);
        // The same logic in process and in fc-sil: the same flight, byte for byte.
        let internal = scratch_dir(&format!("nav_ils_internal_{case}"));
        let (ok, _, err) = run_dasmat(
            &internal,
            &[
                "run",
                s.to_str().unwrap(),
                "--quiet",
                "--out",
                internal.to_str().unwrap(),
                "--",
                "internal",
                case,
            ],
        );
        assert!(ok, "{err}");
        let f = format!("ils_{case}.csv");
        assert_eq!(
            std::fs::read(dir.join(&f)).unwrap(),
            std::fs::read(internal.join(&f)).unwrap(),
            "{case}"
        );
    }
}

#[test]
fn an_approach_without_an_ils_tuned_is_a_clear_error() {
    let dir = scratch_dir("nav_no_ils");
    let script = dir.join("no_ils.rhai");
    std::fs::write(
        &script,
        r#"let ac = aircraft("beaver"); ac.clear_nav();
let op = ac.trim(#{ tas: 45.0, altitude: 600.0 });
let sim = simulation(ac, op);
sim.link(#{ transport: "internal", commands: [#{ t: 1.0, kind: "approach" }] });
sim.run(5.0);"#,
    )
    .unwrap();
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
    assert!(!ok && err.contains("no ILS tuned"), "{err}");
    for (bad, want) in [
        (
            "ac.add_runway(#{ threshold: [0.0, 0.0], heading: deg(400.0) })",
            "between 0 and 360",
        ),
        (
            "ac.add_runway(#{ threshold: [0.0, 0.0], heading: 0.0, glide_path: 0.0 })",
            "glide-path angle",
        ),
        (
            "ac.add_runway(#{ threshold: [0.0, 0.0], heading: 0.0, glide_path: deg(90.0) })",
            "glide-path angle",
        ),
        (
            "ac.add_vor(#{ position: [0.0, 0.0], declination: deg(270.0) })",
            "declination",
        ),
    ] {
        std::fs::write(&script, format!("let ac = aircraft(\"beaver\"); {bad};")).unwrap();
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
        assert!(!ok && err.contains(want), "{bad}: {err}");
    }
}

#[test]
fn vor_nav_leg_captures_passes_the_station_and_tracks_outbound() {
    let dir = scratch_dir("nav_vor");
    let s = workspace_root().join("scripts/vor_nav.rhai");
    let (ok, out, err) = run_dasmat(
        &dir,
        &["run", s.to_str().unwrap(), "--quiet", "--out", dir.to_str().unwrap()],
    );
    assert!(ok, "{err}\n{out}");
    let line = out
        .lines()
        .find(|l| l.starts_with("vor_nav:"))
        .unwrap_or_else(|| panic!("{out}"));
    println!("{line}");
    assert!(
        line.contains(r#"["VOR armed", "VOR capture", "VOR track", "VOR station passage", "VOR track"]"#),
        "{line}"
    );
    let num = |key: &str| -> f64 {
        let s = &line[line.find(key).unwrap() + key.len()..];
        s.trim_start().split(' ').next().unwrap().parse().unwrap()
    };
    let (inb, outb) = (num("|dev| inbound"), num("dot, outbound"));
    assert!(inb < 1.0 && outb < 1.0, "{inb} {outb}");
    assert!(dir.join("vor_nav.png").exists());
}

/// The firmware flight computer in QEMU (the emulated UART on a pseudo-terminal) flies the
/// calm-air approach (the tightest bands): the same bands, and the same flight as the host's
/// logic, byte for byte (the same f32 code); its stack peak is printed for the closing note.
/// The crosswind and turbulence cases are flown by that same logic in process and over
/// `fc-sil` (above); each QEMU flight takes minutes (22,000 frames over the emulated UART), so
/// `DASMAT_QEMU_ALL_CASES=1` flies all three here.
#[test]
fn firmware_in_qemu_flies_the_ils_approach_within_the_bands() {
    use dasmat_tests::qemu::{firmware, firmware_available, pinned, Qemu, Serial};
    if !firmware_available(true) {
        return;
    }
    let s = workspace_root().join("scripts/ils_approach.rhai");
    let cases: &[&str] = if std::env::var_os("DASMAT_QEMU_ALL_CASES").is_some() {
        &["calm", "crosswind", "turbulence"]
    } else {
        &["calm"]
    };
    for &case in cases {
        let qemu = Qemu::boot(&firmware("flight_computer"), Serial::Pty, false);
        let dev = qemu.pty.clone().unwrap();
        let dir = scratch_dir(&format!("nav_ils_qemu_{case}"));
        let out = pinned(dasmat_tests::dasmat_bin())
            .current_dir(&dir)
            .args([
                "run",
                s.to_str().unwrap(),
                "--quiet",
                "--out",
                dir.to_str().unwrap(),
                "--",
                &dev,
                case,
            ])
            .output()
            .expect("run dasmat");
        let (status, text) = qemu.finish(std::time::Duration::from_secs(10));
        let (ok, out, err) = (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).to_string(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        );
        assert!(ok, "{case}: {err}\n{out}");
        check_bands(&out, 1);
        assert_eq!(status, Some(0), "the firmware ends cleanly on the shutdown command");
        let peak = text
            .lines()
            .find_map(|l| l.strip_prefix("flight_computer: stack peak "))
            .unwrap_or("?")
            .to_string();
        println!("firmware {case}: stack peak {peak}");
        let internal = scratch_dir(&format!("nav_ils_qemu_host_{case}"));
        let (ok, _, err) = run_dasmat(
            &internal,
            &[
                "run",
                s.to_str().unwrap(),
                "--quiet",
                "--out",
                internal.to_str().unwrap(),
                "--",
                "internal",
                case,
            ],
        );
        assert!(ok, "{err}");
        let f = format!("ils_{case}.csv");
        assert_eq!(
            std::fs::read(dir.join(&f)).unwrap(),
            std::fs::read(internal.join(&f)).unwrap(),
            "{case}"
        );
    }
}
