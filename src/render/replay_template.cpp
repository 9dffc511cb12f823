// The replay page template (see replay_template.h). Plain HTML, CSS and script with no external
// resource, so the written page opens from the file system with the network closed. The heat
// map colours come from the embedded data (C++ colour_map), not from this script. Every text
// that comes from the trace (symbol, target and cell names, numbers) is written with
// textContent or as an attribute value, never parsed as HTML; the page's Content-Security-Policy
// (replay_page.cpp) lets only this style and this script run.
#include "replay_template.h"

namespace eisp::render {

std::string_view replay_template() {
  static constexpr std::string_view page = R"eisp_html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="/*EISP_CSP*/">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>EISP mission replay</title>
<style>/*EISP_STYLE*/</style>
</head>
<body>
<h1>EISP mission replay</h1>
<div id="summary"></div>
<div id="controls">
  <button id="play" type="button">Play</button>
  <button id="prev" type="button" title="previous step (left arrow)">&#9664;</button>
  <input id="slider" type="range" min="0" max="0" value="0" step="1" aria-label="step">
  <button id="next" type="button" title="next step (right arrow)">&#9654;</button>
  <span>step <span id="step-index">1</span> of <span id="step-count">0</span></span>
</div>
<div id="layout">
  <div>
    <div id="title"></div>
    <div id="energies"></div>
    <svg id="grid" xmlns="http://www.w3.org/2000/svg"></svg>
  </div>
  <div id="side">
    <div id="bar-title">reward R(x)</div>
    <div id="bar"><div id="bar-gradient"></div><div id="bar-labels"></div></div>
    <h2>This step</h2>
    <table class="info" id="step-info"></table>
    <h2>Serviced targets so far</h2>
    <div id="serviced"></div>
    <h2>Key</h2>
    <div id="key"></div>
    <p>Hover a cell for what the robot knows about it and its hidden truth. Keys: left/right arrow, space.</p>
  </div>
</div>
<div id="tooltip"></div>
<pre id="selftest-result"></pre>
<script type="application/json" id="eisp-data">/*EISP_REPLAY_DATA*/</script>
<script>/*EISP_SCRIPT*/</script>
</body>
</html>
)eisp_html";
  return page;
}

