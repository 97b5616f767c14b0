// The side panel: forms over the case, one input per case-file path. The forms are rebuilt
// only when the case's structure changes (a vehicle, a sequence row, an evidence item added
// or removed); otherwise each input just shows the current value, so typing keeps focus.

import { fieldText, parseField, unitOf, fmt } from "./units.js";
import { vehicleColor } from "./scene.js";

export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") el.className = v;
    else if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else if (k === "text") el.textContent = v;
    else el.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

const WHEELS = ["fl", "fr", "rl", "rr"];
const isScalar = (v) => v === null || ["number", "string", "boolean"].includes(typeof v);

// raw value at a case path ("vehicles[0].inputs.brake")
export function rawAt(data, path) {
  let node = data;
  const re = /\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]/g;
  let m;
  while ((m = re.exec(path))) {
    if (node === null || node === undefined) return undefined;
    node = m[1] !== undefined ? node[m[1]] : node[Number(m[2])];
  }
  return node;
}

// the structure that decides the forms (counts and shapes, not values)
export function structureKey(raw) {
  if (!raw || typeof raw !== "object") return "none";
  const shape = (v) => (v === undefined || v === null ? "-" : isScalar(v) ? "s" : Array.isArray(v) ? `a${v.length}` :
    Object.keys(v).sort().map((k) => `${k}:${shape(v[k])}`).join(","));
  const vs = Array.isArray(raw.vehicles) ? raw.vehicles : [];
  const ev = raw.evidence && typeof raw.evidence === "object" ? raw.evidence : {};
  return JSON.stringify({
    v: vs.map((v) => (v && typeof v === "object" ? [shape((v.inputs || {}).brake), shape((v.inputs || {}).steer),
      shape((v.inputs || {}).steering_wheel), (v.inputs || {}).over || "time", v.model || ""] : "x")),
    i: Array.isArray(raw.impacts) ? raw.impacts.length : 0,
    c: shape(raw.contact),
    z: raw.road && Array.isArray(raw.road.friction_zones) ? raw.road.friction_zones.map((z) => (z && Array.isArray(z.polygon) ? z.polygon.length : 0)) : 0,
    o: Array.isArray(raw.obstacles) ? raw.obstacles.map((o) => (o && Array.isArray(o.polygon) ? o.polygon.length : 0)) : 0,
    e: Object.fromEntries(Object.entries(ev).map(([k, list]) => [k, Array.isArray(list) ? list.map((x) => (x && x.points ? x.points.length : 1)) : 0])),
  });
}

export class Panel {
  constructor(root, app) {
    this.root = root; // {vehicles, collision, road, evidence} elements
    this.app = app;
    this.key = null;
    this.fields = []; // {input, path, editPath, kind, nullable, type}
  }

  // rebuild if the structure changed, then show values and problems
  update(force = false) {
    const raw = this.app.state.raw;
    const key = structureKey(raw) + `|${this.app.state.normalised ? 1 : 0}`;
    if (force || key !== this.key) {
      this.key = key;
      this.build();
    }
    this.refresh();
  }

  build() {
    this.fields = [];
    const s = this.app.state;
    for (const el of Object.values(this.root)) el.replaceChildren();
    if (!s.raw || !s.normalised) {
      this.root.vehicles.append(h("p", { class: "muted", text: s.raw ? "The case has problems (listed above): fix them in the YAML tab (Validate shows where, Apply makes the text the case)." : "Open a case." }));
      if (!s.normalised) return;
    }
    this.buildVehicles();
    this.buildCollision();
    this.buildRoad();
    this.buildEvidence();
  }

  // ----------------------------------------------------------------------------------
  // fields
  // ----------------------------------------------------------------------------------

