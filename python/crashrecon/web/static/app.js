// The workspace page: state, the edit → simulate → redraw loop, scene interaction, files,
// playback, results and analyses. The server holds no editing state: every request sends
// the whole raw case plus the edits to apply, and the answer carries the edited case back,
// so undo is an older copy and the file written on save is exactly what was simulated.

import { View, buildScene, renderCanvas, renderSvg, hitTest, wheelMarks, sceneBounds, stateAt, axisRectangle, groupImpacts, ARROW_SECONDS, vehicleColor } from "./scene.js";
import { Panel, h, rawAt } from "./panel.js";
import { drawPlots } from "./plots.js";
import { Analyses } from "./analyses.js";
import { fmt, wrapAngle, parseField, toDisplay, fromDisplay, unitOf, setUnitSystem, unitSystem } from "./units.js";
import { removeVehicleOps, newVehicle, changeModelOps } from "./structure.js";
import { exportCanvas } from "./export.js";
import { trackOf, controlEdit, placeControl } from "./controls.js";

const $ = (id) => document.getElementById(id);

async function api(method, url, body) {
  const opts = { method, headers: {} };
  if (body !== undefined) {
    opts.headers["Content-Type"] = "application/json";
    opts.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(url, opts);
  } catch (err) {
    return { status: 0, data: { error: "network", message: `the server cannot be reached (${err.message})`, problems: [] } };
  }
  let data = null;
  try { data = await res.json(); } catch { data = { error: "bad_response", message: `HTTP ${res.status}`, problems: [] }; }
  return { status: res.status, data };
}