std::string_view replay_style() {
  static constexpr std::string_view style = R"eisp_css(
  body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 18px; color: #1a1a1a; background: #fff; }
  h1 { font-size: 20px; margin: 0 0 4px 0; }
  #summary { color: #444; font-size: 13px; margin-bottom: 10px; }
  #layout { display: flex; gap: 24px; align-items: flex-start; flex-wrap: wrap; }
  #controls { display: flex; align-items: center; gap: 10px; margin: 8px 0 10px 0; font-size: 14px; }
  #controls input[type=range] { width: 320px; }
  button { font-size: 14px; padding: 3px 12px; min-width: 76px; }
  #title { font-weight: bold; font-size: 17px; }
  #energies { font-size: 14px; color: #333; margin: 2px 0 6px 0; }
  svg text { pointer-events: none; font-family: "DejaVu Sans", Arial, sans-serif; }
  rect.cell { stroke: #fff; stroke-width: 1; }
  rect.cell:hover { stroke: #000; stroke-width: 2; }
  #side { font-size: 13px; max-width: 360px; }
  #side h2 { font-size: 14px; margin: 12px 0 4px 0; }
  table.info td { padding: 1px 8px 1px 0; }
  #bar { display: flex; gap: 6px; align-items: stretch; height: 220px; }
  #bar-gradient { width: 22px; border: 1px solid #555; }
  #bar-labels { position: relative; width: 90px; }
  #bar-labels span { position: absolute; left: 0; transform: translateY(-50%); white-space: nowrap; }
  #tooltip { position: fixed; display: none; background: #fffff4; border: 1px solid #888; padding: 6px 8px;
             font-size: 12px; pointer-events: none; box-shadow: 2px 2px 6px rgba(0,0,0,0.2); line-height: 1.45; }
  .key-row { display: flex; align-items: center; gap: 8px; margin: 3px 0; }
  .swatch { width: 16px; height: 16px; display: inline-block; box-sizing: border-box; }
  #selftest-result { font-family: monospace; font-size: 12px; }
  #bar-title { font-weight: bold; margin-bottom: 6px; }
  .energy-bar { display: flex; align-items: center; gap: 8px; margin: 2px 0; }
  .energy-name { width: 54px; }
  .energy-track { width: 160px; height: 10px; border: 1px solid #777; background: #f2f2f2; display: inline-block; }
  .energy-fill { height: 100%; background: #3a7d44; display: block; }
  .tip-head { font-weight: bold; }
)eisp_css";
  return style;
}

std::string_view replay_script() {
  static constexpr std::string_view script = R"eisp_js(
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("eisp-data").textContent);
  const V = data.view, T = data.trace, steps = T.steps;
  const rows = V.rows, cols = V.cols, D = V.D;
  const S = Math.max(24, Math.min(68, Math.floor(600 / Math.max(rows, cols))));
  const PAD = 20;
  const NS = "http://www.w3.org/2000/svg";
  const C = { sensing: "#00c7e6", node: "#0d2e8c", arrow: "#0d0d0d", target: "#8026a6",
              goal: "#007333", blocked: "#54545a", noReward: "#eeeeee" };
  let current = 0, timer = null;

  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  // An HTML element whose text is set as text (never parsed as HTML).
  function html(name, text, className) {
    const e = document.createElement(name);
    if (text !== undefined) e.textContent = text;
    if (className) e.className = className;
    return e;
  }
  function known(v) { return v !== null && v !== undefined; }
  function hexToRgb(h) { return [1, 3, 5].map(i => parseInt(h.substr(i, 2), 16)); }
  function mix(a, b, t) {
    const x = hexToRgb(a), y = hexToRgb(b);
    return "rgb(" + x.map((v, i) => Math.round(v + (y[i] - v) * t)).join(",") + ")";
  }
  // Same map as the C++ RewardColourScale: YlOrRd for R >= 0, blue-grey for R < 0.
  function colour(v) {
    const cm = V.colour;
    if (v === null || v === undefined) return C.noReward;
    if (v < 0) return mix(cm.negative_near_zero, cm.negative_at_min, Math.min(1, v / cm.vmin));
    const t = Math.max(0, Math.min(1, v / cm.vmax)), st = cm.positive;
    for (let k = 1; k < st.length; ++k)
      if (t <= st[k][0]) return mix(st[k - 1][1], st[k][1], (t - st[k - 1][0]) / (st[k][0] - st[k - 1][0]));
    return st[st.length - 1][1];
  }
  function luminance(rgb) {
    const m = rgb.match(/\d+/g).map(Number);
    return (0.2126 * m[0] + 0.7152 * m[1] + 0.0722 * m[2]) / 255;
  }
  function fmt(v) {
    if (v === null || v === undefined) return "";
    const s = Math.abs(v) < 10 ? v.toFixed(2) : v.toFixed(1);
    return s.replace(/\.?0+$/, "");
  }
  function pretty(s) { return s === null ? "?" : s.replace(/_/g, " "); }
  function blocked(r, c) { return T.environment[r][c] === null; }
  function truth(r, c) { const ch = T.environment[r][c]; return ch ? ch[ch.length - 1] : null; }
  function same(a, b) { return a[0] === b[0] && a[1] === b[1]; }
  function dist(a, b) { return Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]); }
  function serviceStep(r, c) {
    for (let k = 0; k < steps.length; ++k)
      if (steps[k].serviced && same(steps[k].cell, [r, c])) return k;
    return -1;
  }
  function cx(c) { return PAD + c * S + S / 2; }
  function cy(r) { return PAD + r * S + S * 0.6; }

  // Static part: one rect per cell, labels, axis numbers; overlays are redrawn per step.
  const svg = document.getElementById("grid");
  svg.setAttribute("width", PAD + cols * S + 4);
  svg.setAttribute("height", PAD + rows * S + 4);
  const defs = el("defs", {}, svg);
  const hatch = el("pattern", { id: "hatch", width: 8, height: 8, patternUnits: "userSpaceOnUse",
                                patternTransform: "rotate(45)" }, defs);
  el("rect", { width: 8, height: 8, fill: C.blocked }, hatch);
  el("line", { x1: 0, y1: 0, x2: 0, y2: 8, stroke: "#9a9a9e", "stroke-width": 2 }, hatch);
  const head = el("marker", { id: "head", markerWidth: 8, markerHeight: 8, refX: 7, refY: 4,
                              orient: "auto", markerUnits: "userSpaceOnUse" }, defs);
  el("path", { d: "M0,0 L8,4 L0,8 z", fill: C.arrow }, head);
  for (let c = 0; c < cols; ++c)
    el("text", { x: cx(c), y: 13, "text-anchor": "middle", "font-size": 11, fill: "#666" }, svg).textContent = c;
  for (let r = 0; r < rows; ++r)
    el("text", { x: 9, y: PAD + r * S + S / 2 + 4, "text-anchor": "middle", "font-size": 11, fill: "#666" }, svg).textContent = r;
  const cellRect = [], valueText = [], knowText = [];
  for (let r = 0; r < rows; ++r) {
    for (let c = 0; c < cols; ++c) {
      const rect = el("rect", { class: blocked(r, c) ? "cell blocked" : "cell", x: PAD + c * S, y: PAD + r * S,
                                width: S, height: S, "data-row": r, "data-col": c }, svg);
      rect.addEventListener("mouseenter", ev => showTip(r, c, ev));
      rect.addEventListener("mousemove", ev => moveTip(ev));
      rect.addEventListener("mouseleave", hideTip);
      cellRect.push(rect);
      valueText.push(el("text", { x: cx(c), y: PAD + r * S + S * 0.43, "text-anchor": "middle",
                                  "font-size": Math.round(S * 0.2), "font-weight": "bold" }, svg));
      knowText.push(el("text", { class: "knowledge", "data-row": r, "data-col": c, x: cx(c), y: PAD + r * S + S * 0.92, "text-anchor": "middle",
                                 "font-size": Math.max(8, Math.round(S * 0.14)) }, svg));
    }
  }
  el("rect", { x: PAD, y: PAD, width: cols * S, height: rows * S, fill: "none", stroke: "#444" }, svg);
  const overlay = el("g", { id: "overlay" }, svg);

  function diamond(x, y, h, state, mark, parent) {
    const g = el("g", { class: "target " + state }, parent);
    el("path", { d: `M${x},${y - h} L${x + h},${y} L${x},${y + h} L${x - h},${y} Z`,
                 fill: state === "hidden" ? "#fff" : C.target, stroke: state === "hidden" ? C.target : "#fff",
                 "stroke-width": 1.5, "stroke-dasharray": state === "hidden" ? "3,2" : "none" }, g);
    el("text", { x: x, y: y + h * 0.4, "text-anchor": "middle", "font-size": Math.round(h * 1.1), "font-weight": "bold",
                 fill: state === "hidden" ? C.target : "#fff" }, g).textContent = state === "serviced" ? "\u2713" : mark;
    return g;
  }
  function targetState(k, r, c) {
    const s = serviceStep(r, c);
    if (s >= 0 && s <= k) return "serviced";
    const m = steps[k].knowledge[r][c];
    return m && m.level === 0 ? "identified" : "hidden";
  }
  function label(x, y, text, colour, parent) {
    el("rect", { x: x, y: y, width: text.length * S * 0.095 + 4, height: S * 0.17, fill: "#fff", "fill-opacity": 0.85 }, parent);
    el("text", { x: x + 2, y: y + S * 0.135, "font-size": Math.round(S * 0.13), "font-weight": "bold", fill: colour }, parent).textContent = text;
  }

  // The step's energies exactly as the trace gives them (SPEC sections 5 and 7): energy_left always; the
  // motion and service parts, each a bar against its share of the split, when the policy splits
  // the energy; one bar against E when it keeps one pool.
  function energyBar(label, id, value, max) {
    const row = html("div", undefined, "energy-bar");
    const track = html("span", undefined, "energy-track"), fill = html("span", undefined, "energy-fill");
    fill.style.width = (max > 0 ? 100 * Math.max(0, Math.min(1, value / max)) : 0) + "%";
    track.appendChild(fill);
    const number = html("span", String(value)), amount = html("span");
    number.id = id;
    amount.append(number, " of " + max);
    row.append(html("span", label, "energy-name"), track, amount);
    return row;
  }
  function showEnergies(st) {
    const box = document.getElementById("energies"), a = T.allocation;
    box.replaceChildren();
    if (known(st.motion_energy_left)) {
      const total = html("div", "energy left ");
      const number = html("span", String(st.energy_left));
      number.id = "energy-left";
      total.appendChild(number);
      box.append(total, energyBar("motion", "motion-left", st.motion_energy_left, a.E_eps),
                 energyBar("service", "service-left", st.service_energy_left, a.E_kappa));
    } else {
      box.appendChild(energyBar("energy", "energy-left", st.energy_left, a.E));
    }
  }

  function render(k) {
    current = k;
    const st = steps[k];
    for (let r = 0; r < rows; ++r) {
      for (let c = 0; c < cols; ++c) {
        const i = r * cols + c, rect = cellRect[i];
        if (blocked(r, c)) {
          rect.setAttribute("fill", "url(#hatch)");
          valueText[i].textContent = "";
          knowText[i].textContent = "blocked";
          knowText[i].setAttribute("fill", "#eee");
          continue;
        }
        const v = st.rewards ? st.rewards[r][c] : null;
        // The goal step has no rewards; its cells show where the robot went (the visited colour).
        const fill = st.rewards ? colour(v)
                                : (steps.slice(0, k + 1).some(s => same(s.cell, [r, c])) ? V.colour.negative_at_min : C.noReward);
        rect.setAttribute("fill", fill);
        const ink = luminance(fill.startsWith("#") ? mix(fill, fill, 0) : fill) > 0.5 ? "#1a1a1a" : "#fff";
        valueText[i].textContent = fmt(v);
        valueText[i].setAttribute("fill", ink);
        const m = st.knowledge[r][c];
        knowText[i].textContent = S >= 44 ? pretty(m.symbol) : "";
        // Long symbols shrink to the cell width (DejaVu Sans averages ~0.6 em per character).
        knowText[i].setAttribute("font-size", Math.min(S * 0.14, (S - 6) / (0.6 * Math.max(1, knowText[i].textContent.length))).toFixed(1));
        knowText[i].setAttribute("fill", ink);
      }
    }
    while (overlay.firstChild) overlay.removeChild(overlay.firstChild);
    const gl = V.goal;
    el("rect", { x: PAD + gl[1] * S + 3, y: PAD + gl[0] * S + 3, width: S - 6, height: S - 6, fill: "none",
                 stroke: C.goal, "stroke-width": 3, "stroke-dasharray": "6,4" }, overlay);
    for (let r = 0; r < rows; ++r)
      for (let c = 0; c < cols; ++c)
        if (!blocked(r, c) && dist([r, c], st.cell) <= D)
          el("rect", { class: "sensing", x: PAD + c * S + 3, y: PAD + r * S + 3, width: S - 6, height: S - 6,
                       fill: "none", stroke: C.sensing, "stroke-width": 3 }, overlay);
    if (!same(V.start, V.goal)) label(PAD + V.start[1] * S + 2, PAD + V.start[0] * S + 2, "START", "#262626", overlay);
    label(PAD + gl[1] * S + 2, PAD + gl[0] * S + 2, "GOAL", C.goal, overlay);
    for (let r = 0; r < rows; ++r)
      for (let c = 0; c < cols; ++c) {
        const h = truth(r, c);
        if (h !== null && V.targets[h])
          diamond(PAD + c * S + S * 0.83, PAD + r * S + S * 0.16, S * 0.13, targetState(k, r, c), V.targets[h].mark, overlay);
      }
    if (st.plan) {
      const p = st.plan;
      for (let i = 1; i < p.length; ++i) {
        const x0 = cx(p[i - 1][1]), y0 = cy(p[i - 1][0]), x1 = cx(p[i][1]), y1 = cy(p[i][0]);
        const len = Math.hypot(x1 - x0, y1 - y0);
        if (len === 0) continue;
        const ux = (x1 - x0) / len, uy = (y1 - y0) / len, a = (i === 1 ? 0.2 : 0.09) * S, b = 0.09 * S;
        el("line", { class: "plan-arrow", x1: x0 + ux * a, y1: y0 + uy * a, x2: x1 - ux * b, y2: y1 - uy * b,
                     stroke: C.arrow, "stroke-width": 2, "marker-end": "url(#head)" }, overlay);
      }
      for (let i = 1; i < p.length; ++i)
        el("circle", { class: "plan-node", cx: cx(p[i][1]), cy: cy(p[i][0]), r: Math.max(2.5, S * 0.065),
                       fill: C.node, stroke: "#fff", "stroke-width": 1 }, overlay);
    }
    el("circle", { id: "robot", cx: cx(st.cell[1]), cy: cy(st.cell[0]), r: S * 0.13, fill: "#141419",
                   stroke: "#fff", "stroke-width": 2 }, overlay);
    el("circle", { cx: cx(st.cell[1]), cy: cy(st.cell[0]), r: S * 0.04, fill: C.sensing }, overlay);

    let title = "t = " + st.t;
    if (!st.plan && same(st.cell, V.goal)) title += " \u2014 goal reached";
    if (st.serviced) title += " \u2014 serviced " + pretty(st.serviced.symbol) + " (+" + fmt(st.serviced.reward) + ")";
    document.getElementById("title").textContent = title;
    showEnergies(st);
    const info = [["cell", "[" + st.cell.join(", ") + "]"],
                  ["plan length", st.plan ? (st.plan.length - 1) + " moves to the goal" : "none (at the goal)"],
                  ["objective J", st.objective === null || st.objective === undefined ? "\u2014" : fmt(st.objective)],
                  ["bound", st.bound === null || st.bound === undefined ? "\u2014" : fmt(st.bound)],
                  ["proven optimal", st.proven_optimal === null || st.proven_optimal === undefined ? "\u2014" : String(st.proven_optimal)],
                  ["solve time", st.solve_ms === null || st.solve_ms === undefined ? "\u2014" : fmt(st.solve_ms) + " ms"]];
    if (known(st.decide_ms)) info.push(["decide time", fmt(st.decide_ms) + " ms"]);
    const table = document.getElementById("step-info");
    table.replaceChildren();
    for (const [a, b] of info) {
      const tr = table.insertRow();
      tr.insertCell().textContent = a;
      tr.insertCell().textContent = b;
    }
    const sv = document.getElementById("serviced");
    sv.replaceChildren();
    let total = 0;
    for (let j = 0; j <= k; ++j)
      if (steps[j].serviced) {
        total += steps[j].serviced.reward;
        sv.appendChild(html("div", "t = " + steps[j].t + ": " + pretty(steps[j].serviced.symbol) + " at [" +
                                   steps[j].cell.join(", ") + "], +" + fmt(steps[j].serviced.reward), "serviced-item"));
      }
    sv.appendChild(html("div")).appendChild(html("b", "service reward: " + fmt(total)));
    document.getElementById("slider").value = k;
    document.getElementById("step-index").textContent = k + 1;
  }

  const tip = document.getElementById("tooltip");
  // The hover text, one string per line; the first is the heading.
  function tipLines(r, c) {
    const st = steps[current];
    const lines = ["cell [" + r + ", " + c + "]"];
    if (blocked(r, c)) return lines.concat(["blocked: not traversable, no symbol"]);
    const m = st.knowledge[r][c];
    lines.push(m.symbol === null ? "knowledge: unobserved (root, level " + m.level + ")"
                                 : "knowledge: " + pretty(m.symbol) + " (level " + m.level + ")");
    lines.push("reward: " + (st.rewards ? fmt(st.rewards[r][c]) : "\u2014 (no planning at the goal)"));
    const chain = T.environment[r][c].map(pretty).join(" \u2192 ");
    const h = truth(r, c);
    lines.push("hidden truth: " + chain + (V.targets[h] ? " (target, " + targetState(current, r, c) + ")" : ""));
    const flags = [];
    if (dist([r, c], st.cell) <= D) flags.push("in sensing range");
    if (st.plan && st.plan.some(p => same(p, [r, c]))) flags.push("on the plan");
    if (flags.length) lines.push(flags.join(", "));
    return lines;
  }
  function showTip(r, c, ev) {
    tip.replaceChildren(...tipLines(r, c).map((line, i) => html("div", line, i === 0 ? "tip-head" : "tip-line")));
    tip.style.display = "block";
    tip.dataset.cell = r + "," + c;
    moveTip(ev);
  }
  function moveTip(ev) { tip.style.left = (ev.clientX + 14) + "px"; tip.style.top = (ev.clientY + 14) + "px"; }
  function hideTip() { tip.style.display = "none"; }

  function setPlaying(on) {
    const btn = document.getElementById("play");
    if (on && !timer) {
      if (current === steps.length - 1) render(0);
      timer = setInterval(() => { if (current + 1 < steps.length) render(current + 1); else setPlaying(false); }, 800);
      btn.textContent = "Pause";
    } else if (!on && timer) {
      clearInterval(timer);
      timer = null;
      btn.textContent = "Play";
    }
  }

  function buildStatic() {
    const a = T.allocation, res = T.result;
    const cellsFree = T.environment.flat().filter(x => x !== null).length;
    const summary = document.getElementById("summary");
    const split = known(a.E_kappa) ? ", E_kappa " + a.E_kappa + ", E_eps " + a.E_eps : " (one energy pool)";
    summary.replaceChildren();
    if (T.policy && typeof T.policy.name === "string") {
      summary.appendChild(document.createTextNode("Policy "));
      summary.appendChild(html("span", T.policy.name)).id = "policy";
      summary.appendChild(document.createTextNode(". "));
    }
    summary.appendChild(document.createTextNode(
      rows + "x" + cols + " grid (" + (rows * cols) + " cells, " + cellsFree + " free), D = " + D +
      ", " + steps.length + " steps. Energy E = " + a.E + ": E_goal " + a.E_goal + split +
      ". Result: " + (res.reached_goal ? "reached the goal" : "did not reach the goal") +
      ", service reward " + fmt(res.service_reward) + ", " + res.targets_serviced + " targets serviced."));
    summary.dataset.cells = rows * cols;
    summary.dataset.steps = steps.length;
    document.getElementById("step-count").textContent = steps.length;
    const slider = document.getElementById("slider");
    slider.max = steps.length - 1;
    slider.addEventListener("input", () => render(Number(slider.value)));
    document.getElementById("play").addEventListener("click", () => setPlaying(!timer));
    document.getElementById("prev").addEventListener("click", () => render(Math.max(0, current - 1)));
    document.getElementById("next").addEventListener("click", () => render(Math.min(steps.length - 1, current + 1)));
    document.addEventListener("keydown", ev => {
      if (ev.key === "ArrowRight") render(Math.min(steps.length - 1, current + 1));
      else if (ev.key === "ArrowLeft") render(Math.max(0, current - 1));
      else if (ev.key === " ") { setPlaying(!timer); ev.preventDefault(); }
    });
    // Colour bar: the same stops as the pictures, bottom = vmin, top = vmax.
    const cm = V.colour, span = cm.vmax - cm.vmin, zero = 100 * cm.vmax / span;
    const parts = cm.positive.slice().reverse().map(s => s[1] + " " + (zero * (1 - s[0])).toFixed(2) + "%");
    parts.push(cm.negative_near_zero + " " + zero.toFixed(2) + "%", cm.negative_at_min + " 100%");
    document.getElementById("bar-gradient").style.background = "linear-gradient(to bottom, " + parts.join(", ") + ")";
    const labels = document.getElementById("bar-labels");
    const ticks = [cm.vmax, cm.vmax / 2, 0];
    for (const v of ticks) {
      const s = document.createElement("span");
      s.style.top = (100 * (cm.vmax - v) / span) + "%";
      s.textContent = "\u2013 " + fmt(v);
      labels.appendChild(s);
    }
    const low = document.createElement("span");
    low.style.top = "100%";
    low.textContent = "\u2013 " + fmt(cm.vmin) + (cm.vmin === -1 ? " visited" : "");
    labels.appendChild(low);
    const key = document.getElementById("key");
    // Icons are styled through the CSSOM (allowed by the page's policy, unlike style attributes).
    function swatch(css) {
      const s = html("span", undefined, "swatch");
      Object.assign(s.style, css);
      return s;
    }
    const entries = [
      [swatch({ borderRadius: "50%", background: "#141419", border: "2px solid #888" }), "robot"],
      [swatch({ borderRadius: "50%", background: C.node, transform: "scale(0.6)" }), "planned path (arrows) to the goal"],
      [swatch({ border: "3px solid " + C.sensing }), "in sensing range (distance \u2264 D = " + D + ")"],
      [swatch({ border: "2px dashed " + C.target, transform: "rotate(45deg) scale(0.8)" }), "target, hidden (not yet identified)"],
      [swatch({ background: C.target, transform: "rotate(45deg) scale(0.8)" }), "target, identified (\u2713 once serviced)"],
      [swatch({ border: "3px dashed " + C.goal }), "goal cell"],
      [swatch({ background: C.blocked }), "blocked cell"],
      [swatch({ background: cm.negative_at_min }), "visited cell (reward -1)"]];
    for (const name in V.targets) {
      const mark = html("b", V.targets[name].mark);
      mark.style.color = C.target;
      entries.push([mark, pretty(name) + ": reward " + fmt(V.targets[name].reward) + ", service energy " + V.targets[name].service_energy]);
    }
    for (const [icon, text] of entries) {
      const d = html("div", undefined, "key-row");
      d.append(icon, html("span", text, "key-text"));
      key.appendChild(d);
    }
  }

  // #selftest: step through every step and check what the page shows; the browser test reads
  // the verdict from #selftest-result (and fails on any console error).
  function selfTest() {
    const problems = [];
    const cells = document.querySelectorAll("rect.cell").length;
    if (cells !== rows * cols) problems.push("cells " + cells + " != " + rows * cols);
    for (let k = 0; k < steps.length; ++k) {
      render(k);
      const nodes = overlay.querySelectorAll("circle.plan-node").length;
      const want = steps[k].plan ? steps[k].plan.length - 1 : 0;
      if (nodes !== want) problems.push("step " + k + ": " + nodes + " plan nodes, want " + want);
      const robot = document.getElementById("robot");
      if (Number(robot.getAttribute("cx")) !== cx(steps[k].cell[1])) problems.push("step " + k + ": robot misplaced");
      if (document.getElementById("step-index").textContent !== String(k + 1)) problems.push("step " + k + ": index not shown");
    }
    const free = cellRect.find(r => !r.classList.contains("blocked"));
    free.dispatchEvent(new MouseEvent("mouseenter", { clientX: 10, clientY: 10 }));
    const shown = Array.from(tip.children, e => e.textContent);
    if (shown.length < 4 || !shown[1].startsWith("knowledge: ") || !shown[2].startsWith("reward: ") ||
        !shown[3].startsWith("hidden truth: ")) problems.push("hover shows no cell details");
    hideTip();
    const out = document.getElementById("selftest-result");
    out.dataset.cells = cells;
    out.dataset.steps = steps.length;
    out.textContent = problems.length ? "SELFTEST FAIL " + problems.join("; ")
                                      : "SELFTEST PASS cells=" + cells + " steps=" + steps.length;
    if (problems.length) console.error(out.textContent);
  }

  buildStatic();
  const hash = window.location.hash;
  const m = hash.match(/step=(\d+)/);
  render(m ? Math.min(steps.length - 1, Number(m[1])) : 0);
  if (hash.indexOf("selftest") >= 0) {
    selfTest();
    render(m ? Math.min(steps.length - 1, Number(m[1])) : 0);
  }
  // #hover=R,C: hover that cell as a mouse would and leave its details shown (for tests).
  const h = hash.match(/hover=(\d+),(\d+)/);
  if (h && Number(h[1]) < rows && Number(h[2]) < cols)
    cellRect[Number(h[1]) * cols + Number(h[2])].dispatchEvent(new MouseEvent("mouseenter", { clientX: 10, clientY: 10 }));
})();
)eisp_js";
  return script;
}

}  // namespace eisp::render