  field(label, path, kind, opts = {}) {
    const input = h("input", { type: "text", inputmode: "decimal", "data-path": path, "aria-label": label,
      placeholder: opts.placeholder || "", autocomplete: "off", spellcheck: "false" });
    const entry = { input, path, editPath: opts.editPath || path, kind, nullable: !!opts.nullable, type: "number", step: opts.step };
    input.addEventListener("change", () => (opts.commit ? opts.commit(entry) : this.commit(entry)));
    if (!opts.commit) input.addEventListener("keydown", (e) => this.keyStep(e, entry));
    this.fields.push(entry);
    const err = h("div", { class: "field-error", hidden: true });
    entry.error = err;
    return h("div", { class: "field" }, h("label", { text: label }), input, h("span", { class: "unit", text: unitOf(kind) }), err);
  }

  textField(label, path, opts = {}) {
    const input = h("input", { type: "text", "data-path": path, "aria-label": label, autocomplete: "off" });
    const entry = { input, path, editPath: path, type: "text", nullable: true };
    input.addEventListener("change", () => {
      const t = input.value.trim();
      this.app.edit([t === "" ? { op: "remove", path } : { op: "set", path, text: t }]);
    });
    this.fields.push(entry);
    const err = h("div", { class: "field-error", hidden: true });
    entry.error = err;
    return h("div", { class: "field" }, h("label", { text: label }), input, h("span", { class: "unit", text: opts.unit || "" }), err);
  }

  select(label, path, options, opts = {}) {
    const sel = h("select", { "data-path": path, "aria-label": label });
    options.forEach(([value, text]) => sel.append(h("option", { value: JSON.stringify(value), text })));
    const entry = { input: sel, path, editPath: path, type: "select", rawValue: opts.rawValue };
    sel.addEventListener("change", () => {
      const value = JSON.parse(sel.value);
      this.app.edit([value === null ? { op: "remove", path } : { op: "set", path, text: value }]);
    });
    this.fields.push(entry);
    const err = h("div", { class: "field-error", hidden: true });
    entry.error = err;
    return h("div", { class: "field" }, h("label", { text: label }), sel, h("span", { class: "unit" }), err);
  }

  checkbox(label, path, opts = {}) {
    const box = h("input", { type: "checkbox", "data-path": path, "aria-label": label });
    const entry = { input: box, path, editPath: path, type: "checkbox", fallback: opts.fallback };
    box.addEventListener("change", () => this.app.edit([{ op: "set", path, text: box.checked }]));
    this.fields.push(entry);
    const err = h("div", { class: "field-error", hidden: true });
    entry.error = err;
    return h("div", { class: "field" }, h("label", { text: label }), h("span", {}, box), h("span", { class: "unit" }), err);
  }

  commit(entry) {
    const parsed = parseField(entry.input.value, entry.kind);
    if (parsed.empty) {
      if (entry.nullable) this.app.edit([{ op: "set", path: entry.editPath, text: null }]);
      else this.refresh();
      return;
    }
    if (parsed.text !== undefined) { this.app.edit([{ op: "set", path: entry.editPath, text: parsed.text }]); return; }
    // unchanged (the field shows the value rounded): no edit, no undo step
    const current = this.app.get(entry.path);
    if (Number.isFinite(current) && fieldText(current, entry.kind) === fieldText(parsed.value, entry.kind)) return;
    this.app.edit([{ op: "set", path: entry.editPath, value: parsed.value, kind: entry.kind }]);
  }

  // arrow keys step the value and re-simulate at once (shift: ×10)
  keyStep(e, entry) {
    if (e.key !== "ArrowUp" && e.key !== "ArrowDown") return;
    const current = this.app.get(entry.path);
    if (current === null || current === undefined || !Number.isFinite(current)) return;
    e.preventDefault();
    const base = entry.step ?? { length: 0.1, speed: 1 / 3.6, angle: Math.PI / 180, angular_velocity: Math.PI / 180,
      time: 0.05, dimensionless: 0.01, mass: 10 }[entry.kind] ?? 0.01;
    const step = base * (e.shiftKey ? 10 : 1) * (e.key === "ArrowUp" ? 1 : -1);
    const value = current + step;
    entry.input.value = fieldText(value, entry.kind);
    this.app.edit([{ op: "set", path: entry.editPath, value, kind: entry.kind }], { merge: `step:${entry.editPath}`, overrides: { [entry.path]: value } });
  }

