//! The example firmware builds for thumbv7em-none-eabihf, boots in qemu-system-arm
//! (mps2-an386), runs the Beaver f32 model on the emulated Cortex-M4F with the same bits as the
//! host's f32 model, and flies the simulated Beaver as the flight computer over the emulated
//! UART (a pseudo-terminal and TCP): calm air, constant wind, and injected faults with a board
//! reset.

use dasmat_core::aircraft::beaver::{beaver, fdc_cruise_trim, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
use dasmat_tests::hil::{
    assert_clean_link, assert_holds_and_captures, assert_replay_is_exact, link_stat as stat, run_hil_script,
    run_hil_script_with, start_sil,
};
use dasmat_tests::qemu::{
    cargo_build_firmware, firmware, firmware_available, firmware_for, free_port, Board, Qemu, Serial,
};
use dasmat_tests::{run_dasmat, scratch_dir, Csv};
use std::sync::Mutex;
use std::time::Duration;

/// One emulated flight at a time: the flights share one pinned core.
static FLIGHT: Mutex<()> = Mutex::new(());

fn parse_bits(text: &str, key: &str) -> Vec<f32> {
    let line = text
        .lines()
        .find(|l| l.starts_with(&format!("{key} ")))
        .unwrap_or_else(|| panic!("no `{key}` line in firmware output:\n{text}"));
    line.split_whitespace()
        .skip(1)
        .map(|h| f32::from_bits(u32::from_str_radix(h, 16).expect("hex")))
        .collect()
}

/// The firmware's `xdot` and `x1` lines equal the host's f32 results bit for bit; the
/// firmware's x1.
fn assert_same_bits(text: &str, xdot: &[f32], x1: &[f32]) -> Vec<f32> {
    let (fw_xdot, fw_x1) = (parse_bits(text, "xdot"), parse_bits(text, "x1"));
    assert_eq!((fw_xdot.len(), fw_x1.len()), (xdot.len(), x1.len()), "{text}");
    for (name, fw, host) in [("xdot", &fw_xdot, xdot), ("x1", &fw_x1, x1)] {
        for (i, (a, b)) in fw.iter().zip(host).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}[{i}]: firmware {a} host {b}");
        }
    }
    fw_x1
}

/// The benchmark line of `step_check`: (steps, SysTick ticks, the core clock in Hz).
fn rk4_bench(text: &str) -> (f64, f64, f64) {
    let w: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("rk4_bench "))
        .unwrap_or_else(|| panic!("no rk4_bench line in:\n{text}"))
        .split_whitespace()
        .collect();
    (w[2].parse().unwrap(), w[4].parse().unwrap(), w[6].parse().unwrap())
}

/// `step_check` on `board`: its f32 derivatives and RK4 step equal the host's bit for bit; its
/// stack peak and, with `-icount`, its instructions per RK4 step are printed and bounded.
fn step_check_on(board: Board) {
    let elf = firmware_for(board, "step_check");
    let (status, text) = Qemu::boot_on(board, &elf, Serial::Stdio, false).finish(Duration::from_secs(60));
    assert_eq!(status, Some(0), "firmware did not exit cleanly; it printed:\n{text}");
    assert!(text.contains("dasmat-firmware: ok"), "{text}");
    assert!(text.contains(&format!("({})", board.machine())), "{text}");
    // Under `-icount shift=0` a guest nanosecond is one instruction: a SysTick tick at the
    // core clock f is 1e9/f instructions (40 at 25 MHz).
    let (icount_status, icount_text) = Qemu::boot_on(board, &elf, Serial::Stdio, true).finish(Duration::from_secs(60));
    assert_eq!(icount_status, Some(0), "{icount_text}");
    let peak: u32 = text
        .lines()
        .find_map(|l| l.strip_prefix("stack peak "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no stack figure in {text}"));
    let (steps, ticks, clock) = rk4_bench(&text);
    let (isteps, iticks, _) = rk4_bench(&icount_text);
    let instructions = iticks * 1e9 / clock / isteps;
    println!(
        "firmware on {}: Beaver f32 RK4 step = {instructions:.0} guest instructions (QEMU -icount shift=0); {:.0} steps/s under QEMU (wall-clock proxy); step_check stack peak {peak} bytes",
        board.machine(),
        steps / (ticks / clock)
    );
    assert!((256..32_768).contains(&peak), "stack peak {peak} bytes");
    // The model runs in hardware f32: software f64 would cost 17–28 times as many instructions
    // (about 130 k for a 12-state linear model alone).
    assert!(
        (5_000.0..150_000.0).contains(&instructions),
        "{instructions} instructions per RK4 step"
    );

    // The same computation on the host, in f32.
    let ac = beaver::<f32>();
    let (x0, u0) = fdc_cruise_trim::<f32>();
    let mut f = |_t: f32, x: &[f32; NX]| ac.derivatives(x, &u0, &WindInput::CALM);
    let xdot = f(0.0, &x0).unwrap();
    let x1 = rk4_step(&mut f, 0.0, &x0, 0.01).unwrap();
    let fw_x1 = assert_same_bits(&text, &xdot, &x1);
    // And the step moved the aircraft: 0.01 s at 45 m/s is 0.45 m north.
    assert!((fw_x1[9] - 0.45).abs() < 1e-3, "xe after one step {}", fw_x1[9]);
}

/// The F-16's derivatives and RK4 step as the host computes them in f32 from the definition
/// file (`dasmat aircraft eval … --f32 --bits`), at the point of `step_check_f16`.
fn host_f16_bits() -> (Vec<f32>, Vec<f32>) {
    let dir = scratch_dir("firmware_f16_host");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "aircraft",
            "eval",
            "f16",
            "--f32",
            "--bits",
            "--rk4-step",
            "0.01",
            "--state",
            "V=172.4165",
            "--state",
            "alpha=0.0462",
            "--state",
            "theta=0.0462",
            "--state",
            "H=3052",
            "--control",
            "elevator=-0.0565",
            "--control",
            "aileron=0",
            "--control",
            "rudder=0",
            "--control",
            "throttle=0.139",
        ],
    );
    assert!(ok, "{err}");
    (parse_bits(&out, "xdot"), parse_bits(&out, "x1"))
}

