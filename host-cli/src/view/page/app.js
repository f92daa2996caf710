// dasmat view: the replay page's program. The data (every sample of every run, base64 of
// little-endian f64) and the libraries (three.js, uPlot, embedded at build time from npm) are
// in the two JSON script elements above; nothing is fetched.
//
// The page's state is `window.dasmatView`: the current time, what each instrument shows, and
// the geometry of the attitude indicator, so that a test (or a user's console) can read
// exactly what is drawn.
"use strict";

(function () {
  const view = {
    ready: false, error: null, t: 0, playing: false, speed: 1, run: 0,
    instruments: {}, scene: {}, webgl: false, drawn: {}, samples: 0,
  };
  window.dasmatView = view;
  main(view).catch(function (e) {
    view.error = String((e && e.stack) || e);
    const p = document.createElement("pre");
    p.textContent = "dasmat view: " + view.error;
    p.style.color = "#ff8080";
    document.body.prepend(p);
  });
})();

// ---------------------------------------------------------------------------------------------
// Data

function bytes(b64) {
  const bin = atob(b64);
  const u = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i);
  return u;
}
function f64(b64) { return new Float64Array(bytes(b64).buffer); }
function u32(b64) { return new Uint32Array(bytes(b64).buffer); }

function decodeRun(r) {
  const cols = {};
  r.names.forEach(function (n, i) { cols[n] = { unit: r.units[i] || "", v: f64(r.data[i]) }; });
  const plots = {};
  for (const k in r.draw.plots) plots[k] = u32(r.draw.plots[k]);
  return {
    label: r.label, source: r.source, info: r.info, n: r.n, t: f64(r.t), names: r.names, cols: cols,
    draw: { trajectory: u32(r.draw.trajectory), plots: plots },
  };
}

// The sample span holding time t: index k and fraction f, value = v[k] + f (v[k+1] - v[k]).
function locate(t, ts) {
  const n = ts.length;
  if (n === 1 || t <= ts[0]) return { k: 0, f: 0 };
  if (t >= ts[n - 1]) return { k: n - 1, f: 0 };
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid; else hi = mid;
  }
  const span = ts[hi] - ts[lo];
  return { k: lo, f: span > 0 ? (t - ts[lo]) / span : 0 };
}
function at(run, name, loc) {
  const c = run.cols[name];
  if (!c) return null;
  const v = c.v, k = loc.k;
  if (loc.f === 0 || k + 1 >= v.length) return v[k];
  return v[k] + loc.f * (v[k + 1] - v[k]);
}
function isAngle(unit) { return unit === "rad" || unit === "rad/s" || unit === "rad/s^2" || unit === "rad/s²"; }
function shownUnit(unit) { return unit.replace(/^rad/, "deg"); }
function shown(unit, v) { return isAngle(unit) ? (v * 180) / Math.PI : v; }

// ---------------------------------------------------------------------------------------------
// Libraries

async function loadLibraries(libs) {
  // uPlot is a classic script: evaluated in the global scope, it defines `uPlot`.
  (0, eval)(libs.uplot + "\n;window.uPlot = uPlot;");
  // three.js is two ES modules: the core, then the module that imports it by relative name.
  let THREE = null;
  try {
    const core = URL.createObjectURL(new Blob([libs.three_core], { type: "text/javascript" }));
    const text = libs.three_module.split('"./three.core.min.js"').join(JSON.stringify(core))
      .split("'./three.core.min.js'").join(JSON.stringify(core));
    const mod = URL.createObjectURL(new Blob([text], { type: "text/javascript" }));
    THREE = await import(mod);
  } catch (e) {
    console.error("three.js did not load", e);
  }
  return THREE;
}

// ---------------------------------------------------------------------------------------------
// Main