  refresh() {
    const problems = this.app.state.problems || [];
    for (const f of this.fields) {
      const mine = problems.filter((p) => p.path === f.path || p.path === f.editPath);
      f.input.classList.toggle("invalid", mine.length > 0);
      f.input.title = mine.map((p) => p.message).join("; ");
      f.error.hidden = mine.length === 0;
      f.error.textContent = mine.map((p) => p.message).join("; ");
      if (document.activeElement === f.input) continue;
      if (f.type === "number") {
        const v = mine.length ? undefined : this.app.get(f.path);
        if (mine.length) {
          const raw = rawAt(this.app.state.raw, f.editPath);
          f.input.value = raw === undefined || raw === null ? "" : String(raw);
        } else f.input.value = v === null || v === undefined ? "" : fieldText(v, f.kind);
      } else if (f.type === "text") {
        const raw = rawAt(this.app.state.raw, f.path);
        f.input.value = raw === undefined || raw === null ? "" : String(raw);
      } else if (f.type === "select") {
        let raw = rawAt(this.app.state.raw, f.path);
        if (raw === undefined) raw = null;
        const wanted = JSON.stringify(raw);
        // a value the options do not name (a reference by index) is shown as written
        if (![...f.input.options].some((o) => o.value === wanted)) f.input.append(h("option", { value: wanted, text: String(wanted) }));
        f.input.value = wanted;
      } else if (f.type === "checkbox") {
        const raw = rawAt(this.app.state.raw, f.path);
        f.input.checked = raw === undefined || raw === null ? !!f.fallback : raw === true;
      }
    }
  }

  // a sequence (at/value) as a small table; `base` is its path, `valueKind` the value kind
  sequence(container, base, atKind, valueKind, raw, title) {
    const seq = raw && typeof raw === "object" && !Array.isArray(raw) ? raw : null;
    const rows = seq && Array.isArray(seq.at) ? seq.at.length : 0;
    const table = h("table", { class: "seq" }, h("tr", {}, h("th", { text: `at (${unitOf(atKind)})` }), h("th", { text: `${title} ${unitOf(valueKind) ? `(${unitOf(valueKind)})` : ""}` }), h("th")));
    for (let k = 0; k < rows; k++) {
      const at = this.field("", `${base}.at[${k}]`, atKind);
      const val = this.field("", `${base}.value[${k}]`, valueKind);
      const atIn = at.querySelector("input"), valIn = val.querySelector("input");
      const errs = h("div", {}, at.querySelector(".field-error"), val.querySelector(".field-error"));
      table.append(h("tr", {}, h("td", {}, atIn), h("td", {}, valIn),
        h("td", {}, h("button", { title: "remove row", text: "−", onclick: () => this.editSequence(base, seq, k, null) })), h("td", {}, errs)));
    }
    container.append(table);
    container.append(h("div", { class: "row" },
      h("button", { text: "+ row", onclick: () => this.editSequence(base, seq, rows, atKind) })));
  }

  editSequence(base, seq, k, atKind) {
    const at = seq ? [...seq.at] : [];
    const value = seq ? [...seq.value] : [];
    if (atKind === null) {
      if (at.length <= 1) { this.app.edit([{ op: "remove", path: base }]); return; }
      at.splice(k, 1); value.splice(k, 1);
    } else {
      const times = this.app.get(`${base}.at`) || [];
      const last = times.length ? times[times.length - 1] : 0;
      at.push(atKind === "length" ? `${(last + 5).toFixed(1)} m` : `${(last + 0.5).toFixed(2)} s`);
      value.push(value.length ? value[value.length - 1] : 0);
    }
    this.app.edit([{ op: "set", path: base, text: { ...(seq || {}), at, value } }]);
  }