#[test]
fn the_f16_compiled_from_its_definition_file_runs_in_qemu_bit_identical_to_the_host() {
    if !firmware_available(true) {
        return;
    }
    let elf = firmware_for(Board::Mps2An386, "step_check_f16");
    let (status, text) = Qemu::boot_on(Board::Mps2An386, &elf, Serial::Stdio, false).finish(Duration::from_secs(60));
    assert_eq!(status, Some(0), "firmware did not exit cleanly; it printed:\n{text}");
    assert!(text.contains("dasmat-firmware: f16 f32 model"), "{text}");
    let (icount_status, icount_text) =
        Qemu::boot_on(Board::Mps2An386, &elf, Serial::Stdio, true).finish(Duration::from_secs(60));
    assert_eq!(icount_status, Some(0), "{icount_text}");
    let (isteps, iticks, clock) = rk4_bench(&icount_text);
    let instructions = iticks * 1e9 / clock / isteps;
    let peak: u32 = text
        .lines()
        .find_map(|l| l.strip_prefix("stack peak "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no stack figure in {text}"));
    println!("firmware on mps2-an386: F-16 (from aircraft/f16.toml) f32 RK4 step = {instructions:.0} guest instructions; stack peak {peak} bytes");
    assert!((256..32_768).contains(&peak), "stack peak {peak} bytes");
    let (xdot, x1) = host_f16_bits();
    let fw_x1 = assert_same_bits(&text, &xdot, &x1);
    // The step moved it: 0.01 s at 172.4 m/s is 1.72 m north.
    assert!((fw_x1[9] - 1.724).abs() < 1e-2, "xe after one step {}", fw_x1[9]);
}

#[test]
fn firmware_runs_the_beaver_in_qemu_bit_identical_to_the_host() {
    if firmware_available(true) {
        step_check_on(Board::Mps2An386);
    }
}

#[test]
fn the_alternative_board_netduinoplus2_runs_it_too_and_flies() {
    if !firmware_available(true) {
        return;
    }
    step_check_on(Board::NetduinoPlus2);
    // The flight computer on the STM32F405's USART1 flies the same lockstep flight, bit for bit
    // the same trajectory as on the MPS2 (same portable code, same f32 arithmetic).
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let elf = firmware_for(Board::NetduinoPlus2, "flight_computer");
    let qemu = Qemu::boot_on(Board::NetduinoPlus2, &elf, Serial::Pty, false);
    let dev = qemu.pty.clone().unwrap();
    let dir = scratch_dir("firmware_hil_netduinoplus2");
    let (ok, out, err) = run_hil_script_with(&dir, &[], &[&dev, "0.5"], true);
    let (status, _) = qemu.finish(Duration::from_secs(10));
    assert!(ok, "{err}");
    assert_clean_link(&out);
    assert_eq!(status, Some(0));
    assert_holds_and_captures(&Csv::read(&dir.join("hil_udp.csv")));
}

#[test]
fn no_panic_path_is_reachable_from_the_firmware() {
    if !firmware_available(false) {
        return;
    }
    // With `prove-no-panic` the panic handler references an undefined symbol: the link of every
    // firmware binary (all of `src/bin/`, for both boards) succeeds only if the optimiser proved
    // every panic unreachable. `step_check` and `step_check_f16` cover the Beaver's and a
    // compiled (calc) aircraft's model and RK4 step; `flight_computer` the link decoder, the
    // session, the autopilot and the firmware's UART and boot code; `prove_core` every public
    // function of the core a flight computer can run, on inputs the optimiser cannot see: the
    // Beaver (derivatives, evaluate, observe, controls, the lagged engine), Euler, RK4,
    // FixedStep and Dormand–Prince (attempt, integrate), `Aircraft::trim` for every trim kind
    // and airspeed form, linearize (and its sub-models), modes (`modes::analyse`, eigenvalues,
    // eigenvectors), dense solve and product, Mat3, Vec3, Complex, both atmospheres, air data,
    // frames, every wind field, Dryden turbulence and gust tracks, random, every input signal
    // (basic, table, sum), every control block, COBS, CRC-32C, encode, parse, the decoder, the
    // autopilot and session, and the calc evaluator (`Program` validate, run, with_registers;
    // Op::Locate, Op::Table in 1, 2 and 3 dimensions, Op::Dot) through `ProgramAero` and
    // `ProgramPropulsion` in an `Aircraft`, the aerodynamic and propulsion libraries (polynomial
    // and table models, engine sets), mass properties, and the lagged Beaver's trim,
    // linearization and modes, and the error texts (all but `TrimError`'s, whose float
    // formatting is core's `flt2dec`, with panic paths of its own).
    for (dir, features) in [
        ("target/prove-no-panic", "prove-no-panic"),
        (
            "target/prove-no-panic-netduinoplus2",
            "prove-no-panic board-netduinoplus2",
        ),
    ] {
        let out = cargo_build_firmware(dir, &["--no-default-features", "--features", features]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{features}: a panic is reachable (or the build failed):\n{err}"
        );
    }
}

#[test]
fn prove_core_runs_every_core_call_to_the_end_on_the_board() {
    if !firmware_available(true) {
        return;
    }
    // The proof program is also a program: under QEMU it goes through every call once.
    let elf = firmware("prove_core");
    let (status, text) = Qemu::boot(&elf, Serial::Stdio, false).finish(Duration::from_secs(60));
    assert_eq!(status, Some(0), "prove_core did not exit cleanly; it printed:\n{text}");
    assert!(text.contains("prove_core: ok"), "{text}");
    // The calls did their work: the on-board f32 cruise trim is FDC's (δe −0.04252208 rad).
    let de: i32 = text
        .lines()
        .find_map(|l| l.strip_prefix("trim elevator "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no trim line in {text:?}"));
    assert!((de + 42_522).abs() <= 5, "on-board trim elevator {de} urad");
}

#[test]
fn firmware_flies_the_beaver_in_lockstep_over_the_emulated_uart() {
    if !firmware_available(true) {
        return;
    }
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let qemu = Qemu::boot(&firmware("flight_computer"), Serial::Pty, false);
    let dev = qemu.pty.clone().unwrap();
    let dir = scratch_dir("firmware_hil");
    // The user's script, pointed at the emulated UART: a device path selects the serial link.
    let (ok, out, err) = run_hil_script_with(&dir, &[], &[&dev, "0.5"], true);
    let (status, text) = qemu.finish(Duration::from_secs(10));
    assert!(ok, "{err}");
    println!("{}", out.lines().find(|l| l.starts_with("link:")).unwrap_or(""));
    assert!(
        out.contains("7000 sent, 7000 answered, 0 lost, 0 late, 0 corrupt"),
        "{out}"
    );
    assert_eq!(status, Some(0), "the firmware ends cleanly on the shutdown command");
    // RAM: the statics (tools/firmware.sh) plus the stack's high-water mark, which the
    // firmware reports through semihosting as it stops.
    let peak: u32 = text
        .lines()
        .find_map(|l| l.strip_prefix("flight_computer: stack peak "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no stack figure in {text:?}"));
    println!("firmware: flight_computer stack peak {peak} bytes");
    assert!((256..32_768).contains(&peak), "stack peak {peak} bytes");
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    assert_holds_and_captures(&csv);
    let k40 = csv.column("t").iter().position(|&t| t >= 40.0).unwrap();
    let ye = csv.column("ye")[k40];
    assert!(
        (ye + 26.5).abs() < 1.0,
        "calm air: only the trim sideslip's drift, ye {ye} m"
    );
    // The autopilot is the same f32 code on the Cortex-M4F as in the host's stand-in: the
    // emulated flight computer's trajectory equals the stand-in's bit for bit.
    let (mut sil, addr) = start_sil(&[]);
    let sil_dir = scratch_dir("firmware_hil_sil");
    let (ok, _, err) = run_hil_script(&sil_dir, &[&addr]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(sil_dir.join("hil_udp.csv")).unwrap(),
        std::fs::read(dir.join("hil_udp.csv")).unwrap()
    );
}

#[test]
fn firmware_flies_in_a_constant_wind_over_tcp_and_the_replay_is_exact() {
    if !firmware_available(true) {
        return;
    }
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let port = free_port();
    let qemu = Qemu::boot(&firmware("flight_computer"), Serial::Tcp(port), false);
    let dir = scratch_dir("firmware_hil_wind");
    // 8 m/s from the west: a crosswind on the initial northerly heading.
    let peer = format!("tcp:127.0.0.1:{port}");
    let (ok, out, err) = run_hil_script_with(&dir, &["--wind", "8@270"], &[&peer, "0.5"], true);
    let (status, _) = qemu.finish(Duration::from_secs(10));
    assert!(ok, "{err}");
    assert_clean_link(&out);
    assert_eq!(status, Some(0));
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    assert_holds_and_captures(&csv);
    // The wind is really there: holding a northerly heading, the aircraft drifts east with the
    // air mass at 8 m/s, 320 m by 40 s (less the 26 m its trim sideslip of -0.84° makes it
    // drift west in calm air too).
    let k40 = csv.column("t").iter().position(|&t| t >= 40.0).unwrap();
    let ye = csv.column("ye")[k40];
    assert!((ye - 320.0 + 26.5).abs() < 1.0, "ye {ye} m at 40 s");
    assert_replay_is_exact(&dir, "hil_udp");
}

#[test]
fn firmware_flight_with_injected_faults_and_a_board_reset_completes_with_them_counted() {
    if !firmware_available(true) {
        return;
    }
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let qemu = Qemu::boot(&firmware("flight_computer"), Serial::Pty, false);
    let dev = qemu.pty.clone().unwrap();
    let dir = scratch_dir("firmware_hil_faults");
    // The simulator drops every 1000th and corrupts every 500th sensor frame it sends; a few
    // seconds in, the board is reset (a new boot, so a new session id).
    let run = {
        let dir = dir.clone();
        std::thread::spawn(move || run_hil_script_with(&dir, &[], &[&dev, "0.2", "drop=1000", "corrupt=500"], true))
    };
    std::thread::sleep(Duration::from_secs(5));
    assert!(!run.is_finished(), "the run ended before the reset");
    qemu.reset();
    let (ok, out, err) = run.join().unwrap();
    let (status, _) = qemu.finish(Duration::from_secs(10));
    assert!(ok, "{err}");
    println!("{}", out.lines().find(|l| l.starts_with("link:")).unwrap_or(""));
    let injected = |what: &str| -> u64 {
        let part = out.split("injected: ").nth(1).unwrap_or("");
        let part = part.split(what).next().unwrap_or("");
        part.split_whitespace()
            .rev()
            .find_map(|w| w.parse().ok())
            .unwrap_or_else(|| panic!("{what} in {out}"))
    };
    // Every 1000th frame is dropped; of every 500th, those not dropped are corrupted.
    let (drops, corruptions) = (injected(" sensor frames dropped"), injected(" corrupted"));
    assert!(drops >= 6 && corruptions >= 6, "{out}");
    assert_eq!(stat(&out, "restarts"), 1, "{out}");
    // The reset board came back with a new session id (its boot counter survives a reset).
    let ids: Vec<&str> = out
        .split("flight computer sessions ")
        .nth(1)
        .and_then(|r| r.split(';').next())
        .map(|r| r.split(" → ").map(str::trim).collect())
        .unwrap_or_default();
    assert!(ids.len() == 2 && ids[0] != ids[1], "{out}");
    // Every dropped or corrupted sensor frame went unanswered (the firmware discards a frame
    // whose CRC fails), and so did the frames sent while the board was rebooting.
    assert!(stat(&out, "lost") >= drops + corruptions, "{out}");
    // The firmware counted the corrupted frames it saw since its reboot.
    let peer = out.split("the flight computer received").nth(1).unwrap_or("");
    let fc_corrupt: u64 = peer
        .split(',')
        .nth(1)
        .and_then(|p| p.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no flight-computer counters in {out}"));
    assert!(fc_corrupt >= 1, "{out}");
    assert_eq!(status, Some(0));
    // Resynchronised, the flight computer still captured the commanded altitude and heading.
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let (t, h, psi) = (csv.column("t"), csv.column("H"), csv.column("psi"));
    let last = t.len() - 1;
    assert!(t[last] > 139.0);
    assert!((h[last] - 1878.8).abs() < 3.0, "H {}", h[last]);
    assert!(
        (psi[last].to_degrees() - 30.0).abs() < 3.0,
        "psi {}",
        psi[last].to_degrees()
    );
}

#[test]
fn a_flight_computer_that_goes_away_mid_run_is_a_clear_error_not_a_hang() {
    if !firmware_available(true) {
        return;
    }
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let mut qemu = Qemu::boot(&firmware("flight_computer"), Serial::Pty, false);
    let dev = qemu.pty.clone().unwrap();
    let dir = scratch_dir("firmware_unplugged");
    let run = {
        let dir = dir.clone();
        std::thread::spawn(move || run_hil_script_with(&dir, &[], &[&dev, "0.5"], true))
    };
    std::thread::sleep(Duration::from_secs(3));
    assert!(!run.is_finished(), "the run ended before the plug was pulled");
    let pulled = std::time::Instant::now();
    qemu.kill();
    let (ok, _, err) = run.join().unwrap();
    assert!(!ok, "the run must fail");
    assert!(err.contains("unplugged") || err.contains("closed"), "{err}");
    assert!(
        pulled.elapsed() < Duration::from_secs(5),
        "it took {:?}",
        pulled.elapsed()
    );
    // Nothing is lost: the recording up to the failure replays with --partial (and without it
    // the replay says how).
    let hil = dir.join("hil_udp.hil");
    let csv = dir.join("partial.csv");
    let (ok, _, err) = run_dasmat(&dir, &["replay", hil.to_str().unwrap(), "-o", csv.to_str().unwrap()]);
    assert!(!ok && err.contains("--partial"), "{err}");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "replay",
            hil.to_str().unwrap(),
            "-o",
            csv.to_str().unwrap(),
            "--partial",
        ],
    );
    assert!(ok && out.contains("(partial recording)"), "{out}{err}");
    let t = Csv::read(&csv).column("t");
    assert!(t.len() > 10 && *t.last().unwrap() > 1.0, "{} rows", t.len());
}

#[test]
fn real_time_over_the_emulated_uart() {
    if !firmware_available(true) {
        return;
    }
    let _one = FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    let port = free_port();
    let qemu = Qemu::boot(&firmware("flight_computer"), Serial::Tcp(port), false);
    let dir = scratch_dir("firmware_realtime");
    std::fs::write(
        dir.join("rt.rhai"),
        r#"
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
sim.link(#{ transport: "tcp", peer: ARGS[0], period: 0.02, mode: "realtime", timeout: 0.2 });
let res = sim.run(5.0);
print(res.link_report());
"#,
    )
    .unwrap();
    let start = std::time::Instant::now();
    let out = dasmat_tests::qemu::pinned(dasmat_tests::dasmat_bin())
        .current_dir(&dir)
        .args(["run", "rt.rhai", "--quiet", "--", &format!("127.0.0.1:{port}")])
        .output()
        .unwrap();
    let wall = start.elapsed().as_secs_f64();
    let (ok, out, err) = dasmat_tests::outcome(&out);
    let (status, _) = qemu.finish(Duration::from_secs(10));
    assert!(ok, "{err}");
    println!("{out}");
    // 250 samples at 50 Hz (the flight computer's own rate) by the wall clock: at least 4.95 s.
    // Every sample is answered within its 20 ms or counted lost (its command held). How many
    // make it is a speed, not a property: the emulated flight computer's round trip is 2–3 ms
    // on a quiet machine and 10–20 ms (p50–p99) on a slow or loaded one, with the approach
    // coupler on board (`dasmat bench` reports it), and on a machine busy with other work most
    // can be late (12 of 250 answered in time seen with two builds beside it). So the test
    // asserts the schedule, the accounting and that the link answers; the figure is printed.
    assert!(wall >= 4.95, "{wall} s");
    let (sent, answered) = (stat(&out, "sent"), stat(&out, "answered"));
    assert!(
        sent == 250 && answered >= 1 && answered + stat(&out, "lost") == sent,
        "{out}"
    );
    assert!(out.contains("real time: send jitter p50"), "{out}");
    assert_eq!(status, Some(0));
}
