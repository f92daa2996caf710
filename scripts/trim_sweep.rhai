// The elevator-trim curve: trims over the airspeed range at 6000 ft, written as a table.
//
//   dasmat run scripts/trim_sweep.rhai

let ac = aircraft("beaver");
let v = [];
let de = [];
let alpha = [];
let pz = [];
let speed = 35.0;
while speed <= 55.0 {
    let t = ac.trim(#{ tas: speed, altitude: 1828.8, controls: #{ n: 1800.0 } });
    v.push(speed);
    de.push(t.get("deltae"));
    alpha.push(t.get("alpha"));
    pz.push(t.get("pz"));
    speed += 1.0;
}
write_csv("elevator_trim_curve.csv", #{ V: v, deltae: de, alpha: alpha, pz: pz });
print(`${v.len()} trims: deltae from ${to_deg(de[0])} deg at ${v[0]} m/s to ${to_deg(de[-1])} deg at ${v[-1]} m/s`);