  // ----------------------------------------------------------------------------------
  // tabs
  // ----------------------------------------------------------------------------------

  // the database records as select options ([id, label]); `withNone`: "own values" first
  modelOptions(withNone) {
    const db = this.app.vehicleDb || [];
    const opts = db.map((r) => [r.id, `${r.id} (${r.name})`]);
    return withNone ? [[null, "— own values (no database model) —"], ...opts] : opts;
  }

  buildVehicles() {
    const s = this.app.state;
    const root = this.root.vehicles;
    const count = (s.raw.vehicles || []).length;
    const newModel = h("select", { id: "new-vehicle-model", "aria-label": "database model of a new vehicle" },
      this.modelOptions(false).map(([v, t]) => h("option", { value: v, text: t })));
    if (this.app.lastNewModel) newModel.value = this.app.lastNewModel;
    root.append(h("div", { class: "row" },
      h("button", { id: "btn-add-vehicle", text: "+ vehicle", title: "Add a vehicle of this model at the centre of the view",
        onclick: () => { this.app.lastNewModel = newModel.value; this.app.addVehicle(newModel.value); } }), newModel));
    (s.raw.vehicles || []).forEach((rv, i) => {
      if (!rv || typeof rv !== "object") return;
      const nv = s.normalised.vehicles[i];
      const base = `vehicles[${i}]`;
      const card = h("div", { class: `card${s.selected === i ? " selected" : ""}`, "data-vehicle": i, onclick: () => this.app.select(i) });
      // the colour through the CSSOM: a style attribute is inline style, which the page's CSP refuses
      const swatch = h("span", { class: "swatch" });
      swatch.style.background = vehicleColor(i);
      card.append(h("h3", {}, swatch, nv ? nv.name : `V${i + 1}`,
        rv.model ? h("span", { class: "muted", text: rv.model }) : null,
        h("button", { class: "btn-remove-vehicle", text: "remove", disabled: count <= 1, title: count <= 1 ? "a case has at least one vehicle" : "Remove the vehicle with its impacts and evidence",
          onclick: (e) => { e.stopPropagation(); this.app.removeVehicle(i); } })));
      card.append(this.textField("name", `${base}.name`));
      const model = h("select", { "data-path": `${base}.model`, "aria-label": "database model" },
        this.modelOptions(true).map(([v, t]) => h("option", { value: JSON.stringify(v), text: t })));
      model.value = JSON.stringify(rv.model ?? null);
      if (rv.model && !(this.app.vehicleDb || []).some((r) => r.id === rv.model)) model.append(h("option", { value: JSON.stringify(rv.model), text: `${rv.model} (not in the database)` }));
      model.value = JSON.stringify(rv.model ?? null);
      model.addEventListener("change", () => this.app.changeModel(i, JSON.parse(model.value)));
      card.append(h("div", { class: "field" }, h("label", { text: "database model" }), model, h("span", { class: "unit" })));
      card.append(this.field("mass", `${base}.mass`, "mass"));
      card.append(h("div", { class: "sub", text: "initial state (t = 0)" }));
      card.append(this.field("x", `${base}.initial.x`, "length"));
      card.append(this.field("y", `${base}.initial.y`, "length"));
      card.append(this.field("heading", `${base}.initial.heading`, "angle"));
      card.append(this.field("speed", `${base}.initial.speed`, "speed"));
      card.append(this.field("direction (course)", `${base}.initial.course`, "angle", { nullable: true, placeholder: "= heading" }));
      card.append(this.field("yaw rate", `${base}.initial.yaw_rate`, "angular_velocity"));
      const inputs = rv.inputs && typeof rv.inputs === "object" ? rv.inputs : {};
      const over = inputs.over === "distance" ? "distance" : "time";
      const atKind = over === "distance" ? "length" : "time";
      card.append(h("div", { class: "sub", text: "driver inputs" }));
      card.append(this.select("sequences over", `${base}.inputs.over`, [[null, "time (default)"], ["time", "time"], ["distance", "distance"]]));
      card.append(this.checkbox("ABS", `${base}.inputs.abs`));
      // brake
      const brake = inputs.brake;
      card.append(h("div", { class: "sub", text: "brake factor (0 free … 1 locked)" }));
      if (brake === undefined || brake === null) {
        card.append(h("div", { class: "row" },
          h("button", { text: "+ constant brake", onclick: () => this.app.edit([{ op: "set", path: `${base}.inputs.brake`, text: 0.5 }]) }),
          h("button", { text: "+ brake sequence", onclick: () => this.app.edit([{ op: "set", path: `${base}.inputs.brake`, text: { at: [over === "distance" ? "0 m" : "0 s"], value: [0.5] } }]) })));
      } else if (isScalar(brake)) {
        card.append(this.field("all wheels", `${base}.inputs.brake.value[0]`, "dimensionless", { editPath: `${base}.inputs.brake` }));
        card.append(h("div", { class: "row" },
          h("button", { text: "as sequence", onclick: () => this.app.edit([{ op: "set", path: `${base}.inputs.brake`, text: { at: [over === "distance" ? "0 m" : "0 s"], value: [brake] } }]) }),
          h("button", { text: "remove", onclick: () => this.app.edit([{ op: "remove", path: `${base}.inputs.brake` }]) })));
      } else if (Array.isArray(brake.at)) {
        this.sequence(card, `${base}.inputs.brake`, atKind, "dimensionless", brake, "brake");
      } else {
        WHEELS.forEach((w) => {
          if (brake[w] === undefined || brake[w] === null) return;
          card.append(h("div", { class: "muted", text: w.toUpperCase() }));
          if (isScalar(brake[w])) card.append(this.field(w.toUpperCase(), `${base}.inputs.brake.${w}.value[0]`, "dimensionless", { editPath: `${base}.inputs.brake.${w}` }));
          else this.sequence(card, `${base}.inputs.brake.${w}`, atKind, "dimensionless", brake[w], "brake");
        });
      }
      // steering
      card.append(h("div", { class: "sub", text: "steer (road-wheel angle, + left)" }));
      const steer = inputs.steer;
      if (inputs.steering_wheel !== undefined && inputs.steering_wheel !== null) {
        const sw = inputs.steering_wheel;
        if (isScalar(sw)) card.append(this.field("steering wheel", `${base}.inputs.steering_wheel.value[0]`, "angle", { editPath: `${base}.inputs.steering_wheel` }));
        else if (sw && typeof sw === "object" && sw.edr !== undefined && sw.edr !== null) {
          // played back from an EDR record (docs/edr.md): its samples are data; the trigger time is editable
          card.append(h("div", { class: "muted", text: `steering wheel played back from edr[${sw.edr}]` }));
          card.append(this.field("record trigger at", `${base}.inputs.steering_wheel.trigger_at`, "time"));
        } else this.sequence(card, `${base}.inputs.steering_wheel`, atKind, "angle", sw, "steering wheel");
      } else if (steer === undefined || steer === null) {
        card.append(h("div", { class: "row" }, h("button", { text: "+ steer sequence", onclick: () => this.app.edit([{ op: "set", path: `${base}.inputs.steer`, text: { at: [over === "distance" ? "0 m" : "0 s"], value: ["0 deg"] } }]) })));
      } else if (isScalar(steer)) {
        card.append(this.field("constant", `${base}.inputs.steer.value[0]`, "angle", { editPath: `${base}.inputs.steer` }));
      } else {
        this.sequence(card, `${base}.inputs.steer`, atKind, "angle", steer, "steer");
      }
      root.append(card);
    });
  }

