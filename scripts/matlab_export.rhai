// For a MATLAB (and FDC) user: the Beaver's cruise trim (FDC's cr4560 condition), a 30° banked
// turn, the cruise linear model with its modes (all states, and FDC's 8 states without
// psi, xe, ye, H), and a 3211 elevator response, all saved in one MATLAB MAT-file, with the
// plot in degrees.
//
//   dasmat run scripts/matlab_export.rhai
//   then in MATLAB:  load scripts/out/matlab_export/beaver.mat
//                    plot(step(:, 1), step(:, 3) * 180/pi)   % theta (deg); step_names lists the columns
//                    eig(cruise_lin_A)                       % the modes
//
// The cruise point is also saved alone at level 4 (MATLAB 4); FDC 1.3's own `.tri` layout comes
// from the command line: dasmat trim --tas-m-s 45 --set n=1800 --mat cr4560.tri

let ac = aircraft("beaver");
let cruise = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let turn = ac.trim(#{ tas: 45.0, altitude: 1828.8, bank: deg(30.0), controls: #{ n: 1800.0 } });
print(cruise);
print(`30 deg bank: turn rate ${to_deg(ac.output(turn, "psidot"))} deg/s`);

let lin = ac.linearize(cruise, ["nz", "alpha", "Vc"]);
let all = lin.modes();
let fdc = lin.modes("fdc8");
let wn = |modes, kind| { let w = 0.0; for m in modes { if m.kind == kind { w = m.wn; } } w };
print(`phugoid: wn ${wn.call(all, "phugoid")} rad/s (all states, H included), ${wn.call(fdc, "phugoid")} rad/s (FDC's 8 states)`);

let sim = simulation(ac, cruise);
sim.input("deltae", s3211(1.0, 0.7, deg(2.0)));     // unit: the 3211's time step, 0.7 s
sim.record(["deltae", "theta", "q", "alpha", "nz", "V", "H"], 0.02);
let res = sim.run(20.0);

save_mat("beaver.mat", #{ cruise: cruise, turn: turn, cruise_lin: lin, step: res });
save_mat("cr4560_point.mat", cruise, #{ level: 4 });
plot(res, #{
    file: "matlab_export.png",
    title: "Beaver 3211 elevator input (angles in degrees)",
    unit: "deg",
    panels: [["deltae"], ["theta", "alpha"], ["q"], ["nz"]],
});