async function main(view) {
  const t0 = performance.now();
  const libs = JSON.parse(document.getElementById("dasmat-libs").textContent);
  const data = JSON.parse(document.getElementById("dasmat-data").textContent);
  const THREE = await loadLibraries(libs);
  const runs = data.runs.map(decodeRun);
  view.runs = runs.map(function (r) { return { label: r.label, source: r.source, samples: r.n, info: r.info }; });
  view.signals = data.signals;
  document.getElementById("title").textContent = data.title;
  document.getElementById("footer").textContent =
    data.generator + " · libraries: " + data.libraries.join(", ") +
    " · every sample kept; lines drawn through min–max decimation (" + data.buckets + " spans)";

  const pfd = makePfd(document.getElementById("pfd"));
  view.adi = pfd.geometry;
  const scene = makeScene(THREE, document.getElementById("scene"), runs, data.runway, view);
  const plots = makePlots(document.getElementById("plots"), data.signals);
  const slider = document.getElementById("slider");
  const timeLabel = document.getElementById("time");
  const playButton = document.getElementById("play");
  let run = runs[0];

  function pick(i) {
    if (!(i >= 0 && i < runs.length)) throw new Error("no run " + i + " (the page holds " + runs.length + ")");
    view.run = i;
    run = runs[i];
    view.samples = run.n;
    document.getElementById("source").textContent = run.source + " · " + run.n + " samples";
    slider.min = run.t[0];
    slider.max = run.t[run.n - 1];
    plots.show(run);
    scene.pickRun(i);
    view.drawn = { trajectory: run.draw.trajectory.length, plots: plots.drawn() };
    document.getElementById("run-pick").value = String(i);
    document.querySelectorAll("#batch-table tr[data-run]").forEach(function (tr) {
      tr.classList.toggle("picked", tr.dataset.run === String(i));
    });
    setTime(Math.min(Math.max(view.t, run.t[0]), run.t[run.n - 1]));
  }

  function setTime(t) {
    t = Math.min(Math.max(Number(t), run.t[0]), run.t[run.n - 1]);
    view.t = t;
    const loc = locate(t, run.t);
    const s = function (n) { return at(run, n, loc); };
    let vs = s("Hdot");
    if (vs === null && run.cols.H && run.n > 1) {
      const k = Math.min(loc.k, run.n - 2);
      vs = (run.cols.H.v[k + 1] - run.cols.H.v[k]) / (run.t[k + 1] - run.t[k]);
    }
    const cas = s("Vc");
    const dots = ils(s);
    const state = {
      time: t,
      theta: s("theta"), phi: s("phi"), psi: s("psi"),
      airspeed: cas !== null ? cas : s("V"), airspeedKind: cas !== null ? "CAS" : "TAS",
      altitude: s("H"), verticalSpeed: vs, loc: dots.loc, gs: dots.gs, ilsSource: dots.source,
    };
    view.instruments = pfd.draw(state);
    view.scene = scene.update(run, loc, s);
    plots.cursor(t);
    slider.value = t;
    timeLabel.textContent = "t = " + t.toFixed(2) + " s of " + run.t[run.n - 1].toFixed(1) + " s";
    return view.instruments;
  }

  // Play: the time advances with the wall clock times the speed.
  let last = null;
  function frame(now) {
    if (!view.playing) { last = null; return; }
    if (last !== null) {
      const t = view.t + ((now - last) / 1000) * view.speed;
      setTime(t);
      if (t >= run.t[run.n - 1]) { pause(); return; }
    }
    last = now;
    requestAnimationFrame(frame);
  }
  function play() {
    if (view.t >= run.t[run.n - 1]) setTime(run.t[0]);
    view.playing = true;
    playButton.innerHTML = "&#10074;&#10074; pause";
    requestAnimationFrame(frame);
  }
  function pause() {
    view.playing = false;
    playButton.innerHTML = "&#9654; play";
  }
  function setSpeed(x) {
    view.speed = Number(x);
    document.getElementById("speed").value = String(x);
  }

  playButton.addEventListener("click", function () { if (view.playing) pause(); else play(); });
  document.getElementById("speed").addEventListener("change", function (e) { setSpeed(e.target.value); });
  slider.addEventListener("input", function () { setTime(slider.value); });
  document.addEventListener("keydown", function (e) {
    if (e.key === " " && e.target === document.body) { e.preventDefault(); if (view.playing) pause(); else play(); }
  });
  plots.onPick(setTime);
  document.querySelectorAll("input[name=camera]").forEach(function (r) {
    r.addEventListener("change", function () { scene.camera(r.value); setTime(view.t); });
  });

  // A batch: the runs in a picker and a table (parameters and metrics from the batch table).
  if (runs.length > 1) {
    const sel = document.getElementById("run-pick");
    runs.forEach(function (r, i) {
      const o = document.createElement("option");
      o.value = String(i);
      o.textContent = r.label;
      sel.appendChild(o);
    });
    sel.addEventListener("change", function () { pick(Number(sel.value)); });
    document.getElementById("run-pick-box").hidden = false;
    const table = document.getElementById("batch-table");
    const keys = runs[0].info.map(function (kv) { return kv[0]; });
    const head = document.createElement("tr");
    ["run"].concat(keys).forEach(function (k) { const th = document.createElement("th"); th.textContent = k; head.appendChild(th); });
    table.appendChild(head);
    runs.forEach(function (r, i) {
      const tr = document.createElement("tr");
      tr.dataset.run = String(i);
      [r.label].concat(r.info.map(function (kv) { return kv[1]; })).forEach(function (v) {
        const td = document.createElement("td");
        const x = Number(v);
        td.textContent = v !== "" && isFinite(x) && String(v).length > 8 ? x.toPrecision(6) : v;
        tr.appendChild(td);
      });
      tr.addEventListener("click", function () { pick(i); });
      table.appendChild(tr);
    });
    document.getElementById("batch").hidden = false;
  }

  view.setTime = setTime;
  view.play = play;
  view.pause = pause;
  view.setSpeed = setSpeed;
  view.pick = pick;
  view.camera = function (mode) {
    document.querySelector("input[name=camera][value=" + mode + "]").checked = true;
    scene.camera(mode);
    setTime(view.t);
  };
  pick(0);
  setTime(run.t[0]);
  view.loadMs = performance.now() - t0;
  view.ready = true;
}