  buildCollision() {
    const s = this.app.state;
    const root = this.root.collision;
    const names = s.normalised.vehicles.map((v) => v.name);
    const vehicleOptions = (s.raw.vehicles || []).map((v, i) => [v && v.name ? v.name : i, v && v.name ? v.name : `V${i + 1}`]);
    const partnerOptions = [...vehicleOptions.map(([ref, label]) => [{ vehicle: ref }, label]),
      ...(s.raw.obstacles || []).map((o, j) => [{ obstacle: o && o.name ? o.name : j }, `obstacle ${o && o.name ? o.name : j}`])];
    root.append(h("div", { class: "row" },
      h("button", { id: "btn-add-impact", text: "+ impact", disabled: vehicleOptions.length < 2 && !(s.raw.obstacles || []).length,
        title: "Place an explicit impact at the playback time, between the selected vehicle and the nearest other body", onclick: () => this.app.addImpact() })));
    (s.raw.impacts || []).forEach((imp, k) => {
      const ni = s.normalised.impacts[k];
      if (!ni) return;
      const base = `impacts[${k}]`;
      const partner = ni.partner.vehicle !== null && ni.partner.vehicle !== undefined ? names[ni.partner.vehicle] : `obstacle ${ni.partner.obstacle}`;
      const card = h("div", { class: "card" }, h("h3", { text: `impact ${k}: ${names[ni.vehicle]} – ${partner}` }));
      card.append(this.select("vehicle (body 1)", `${base}.vehicle`, vehicleOptions));
      card.append(this.select("partner (body 2)", `${base}.partner`, partnerOptions));
      card.append(this.field("time", `${base}.time`, "time"));
      card.append(this.field("impulse point x", `${base}.point[0]`, "length"));
      card.append(this.field("impulse point y", `${base}.point[1]`, "length"));
      card.append(this.field("contact plane", `${base}.plane_angle`, "angle"));
      card.append(this.field("restitution ε", `${base}.restitution`, "dimensionless"));
      card.append(this.field("friction μ", `${base}.friction`, "dimensionless"));
      card.append(this.field("impulse ratio μ/μ₀", `${base}.impulse_ratio`, "dimensionless", { nullable: true, placeholder: "friction law" }));
      card.append(h("div", { class: "row" }, h("button", { class: "btn-remove-impact", text: "remove impact", onclick: () => this.app.edit([(s.raw.impacts || []).length > 1 ? { op: "remove", path: base } : { op: "remove", path: "impacts" }]) })));
      root.append(card);
    });
    const c = h("div", { class: "card" }, h("h3", { text: "automatic contact detection" }));
    c.append(this.checkbox("enabled", "contact.enabled", { fallback: true }));
    c.append(this.field("penetration time", "contact.penetration_time", "time"));
    c.append(this.field("restitution ε", "contact.restitution", "dimensionless"));
    c.append(this.field("friction μ", "contact.friction", "dimensionless"));
    c.append(this.field("impulse ratio μ/μ₀", "contact.impulse_ratio", "dimensionless", { nullable: true, placeholder: "friction law" }));
    // the offset is a pair (and may be absent from the file): edit both numbers together
    const offset = (j) => (f) => {
      const parsed = parseField(f.input.value, "length");
      if (parsed.value === undefined) { this.refresh(); return; }
      const cur = [this.app.get("contact.point_offset[0]") || 0, this.app.get("contact.point_offset[1]") || 0];
      cur[j] = parsed.value;
      this.app.edit([{ op: "set", path: "contact.point_offset", value: cur, kind: "length" }]);
    };
    c.append(this.field("point offset x", "contact.point_offset[0]", "length", { editPath: "contact.point_offset", commit: offset(0) }));
    c.append(this.field("point offset y", "contact.point_offset[1]", "length", { editPath: "contact.point_offset", commit: offset(1) }));
    c.append(this.field("contact plane", "contact.plane_angle", "angle", { nullable: true, placeholder: "struck face" }));
    c.append(this.select("sustained contact", "contact.sustained",
      [[null, "resolved every step (default)"], ["per_step", "resolved every step"], ["secondary_impulses", "secondary impulses (PC-Crash)"]]));
    c.append(this.select("secondary impulses at", "contact.secondary_point",
      [[null, "overlap centroid (default)"], ["centroid", "overlap centroid"], ["fastest_approach", "fastest-approaching point"]]));
    root.append(c);
  }