function download(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

// the comment block (and blank lines) a case file starts with, as the server's
// casefile.leading_comments reads it
// load a classic script once (the 3D view's: they set window globals)
const scripts = new Map();
function loadScript(src) {
  if (!scripts.has(src)) {
    scripts.set(src, new Promise((resolve, reject) => {
      const el = document.createElement("script");
      el.src = src;
      el.onload = () => resolve();
      el.onerror = () => { scripts.delete(src); reject(new Error(`cannot load ${src}`)); };
      document.head.append(el);
    }));
  }
  return scripts.get(src);
}

export function leadingComments(text) {
  const lines = [];
  for (const line of String(text || "").split(/\r?\n/)) {
    if (line.startsWith("#") || !line.trim()) lines.push(line);
    else break;
  }
  while (lines.length && !lines[lines.length - 1].trim()) lines.pop();
  return lines.length ? lines.join("\n") + "\n" : "";
}

function percentile(values, p) {
  if (!values.length) return null;
  const sorted = [...values].sort((a, b) => a - b);
  const k = Math.min(sorted.length - 1, Math.ceil((p / 100) * sorted.length) - 1);
  return sorted[Math.max(0, k)];
}

class App {
  constructor() {
    this.state = {
      path: null, raw: null, normalised: null, result: null, problems: [], sidecar: {},
      selected: 0, time: 0, playing: false, playSpeed: 1, outlineEvery: 1, mode: "select",
      dirty: false, showingFit: false, header: "", text: null,
    };
    this.yamlFor = null; // the raw case (JSON) the YAML tab shows; null: not loaded
    this.yamlDirty = false; // typed in since it was loaded
    this.view = new View();
    this.overrides = new Map(); // path → {value, seq}: edits drawn before the server answers
    this.pending = []; // [{ops, seq, txn, t0}]
    this.inflight = false;
    this.seq = 0;
    this.txnCounter = 0;
    this.openTxn = null; // merge key → txn of the gesture in progress
    this.lastSentTxn = null;
    this.undoStack = [];
    this.redoStack = [];
    this.latencies = []; // ms from an edit to the redrawn scene
    this.fullLatencies = []; // … to the redrawn scene, panel, plots and tables
    this.serverMs = [];
    this.idleWaiters = [];
    this.marks = [];
    this.handles = [];
    this.prims = [];
    this.draft = [];
    this.scalePicks = [];
    this.underlayImg = null;
    this.job = null;
    this.renderQueued = false;
    this.canvas = $("scene");
    this.ctx = this.canvas.getContext("2d");
    this.panel = new Panel({
      vehicles: $("tab-vehicles"), collision: $("tab-collision"), road: $("tab-road"),
      evidence: $("tab-evidence"),
    }, this); // the underlay tab is the app's (renderUnderlayTab): a panel rebuild must not clear it
    this.analyses = new Analyses($("tab-analyses"), this);
    this.ready = new Promise((resolve) => { this.resolveReady = resolve; });
    this.wire();
  }

  // ----------------------------------------------------------------------------------
  // values
  // ----------------------------------------------------------------------------------

  // SI value at a case path: a pending edit first, else the last normalised case
  get(path) {
    const o = this.overrides.get(path);
    if (o) return o.value;
    return rawAt(this.state.normalised, path);
  }

  vehicleRef(i) {
    const v = (this.state.raw.vehicles || [])[i];
    return v && v.name ? v.name : i;
  }

  // ----------------------------------------------------------------------------------
  // edits and the simulation loop
  // ----------------------------------------------------------------------------------

  // queue edits; `merge`: a key shared by the edits of one gesture (one undo step),
  // `overrides`: {path: SI value} to draw at once
  edit(ops, opts = {}) {
    if (!this.state.raw) return;
    const seq = ++this.seq;
    let txn;
    if (opts.merge && this.openTxn && this.openTxn.key === opts.merge) txn = this.openTxn.txn;
    else {
      txn = ++this.txnCounter;
      this.openTxn = opts.merge ? { key: opts.merge, txn } : null;
    }
    for (const [p, v] of Object.entries(opts.overrides || {})) this.overrides.set(p, { value: v, seq });
    this.pending.push({ ops, seq, txn, t0: performance.now() });
    this.state.dirty = true;
    this.state.showingFit = false;
    $("fit-bar").hidden = true;
    this.pump();
    this.scheduleRender();
  }

  endGesture() {
    this.openTxn = null;
  }

  // re-simulate the current case with no edit (open, undo, redo)
  resimulate() {
    this.pending.push({ ops: [], seq: ++this.seq, txn: null, t0: performance.now() });
    this.pump();
  }

  pushUndo() {
    this.undoStack.push({ raw: JSON.stringify(this.state.raw), sidecar: JSON.stringify(this.state.sidecar) });
    if (this.undoStack.length > 200) this.undoStack.shift();
    this.redoStack = [];
    this.updateButtons();
  }

  async pump() {
    if (this.inflight || !this.pending.length) {
      if (!this.inflight && !this.pending.length) this.notifyIdle();
      return;
    }
    const txn = this.pending[0].txn;
    let n = 0;
    while (n < this.pending.length && this.pending[n].txn === txn) n++;
    const batch = this.pending.splice(0, n);
    let ops = batch.flatMap((e) => e.ops);
    if (ops.every((o) => (o.op || "set") === "set")) {
      // a gesture sends only the latest value of each path
      const last = new Map();
      ops.forEach((o) => { last.delete(o.path); last.set(o.path, o); });
      ops = [...last.values()];
    }
    if (txn !== null && txn !== this.lastSentTxn) this.pushUndo();
    if (txn !== null) this.lastSentTxn = txn;
    this.inflight = true;
    const t0 = performance.now();
    const body = { case: this.state.raw, source: this.state.path || undefined };
    if (ops.length) body.edits = ops;
    const { status, data } = await api("POST", "/api/simulate", body);
    this.serverMs.push(performance.now() - t0);
    this.applyAnswer(status, data);
    const maxSeq = batch[batch.length - 1].seq;
    for (const [p, o] of [...this.overrides]) if (o.seq <= maxSeq) this.overrides.delete(p);
    this.renderNow();
    const t1 = performance.now();
    this.updateSide();
    const t2 = performance.now();
    batch.forEach((e) => {
      if (!e.ops.length) return;
      this.latencies.push(t1 - e.t0);
      this.fullLatencies.push(t2 - e.t0);
    });
    this.inflight = false;
    this.pump();
  }

  applyAnswer(status, data) {
    const s = this.state;
    if (status === 200) {
      s.raw = data.case;
      s.normalised = data.normalised;
      s.result = data.result;
      s.problems = [];
      this.marks = wheelMarks(s.result);
      this.tracks = s.result.vehicles.map((_, i) => trackOf(s.result, i));
      const end = s.result.time.length ? s.result.time[s.result.time.length - 1] : 0;
      $("time-slider").max = String(end || 1);
      if (s.time > end) s.time = end;
      const ms = this.serverMs[this.serverMs.length - 1];
      const notice = this.notice ? `${this.notice} · ` : "";
      this.notice = null;
      this.setStatus(`${notice}${s.result.status.replace(/_/g, " ")} · ${fmt(s.result.end_time, "time", 2)} · ${s.result.impacts.length} impact(s) · ${ms.toFixed(0)} ms`);
    } else if (data && data.case && status === 422) {
      s.raw = data.case;
      s.problems = data.problems || [];
      this.setStatus("the case has problems: not simulated", true);
    } else {
      s.problems = (data && data.problems) || [];
      this.setStatus((data && data.message) || `request failed (HTTP ${status})`, true);
    }
    this.showProblems();
  }

  idle() {
    if (!this.inflight && !this.pending.length) return Promise.resolve();
    return new Promise((resolve) => this.idleWaiters.push(resolve));
  }

  notifyIdle() {
    const waiters = this.idleWaiters;
    this.idleWaiters = [];
    waiters.forEach((w) => w());
  }

  async undo() {
    await this.idle();
    const snap = this.undoStack.pop();
    if (!snap) return;
    this.redoStack.push({ raw: JSON.stringify(this.state.raw), sidecar: JSON.stringify(this.state.sidecar) });
    this.restore(snap);
  }

  async redo() {
    await this.idle();
    const snap = this.redoStack.pop();
    if (!snap) return;
    this.undoStack.push({ raw: JSON.stringify(this.state.raw), sidecar: JSON.stringify(this.state.sidecar) });
    this.restore(snap);
  }

  restore(snap) {
    this.state.raw = JSON.parse(snap.raw);
    this.setSidecar(JSON.parse(snap.sidecar), false);
    this.state.dirty = true;
    this.lastSentTxn = null;
    this.endGesture();
    this.updateButtons();
    this.resimulate();
  }

  updateButtons() {
    $("btn-undo").disabled = !this.undoStack.length;
    $("btn-redo").disabled = !this.redoStack.length;
  }

  // ----------------------------------------------------------------------------------
  // drawing
  // ----------------------------------------------------------------------------------

  model() {
    const s = this.state;
    const u = s.sidecar && s.sidecar.underlay;
    return {
      result: s.result, normalised: s.normalised, get: (p) => this.get(p), time: s.time,
      outlineEvery: s.outlineEvery, marks: this.marks, mode: s.mode, selected: s.selected, raw: s.raw, tracks: this.tracks,
      draft: this.draft, scalePicks: this.scalePicks,
      underlay: u && this.underlayImg ? { ...u, img: this.underlayImg, href: `/api/file?path=${encodeURIComponent(u.image)}` } : null,
    };
  }

  scheduleRender() {
    if (this.renderQueued) return;
    this.renderQueued = true;
    requestAnimationFrame(() => { this.renderQueued = false; this.renderNow(); });
  }

  renderNow() {
    const dpr = window.devicePixelRatio || 1;
    const { prims, handles } = buildScene(this.model(), this.view);
    renderCanvas(this.ctx, prims, this.view, dpr);
    this.prims = prims;
    this.handles = handles;
    this.renderCount = (this.renderCount || 0) + 1;
    this.update3d();
  }

  // ----------------------------------------------------------------------------------
  // 3D playback view (cases with a 3D vehicle or a terrain): the view of animation.html,
  // output/view3d.js with the vendored three.js, loaded on first use
  // ----------------------------------------------------------------------------------

  update3d() {
    const r = this.state.result;
    const has = !!(r && r.view3d);
    $("btn-3d").hidden = !has;
    if (!has && this.state.show3d) this.toggle3d(false);
    if (!this.state.show3d) return;
    if (this.view3d && this.view3dFor !== r) this.unmount3d();
    if (!this.view3d && !this.mounting3d) { this.mount3d(); return; }
    if (this.view3d) this.view3d.render(this.state.time);
  }

  async toggle3d(on = !this.state.show3d) {
    this.state.show3d = on;
    $("view3d").hidden = !on;
    $("btn-3d").classList.toggle("active", on);
    if (!on) { this.unmount3d(); return; }
    await this.mount3d();
  }

  async mount3d() {
    const r = this.state.result;
    if (!r || !r.view3d) return;
    this.mounting3d = true;
    try {
      await loadScript("/static/three.min.js");
      await loadScript("/static/view3d.js");
    } finally {
      this.mounting3d = false;
    }
    if (!this.state.show3d || this.state.result !== r) return;
    this.unmount3d();
    const data = {
      t: r.time,
      view3d: r.view3d,
      vehicles: r.vehicles.map((v, i) => ({
        color: vehicleColor(i),
        frames: { x: (v.x || []).map((a) => a * 1000), y: (v.y || []).map((a) => a * 1000), h: (v.psi || []).map((a) => a * 1e4) },
      })),
    };
    this.view3d = window.crashreconMount3d($("view3d-stage"), data, $("follow3d"));
    this.view3dFor = r;
    if (this.view3d) this.view3d.render(this.state.time);
  }

  unmount3d() {
    if (this.view3d) this.view3d.dispose();
    this.view3d = null;
    this.view3dFor = null;
  }

  resize() {
    const wrap = $("scene-wrap");
    const dpr = window.devicePixelRatio || 1;
    const w = wrap.clientWidth, hgt = wrap.clientHeight;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(hgt * dpr);
    this.view.w = w;
    this.view.h = hgt;
    this.renderNow();
    this.drawPlots();
  }

  fitView() {
    const b = sceneBounds(this.model());
    if (b) this.view.fit(b);
    this.renderNow();
  }

  updateSide() {
    this.refreshYaml();
    this.panel.update();
    this.drawPlots();
    this.renderResults();
    this.renderUnderlayTab();
  }

  drawPlots() {
    drawPlots({ speed: $("plot-speed"), yaw: $("plot-yaw"), force: $("plot-force") }, this.state.result, this.state.time, this.state.selected);
  }

  setStatus(text, error = false) {
    const el = $("status");
    el.textContent = text;
    el.title = text;
    el.classList.toggle("error", error);
  }

  showProblems() {
    const el = $("problems");
    const problems = this.state.problems || [];
    el.hidden = !problems.length;
    el.replaceChildren();
    if (!problems.length) return;
    el.append(h("b", { text: `${problems.length} problem${problems.length > 1 ? "s" : ""} (as crashrecon check reports them):` }));
    el.append(h("ul", {}, problems.map((p) => h("li", {}, p.path ? h("code", { text: p.path }) : null, p.path ? ": " : "", p.message))));
  }

  renderResults() {
    const r = this.state.result;
    const root = $("results");
    root.replaceChildren();
    if (!r) return;
    const names = r.vehicles.map((v) => v.name);
    const L = unitOf("length"), V = unitOf("speed");
    const len = (m) => toDisplay(m, "length").toFixed(2), spd = (ms) => toDisplay(ms, "speed").toFixed(1);
    const t = h("table", { id: "table-vehicles" }, h("tr", {}, ["vehicle", `rest X (${L})`, `rest Y (${L})`, "rest heading (deg)", `path (${L})`, "rest time (s)", "at rest"].map((c) => h("th", { text: c }))));
    r.vehicles.forEach((v) => {
      const p = v.rest_pose || [NaN, NaN, NaN];
      t.append(h("tr", {}, h("td", { text: v.name }), h("td", { text: len(p[0]) }), h("td", { text: len(p[1]) }),
        h("td", { text: ((p[2] * 180) / Math.PI).toFixed(1) }), h("td", { text: len(Number(v.path_length)) }),
        h("td", { text: v.rest_time === null ? "–" : Number(v.rest_time).toFixed(2) }), h("td", { class: v.at_rest ? "ok" : "bad", text: v.at_rest ? "yes" : "no" })));
    });
    root.append(h("h4", { text: "vehicles" }), t);
    if (r.impacts.length) {
      const it = h("table", { id: "table-impacts" }, h("tr", {}, ["#", "t (s)", "vehicle", "kind", `Δv (${V})`, "PDOF (deg / clock)", `EES (${V})`, "KE before → after (kJ)", "dissipated (kJ)"].map((c) => h("th", { text: c }))));
      // one impact's rows; `cls`: "follow-on" rows are indented and hidden until their group opens
      const rows = (imp, k, cls, group) => {
        imp.bodies.forEach((b, j) => {
          it.append(h("tr", { class: cls, "data-impact": k, "data-group": group },
            h("td", { text: j === 0 ? (cls ? `↳ ${k}` : String(k)) : "" }), h("td", { text: j === 0 ? imp.time.toFixed(3) : "" }),
            h("td", { text: b.name }), h("td", { text: j === 0 ? `${imp.kind}${imp.automatic ? " (auto)" : ""}${imp.sideswipe ? `, sideswipe μ/μ₀ ${Number(imp.impulse_ratio_fraction).toFixed(2)}` : ""}` : "" }),
            h("td", { text: spd(b.delta_v_magnitude) }), h("td", { text: `${Number(b.pdof_deg).toFixed(0)} / ${b.pdof_clock}` }),
            h("td", { text: b.ees === null ? "–" : spd(b.ees) }),
            h("td", { text: `${(b.kinetic_before / 1000).toFixed(1)} → ${(b.kinetic_after / 1000).toFixed(1)}` }),
            h("td", { text: j === 0 ? ((imp.energy_dissipated || 0) / 1000).toFixed(1) : "" })));
        });
        if (!imp.bodies.length) it.append(h("tr", { class: cls, "data-impact": k, "data-group": group }, h("td", { text: String(k) }), h("td", { text: imp.time.toFixed(3) }), h("td", { text: names[imp.vehicle] })));
      };
      this.openGroups = this.openGroups || new Set();
      groupImpacts(r.impacts).forEach((g) => {
        rows(g.primary, g.index, null, g.index);
        if (!g.followers.length) return;
        const n = g.followers.length;
        const first = g.followers[0].impact.time, last = g.followers[n - 1].impact.time;
        const isOpen = this.openGroups.has(g.index);
        const summary = `${isOpen ? "▾" : "▸"} ${n} follow-on contact impulse${n > 1 ? "s" : ""} of impact ${g.index} (${first.toFixed(3)}–${last.toFixed(3)} s, Δv ≤ ${spd(g.maxDv)} ${V}, ${(g.energy / 1000).toFixed(1)} kJ)`;
        it.append(h("tr", { class: "follow-on-summary", "data-group": g.index, title: "Impulses of sustained contact after the primary impact (same bodies, within 0.5 s of the one before, each below a quarter of the primary's Δv and below 1 m/s); click to show them",
          onclick: () => { if (isOpen) this.openGroups.delete(g.index); else this.openGroups.add(g.index); this.renderResults(); } },
          h("td", { colspan: 9, text: summary })));
        g.followers.forEach((f) => rows(f.impact, f.index, `follow-on${isOpen ? "" : " collapsed"}`, g.index));
      });
      root.append(h("h4", { text: "impacts" }), it);
    }
    if ((r.contacts || []).length) {
      // sustained contact after an impulse, resolved every step: one row per contact
      const ct = h("table", { id: "table-contacts" }, h("tr", {}, ["bodies", "after impulse at (s)", "in contact (s)", "duration (s)", "|ΣP| (kN·s)", "normal work (kJ)", "friction work (kJ)"].map((c) => h("th", { text: c }))));
      r.contacts.forEach((c) => {
        const partner = c.partner && c.partner.vehicle !== undefined ? names[c.partner.vehicle] : (r.obstacles[c.partner && c.partner.obstacle] || {}).name || "obstacle";
        const p = c.impulse || [NaN, NaN];
        ct.append(h("tr", {}, h("td", { text: `${names[c.vehicle]} – ${partner}` }), h("td", { text: Number(c.after_impulse_at).toFixed(3) }),
          h("td", { text: `${Number(c.start).toFixed(3)}–${Number(c.end).toFixed(3)}` }), h("td", { text: Number(c.duration).toFixed(3) }),
          h("td", { text: (Math.hypot(p[0], p[1]) / 1000).toFixed(2) }), h("td", { text: (c.normal_work / 1000).toFixed(1) }),
          h("td", { text: (c.friction_work / 1000).toFixed(1) })));
      });
      root.append(h("h4", { text: "sustained contact" }), ct);
    }
    const ev = r.evidence || {};
    if (ev.items && ev.items.length) {
      const et = h("table", { id: "table-evidence" }, h("tr", {}, ["evidence", "residual", "tolerance", "error / tol", "ok"].map((c) => h("th", { text: c }))));
      const units = { distance: ["length", 2], heading: ["angle", 1], speed: ["speed", 1], delta_v: ["speed", 1] };
      ev.items.forEach((it) => {
        const res = Object.entries(it.residual).map(([k, v]) => fmt(v, (units[k] || ["dimensionless"])[0], (units[k] || [0, 3])[1])).join(", ");
        const tol = Object.entries(it.tolerance).map(([k, v]) => fmt(v, (units[k] || ["dimensionless"])[0], (units[k] || [0, 3])[1])).join(", ");
        const ok = it.within_tolerance;
        et.append(h("tr", {}, h("td", { text: it.path + (it.label ? ` (${it.label})` : "") }), h("td", { text: res }), h("td", { text: tol }),
          h("td", { text: it.normalised_error === null ? "–" : it.normalised_error.toFixed(2) }),
          h("td", { class: ok === null ? "" : ok ? "ok" : "bad", text: ok === null ? "–" : ok ? "yes" : "NO" })));
      });
      root.append(h("h4", { text: "evidence" }), et);
      const te = ev.trajectory_error;
      if (te && te.delta_T !== null && te.delta_T !== undefined) root.append(h("p", { id: "delta-t", text: `trajectory error δ_T = ${te.percent.toFixed(1)} %` }));
    }
  }

  // ----------------------------------------------------------------------------------
  // scene interaction
  // ----------------------------------------------------------------------------------

  eventPoint(e) {
    const rect = this.canvas.getBoundingClientRect();
    return [e.clientX - rect.left, e.clientY - rect.top];
  }

  setMode(mode) {
    this.state.mode = mode;
    this.draft = [];
    if (mode !== "scale-underlay") this.scalePicks = [];
    document.querySelectorAll("#tools button").forEach((b) => b.classList.toggle("active", b.dataset.mode === mode));
    const hints = {
      "add-rest": "click where the vehicle came to rest (the selected vehicle)",
      "add-poi": "click the point of impact",
      "add-mark": "click the points of the tire mark; Enter or double-click finishes, Esc cancels",
      "move-underlay": "drag the underlay image",
      "scale-underlay": "click two points on the underlay whose distance you know",
      "add-zone": "click the corners of the friction zone; Enter or double-click finishes (3 or more), Esc cancels",
      "add-obstacle": "click two opposite corners of the obstacle (a rectangle; drag its corners afterwards)",
      "add-brake": "click a vehicle's path where braking starts (then drag the B along the path)",
      "add-steer": "click a vehicle's path to add a steer point (then drag the S across the path to set the angle)",
    };
    $("hint").textContent = hints[mode] || "";
    if (mode === "add-rest" || mode === "add-poi" || mode === "add-mark") this.showTab("evidence");
    if (mode === "add-zone" || mode === "add-obstacle") this.showTab("road");
    this.renderNow();
    this.renderUnderlayTab();
  }

  select(i) {
    if (this.state.selected === i) return;
    this.state.selected = i;
    document.querySelectorAll("#tab-vehicles .card").forEach((c) => c.classList.toggle("selected", Number(c.dataset.vehicle) === i));
    this.drawPlots();
    this.renderNow();
  }

  onPointerDown(e) {
    if (!this.state.normalised && !this.state.sidecar.underlay) return;
    const [sx, sy] = this.eventPoint(e);
    const world = this.view.toWorld(sx, sy);
    const mode = this.state.mode;
    const fixed = (v) => `${v.toFixed(3)} m`;
    if (mode === "add-rest") {
      const i = this.state.selected;
      const rest = this.state.result && this.state.result.vehicles[i] ? this.state.result.vehicles[i].rest_pose : null;
      const heading = rest ? ((rest[2] * 180) / Math.PI).toFixed(1) : "0";
      this.edit([{ op: "append", path: "evidence.rest", item: { vehicle: this.vehicleRef(i), position: [fixed(world[0]), fixed(world[1])], heading: `${heading} deg`, tolerance: { position: "0.5 m", heading: "5 deg" } } }]);
      this.setMode("select");
      return;
    }
    if (mode === "add-poi") {
      this.edit([{ op: "append", path: "evidence.impact_points", item: { impact: 0, position: [fixed(world[0]), fixed(world[1])], tolerance: "0.5 m" } }]);
      this.setMode("select");
      return;
    }
    if (mode === "add-mark" || mode === "add-zone") {
      this.draft.push(world);
      this.renderNow();
      return;
    }
    if (mode === "add-brake" || mode === "add-steer") {
      const placed = placeControl(mode === "add-brake" ? "brake" : "steer", world, this.model(), this.tracks || [], 15 / this.view.s);
      if (!placed) { this.setStatus("click on a vehicle's path (its dashed CG path) to place the control", true); return; }
      this.select(placed.i);
      this.notice = `${mode === "add-brake" ? "brake point" : "steer point"} for ${this.vehicleRef(placed.i)} at ${placed.a.toFixed(2)} ${(this.state.raw.vehicles[placed.i].inputs || {}).over === "distance" ? "m" : "s"}`;
      this.edit(placed.ops, { overrides: placed.overrides });
      this.setMode("select");
      return;
    }
    if (mode === "add-obstacle") {
      this.draft.push(world);
      if (this.draft.length === 2) this.finishObstacle();
      else this.renderNow();
      return;
    }
    if (mode === "scale-underlay") {
      if (this.scalePicks.length >= 2) this.scalePicks = [];
      this.scalePicks.push(world);
      this.renderNow();
      this.renderUnderlayTab();
      return;
    }
    const handle = hitTest(this.handles, this.view, sx, sy);
    this.canvas.setPointerCapture(e.pointerId);
    if (handle) {
      this.drag = { handle, start: world, gesture: `drag-${++this.seq}`, init: this.dragInit(handle) };
      if (handle.kind.startsWith("vehicle")) this.select(handle.data.i);
      if (handle.kind === "underlay-move") this.pushUndo();
    } else {
      this.pan = { sx, sy, cx: this.view.cx, cy: this.view.cy };
    }
  }

  dragInit(handle) {
    const d = handle.data;
    const g = (p) => this.get(p);
    switch (handle.kind) {
      case "vehicle-move": return { x: g(`vehicles[${d.i}].initial.x`), y: g(`vehicles[${d.i}].initial.y`) };
      case "vehicle-rotate": return { heading: g(`vehicles[${d.i}].initial.heading`) };
      case "vehicle-velocity": { const c = g(`vehicles[${d.i}].initial.course`); return { course: c ?? g(`vehicles[${d.i}].initial.heading`) }; }
      case "impact-plane": return { angle: g(`impacts[${d.k}].plane_angle`) };
      case "contact-point": return { offset: [g("contact.point_offset[0]") || 0, g("contact.point_offset[1]") || 0] };
      case "contact-plane": { const fixed = g("contact.plane_angle"); const auto = this.state.result.impacts.find((i) => i.automatic); return { angle: fixed ?? (auto ? auto.plane_angle : 0) }; }
      case "rest-heading": return { heading: g(`evidence.rest[${d.j}].heading`) };
      case "brake-point": case "steer-point": {
        const path = `vehicles[${d.i}].inputs.${handle.kind === "brake-point" ? "brake" : "steer"}`;
        const at = g(`${path}.at`) || [];
        return { track: this.tracks[d.i], seq: { at: at.map((_, k) => g(`${path}.at[${k}]`)), value: at.map((_, k) => g(`${path}.value[${k}]`)) } };
      }
      case "underlay-move": { const u = this.state.sidecar.underlay; return { x: u.x, y: u.y }; }
      default: return {};
    }
  }

  onPointerMove(e) {
    const [sx, sy] = this.eventPoint(e);
    if (this.pan) {
      this.view.cx = this.pan.cx - (sx - this.pan.sx) / this.view.s;
      this.view.cy = this.pan.cy + (sy - this.pan.sy) / this.view.s;
      this.scheduleRender();
      return;
    }
    if (!this.drag) {
      const hover = this.state.mode === "select" || this.state.mode === "move-underlay" ? hitTest(this.handles, this.view, sx, sy) : null;
      this.canvas.style.cursor = hover ? hover.cursor || "pointer" : this.state.mode === "select" ? "default" : "crosshair";
      return;
    }
    this.applyDrag(this.view.toWorld(sx, sy));
  }

  applyDrag(world) {
    const { handle, start, gesture, init } = this.drag;
    const d = handle.data;
    const [wx, wy] = world;
    const dx = wx - start[0], dy = wy - start[1];
    const g = (p) => this.get(p);
    const near = (angle, ref) => (ref === null || ref === undefined ? angle : ref + wrapAngle(angle - ref));
    const set = (path, value, kind, overrides) => ({ ops: [{ op: "set", path, value, kind }], overrides: overrides || { [path]: value } });
    const pair = (path, x, y) => ({ ops: [{ op: "set", path, value: [x, y], kind: "length" }], overrides: { [`${path}[0]`]: x, [`${path}[1]`]: y } });
    let change = null;
    switch (handle.kind) {
      case "vehicle-move": {
        const x = init.x + dx, y = init.y + dy;
        change = { ops: [{ op: "set", path: `vehicles[${d.i}].initial.x`, value: x, kind: "length" }, { op: "set", path: `vehicles[${d.i}].initial.y`, value: y, kind: "length" }],
          overrides: { [`vehicles[${d.i}].initial.x`]: x, [`vehicles[${d.i}].initial.y`]: y } };
        break;
      }
      case "vehicle-rotate": {
        const cx = g(`vehicles[${d.i}].initial.x`), cy = g(`vehicles[${d.i}].initial.y`);
        change = set(`vehicles[${d.i}].initial.heading`, near(Math.atan2(wy - cy, wx - cx), init.heading), "angle");
        break;
      }
      case "vehicle-velocity": {
        const cx = g(`vehicles[${d.i}].initial.x`), cy = g(`vehicles[${d.i}].initial.y`);
        const speed = Math.min(Math.hypot(wx - cx, wy - cy) / ARROW_SECONDS, 99);
        const course = near(Math.atan2(wy - cy, wx - cx), init.course);
        change = { ops: [{ op: "set", path: `vehicles[${d.i}].initial.speed`, value: speed, kind: "speed" }, { op: "set", path: `vehicles[${d.i}].initial.course`, value: course, kind: "angle" }],
          overrides: { [`vehicles[${d.i}].initial.speed`]: speed, [`vehicles[${d.i}].initial.course`]: course } };
        break;
      }
      case "impact-point": change = pair(`impacts[${d.k}].point`, wx, wy); break;
      case "impact-plane": {
        const px = g(`impacts[${d.k}].point[0]`), py = g(`impacts[${d.k}].point[1]`);
        change = set(`impacts[${d.k}].plane_angle`, near(Math.atan2(wy - py, wx - px), init.angle), "angle");
        break;
      }
      case "contact-point": change = pair("contact.point_offset", init.offset[0] + dx, init.offset[1] + dy); break;
      case "contact-plane": {
        const [px, py] = d.point;
        change = set("contact.plane_angle", near(Math.atan2(wy - py, wx - px), init.angle), "angle");
        break;
      }
      case "rest": change = pair(`evidence.rest[${d.j}].position`, wx, wy); break;
      case "rest-heading": {
        const px = g(`evidence.rest[${d.j}].position[0]`), py = g(`evidence.rest[${d.j}].position[1]`);
        change = set(`evidence.rest[${d.j}].heading`, near(Math.atan2(wy - py, wx - px), init.heading), "angle");
        break;
      }
      case "poi": change = pair(`evidence.impact_points[${d.j}].position`, wx, wy); break;
      case "mark-vertex": change = pair(`evidence.tire_marks[${d.j}].points[${d.q}]`, wx, wy); break;
      case "brake-point": case "steer-point": change = controlEdit(handle, world, init.track, init.seq, this.view); break;
      case "zone-vertex": change = pair(`road.friction_zones[${d.j}].polygon[${d.q}]`, wx, wy); break;
      case "obstacle-vertex": change = pair(`obstacles[${d.j}].polygon[${d.q}]`, wx, wy); break;
      case "underlay-move": {
        const u = this.state.sidecar.underlay;
        u.x = init.x + dx; u.y = init.y + dy;
        this.state.dirty = true;
        this.scheduleRender();
        return;
      }
      default: return;
    }
    if (change) this.edit(change.ops, { merge: gesture, overrides: change.overrides });
  }

  onPointerUp(e) {
    if (this.drag) { this.drag = null; this.endGesture(); if (this.state.mode === "move-underlay") this.renderUnderlayTab(); }
    this.pan = null;
    try { this.canvas.releasePointerCapture(e.pointerId); } catch { /* not captured */ }
  }

  // a friction zone of the clicked corners (a double-click adds its point twice: dropped)
  finishZone() {
    const pts = this.draft.filter((p, k, all) => k === 0 || Math.hypot(p[0] - all[k - 1][0], p[1] - all[k - 1][1]) > 1e-6);
    if (pts.length >= 3) {
      const zones = (this.state.raw.road && this.state.raw.road.friction_zones) || [];
      const item = { name: `zone ${zones.length + 1}`, polygon: pts.map(([x, y]) => [`${x.toFixed(3)} m`, `${y.toFixed(3)} m`]), mu: 0.4 };
      this.notice = `${item.name} added (μ 0.4: set it in the Road tab)`;
      this.edit([{ op: "append", path: "road.friction_zones", item }]);
    }
    this.setMode("select");
  }

  // a rectangular obstacle with the two clicked corners
  finishObstacle() {
    const [a, b] = this.draft;
    if (Math.abs(a[0] - b[0]) > 0.05 && Math.abs(a[1] - b[1]) > 0.05) {
      const list = this.state.raw.obstacles || [];
      const item = { name: `obstacle ${list.length + 1}`, polygon: axisRectangle(a, b).map(([x, y]) => [`${x.toFixed(3)} m`, `${y.toFixed(3)} m`]) };
      this.notice = `${item.name} added`;
      this.edit([{ op: "append", path: "obstacles", item }]);
    }
    this.setMode("select");
  }

  // remove obstacle j with the impacts that have it as partner; index references after it move down
  removeObstacle(j) {
    const raw = this.state.raw;
    const list = raw.obstacles || [];
    const o = list[j] || {};
    const names = (ref, k) => (typeof ref === "number" ? ref === k : typeof ref === "string" && list[k] && list[k].name === ref);
    const ops = [list.length > 1 ? { op: "remove", path: `obstacles[${j}]` } : { op: "remove", path: "obstacles" }];
    let dropped = 0;
    if (Array.isArray(raw.impacts) && raw.impacts.length) {
      const kept = [];
      raw.impacts.forEach((imp) => {
        const ref = imp && imp.partner ? imp.partner.obstacle : undefined;
        if (ref !== undefined && ref !== null && names(ref, j)) { dropped++; return; }
        kept.push(typeof ref === "number" && ref > j ? { ...imp, partner: { ...imp.partner, obstacle: ref - 1 } } : imp);
      });
      ops.push(kept.length ? { op: "set", path: "impacts", text: kept } : { op: "remove", path: "impacts" });
    }
    if (dropped && !window.confirm(`Remove ${o.name || `obstacle ${j}`} with ${dropped} impact(s) against it?`)) return;
    this.notice = `removed ${o.name || `obstacle ${j}`}${dropped ? ` with ${dropped} impact(s)` : ""}`;
    this.edit(ops);
  }

  finishMark() {
    if (this.draft.length >= 2) {
      const pts = this.draft.map(([x, y]) => [`${x.toFixed(3)} m`, `${y.toFixed(3)} m`]);
      this.edit([{ op: "append", path: "evidence.tire_marks", item: { vehicle: this.vehicleRef(this.state.selected), points: pts, tolerance: "0.3 m" } }]);
    }
    this.setMode("select");
  }

  // ----------------------------------------------------------------------------------
  // playback
  // ----------------------------------------------------------------------------------

  setTime(t) {
    this.state.time = t;
    $("time-slider").value = String(t);
    $("time-label").textContent = `${t.toFixed(3)} s`;
    this.renderNow();
    this.drawPlots();
  }

  togglePlay() {
    const s = this.state;
    s.playing = !s.playing;
    $("btn-play").textContent = s.playing ? "❚❚" : "▶";
    if (!s.playing) return;
    const end = Number($("time-slider").max);
    if (s.time >= end) s.time = 0;
    let last = performance.now();
    const step = (now) => {
      if (!s.playing) return;
      const t = Math.min(s.time + ((now - last) / 1000) * s.playSpeed, end);
      last = now;
      this.setTime(t);
      if (t >= end) { s.playing = false; $("btn-play").textContent = "▶"; return; }
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  // ----------------------------------------------------------------------------------
  // files
  // ----------------------------------------------------------------------------------

  async loadFiles() {
    const { status, data } = await api("GET", "/api/files");
    if (status !== 200) return;
    this.files = data;
    const sel = $("file-select");
    sel.replaceChildren(...data.cases.map((c) => h("option", { value: c, text: c })));
    if (this.state.path) sel.value = this.state.path;
    this.renderUnderlayTab();
  }

  async open(path) {
    if (this.state.dirty && !window.confirm("Discard the unsaved changes?")) return;
    await this.idle();
    const { status, data } = await api("GET", `/api/case?path=${encodeURIComponent(path)}`);
    if (status !== 200) {
      this.state.problems = data.problems || [];
      this.setStatus(data.message || `cannot open ${path}`, true);
      this.showProblems();
      return;
    }
    const s = this.state;
    s.path = data.path;
    s.raw = data.case;
    s.text = data.text;
    s.header = data.format === "yaml" ? leadingComments(data.text) : "";
    this.showYamlText(data.text, data.case, data.problems);
    s.normalised = null;
    s.result = null;
    s.problems = data.problems;
    s.time = 0;
    s.selected = 0;
    this.undoStack = [];
    this.redoStack = [];
    this.lastSentTxn = null;
    this.updateButtons();
    this.setSidecar(data.workspace || {}, false);
    $("file-select").value = data.path;
    history.replaceState(null, "", `?case=${encodeURIComponent(data.path)}`);
    document.title = `${data.path} · crashrecon`;
    this.showProblems();
    this.panel.update(true);
    if (!data.valid) this.showTab("yaml");
    if (data.case) {
      this.resimulate();
      await this.idle();
      s.dirty = false;
      this.fitView();
      this.panel.update(true);
      this.setTime(0);
    }
  }

  async save(path, allowInvalid = false) {
    await this.idle();
    const target = path || this.state.path;
    if (!target) { this.showSaveAs(); return; }
    if (!this.state.raw) { this.setStatus("not saved: the text is not a case yet (fix it in the YAML tab and apply)", true); return; }
    const body = { path: target, case: this.state.raw, workspace: this.state.sidecar || {}, allow_invalid: allowInvalid,
      header: this.state.header || "", source: this.state.path || undefined };
    const { status, data } = await api("POST", "/api/save", body);
    if (status === 422 && !allowInvalid) {
      this.state.problems = data.problems || [];
      this.showProblems();
      if (window.confirm("The case has problems. Save it anyway?")) return this.save(target, true);
      this.setStatus("not saved: the case has problems", true);
      return;
    }
    if (status !== 200) { this.setStatus(data.message || "not saved", true); return; }
    this.state.path = data.path;
    if (data.case) this.state.raw = data.case; // as written: with its `underlay` section
    if (data.text) this.showYamlText(data.text, this.state.raw, []);
    this.state.dirty = false;
    this.setStatus(`saved ${data.path} (${data.bytes} bytes)`);
    history.replaceState(null, "", `?case=${encodeURIComponent(data.path)}`);
    await this.loadFiles();
    $("file-select").value = data.path;
    this.lastSaved = data;
  }

  showSaveAs() {
    $("save-as-bar").hidden = false;
    $("save-as-path").value = this.state.path || "case.yaml";
    $("save-as-path").focus();
  }

  async report() {
    await this.idle();
    const { status, data } = await api("POST", "/api/report", { case: this.state.raw, source: this.state.path || undefined });
    if (status !== 201) { this.setStatus(data.message || "no report", true); return; }
    this.setStatus(`report written: ${data.path}`);
    window.open(data.url, "_blank", "noopener");
  }

  // the scene as shown with a title, scale bars (m and ft) and a legend, at twice the screen resolution
  exportPng() {
    const s = this.state;
    const name = (s.path || "scene").replace(/^.*\//, "").replace(/\.[^.]+$/, "");
    const { prims } = buildScene(this.model(), this.view);
    const te = s.result && s.result.evidence ? s.result.evidence.trajectory_error : null;
    const parts = [s.path || "unsaved case", `t = ${s.time.toFixed(2)} s`];
    if (s.showingFit) parts.push("fitted (not applied)");
    if (te && te.percent !== null && te.percent !== undefined) parts.push(`trajectory error δ_T ${te.percent.toFixed(1)} %`);
    if (s.dirty) parts.push("unsaved edits");
    parts.push(`crashrecon ${(this.info && this.info.engine_version) || ""}`.trim(), new Date().toISOString().slice(0, 10));
    const title = (s.raw && typeof s.raw.name === "string" && s.raw.name) || name;
    const { canvas, layout } = exportCanvas(this.model(), this.view, prims, { title, subtitle: parts.join(" · ") });
    this.lastPng = layout;
    canvas.toBlob((blob) => download(`${name}-scene.png`, blob), "image/png");
  }

  async exportSvg() {
    const name = (this.state.path || "scene").replace(/^.*\//, "").replace(/\.[^.]+$/, "");
    const { prims } = buildScene(this.model(), this.view);
    // embed the underlay so the file stands alone
    for (const p of prims) {
      if (p.t !== "image") continue;
      try {
        const blob = await (await fetch(p.href)).blob();
        p.href = await new Promise((resolve) => { const r = new FileReader(); r.onload = () => resolve(r.result); r.readAsDataURL(blob); });
      } catch { /* keep the link */ }
    }
    const svg = renderSvg(prims, this.view, this.state.path || "crashrecon scene");
    this.lastSvg = svg;
    download(`${name}-scene.svg`, new Blob([svg], { type: "image/svg+xml" }));
  }

  // ----------------------------------------------------------------------------------
  // underlay (stored in the case's `underlay` section on save; `sidecar` is the page's SI copy)
  // ----------------------------------------------------------------------------------

  setSidecar(sidecar, undoable = true) {
    if (undoable) { this.pushUndo(); this.state.dirty = true; }
    this.state.sidecar = sidecar || {};
    const u = this.state.sidecar.underlay;
    const href = u ? `/api/file?path=${encodeURIComponent(u.image)}` : null;
    if (!u) this.underlayImg = null;
    else if (!this.underlayImg || this.underlayImg.dataset.href !== href) {
      const img = new Image();
      img.dataset.href = href;
      img.onload = () => { this.renderNow(); this.renderUnderlayTab(); };
      img.src = href;
      this.underlayImg = img;
    }
    this.renderNow();
    this.renderUnderlayTab();
  }

  setUnderlayImage(image) {
    const u = this.state.sidecar.underlay;
    const img = new Image();
    img.onload = () => {
      // first placement: the image spans the view
      const scale = u && u.image === image ? u.scale : (this.view.w / this.view.s) / img.naturalWidth;
      const next = { image, x: u ? u.x : this.view.cx, y: u ? u.y : this.view.cy, scale, rotation: u ? u.rotation : 0, opacity: u ? u.opacity : 0.5 };
      this.setSidecar({ ...this.state.sidecar, underlay: next });
    };
    img.onerror = () => this.setStatus(`cannot load ${image}`, true);
    img.src = `/api/file?path=${encodeURIComponent(image)}`;
  }

  async uploadUnderlay(file) {
    if (!file) return;
    const res = await fetch(`/api/upload?name=${encodeURIComponent(file.name)}`, { method: "POST", headers: { "Content-Type": file.type || "image/png" }, body: file });
    const data = await res.json();
    if (res.status !== 201) { this.setStatus(data.message || "upload failed", true); return; }
    await this.loadFiles();
    this.setUnderlayImage(data.path);
  }

  // a distance as typed: a bare number in the display unit, or with any length unit the case
  // file accepts (read by the server's unit edge); an error is shown under the field
  async applyTypedScale(typed, err) {
    const parsed = parseField(typed, "length");
    let distance = parsed.value, text;
    if (parsed.empty) distance = undefined;
    else if (parsed.text !== undefined) {
      const { status, data } = await api("GET", `/api/quantity?text=${encodeURIComponent(parsed.text)}&kind=length`);
      if (status !== 200) { err.hidden = false; err.textContent = data.message || "not a length"; return; }
      distance = data.value;
      text = parsed.text;
    } else text = `${typed.trim()} ${unitOf("length")}`;
    if (!(distance > 0)) { err.hidden = false; err.textContent = "the distance must be a length > 0 (10 m, 32.8 ft)"; return; }
    err.hidden = true;
    this.applyUnderlayScale(distance, text);
  }

  applyUnderlayScale(distance, text) {
    const u = this.state.sidecar.underlay;
    if (!u || this.scalePicks.length !== 2 || !(distance > 0)) return;
    const [p1, p2] = this.scalePicks;
    const pixels = Math.hypot(p2[0] - p1[0], p2[1] - p1[1]) / u.scale;
    if (!(pixels > 0)) return;
    const scale = distance / pixels;
    // keep the first picked point where it is
    const c = Math.cos(u.rotation), s = Math.sin(u.rotation);
    const lx = (c * (p1[0] - u.x) + s * (p1[1] - u.y)) / u.scale;
    const ly = (-s * (p1[0] - u.x) + c * (p1[1] - u.y)) / u.scale;
    const next = { ...u, scale, x: p1[0] - (c * lx - s * ly) * scale, y: p1[1] - (s * lx + c * ly) * scale };
    // the two points in image pixels (from the top-left corner, y down), stored with the case
    const img = this.underlayImg;
    if (img && img.naturalWidth) {
      const pix = (p) => {
        const qx = (c * (p[0] - u.x) + s * (p[1] - u.y)) / u.scale, qy = (-s * (p[0] - u.x) + c * (p[1] - u.y)) / u.scale;
        return [img.naturalWidth / 2 + qx, img.naturalHeight / 2 - qy];
      };
      next.scale_points = { pixels: [pix(p1), pix(p2)], distance };
      if (text) next.scale_points.distance_text = text;
    }
    this.scalePicks = [];
    this.setMode("select");
    this.setSidecar({ ...this.state.sidecar, underlay: next });
  }

  renderUnderlayTab() {
    const root = $("tab-underlay");
    const focused = document.activeElement && root.contains(document.activeElement) ? document.activeElement.id : null;
    root.replaceChildren();
    const u = this.state.sidecar.underlay;
    const images = (this.files && this.files.images) || [];
    const sel = h("select", { id: "underlay-select", onchange: (e) => { if (e.target.value) this.setUnderlayImage(e.target.value); } },
      h("option", { value: "", text: "— image in the workspace —" }), images.map((p) => h("option", { value: p, text: p })));
    if (u) sel.value = u.image;
    const upload = h("input", { id: "underlay-upload", type: "file", accept: "image/png,image/jpeg", onchange: (e) => this.uploadUnderlay(e.target.files[0]) });
    root.append(h("div", { class: "card" }, h("h3", { text: "scene diagram or aerial photo" }),
      h("div", { class: "row" }, sel), h("div", { class: "row" }, "or upload ", upload),
      h("p", { class: "muted", text: "Stored in the case's `underlay` section when you save." })));
    if (!u) return;
    const num = (id, label, value, unit, onchange, step) => h("div", { class: "field" }, h("label", { text: label }),
      h("input", { id, type: "text", value: String(value), onchange: (e) => { const v = Number(e.target.value); if (Number.isFinite(v)) onchange(v); }, onkeydown: step ? (e) => {
        if (e.key !== "ArrowUp" && e.key !== "ArrowDown") return;
        e.preventDefault(); const v = Number(e.target.value) + (e.key === "ArrowUp" ? step : -step); e.target.value = String(v); onchange(v);
      } : null }), h("span", { class: "unit", text: unit }));
    const change = (patch) => this.setSidecar({ ...this.state.sidecar, underlay: { ...this.state.sidecar.underlay, ...patch } });
    const card = h("div", { class: "card" }, h("h3", { text: "placement" }));
    card.append(num("underlay-opacity", "opacity", u.opacity.toFixed(2), "", (v) => change({ opacity: Math.min(Math.max(v, 0), 1) }), 0.05));
    card.append(num("underlay-rotation", "rotation", ((u.rotation * 180) / Math.PI).toFixed(2), "deg", (v) => change({ rotation: (v * Math.PI) / 180 }), 0.5));
    card.append(num("underlay-scale", "scale", (u.scale * 1000).toPrecision(6), "mm/px", (v) => { if (v > 0) change({ scale: v / 1000, scale_points: undefined }); }));
    card.append(num("underlay-x", "centre x", toDisplay(u.x, "length").toFixed(2), unitOf("length"), (v) => change({ x: fromDisplay(v, "length") })));
    card.append(num("underlay-y", "centre y", toDisplay(u.y, "length").toFixed(2), unitOf("length"), (v) => change({ y: fromDisplay(v, "length") })));
    card.append(h("div", { class: "row" },
      h("button", { id: "btn-underlay-pick", text: "scale by two points", onclick: () => { this.scalePicks = []; this.setMode("scale-underlay"); } }),
      h("button", { id: "btn-underlay-move", text: "move", onclick: () => this.setMode(this.state.mode === "move-underlay" ? "select" : "move-underlay") }),
      h("button", { id: "btn-underlay-remove", text: "remove", onclick: () => { const rest = { ...this.state.sidecar }; delete rest.underlay; this.setSidecar(rest); } })));
    if (this.state.mode === "scale-underlay") {
      const picks = this.scalePicks.length;
      const dist = h("input", { id: "underlay-distance", type: "text", placeholder: "distance", size: 8 });
      const err = h("div", { id: "underlay-distance-error", class: "field-error", hidden: true });
      card.append(h("div", { class: "row" }, picks < 2 ? `pick point ${picks + 1} of 2 on the scene` : "distance between the points ", picks === 2 ? dist : null,
        picks === 2 ? ` ${unitOf("length")} (or with a unit: 10 m, 32.8 ft) ` : null,
        picks === 2 ? h("button", { id: "btn-underlay-apply", text: "apply", onclick: () => this.applyTypedScale(dist.value, err) }) : null), err);
    }
    root.append(card);
    if (focused && document.getElementById(focused)) document.getElementById(focused).focus();
  }

  // metric (m, km/h) or imperial (ft, mph) in the panels, tables and plots; kept in the browser
  setUnits(name) {
    setUnitSystem(name);
    try { localStorage.setItem("crashrecon.units", unitSystem()); } catch { /* storage off */ }
    $("units-select").value = unitSystem();
    this.panel.update(true);
    this.renderResults();
    this.drawPlots();
    this.renderUnderlayTab();
    this.renderNow();
  }

  // ----------------------------------------------------------------------------------
  // structure: vehicles, models, impacts
  // ----------------------------------------------------------------------------------

  async loadVehicleDb() {
    const { status, data } = await api("GET", "/api/vehicles");
    this.vehicleDb = status === 200 ? data.vehicles : [];
  }

  // a vehicle of database record `model` at the centre of the view, at rest
  addVehicle(model) {
    const raw = this.state.raw;
    if (!raw || !model) return;
    const item = newVehicle(raw, model, this.view.cx, this.view.cy);
    this.state.selected = (raw.vehicles || []).length;
    this.edit([{ op: "append", path: "vehicles", item }]);
    this.notice = (`added ${item.name} (${model}) at the centre of the view: drag it into place`);
  }

  removeVehicle(i) {
    const raw = this.state.raw;
    if (!raw || !raw.vehicles || raw.vehicles.length <= 1) return;
    const { ops, removed } = removeVehicleOps(raw, i);
    const name = (raw.vehicles[i] && raw.vehicles[i].name) || `V${i + 1}`;
    const parts = Object.entries(removed).filter(([, n]) => n).map(([what, n]) => `${n} ${what === "parameters" ? "free/uncertain parameter(s)" : what === "edr" ? "EDR record(s)" : what === "impacts" ? "impact(s)" : "evidence item(s)"}`);
    if (parts.length && !window.confirm(`Remove ${name} with ${parts.join(", ")} that refer to it?`)) return;
    if (this.state.selected >= raw.vehicles.length - 1) this.state.selected = Math.max(0, raw.vehicles.length - 2);
    this.edit(ops);
    this.notice = (`removed ${name}${parts.length ? ` with ${parts.join(", ")}` : ""} (Undo restores)`);
  }

  changeModel(i, id) {
    const raw = this.state.raw;
    if (!raw) return;
    const db = this.vehicleDb || [];
    const record = id === null ? null : db.find((r) => r.id === id);
    if (id !== null && !record) return;
    const currentId = raw.vehicles[i] && raw.vehicles[i].model;
    const { ops, replaced } = changeModelOps(raw, i, record, db.find((r) => r.id === currentId) || null);
    this.edit(ops);
    const name = (raw.vehicles[i] && raw.vehicles[i].name) || `V${i + 1}`;
    this.notice = (record ? `${name}: model ${record.id}${replaced.length ? ` (its ${replaced.join(", ")} replace the values the case gave; Undo restores them)` : ""}`
      : `${name}: no database model (its values are written into the case)`);
  }

  // an explicit impact at the playback time between the selected vehicle and the nearest
  // other vehicle (or the first obstacle), at the midpoint of their CGs, contact plane
  // across the line between them
  addImpact() {
    const raw = this.state.raw, r = this.state.result;
    if (!raw) return;
    const i = this.state.selected;
    const t = this.state.time;
    const poseOf = (k) => {
      const v = r && r.vehicles[k];
      if (v && v.x && v.x.length) {
        const st = stateAt(r, k, t);
        if (st) return st.pose;
      }
      return [this.get(`vehicles[${k}].initial.x`), this.get(`vehicles[${k}].initial.y`), 0];
    };
    const ref = (k) => this.vehicleRef(k);
    const n = (raw.vehicles || []).length;
    const p1 = poseOf(i);
    let partner = null, p2 = null, best = Infinity;
    for (let k = 0; k < n; k++) {
      if (k === i) continue;
      const p = poseOf(k);
      const d = Math.hypot(p[0] - p1[0], p[1] - p1[1]);
      if (d < best) { best = d; partner = { vehicle: ref(k) }; p2 = p; }
    }
    if (!partner && (raw.obstacles || []).length) {
      const o = raw.obstacles[0];
      const poly = (this.state.normalised.obstacles[0] || {}).polygon || [[p1[0] + 1, p1[1]]];
      p2 = [poly.reduce((a, q) => a + q[0], 0) / poly.length, poly.reduce((a, q) => a + q[1], 0) / poly.length];
      partner = { obstacle: o && o.name ? o.name : 0 };
    }
    if (!partner) return;
    const mx = (p1[0] + p2[0]) / 2, my = (p1[1] + p2[1]) / 2;
    // the plane's tangent is perpendicular to the line from body 2 to body 1
    const angle = Math.atan2(p1[1] - p2[1], p1[0] - p2[0]) + Math.PI / 2;
    const item = { vehicle: ref(i), partner, time: `${t.toFixed(3)} s`, point: [`${mx.toFixed(3)} m`, `${my.toFixed(3)} m`],
      plane_angle: `${((wrapAngle(angle) * 180) / Math.PI).toFixed(1)} deg` };
    this.edit([{ op: "append", path: "impacts", item }]);
    this.showTab("collision");
    this.notice = (`impact added at ${t.toFixed(3)} s: drag its point and plane on the scene`);
  }

  // ----------------------------------------------------------------------------------
  // the YAML tab: the case as text (edit, validate with located problems, apply)
  // ----------------------------------------------------------------------------------

  // show `text` as the text of the raw case `raw` (not typed in)
  showYamlText(text, raw, problems) {
    $("yaml-text").value = text || "";
    this.yamlFor = JSON.stringify(raw ?? null);
    this.yamlDirty = false;
    this.showYamlProblems(problems || [], null);
  }

  // the text of the current case, unless the user is editing it or it already shows it
  async refreshYaml(force = false) {
    if ($("tab-yaml").hidden && !force) return;
    if (this.yamlDirty && !force) return;
    const raw = this.state.raw;
    if (!raw) { if (force) this.showYamlText(this.state.text, null, []); return; } // not a case yet: its text stays
    const key = JSON.stringify(raw);
    if (!force && key === this.yamlFor) return;
    const { status, data } = await api("POST", "/api/validate", { case: raw, render: true, header: this.state.header || "", source: this.state.path || undefined });
    if (status !== 200 || typeof data.text !== "string") return;
    if (JSON.stringify(this.state.raw) !== key || (this.yamlDirty && !force)) return; // changed meanwhile
    this.showYamlText(data.text, raw, data.problems);
  }

  showYamlProblems(problems, verdict) {
    const list = $("yaml-problems");
    list.replaceChildren(...problems.map((p) => {
      const where = p.line ? `line ${p.line}, column ${p.column}: ` : "";
      const li = h("li", { "data-line": p.line || "" }, where, p.path ? h("code", { text: p.path }) : null, p.path ? ": " : "", p.message);
      if (p.line) li.onclick = () => this.gotoYamlLine(p.line, p.column);
      return li;
    }));
    $("yaml-text").classList.toggle("invalid", problems.length > 0);
    $("yaml-state").textContent = verdict || (problems.length ? `${problems.length} problem${problems.length > 1 ? "s" : ""}` : "");
  }

  // put the caret at line, column of the text area and scroll it into view
  gotoYamlLine(line, column = 1) {
    const ta = $("yaml-text");
    const lines = ta.value.split("\n");
    let pos = 0;
    for (let k = 0; k < Math.min(line - 1, lines.length); k++) pos += lines[k].length + 1;
    pos += Math.max(0, Math.min(column - 1, (lines[line - 1] || "").length));
    ta.focus();
    ta.setSelectionRange(pos, pos);
    const lineHeight = parseFloat(getComputedStyle(ta).lineHeight) || 16;
    ta.scrollTop = Math.max(0, (line - 4) * lineHeight);
  }

  async validateYaml() {
    const text = $("yaml-text").value;
    const { status, data } = await api("POST", "/api/validate", { text, source: this.state.path || undefined });
    const problems = status === 200 ? data.problems : (data.problems || [{ path: "", message: data.message }]);
    this.showYamlProblems(problems, status === 200 && data.valid ? "valid ✓" : null);
    return problems;
  }

  // the text becomes the case (one undo step); text that is not YAML leaves the case as it is
  async applyYaml() {
    await this.idle();
    const text = $("yaml-text").value;
    const before = { raw: JSON.stringify(this.state.raw), sidecar: JSON.stringify(this.state.sidecar) };
    const t0 = performance.now();
    const { status, data } = await api("POST", "/api/simulate", { text, source: this.state.path || undefined });
    this.serverMs.push(performance.now() - t0);
    if (!data || !data.case) {
      this.showYamlProblems(data.problems || [{ path: "", message: data.message }], null);
      this.setStatus(`not applied: ${data.message || "the text is not a case"}`, true);
      return false;
    }
    if (this.state.raw) {
      this.undoStack.push(before);
      this.redoStack = [];
      this.updateButtons();
    }
    const hadScene = !!this.state.normalised;
    this.state.header = leadingComments(text);
    this.state.dirty = true;
    this.applyAnswer(status, data);
    this.yamlFor = JSON.stringify(data.case);
    this.yamlDirty = false;
    this.showYamlProblems(status === 200 ? [] : (data.problems || []), status === 200 ? "applied ✓" : null);
    this.renderNow();
    this.panel.update(true);
    this.drawPlots();
    this.renderResults();
    if (status === 200 && !hadScene) this.fitView();
    return status === 200;
  }

  // ----------------------------------------------------------------------------------
  // reconstruction
  // ----------------------------------------------------------------------------------

  async reconstruct() {
    await this.idle();
    const maxEvals = Math.round(Number($("recon-evals").value) || 1500);
    const { status, data } = await api("POST", "/api/reconstruct", { case: this.state.raw, source: this.state.path || undefined, options: { max_evals: maxEvals, polish_evals: Math.min(400, Math.round(maxEvals / 4)), colm: $("recon-colm").checked } });
    if (status !== 202) {
      this.state.problems = data.problems || [];
      this.showProblems();
      this.setStatus(data.message || "cannot start the reconstruction", true);
      return;
    }
    this.beginJob(data.job);
  }

  // a sensitivity or uncertainty study of the case as shown (Analyses tab)
  async startStudy(kind) {
    await this.idle();
    const { status, data } = await api("POST", `/api/${kind}`, { case: this.state.raw, source: this.state.path || undefined, options: this.analyses.options(kind) });
    if (status !== 202) {
      this.state.problems = data.problems || [];
      this.showProblems();
      const message = data.message || `cannot start the ${kind} study`;
      this.setStatus(message, true);
      this.analyses.status(message);
      return;
    }
    this.analyses.status("");
    this.beginJob(data.job);
  }

  beginJob(job) {
    this.job = job;
    $("recon-progress").hidden = false;
    $("recon-progress").value = 0;
    $("btn-cancel").hidden = false;
    $("btn-reconstruct").disabled = true;
    this.analyses.setRunning(true);
    if (job.kind !== "reconstruct") this.analyses.progress(job);
    this.pollJob();
  }

  jobText(job) {
    const done = job.fraction === null || job.fraction === undefined ? "" : ` · ${Math.round(job.fraction * 100)} %`;
    if (job.kind === "reconstruct") {
      const best = job.best === null ? "" : ` · J ${job.best.toExponential(2)}`;
      if (/momentum/.test(job.phase || "")) return `reconstructing: momentum (COLM) seed (its own simulations, before the budget)`;
      return `reconstructing: ${job.evaluations} / ${job.total} simulations of the budget (${job.phase})${best}`;
    }
    if (job.kind === "sensitivity") return `sensitivity: ${job.evaluations} / ${job.total} simulations (${job.phase.replace(/_/g, " ")})${done}`;
    return `uncertainty: ${job.evaluations} simulations (${job.phase})${done}`;
  }

  async pollJob() {
    if (!this.job) return;
    const { status, data } = await api("GET", `/api/jobs/${this.job.id}`);
    if (status !== 200) { this.jobDone(); this.setStatus(data.message || "job lost", true); return; }
    const job = data.job;
    this.job = job;
    // the momentum seed reports no progress of its own: the bar is indeterminate then
    if (job.kind === "reconstruct" && job.state === "running" && /momentum/.test(job.phase || "")) $("recon-progress").removeAttribute("value");
    else $("recon-progress").value = job.fraction || 0;
    if (job.kind !== "reconstruct") this.analyses.progress(job);
    if (job.state === "running") {
      const text = this.jobText(job);
      this.setStatus(text);
      if (job.kind !== "reconstruct") this.analyses.status(text);
      setTimeout(() => this.pollJob(), 250);
      return;
    }
    this.jobDone();
    const what = job.kind === "reconstruct" ? "reconstruction" : `${job.kind} study`;
    if (job.state === "done") {
      if (job.kind === "reconstruct") this.showFit(job.result);
      else {
        const text = `${what} done: ${job.result.simulations} simulations in ${job.result.seconds.toFixed(1)} s`;
        this.setStatus(text);
        this.analyses.status(text);
        this.showTab("analyses");
        this.analyses.showResult(job.kind, job.result);
      }
    } else if (job.state === "cancelled") {
      const text = `${what} cancelled after ${job.evaluations} simulations`;
      this.setStatus(text);
      if (job.kind !== "reconstruct") this.analyses.status(text);
    } else {
      this.state.problems = (job.error && job.error.problems) || [];
      this.showProblems();
      const text = `${what} failed: ${job.error ? job.error.message : "?"}`;
      this.setStatus(text, true);
      if (job.kind !== "reconstruct") this.analyses.status(text);
    }
  }

  jobDone() {
    $("recon-progress").hidden = true;
    $("btn-cancel").hidden = true;
    $("btn-reconstruct").disabled = false;
    this.analyses.setRunning(false);
    this.analyses.progress(null);
  }

  async cancelJob() {
    if (this.job) await api("POST", `/api/jobs/${this.job.id}/cancel`, undefined);
  }

  showFit(fit) {
    const s = this.state;
    this.fit = fit;
    s.showingFit = true;
    s.result = fit.result;
    if (fit.normalised) s.normalised = fit.normalised;
    this.marks = wheelMarks(s.result);
    this.tracks = s.result.vehicles.map((_, i) => trackOf(s.result, i));
    const values = (fit.parameters || []).map((p) => {
      const kind = /speed$/.test(p.path) ? "speed" : /(plane_angle|heading|course)$/.test(p.path) ? "angle" : "dimensionless";
      return `${p.path} = ${fmt(p.value, kind, kind === "dimensionless" ? 3 : 1)}${p.at_bound ? " (at bound)" : ""}`;
    });
    const dt = fit.delta_T === null || fit.delta_T === undefined ? "" : ` · δ_T ${(fit.delta_T * 100).toFixed(2)} %`;
    const sims = fit.simulations || {};
    const seed = sims.momentum_seed ? ` + ${sims.momentum_seed} of the momentum seed` : "";
    const budget = fit.budget ? ` of ${fit.budget}` : "";
    $("fit-text").textContent = `fit after ${sims.search ?? fit.search.evaluations}${budget} simulations${seed}${dt}: ${values.join(", ")}`;
    const quality = fit.fit_quality || {};
    $("fit-warning").hidden = !quality.warn;
    $("fit-warning").textContent = quality.warn ? `⚠ ${quality.message}` : "";
    $("fit-bar").classList.toggle("warn", !!quality.warn);
    $("fit-bar").hidden = false;
    this.setStatus("showing the fitted result");
    this.renderNow();
    this.updateSide();
  }

  applyFit() {
    if (!this.fit) return;
    const quality = this.fit.fit_quality || {};
    if (quality.warn && !window.confirm(`${quality.message}\n\nApply this fit to the case anyway?`)) {
      this.setStatus(`fit not applied (δ_T ${quality.delta_T_percent === null ? "–" : quality.delta_T_percent.toFixed(1)} %)`);
      return;
    }
    const ops = Object.entries(this.fit.values).map(([path, value]) => ({ op: "set", path, value }));
    $("fit-bar").hidden = true;
    this.state.showingFit = false;
    this.edit(ops);
  }

  discardFit() {
    $("fit-bar").hidden = true;
    this.state.showingFit = false;
    this.fit = null;
    this.resimulate();
  }

  // ----------------------------------------------------------------------------------
  // wiring
  // ----------------------------------------------------------------------------------

  showTab(name) {
    document.querySelectorAll("#tabs button").forEach((b) => b.classList.toggle("active", b.dataset.tab === name));
    document.querySelectorAll("#panel .tab").forEach((t) => { t.hidden = t.id !== `tab-${name}`; });
    if (name === "yaml") this.refreshYaml();
  }

  wire() {
    $("btn-open").onclick = () => this.open($("file-select").value);
    $("btn-save").onclick = () => this.save();
    $("btn-save-as").onclick = () => this.showSaveAs();
    $("btn-save-as-ok").onclick = async () => { $("save-as-bar").hidden = true; await this.save($("save-as-path").value.trim()); };
    $("btn-save-as-cancel").onclick = () => { $("save-as-bar").hidden = true; };
    $("btn-undo").onclick = () => this.undo();
    $("units-select").value = unitSystem();
    $("units-select").onchange = (e) => this.setUnits(e.target.value);
    $("btn-yaml-validate").onclick = () => this.validateYaml();
    $("btn-yaml-apply").onclick = () => this.applyYaml();
    $("btn-yaml-revert").onclick = () => { this.yamlDirty = false; this.refreshYaml(true); };
    $("yaml-text").addEventListener("input", () => { this.yamlDirty = true; $("yaml-state").textContent = "edited (not applied)"; });
    $("btn-redo").onclick = () => this.redo();
    $("btn-fit").onclick = () => this.fitView();
    $("btn-png").onclick = () => this.exportPng();
    $("btn-svg").onclick = () => this.exportSvg();
    $("btn-report").onclick = () => this.report();
    $("btn-reconstruct").onclick = () => this.reconstruct();
    $("btn-cancel").onclick = () => this.cancelJob();
    $("btn-fit-apply").onclick = () => this.applyFit();
    $("btn-fit-discard").onclick = () => this.discardFit();
    $("btn-play").onclick = () => this.togglePlay();
    $("btn-3d").onclick = () => this.toggle3d();
    $("time-slider").oninput = (e) => this.setTime(Number(e.target.value));
    $("play-speed").onchange = (e) => { this.state.playSpeed = Number(e.target.value); };
    $("outline-every").onchange = (e) => { this.state.outlineEvery = Number(e.target.value); this.renderNow(); };
    document.querySelectorAll("#tabs button").forEach((b) => { b.onclick = () => this.showTab(b.dataset.tab); });
    document.querySelectorAll("#tools button").forEach((b) => { b.onclick = () => this.setMode(b.dataset.mode); });
    const c = this.canvas;
    c.addEventListener("pointerdown", (e) => this.onPointerDown(e));
    c.addEventListener("pointermove", (e) => this.onPointerMove(e));
    c.addEventListener("pointerup", (e) => this.onPointerUp(e));
    c.addEventListener("pointercancel", (e) => this.onPointerUp(e));
    c.addEventListener("dblclick", () => {
      if (this.state.mode === "add-mark") this.finishMark();
      else if (this.state.mode === "add-zone") this.finishZone();
      else if (this.state.mode === "select") this.fitView();
    });
    c.addEventListener("wheel", (e) => {
      e.preventDefault();
      const [sx, sy] = this.eventPoint(e);
      this.view.zoomAt(sx, sy, Math.exp(-e.deltaY * 0.0015));
      this.scheduleRender();
    }, { passive: false });
    window.addEventListener("keydown", (e) => {
      const typing = e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement || e.target instanceof HTMLTextAreaElement;
      const mod = e.ctrlKey || e.metaKey;
      if (mod && e.key.toLowerCase() === "z" && !typing) { e.preventDefault(); if (e.shiftKey) this.redo(); else this.undo(); }
      else if (mod && e.key.toLowerCase() === "y" && !typing) { e.preventDefault(); this.redo(); }
      else if (mod && e.key.toLowerCase() === "s") { e.preventDefault(); this.save(); }
      else if (e.key === "Escape") this.setMode("select");
      else if (e.key === "Enter" && this.state.mode === "add-mark") this.finishMark();
      else if (e.key === "Enter" && this.state.mode === "add-zone") this.finishZone();
      else if (e.key === " " && !typing) { e.preventDefault(); this.togglePlay(); }
    });
    window.addEventListener("beforeunload", (e) => { if (this.state.dirty) { e.preventDefault(); e.returnValue = ""; } });
    new ResizeObserver(() => this.resize()).observe($("scene-wrap"));
    new ResizeObserver(() => this.drawPlots()).observe($("plots"));
    this.updateButtons();
  }

  async start() {
    let saved = null;
    try { saved = localStorage.getItem("crashrecon.units"); } catch { /* storage off */ }
    if (saved) { setUnitSystem(saved); $("units-select").value = unitSystem(); }
    this.resize();
    const { data: info } = await api("GET", "/api/info");
    this.info = info;
    if (info && info.analyses && !info.analyses.reconstruct) $("btn-reconstruct").disabled = true;
    if (info && info.analyses && !info.analyses.sensitivity) this.analyses.setRunning(true);
    await Promise.all([this.loadFiles(), this.loadVehicleDb()]);
    const wanted = new URLSearchParams(location.search).get("case") || (info && info.case) || (this.files && this.files.cases[0]);
    if (wanted) await this.open(wanted);
    else this.setStatus("no case files in the workspace");
    this.resolveReady();
  }

  // latency summary for tests and the status line
  latencySummary() {
    return {
      edits: this.latencies.length,
      p50: percentile(this.latencies, 50), p95: percentile(this.latencies, 95), max: percentile(this.latencies, 100),
      full_p95: percentile(this.fullLatencies, 95), server_p95: percentile(this.serverMs, 95),
    };
  }

  // page coordinates of a world point (tests drive the mouse with it)
  worldToPage(x, y) {
    const rect = this.canvas.getBoundingClientRect();
    const [sx, sy] = this.view.toScreen(x, y);
    return [rect.left + sx, rect.top + sy];
  }

  vehicleHandles(i) {
    const find = (kind) => this.handles.find((hd) => hd.kind === kind && hd.data.i === i);
    const rot = find("vehicle-rotate"), vel = find("vehicle-velocity");
    return { cg: [this.get(`vehicles[${i}].initial.x`), this.get(`vehicles[${i}].initial.y`)], rotate: rot ? [rot.x, rot.y] : null, velocity: vel ? [vel.x, vel.y] : null };
  }
}

const app = new App();
window.crashrecon = app;
app.start();
export { app };