// ILS deviations in dots: the data's own (`loc_dev_dots`, `gs_dev_dots`), else from the
// angular deviations (rad) with the usual full scales: localizer 2 dots = 2.5°, glideslope
// 2 dots = 0.7°.
function ils(s) {
  const ld = s("loc_dev_dots"), gd = s("gs_dev_dots");
  if (ld !== null || gd !== null) return { loc: ld, gs: gd, source: "dots" };
  const l = s("loc_dev"), g = s("gs_dev");
  if (l === null && g === null) return { loc: null, gs: null, source: null };
  const deg = 180 / Math.PI;
  return { loc: l === null ? null : (l * deg) / 1.25, gs: g === null ? null : (g * deg) / 0.35, source: "rad" };
}

// ---------------------------------------------------------------------------------------------
// Primary flight display (2-D canvas): attitude, airspeed, altitude, vertical speed, heading,
// ILS deviations.

const SKY = "#2f7fd0", GROUND = "#8a5a2b";

function makePfd(canvas) {
  const W = 560, H = 420;
  const dpr = window.devicePixelRatio || 1;
  canvas.width = W * dpr;
  canvas.height = H * dpr;
  const g = canvas.getContext("2d");
  // The attitude indicator: centre, radius, pixels per degree of pitch (CSS pixels).
  const adi = { cx: 280, cy: 185, r: 130, pxPerDeg: 6, skyColor: SKY, groundColor: GROUND };
  let drawnOffset = 0; // the horizon's offset from the centre as last drawn (px, + down)

  function text(s, x, y, align, color, size) {
    g.fillStyle = color || "#fff";
    g.font = (size || 13) + "px sans-serif";
    g.textAlign = align || "center";
    g.textBaseline = "middle";
    g.fillText(s, x, y);
  }

  function attitude(pitchDeg, rollDeg) {
    const { cx, cy, r, pxPerDeg } = adi;
    g.save();
    g.beginPath();
    g.arc(cx, cy, r, 0, 2 * Math.PI);
    g.clip();
    g.translate(cx, cy);
    g.rotate((-rollDeg * Math.PI) / 180);
    const off = pitchDeg * pxPerDeg; // the horizon moves down when the nose is up
    g.fillStyle = SKY;
    g.fillRect(-3 * r, -6 * r + off, 6 * r, 6 * r);
    g.fillStyle = GROUND;
    g.fillRect(-3 * r, off, 6 * r, 6 * r);
    g.strokeStyle = "#fff";
    g.lineWidth = 2;
    g.beginPath(); g.moveTo(-3 * r, off); g.lineTo(3 * r, off); g.stroke();
    // Pitch ladder every 5°, labelled every 10°.
    g.lineWidth = 1.5;
    for (let p = -90; p <= 90; p += 5) {
      if (p === 0) continue;
      const y = off - p * pxPerDeg;
      if (Math.abs(y) > r) continue;
      const half = p % 10 === 0 ? 40 : 20;
      g.beginPath(); g.moveTo(-half, y); g.lineTo(half, y); g.stroke();
      if (p % 10 === 0) { text(String(Math.abs(p)), -half - 12, y, "center", "#fff", 11); text(String(Math.abs(p)), half + 12, y, "center", "#fff", 11); }
    }
    g.restore();
    drawnOffset = off;
    // Roll scale and pointer.
    g.save();
    g.translate(cx, cy);
    g.strokeStyle = "#fff";
    g.lineWidth = 2;
    g.beginPath(); g.arc(0, 0, r - 4, (-150 * Math.PI) / 180, (-30 * Math.PI) / 180); g.stroke();
    [-60, -45, -30, -20, -10, 0, 10, 20, 30, 45, 60].forEach(function (a) {
      const q = ((a - 90) * Math.PI) / 180;
      const l = a % 30 === 0 ? 14 : 8;
      g.beginPath();
      g.moveTo((r - 4) * Math.cos(q), (r - 4) * Math.sin(q));
      g.lineTo((r - 4 - l) * Math.cos(q), (r - 4 - l) * Math.sin(q));
      g.stroke();
    });
    g.rotate((-rollDeg * Math.PI) / 180);
    g.fillStyle = "#ffd400";
    g.beginPath(); g.moveTo(0, -r + 6); g.lineTo(-7, -r + 18); g.lineTo(7, -r + 18); g.closePath(); g.fill();
    g.restore();
    // The aircraft symbol (fixed).
    g.fillStyle = "#ffd400";
    g.strokeStyle = "#000";
    g.lineWidth = 1;
    [[-95, -40], [40, 95]].forEach(function (w) { g.fillRect(cx + w[0], cy - 3, w[1] - w[0], 6); g.strokeRect(cx + w[0], cy - 3, w[1] - w[0], 6); });
    g.fillRect(cx - 4, cy - 4, 8, 8);
  }

  function tape(x, w, value, pxPerUnit, tick, label, digits, title, unit) {
    const top = 55, bottom = 315, mid = (top + bottom) / 2;
    g.fillStyle = "rgba(60,60,70,0.9)";
    g.fillRect(x, top, w, bottom - top);
    g.save();
    g.beginPath(); g.rect(x, top, w, bottom - top); g.clip();
    g.strokeStyle = "#fff";
    g.lineWidth = 1;
    const span = (bottom - top) / 2 / pxPerUnit;
    const first = Math.ceil((value - span) / tick) * tick;
    for (let v = first; v <= value + span; v += tick) {
      const y = mid - (v - value) * pxPerUnit;
      const major = Math.abs(v / label - Math.round(v / label)) < 1e-6;
      g.beginPath(); g.moveTo(x + w - (major ? 14 : 7), y); g.lineTo(x + w, y); g.stroke();
      if (major) text(v.toFixed(0), x + w - 18, y, "right", "#fff", 12);
    }
    g.restore();
    g.fillStyle = "#000";
    g.fillRect(x - 2, mid - 13, w + 4, 26);
    g.strokeStyle = "#fff";
    g.strokeRect(x - 2, mid - 13, w + 4, 26);
    text(value.toFixed(digits), x + w / 2, mid, "center", "#fff", 15);
    text(title, x + w / 2, top - 20, "center", "#9fd3ff", 12);
    text(unit, x + w / 2, bottom + 12, "center", "#9fd3ff", 11);
  }

  function heading(deg) {
    const x0 = 150, x1 = 410, y = 370, mid = (x0 + x1) / 2, k = 4;
    g.fillStyle = "rgba(60,60,70,0.9)";
    g.fillRect(x0, y - 16, x1 - x0, 34);
    g.save();
    g.beginPath(); g.rect(x0, y - 16, x1 - x0, 34); g.clip();
    g.strokeStyle = "#fff";
    const first = Math.ceil((deg - 35) / 5) * 5;
    for (let d = first; d <= deg + 35; d += 5) {
      const x = mid + (d - deg) * k;
      g.beginPath(); g.moveTo(x, y - 16); g.lineTo(x, y - (d % 10 === 0 ? 6 : 10)); g.stroke();
      if (d % 10 === 0) text(String(((d % 360) + 360) % 360).padStart(3, "0"), x, y + 6, "center", "#fff", 11);
    }
    g.restore();
    g.fillStyle = "#000";
    g.fillRect(mid - 24, y - 40, 48, 22);
    g.strokeStyle = "#fff";
    g.strokeRect(mid - 24, y - 40, 48, 22);
    text(deg.toFixed(0).padStart(3, "0") + "°", mid, y - 29, "center", "#fff", 14);
  }

  function verticalSpeed(vs) {
    const x = 530, mid = 185, k = 12, lim = 10;
    g.fillStyle = "rgba(60,60,70,0.9)";
    g.fillRect(x, mid - lim * k, 22, 2 * lim * k);
    g.strokeStyle = "#fff";
    for (let v = -lim; v <= lim; v += 2) { const y = mid - v * k; g.beginPath(); g.moveTo(x, y); g.lineTo(x + 5, y); g.stroke(); }
    const c = Math.max(-lim, Math.min(lim, vs));
    g.strokeStyle = "#5cff7a";
    g.lineWidth = 3;
    g.beginPath(); g.moveTo(x + 2, mid); g.lineTo(x + 20, mid - c * k); g.stroke();
    g.lineWidth = 1;
    text("VS", x + 11, mid - lim * k - 20, "center", "#9fd3ff", 12);
    text(vs.toFixed(1), x + 11, mid + lim * k + 12, "center", "#fff", 12);
    text("m/s", x + 11, mid + lim * k + 26, "center", "#9fd3ff", 10);
  }

  function deviation(dots, horizontal, label) {
    const { cx, cy, r } = adi;
    const sp = 24;
    const bx = horizontal ? cx : cx + r + 14, by = horizontal ? cy + r + 12 : cy;
    g.strokeStyle = "#fff";
    g.lineWidth = 1.5;
    for (let d = -2; d <= 2; d++) {
      if (d === 0) continue;
      g.beginPath();
      g.arc(bx + (horizontal ? d * sp : 0), by + (horizontal ? 0 : d * sp), 3.5, 0, 2 * Math.PI);
      g.stroke();
    }
    const c = Math.max(-2.4, Math.min(2.4, dots));
    // Localizer: the diamond shows where the centre line is (aircraft right of it: diamond
    // left). Glideslope: where the glide path is (aircraft above: diamond below).
    const px = horizontal ? bx - c * sp : bx, py = horizontal ? by : by + c * sp;
    g.fillStyle = "#ff4fd8";
    g.beginPath(); g.moveTo(px, py - 7); g.lineTo(px + 6, py); g.lineTo(px, py + 7); g.lineTo(px - 6, py); g.closePath(); g.fill();
    text(label, horizontal ? bx - 2.7 * sp : bx, horizontal ? by : by - 2.8 * sp, "center", "#ff9fea", 11);
  }

  function draw(s) {
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#111";
    g.fillRect(0, 0, W, H);
    const deg = 180 / Math.PI;
    const pitch = s.theta === null ? 0 : s.theta * deg;
    const roll = s.phi === null ? 0 : s.phi * deg;
    const hdg = s.psi === null ? 0 : (((s.psi * deg) % 360) + 360) % 360;
    attitude(pitch, roll);
    const shownValues = {
      time: s.time,
      // What the attitude indicator draws: its horizon offset in pixels / pixels per degree.
      pitch_deg: drawnOffset / adi.pxPerDeg,
      horizon_offset_px: drawnOffset,
      roll_deg: roll,
      heading_deg: hdg,
      airspeed_m_s: s.airspeed, airspeed_kind: s.airspeedKind,
      altitude_m: s.altitude,
      vertical_speed_m_s: s.verticalSpeed,
      loc_dots: s.loc, gs_dots: s.gs, ils_source: s.ilsSource,
      missing: ["theta", "phi", "psi", "airspeed", "altitude"].filter(function (k) { return s[k] === null; }),
    };
    if (s.airspeed !== null) tape(40, 70, s.airspeed, 8, 1, 5, 1, s.airspeedKind, "m/s  " + (s.airspeed / 0.514444).toFixed(0) + " kt");
    else text("no airspeed", 75, 185, "center", "#f0c36d", 12);
    if (s.altitude !== null) tape(445, 75, s.altitude, 1.2, 10, 50, 0, "ALT", "m  " + (s.altitude / 0.3048).toFixed(0) + " ft");
    else text("no altitude", 482, 185, "center", "#f0c36d", 12);
    if (s.verticalSpeed !== null) verticalSpeed(s.verticalSpeed);
    heading(hdg);
    if (s.loc !== null) deviation(s.loc, true, "LOC");
    if (s.gs !== null) deviation(s.gs, false, "GS");
    text("t " + s.time.toFixed(2) + " s", 10, 14, "left", "#8a96a3", 12);
    return shownValues;
  }

  return { draw: draw, geometry: adi };
}