  buildRoad() {
    const s = this.app.state;
    const root = this.root.road;
    const card = h("div", { class: "card" }, h("h3", { text: "road" }));
    card.append(this.field("road μ", "road.mu", "dimensionless"));
    const g = s.normalised.road.grade;
    card.append(h("div", { class: "muted", text: g ? `grade ${fmt(g.angle ?? Math.atan(g.slope), "angle", 2)} towards ${fmt(g.downhill_direction, "angle", 0)}` : "level road" }));
    root.append(card);
    root.append(h("div", { class: "row" },
      h("button", { id: "btn-add-zone", text: "+ friction zone", title: "Click its corners on the scene", onclick: () => this.app.setMode("add-zone") }),
      h("button", { id: "btn-add-obstacle", text: "+ obstacle", title: "Click two opposite corners on the scene", onclick: () => this.app.setMode("add-obstacle") })));
    const zones = (s.raw.road && s.raw.road.friction_zones) || [];
    zones.forEach((z, j) => {
      const base = `road.friction_zones[${j}]`;
      const n = z && Array.isArray(z.polygon) ? z.polygon.length : 0;
      const zc = h("div", { class: "card", "data-zone": j }, h("h3", {}, `friction zone ${j}`,
        h("button", { class: "btn-remove-zone", text: "delete", onclick: () => this.app.edit([zones.length > 1 ? { op: "remove", path: base } : { op: "remove", path: "road.friction_zones" }]) })));
      zc.append(this.textField("name", `${base}.name`));
      zc.append(this.field("μ", `${base}.mu`, "dimensionless"));
      zc.append(h("div", { class: "muted", text: `${n} corners: drag them on the scene` }));
      root.append(zc);
    });
    (s.raw.obstacles || []).forEach((o, j) => {
      const n = o && Array.isArray(o.polygon) ? o.polygon.length : 0;
      const oc = h("div", { class: "card", "data-obstacle": j }, h("h3", {}, `obstacle ${j}`,
        h("button", { class: "btn-remove-obstacle", text: "delete", onclick: () => this.app.removeObstacle(j) })));
      oc.append(this.textField("name", `obstacles[${j}].name`));
      oc.append(h("div", { class: "muted", text: `${n} corners (convex polygon, fixed): drag them on the scene` }));
      root.append(oc);
    });
    const sim = h("div", { class: "card" }, h("h3", { text: "simulation" }));
    sim.append(this.field("time step", "simulation.dt", "time"));
    sim.append(this.field("end time (max)", "simulation.t_max", "time"));
    sim.append(this.field("record interval", "simulation.record_interval", "time"));
    root.append(sim);
  }

