// The Beaver's cruise point: trim, linearization and the modes report (FDC's ACTRIM + ACLIN).
//
//   dasmat run scripts/cruise_trim_modes.rhai

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, gamma: 0.0, controls: #{ n: 1800.0 } });
print(`trimmed in ${trim.iterations} iterations, largest residual ${trim.residual}`);
print(trim);
trim.save("cruise_trim.json");

let lin = ac.linearize(trim, ["nz", "alpha", "Vc"]);
lin.save("cruise_linear.json");
lin.save_csv("matrices");
lin.print_modes();

// The modes as a table, for reports.
let modes = lin.modes();
let names = [];
let wn = [];
let zeta = [];
for m in modes {
    if m.kind != "neutral (heading/position)" {
        names.push(m.kind);
        wn.push(m.wn);
        zeta.push(m.zeta);
    }
}
write_json("cruise_modes.json", modes);
print(`${names.len()} modes besides the neutral ones: ${names}`);