// ---------------------------------------------------------------------------------------------
// 3-D view (three.js). Earth frame (xe north, ye east, H up, m) to the scene's (x east, y up,
// z south): (ye, H, −xe). Attitude: yaw ψ about up, pitch θ about the right wing, roll φ about
// the nose (Euler order YXZ with (θ, −ψ, −φ)).

function makeScene(THREE, canvas, runs, runway, view) {
  const none = { pickRun: function () {}, update: function () { return {}; }, camera: function () {} };
  const note = document.getElementById("scene-note");
  if (!THREE) { note.hidden = false; note.textContent = "The 3-D view could not load three.js."; return none; }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true, logarithmicDepthBuffer: true });
  } catch (e) {
    note.hidden = false;
    note.textContent = "The 3-D view needs WebGL, which this browser does not offer; the instruments and plots work without it.";
    return none;
  }
  view.webgl = true;
  const toScene = function (xe, ye, h) { return new THREE.Vector3(ye, h, -xe); };
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x9cc7ee);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x445533, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(300, 1000, 200);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(55, 1, 0.5, 5e6);

  // Bounds of every trajectory.
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  runs.forEach(function (r) {
    const xe = r.cols.xe, ye = r.cols.ye, H = r.cols.H;
    r.draw.trajectory.forEach(function (k) {
      const p = [xe ? xe.v[k] : 0, ye ? ye.v[k] : 0, H ? H.v[k] : 0];
      for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); }
    });
  });
  const groundH = runway ? runway.threshold[2] : 0;
  if (runway) {
    [runway.threshold, runway.localizer].forEach(function (p) {
      for (let i = 0; i < 2; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); }
    });
  }
  const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - groundH, 200);
  const centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2];

  // Ground with a grid of round spacing.
  const size = extent * 3 + 20000;
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(size, size), new THREE.MeshLambertMaterial({ color: 0x5f8f4a }));
  ground.rotation.x = -Math.PI / 2;
  ground.position.copy(toScene(centre[0], centre[1], groundH - 0.5));
  scene.add(ground);
  const step = Math.pow(10, Math.floor(Math.log10(size / 40)));
  const grid = new THREE.GridHelper(size, Math.round(size / step), 0x3d5e30, 0x4f7a3e);
  grid.position.copy(toScene(centre[0], centre[1], groundH - 0.3));
  scene.add(grid);

  // The runway: threshold to the localizer's end, with its centre line.
  if (runway) {
    const rw = new THREE.Group();
    const strip = new THREE.Mesh(new THREE.PlaneGeometry(runway.width, runway.length), new THREE.MeshLambertMaterial({ color: 0x3b3b3f }));
    strip.rotation.x = -Math.PI / 2;
    strip.position.set(0, 0.05, -runway.length / 2);
    rw.add(strip);
    for (let d = 30; d < runway.length - 30; d += 60) {
      const dash = new THREE.Mesh(new THREE.PlaneGeometry(0.9, 30), new THREE.MeshBasicMaterial({ color: 0xffffff }));
      dash.rotation.x = -Math.PI / 2;
      dash.position.set(0, 0.1, -d - 15);
      rw.add(dash);
    }
    for (let i = -7; i <= 7; i++) {
      if (i === 0) continue;
      const bar = new THREE.Mesh(new THREE.PlaneGeometry(1.8, 30), new THREE.MeshBasicMaterial({ color: 0xffffff }));
      bar.rotation.x = -Math.PI / 2;
      bar.position.set(i * 2.8, 0.1, -20);
      rw.add(bar);
    }
    rw.position.copy(toScene(runway.threshold[0], runway.threshold[1], groundH));
    rw.rotation.y = -runway.heading;
    scene.add(rw);
  }

  // Trajectories: every run thin, the picked one bright.
  const lines = runs.map(function (r) {
    const pts = [];
    r.draw.trajectory.forEach(function (k) {
      pts.push(toScene(r.cols.xe ? r.cols.xe.v[k] : 0, r.cols.ye ? r.cols.ye.v[k] : 0, r.cols.H ? r.cols.H.v[k] : 0));
    });
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x777777, transparent: true, opacity: 0.6 }));
    scene.add(line);
    return line;
  });

  // The aircraft: a schematic high-wing monoplane (about the Beaver's size: 14.6 m span),
  // nose along −z, right wing +x, up +y, with hinged control surfaces.
  const body = new THREE.Group();
  const white = new THREE.MeshLambertMaterial({ color: 0xf4f1e8 });
  const red = new THREE.MeshLambertMaterial({ color: 0xd23a2a });
  const surf = new THREE.MeshLambertMaterial({ color: 0xf2b01e });
  function box(w, h, d, mat, x, y, z) { const m = new THREE.Mesh(new THREE.BoxGeometry(w, h, d), mat); m.position.set(x, y, z); return m; }
  body.add(box(1.3, 1.5, 7.5, white, 0, 0, 0.6));
  body.add(box(1.5, 1.4, 0.4, red, 0, 0, -3.3));
  body.add(box(14.6, 0.22, 1.6, white, 0, 0.8, -0.9));
  body.add(box(5.0, 0.15, 0.9, white, 0, 0.2, 4.6));
  body.add(box(0.15, 1.8, 1.1, red, 0, 1.1, 4.7));
  // A hinged surface: a pivot at the hinge line, the surface behind it.
  function hinged(w, h, d, x, y, z) {
    const pivot = new THREE.Group();
    pivot.position.set(x, y, z);
    pivot.add(box(w, h, d, surf, 0, 0, d / 2));
    body.add(pivot);
    return pivot;
  }
  const aileronL = hinged(3.2, 0.12, 0.45, -5.3, 0.8, -0.1);
  const aileronR = hinged(3.2, 0.12, 0.45, 5.3, 0.8, -0.1);
  const flapL = hinged(3.0, 0.12, 0.45, -2.2, 0.8, -0.1);
  const flapR = hinged(3.0, 0.12, 0.45, 2.2, 0.8, -0.1);
  const elevator = hinged(5.0, 0.1, 0.5, 0, 0.2, 5.05);
  const rudder = hinged(0.1, 1.8, 0.55, 0, 1.1, 5.25);
  const aircraft = new THREE.Group();
  aircraft.add(body);
  body.rotation.order = "YXZ";
  scene.add(aircraft);

  let mode = "chase";
  let picked = 0;
  function resize() {
    const w = canvas.clientWidth || 640, h = canvas.clientHeight || 420;
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  resize();
  window.addEventListener("resize", function () { resize(); view.setTime && view.setTime(view.t); });

  function update(run, loc, s) {
    const xe = s("xe") || 0, ye = s("ye") || 0, h = s("H");
    const alt = h === null ? groundH + 100 : h;
    const theta = s("theta") || 0, phi = s("phi") || 0, psi = s("psi") || 0;
    const p = toScene(xe, ye, alt);
    aircraft.position.copy(p);
    body.rotation.set(theta, -psi, -phi, "YXZ");
    // Surfaces (rad): elevator and flaps trailing edge down positive; ailerons antisymmetric
    // (left trailing edge down for positive δa); rudder trailing edge left positive.
    const de = s("deltae") || 0, da = s("deltaa") || 0, dr = s("deltar") || 0, df = s("deltaf") || 0;
    elevator.rotation.x = -de;
    aileronL.rotation.x = -da;
    aileronR.rotation.x = da;
    flapL.rotation.x = flapR.rotation.x = -df;
    rudder.rotation.y = -dr;
    const scale = mode === "overview" ? Math.max(1, extent / 250) : 1;
    aircraft.scale.setScalar(scale);
    if (mode === "chase") {
      // Behind along the heading: the nose points to (sin ψ, 0, −cos ψ) in the scene.
      const back = new THREE.Vector3(-Math.sin(psi), 0, Math.cos(psi));
      camera.position.copy(p).addScaledVector(back, 38).add(new THREE.Vector3(0, 9, 0));
      camera.lookAt(p);
    } else {
      const c = toScene(centre[0], centre[1], (lo[2] + hi[2]) / 2);
      camera.position.copy(c).add(new THREE.Vector3(extent * 0.6, extent * 0.7 + 200, extent * 0.9));
      camera.lookAt(c);
    }
    renderer.render(scene, camera);
    return {
      position_m: [xe, ye, alt], euler_rad: [psi, theta, phi], camera: mode,
      surfaces_rad: { deltae: de, deltaa: da, deltar: dr, deltaf: df },
    };
  }
  function pickRun(i) {
    lines.forEach(function (l, j) {
      l.material.color.setHex(j === i ? 0xff7a00 : 0x777777);
      l.material.opacity = j === i ? 1 : 0.5;
    });
    picked = i;
    return picked;
  }
  return { pickRun: pickRun, update: update, camera: function (m) { mode = m; } };
}