  buildEvidence() {
    const s = this.app.state;
    const root = this.root.evidence;
    const rawEv = (s.raw.evidence && typeof s.raw.evidence === "object") ? s.raw.evidence : {};
    const vehicleOptions = (s.raw.vehicles || []).map((v, i) => [v && v.name ? v.name : i, v && v.name ? v.name : `V${i + 1}`]);
    const remove = (path) => h("button", { text: "delete", onclick: (e) => { e.stopPropagation(); this.app.edit([{ op: "remove", path }]); } });
    root.append(h("div", { class: "row" },
      h("button", { text: "+ rest position", onclick: () => this.app.setMode("add-rest") }),
      h("button", { text: "+ point of impact", onclick: () => this.app.setMode("add-poi") }),
      h("button", { text: "+ tire mark", onclick: () => this.app.setMode("add-mark") })));
    // impact indices are whole numbers, written as such
    const wholeNumber = (f) => {
      const t = f.input.value.trim();
      const v = Number(t);
      this.app.edit([{ op: "set", path: f.path, text: t === "" ? null : Number.isInteger(v) ? v : t }]);
    };
    const sections = [
      ["rest", "rest position", (base) => [
        this.select("vehicle", `${base}.vehicle`, vehicleOptions),
        this.field("x", `${base}.position[0]`, "length"), this.field("y", `${base}.position[1]`, "length"),
        this.field("heading", `${base}.heading`, "angle", { nullable: true, placeholder: "not measured" }),
        this.field("± position", `${base}.tolerance.position`, "length"), this.field("± heading", `${base}.tolerance.heading`, "angle")]],
      ["impact_points", "point of impact", (base) => [
        this.field("impact (index)", `${base}.impact`, "dimensionless", { commit: wholeNumber }),
        this.field("x", `${base}.position[0]`, "length"), this.field("y", `${base}.position[1]`, "length"),
        this.field("± distance", `${base}.tolerance`, "length")]],
      ["tire_marks", "tire mark", (base, item) => [
        this.select("vehicle", `${base}.vehicle`, vehicleOptions),
        this.select("wheel", `${base}.wheel`, [[null, "best match"], ["fl", "FL"], ["fr", "FR"], ["rl", "RL"], ["rr", "RR"]]),
        this.field("± distance", `${base}.tolerance`, "length"),
        h("div", { class: "muted", text: `${(item.points || []).length} points: drag them on the scene` })]],
      ["positions", "position", (base) => [
        this.select("vehicle", `${base}.vehicle`, vehicleOptions),
        this.field("x", `${base}.position[0]`, "length"), this.field("y", `${base}.position[1]`, "length"),
        this.field("heading", `${base}.heading`, "angle", { nullable: true }), this.field("time", `${base}.time`, "time", { nullable: true }),
        this.field("± position", `${base}.tolerance.position`, "length")]],
      ["speeds", "speed", (base) => [
        this.select("vehicle", `${base}.vehicle`, vehicleOptions),
        this.field("speed", `${base}.speed`, "speed"), this.field("time", `${base}.time`, "time", { nullable: true }),
        this.field("before impact", `${base}.impact`, "dimensionless", { nullable: true, commit: wholeNumber }),
        this.field("± speed", `${base}.tolerance`, "speed")]],
      ["delta_v", "delta-v", (base) => [
        this.select("vehicle", `${base}.vehicle`, vehicleOptions),
        this.field("impact (index)", `${base}.impact`, "dimensionless", { commit: wholeNumber }),
        this.field("Δv", `${base}.delta_v`, "speed"), this.field("± Δv", `${base}.tolerance`, "speed")]],
      ["energy", "deformation energy", (base) => [
        this.select("vehicle", `${base}.vehicle`, [[null, "both (whole impact)"], ...vehicleOptions]),
        this.field("impact (index)", `${base}.impact`, "dimensionless", { commit: wholeNumber }),
        this.field("energy", `${base}.energy`, "energy"), this.field("± energy", `${base}.tolerance`, "energy")]],
    ];
    for (const [section, title, fields] of sections) {
      const items = Array.isArray(rawEv[section]) ? rawEv[section] : [];
      items.forEach((item, j) => {
        const base = `evidence.${section}[${j}]`;
        const res = s.result && s.result.evidence ? s.result.evidence.items.find((it) => it.section === section && it.index === j) : null;
        const badge = res && res.normalised_error !== null ? h("span", { class: res.within_tolerance ? "ok" : "bad", text: ` ${res.within_tolerance ? "✓" : "✗"} ${res.normalised_error.toFixed(2)}×tol` }) : null;
        const card = h("div", { class: "card", "data-evidence": base },
          h("h3", {}, `${title} ${j}`, badge, remove(base)));
        card.append(this.textField("label", `${base}.label`));
        fields(base, item || {}).forEach((f) => card.append(f));
        root.append(card);
      });
    }
  }
}