// ---------------------------------------------------------------------------------------------
// Plots (uPlot): one per chosen signal, angles in degrees, drawn through the decimated
// samples, with the current time as a line.

// The y range of a plot: the data's, padded; a constant (or nearly constant) signal gets a
// small span around its value instead of a zero or round-off one.
function yRange(u, min, max) {
  if (!isFinite(min) || !isFinite(max)) return [0, 1];
  const mag = Math.max(Math.abs(min), Math.abs(max));
  const span = max - min;
  if (span <= mag * 1e-6 || span < 1e-9) {
    const c = (min + max) / 2, h = mag * 1e-3 + 1e-3;
    return [c - h, c + h];
  }
  return [min - span * 0.05, max + span * 0.05];
}

function makePlots(box, signals) {
  let plots = [];
  let pickCb = function () {};
  function show(run) {
    plots.forEach(function (p) { p.u.destroy(); p.div.remove(); });
    plots = [];
    const width = Math.max(400, box.clientWidth - 24);
    signals.forEach(function (name) {
      const c = run.cols[name];
      if (!c) return;
      const idx = run.draw.plots[name];
      const xs = new Float64Array(idx.length), ys = new Array(idx.length);
      // A NaN sample is a gap (null for uPlot).
      idx.forEach(function (k, i) { xs[i] = run.t[k]; const y = shown(c.unit, c.v[k]); ys[i] = isFinite(y) ? y : null; });
      const div = document.createElement("div");
      div.className = "plot";
      box.appendChild(div);
      const label = name + (c.unit ? " [" + shownUnit(c.unit) + "]" : "");
      const u = new uPlot({
        width: width, height: 120,
        cursor: { sync: { key: "dasmat" }, drag: { x: false, y: false } },
        legend: { show: false },
        scales: { x: { time: false }, y: { range: yRange } },
        axes: [{}, { label: label, size: 70 }],
        series: [{ label: "t [s]" }, { label: label, stroke: "#1f5fbf", width: 1.5 }],
      }, [xs, ys], div);
      const now = document.createElement("div");
      now.className = "now";
      u.over.appendChild(now);
      u.over.addEventListener("click", function (e) {
        const r = u.over.getBoundingClientRect();
        pickCb(u.posToVal(e.clientX - r.left, "x"));
      });
      plots.push({ u: u, div: div, now: now, name: name, points: idx.length });
    });
  }
  function cursor(t) {
    plots.forEach(function (p) { p.now.style.left = p.u.valToPos(t, "x") + "px"; });
  }
  function drawn() {
    const d = {};
    plots.forEach(function (p) { d[p.name] = p.points; });
    return d;
  }
  return { show: show, cursor: cursor, drawn: drawn, onPick: function (f) { pickCb = f; } };
}
