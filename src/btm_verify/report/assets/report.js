/* btm-verify HTML report: draws the embedded JSON (script#report-data).
 * Safety: every string from the model is put in the page with textContent or
 * setAttribute (never innerHTML); links only to file:/http(s): URLs.
 * Steps: one per tick (the state before it, the nodes it ran, the state after
 * it), plus "end" (the final state) for a finite path. A lasso's last tick is
 * followed by its loop-start tick again. Keys: ←/→ step, Home/End, space play,
 * L play the loop. */
(function () {
  "use strict";
  const SVGNS = "http://www.w3.org/2000/svg";
  const DATA = JSON.parse(document.getElementById("report-data").textContent);
  const BOX_H = 36, SYM_W = 14;  /* layout.py: BOX_H, SYMBOL */
  const STATUS_LABEL = { success: "success", failure: "failure", running: "running", none: "not ticked" };
  const SYMBOL = { success: "\u2713", failure: "\u2717", running: "\u2026", none: "\u00b7" };

  function el(tag, attrs, ...kids) { return build(document.createElement(tag), attrs, kids); }
  function sv(tag, attrs, ...kids) { return build(document.createElementNS(SVGNS, tag), attrs, kids); }
  function build(node, attrs, kids) {
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v !== null && v !== undefined && v !== false) node.setAttribute(k, String(v));
    }
    for (const kid of kids.flat(Infinity)) {
      if (kid === null || kid === undefined || kid === false) continue;
      node.appendChild(typeof kid === "object" ? kid : document.createTextNode(String(kid)));
    }
    return node;
  }
  function fmt(v) {
    if (v === null || v === undefined) return "\u2014";
    if (typeof v === "boolean") return v ? "true" : "false";
    if (Array.isArray(v)) return "{" + v.map(fmt).join(", ") + "}";
    return String(v);
  }
  const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
  const plural = (n, w) => `${n} ${w}${n === 1 ? "" : "s"}`;

  /* ---------------------------------------------------------------- source links */
  const SRC = DATA.source || { lines: {} };
  const SAFE_URL = typeof SRC.url === "string" && /^(file|https?):/i.test(SRC.url) ? SRC.url : null;  // the model
  function where(line) { return line ? `${SRC.path}:${line}` : SRC.path; }
  const safeUrl = (url) => (typeof url === "string" && /^(file|https?):/i.test(url) ? url : null);
  function srcLink(text, line, cls, place) {
    /* a link to `line` of the model, or to place = {path, line, url} (a spec in a spec file) */
    const url = place ? safeUrl(place.url) : SAFE_URL, ln = place ? place.line : line;
    const attrs = { class: cls || "src", title: ln ? `${place ? place.path : SRC.path}:${ln}` : "" };
    if (url && ln) attrs.href = `${url}#L${ln}`;
    return el(url && ln ? "a" : "span", attrs, text);
  }

  /* ---------------------------------------------------------------- header and spec table */
  function header() {
    const eng = DATA.engine || {};
    const facts = [
      ["model", DATA.model], ["file", DATA.file],
      ["engine", [eng.name, eng.version].filter(Boolean).join(" ") + (eng.path ? ` (${eng.path})` : "")],
      ["without monitors", (DATA.without_monitors || []).join(", ")],
      ["generated", DATA.generated],
    ].filter(([, v]) => v);
    return el("header", {},
      el("h1", {}, DATA.title || "btm-verify report"),
      el("dl", { class: "facts" }, facts.map(([k, v]) => [el("dt", {}, k), el("dd", {}, v)])));
  }

  function specTable(select) {
    const engine = [DATA.engine && DATA.engine.name, DATA.engine && DATA.engine.version].filter(Boolean).join(" ");
    const rows = (DATA.results || []).map((r, i) => {
      const t = r.trace;
      const cex = t ? `${plural(t.ticks.length, "tick")}${t.loop_start !== null && t.loop_start !== undefined ? ", lasso" : ""}${t.confirmed ? ", confirmed" : ""}` : "\u2014";
      const verdict = r.verdict === "unknown" && r.bound ? `unknown (no counterexample \u2264 ${r.bound})` : r.verdict;
      const tr = el("tr", { class: `verdict-${r.verdict}`, "data-spec": r.spec },
        el("td", {}, srcLink(r.spec, null, "spec-name", (DATA.spec_lines || {})[r.spec] || {})),
        el("td", {}, r.kind), el("td", { class: "verdict" }, verdict), el("td", {}, engine), el("td", {}, r.method),
        el("td", { class: "num" }, typeof r.seconds === "number" ? r.seconds.toFixed(2) : fmt(r.seconds)),
        el("td", {}, t ? el("button", { type: "button", class: "show-trace", "data-index": i }, cex) : cex),
        el("td", { class: "message" }, r.verdict === "violated" ? "" : r.message || ""));
      return tr;
    });
    for (const m of DATA.not_checked || []) {
      rows.push(el("tr", { class: "verdict-unknown", "data-spec": m.spec }, el("td", {}, m.spec), el("td", {}, ""),
        el("td", { class: "verdict" }, "not checked"), el("td", {}, engine), el("td", {}, ""), el("td", {}, ""),
        el("td", {}, "\u2014"), el("td", { class: "message" }, m.message)));
    }
    const table = el("table", { id: "specs", class: "grid-table" },
      el("thead", {}, el("tr", {}, ["spec", "kind", "verdict", "engine", "method", "seconds", "counterexample", "message"].map((h) => el("th", {}, h)))),
      el("tbody", {}, rows));
    table.addEventListener("click", (ev) => {
      const b = ev.target.closest("button.show-trace");
      if (b) select(Number(b.dataset.index));
    });
    return el("section", {}, el("h2", {}, "Specs"), table);
  }

  /* ---------------------------------------------------------------- steps of a trace */
  function stepsOf(trace) {
    const n = trace.ticks.length, loop = trace.loop_start;
    const hasEnd = (loop === null || loop === undefined) && Object.keys(trace.final_state || {}).length > 0;
    const after = (i) => (i + 1 < n ? trace.ticks[i + 1].state : loop !== null && loop !== undefined ? trace.ticks[loop].state : hasEnd ? trace.final_state : null);
    const steps = trace.ticks.map((t, i) => ({ kind: "tick", index: i, tick: t, before: t.state, after: after(i) }));
    if (hasEnd) steps.push({ kind: "end", index: n, tick: null, before: trace.final_state, after: null });
    return steps;
  }
  const isLasso = (trace) => trace.loop_start !== null && trace.loop_start !== undefined;

  /* ---------------------------------------------------------------- the tree diagram */
  function treeSvg(onPick) {
    const tree = DATA.tree;
    const byId = {};
    tree.nodes.forEach((n) => { byId[n.id] = n; });
    const svg = sv("svg", { id: "tree", width: tree.width, height: tree.height, viewBox: `0 0 ${tree.width} ${tree.height}`, role: "img", "aria-label": "behavior tree" });
    const edges = sv("g", { class: "edges" }), nodes = sv("g", { class: "nodes" });
    const parts = {};
    for (const n of tree.nodes) {
      if (n.parent !== null && byId[n.parent]) {
        const p = byId[n.parent], y0 = p.y + BOX_H / 2, y1 = n.y - BOX_H / 2, ym = (y0 + y1) / 2;
        const edge = sv("path", { class: "edge", "data-child": n.id, d: `M${p.x},${y0} C${p.x},${ym} ${n.x},${ym} ${n.x},${y1}` });
        edges.appendChild(edge);
      }
      const title = sv("title", {}, `${n.name} (${n.kind}${n.detail ? ", " + n.detail : ""})${n.line ? " \u2014 " + where(n.line) : ""}`);
      const g = sv("g", { class: "node st-none", "data-id": n.id, "data-status": "none", transform: `translate(${n.x - n.w / 2},${n.y - BOX_H / 2})`, tabindex: -1 },
        title,
        sv("rect", { width: n.w, height: BOX_H, rx: 6 }),
        sv("text", { class: "name", x: (n.w + SYM_W) / 2, y: 15 }, n.name),
        sv("text", { class: "kind", x: (n.w + SYM_W) / 2, y: 29 }, n.kind + (n.detail ? " \u00b7 " + n.detail : "")),
        sv("text", { class: "sym", x: 9, y: 15 }, ""));
      g.addEventListener("click", () => onPick(n.id));
      nodes.appendChild(g);
      parts[n.id] = { g, sym: g.lastChild, edge: edges.lastChild && edges.lastChild.dataset.child === n.id ? edges.lastChild : null };
    }
    svg.append(edges, nodes);
    return { svg, parts, byId };
  }

  function paintTree(tree, step) {
    const status = {};
    if (step.tick) step.tick.nodes.forEach((r) => { status[r.id] = r.status || "none"; });
    for (const [id, p] of Object.entries(tree.parts)) {
      const s = status[id] || "none";
      if (p.g.dataset.status !== s) {
        p.g.dataset.status = s;
        p.g.setAttribute("class", `node st-${s}${p.g.classList.contains("picked") ? " picked" : ""}`);
        p.sym.textContent = s === "none" ? "" : SYMBOL[s];
        if (p.edge) p.edge.setAttribute("class", s === "none" ? "edge" : "edge ticked");
      }
    }
  }

  /* ---------------------------------------------------------------- the grid view */
  function gridView(view, trace, steps, k) {
    const states = steps.map((s) => s.before);
    const pos = (s) => (s && Number.isInteger(s[view.x]) && Number.isInteger(s[view.y]) ? [s[view.x], s[view.y]] : null);
    const goal = (s) => (s && view.goal_x && view.goal_y && Number.isInteger(s[view.goal_x]) && Number.isInteger(s[view.goal_y]) ? [s[view.goal_x], s[view.goal_y]] : null);
    const cell = Math.max(6, Math.min(28, Math.floor(360 / Math.max(view.width, view.height))));
    const W = view.width * cell, H = view.height * cell;
    const cx = (p) => p[0] * cell + cell / 2, cy = (p) => (view.height - 1 - p[1]) * cell + cell / 2;
    const obstacles = new Set(view.obstacles.map((c) => c.join(",")));
    const svg = sv("svg", { class: "gridview", width: W + 2, height: H + 2, viewBox: `-1 -1 ${W + 2} ${H + 2}`, role: "img", "aria-label": "grid view" });
    svg.appendChild(sv("rect", { class: "free", x: 0, y: 0, width: W, height: H }));
    const lines = sv("g", { class: "gridlines" });
    for (let i = 1; i < view.width; i++) lines.appendChild(sv("line", { x1: i * cell, y1: 0, x2: i * cell, y2: H }));
    for (let j = 1; j < view.height; j++) lines.appendChild(sv("line", { x1: 0, y1: j * cell, x2: W, y2: j * cell }));
    svg.appendChild(lines);
    for (const [x, y] of view.obstacles) svg.appendChild(sv("rect", { class: "obstacle", x: x * cell, y: (view.height - 1 - y) * cell, width: cell, height: cell }));
    const path = states.slice(0, k + 1).map(pos);
    const loop = isLasso(trace) ? trace.loop_start : null;
    path.forEach((p, i) => {
      if (p && loop !== null && i >= loop) svg.appendChild(sv("rect", { class: "loopcell", x: p[0] * cell + 2, y: (view.height - 1 - p[1]) * cell + 2, width: cell - 4, height: cell - 4 }));
    });
    const pts = path.filter(Boolean).map((p) => `${cx(p)},${cy(p)}`).join(" ");
    if (pts) svg.appendChild(sv("polyline", { class: "path", points: pts }));
    states.slice(0, k).map(goal).forEach((g) => { if (g) svg.appendChild(sv("circle", { class: "oldgoal", cx: cx(g), cy: cy(g), r: cell * 0.18 })); });
    const g = goal(states[k]);
    if (g) svg.appendChild(sv("rect", { class: "goal", x: g[0] * cell + cell * 0.15, y: (view.height - 1 - g[1]) * cell + cell * 0.15, width: cell * 0.7, height: cell * 0.7, rx: 2 }));
    if (path[0]) svg.appendChild(sv("text", { class: "start", x: cx(path[0]), y: cy(path[0]) + cell * 0.3 }, "S"));
    const next = pos(steps[k].after), here = path[k];
    if (next && here && !same(next, here)) {
      svg.appendChild(sv("line", { class: "next", x1: cx(here), y1: cy(here), x2: cx(next), y2: cy(next) }));
      svg.appendChild(sv("circle", { class: "nextpos", cx: cx(next), cy: cy(next), r: cell * 0.25 }));
    }
    const crash = here && obstacles.has(here.join(","));
    if (here) {
      const drone = sv("g", { class: crash ? "drone crash" : "drone" }, sv("circle", { cx: cx(here), cy: cy(here), r: cell * 0.36 }));
      if (crash) drone.appendChild(sv("path", { d: `M${cx(here) - cell * 0.22},${cy(here) - cell * 0.22} l${cell * 0.44},${cell * 0.44} m0,${-cell * 0.44} l${-cell * 0.44},${cell * 0.44}` }));
      svg.appendChild(drone);
    }
    svg.dataset.drone = here ? here.join(",") : "";
    svg.dataset.crash = crash ? "true" : "false";
    const words = [];
    if (here) words.push(`drone at (${here.join(", ")})` + (crash ? ", ON AN OBSTACLE" : ""));
    if (next && here && !same(next, here)) words.push(`moves to (${next.join(", ")})`);
    if (g) words.push(`destination (${g.join(", ")})` + (obstacles.has(g.join(",")) ? " (an obstacle)" : ""));
    const legend = el("p", { class: "legend" },
      el("span", { class: "lg obstacle" }), "obstacle ", el("span", { class: "lg path" }), "path ",
      el("span", { class: "lg loopcell" }), "loop ", el("span", { class: "lg drone" }), "drone ",
      el("span", { class: "lg crash" }), "crash ", el("span", { class: "lg goal" }), "destination ",
      el("span", { class: "lg nextpos" }), "after this tick");
    return el("div", { class: "view", "data-view": "grid" },
      el("h3", {}, `grid ${view.width}\u00d7${view.height}`), el("p", { class: "caption" }, words.join(", ")), svg, legend);
  }

  /* ---------------------------------------------------------------- side panels */
  function varsTable(trace, step) {
    const names = Object.keys(step.before || {});
    const derived = new Set(trace.derived || []);
    const rows = names.map((v) => {
      const changed = step.after !== null && !same(step.before[v], step.after[v]);
      return el("tr", { class: changed ? "changed" : null, "data-var": v, "data-changed": changed ? "true" : "false" },
        el("th", { scope: "row" }, v, derived.has(v) ? el("small", { title: "not kept as state by the model checker" }, " derived") : null),
        el("td", { class: "before" }, fmt(step.before[v])),
        step.after === null ? null : el("td", { class: "after" }, (changed ? "\u2192 " : "") + fmt(step.after[v])));
    });
    const head = step.kind === "end" ? ["variable", "final state"] : step.after === null ? ["variable", "before the tick"] : ["variable", "before the tick", "after it"];
    return el("table", { id: "vars", class: "grid-table" },
      el("thead", {}, el("tr", {}, head.map((h) => el("th", {}, h)))), el("tbody", {}, rows));
  }

  function kvTable(id, entries, empty) {
    if (!entries.length) return el("p", { id, class: "empty" }, empty);
    return el("table", { id, class: "grid-table" }, el("tbody", {}, entries.map(([k, v]) => el("tr", { "data-key": k }, el("th", { scope: "row" }, k), el("td", {}, fmt(v))))));
  }

  function monitorTable(step) {
    const uses = step.tick ? step.tick.monitors : [];
    if (!uses.length) return el("p", { id: "monitors", class: "empty" }, "no monitor step in this tick");
    return el("table", { id: "monitors", class: "grid-table" },
      el("thead", {}, el("tr", {}, ["monitor", "step", "in node", "state", "verdict"].map((h) => el("th", {}, h)))),
      el("tbody", {}, uses.map((m) => el("tr", { "data-monitor": m.monitor },
        el("th", { scope: "row" }, m.monitor), el("td", {}, m.mode), el("td", {}, m.node),
        el("td", {}, m.mode === "commit" ? `${fmt(m.before)} \u2192 ${fmt(m.after)}` : `${fmt(m.before)} (not advanced)`),
        el("td", { class: `mv mv-${m.verdict}` }, m.verdict)))));
  }

  function tickLog(tree, step) {
    const list = el("ol", { id: "ticklog" });
    if (!step.tick) { list.appendChild(el("li", { class: "empty" }, "the final state: no tick runs")); return list; }
    if (!step.tick.ticked) list.appendChild(el("li", { class: "empty" }, "the prerequisite is false: the tree is not ticked"));
    const byNode = {};
    [...step.tick.writes.map((w) => ({ w, order: w.order })), ...step.tick.monitors.map((m) => ({ m, order: m.order }))]
      .sort((a, b) => a.order - b.order)
      .forEach((e) => { const node = (e.w || e.m).node; (byNode[node] = byNode[node] || []).push(e); });
    const stepItem = (e) => e.w
      ? el("li", { class: "write", "data-var": e.w.var }, `${e.w.var}: ${fmt(e.w.old)} \u2192 ${fmt(e.w.new)}`)
      : el("li", { class: "mstep" }, `${e.m.mode} ${e.m.monitor} \u2192 `, el("span", { class: `mv mv-${e.m.verdict}` }, e.m.verdict));
    for (const r of step.tick.nodes) {
      const n = tree.byId[r.id];
      const item = el("li", { class: `run st-${r.status}`, style: `padding-left:${r.depth * 1.1}em`, "data-id": r.id },
        el("span", { class: "sym" }, SYMBOL[r.status] || "?"), " ", srcLink(r.name, n ? n.line : null, "node-link"), " ",
        el("small", {}, r.kind));
      const steps = byNode[r.id];
      delete byNode[r.id];
      if (steps) item.appendChild(el("ul", {}, steps.map(stepItem)));
      list.appendChild(item);
    }
    for (const [node, steps] of Object.entries(byNode)) {
      list.appendChild(el("li", { class: "run env" }, el("span", { class: "sym" }, "\u21bb"), " ", node, el("ul", {}, steps.map(stepItem))));
    }
    return list;
  }

  function nodeInfo(tree, id) {
    const n = tree.byId[id];
    if (!n) return el("div", { id: "node-info", class: "empty" }, "click a node of the tree to see it in the model");
    const lines = [];
    if (n.line) {
      for (let i = n.line - 2; i <= n.line + 2; i++) {
        const text = SRC.lines ? SRC.lines[String(i)] : undefined;
        if (text !== undefined) lines.push(el("div", { class: i === n.line ? "line here" : "line" }, el("span", { class: "ln" }, String(i)), text));
      }
    }
    return el("div", { id: "node-info", "data-id": n.id },
      el("p", {}, el("strong", {}, n.name), ` ${n.kind}${n.detail ? " (" + n.detail + ")" : ""}`, n.name !== n.id ? ` [${n.id}]` : "", " \u2014 ",
        n.line ? srcLink(where(n.line), n.line, "node-src") : "no source line"),
      lines.length ? el("pre", { class: "source" }, lines) : null);
  }

  /* ---------------------------------------------------------------- the viewer */
  function traceTitle(t) {
    const loop = isLasso(t) ? t.loop_start : null;
    return [el("strong", {}, `spec ${t.spec}`), ` (${t.kind}) `, el("span", { class: "verdict-violated verdict" }, String(t.verdict).toUpperCase()),
      `  counterexample of ${plural(t.ticks.length, "tick")}, ` + (loop !== null ? `lasso: ticks ${loop}..${t.ticks.length - 1} repeat forever` : "finite path"),
      t.without_monitors && t.without_monitors.length ? `  [without monitor ${t.without_monitors.join(", ")}]` : "",
      t.confirmed ? el("small", {}, "  confirmed: the interpreter replayed every tick to the same states") : "",
      t.note ? el("small", {}, "  " + t.note) : ""];
  }

  function stepLabel(trace, step) {
    if (step.kind === "end") return `end: the final state (after tick ${step.index - 1})`;
    const loop = isLasso(trace) ? trace.loop_start : null, last = trace.ticks.length - 1;
    return `tick ${step.index} of ${last}` + (loop !== null && step.index >= loop ? `  \u21ba in the loop (ticks ${loop}..${last})` : "")
      + (loop !== null && step.index === last ? `, then back to tick ${loop}` : "");
  }

  class Viewer {
    /* One counterexample at a time: the controls, the tree, the side panels. */
    constructor(root, traces) {
      this.traces = traces;
      this.trace = null; this.steps = []; this.k = 0; this.picked = null; this.timer = null; this.loopOnly = false;
      this.buildControls();
      this.treePane = el("div", { class: "pane tree-pane" });
      this.side = el("div", { class: "pane side" });
      const fit = el("label", { class: "fit" }, el("input", { type: "checkbox", id: "fit-tree" }), " fit tree to pane");
      fit.firstChild.addEventListener("change", (ev) => this.treePane.classList.toggle("fitted", ev.target.checked));
      this.section = el("section", { id: "viewer" }, el("h2", {}, "Counterexample"), this.tabs, this.title,
        el("div", { class: "controls" }, Object.values(this.buttons), this.slider, this.label),
        this.strip, el("div", { class: "panes" }, el("div", { class: "tree-col" }, fit, this.treePane), this.side));
      root.appendChild(this.section);
      this.tree = treeSvg((id) => this.pick(id));
      this.treePane.appendChild(this.tree.svg);
      if (DATA.tree.partial) this.treePane.appendChild(el("p", { class: "note" }, "Drawn without the model (its file is gone, or --no-view): the tree shows only the nodes that ran, in the order they ran."));
      document.addEventListener("keydown", (ev) => this.onKey(ev));
    }

    buildControls() {
      this.tabs = el("nav", { class: "tabs" }, this.traces.length > 1 ? this.traces.map((x) => el("button", { type: "button", class: "tab", "data-index": x.i }, x.r.spec)) : null);
      this.tabs.addEventListener("click", (ev) => { const b = ev.target.closest("button.tab"); if (b) this.select(Number(b.dataset.index)); });
      this.title = el("p", { class: "trace-title" });
      this.slider = el("input", { type: "range", id: "tick-slider", min: 0, max: 0, value: 0, "aria-label": "tick" });
      this.slider.addEventListener("input", () => { this.stop(); this.show(Number(this.slider.value)); });
      this.label = el("span", { id: "tick-label" });
      this.strip = el("div", { id: "strip", "aria-hidden": "true" });
      const btn = (id, text, tip, action) => {
        const b = el("button", { type: "button", id, title: tip }, text);
        b.addEventListener("click", action);
        return b;
      };
      this.buttons = {
        first: btn("first", "|\u25c0", "first tick (Home)", () => { this.stop(); this.show(0); }),
        prev: btn("prev", "\u25c0", "previous tick (\u2190)", () => { this.stop(); this.show(this.k - 1); }),
        play: btn("play", "\u25b6 play", "play the run (space)", () => this.togglePlay()),
        next: btn("next", "\u25b6", "next tick (\u2192)", () => { this.stop(); this.advance(); }),
        last: btn("last", "\u25b6|", "last step (End)", () => { this.stop(); this.show(this.steps.length - 1); }),
        loop: btn("play-loop", "\u21ba play loop", "play the lasso's loop forever (L)", () => this.play(true)),
      };
    }

    select(index) {
      const x = this.traces.find((t) => t.i === index) || this.traces[0];
      this.stop();
      this.trace = x.r.trace;
      this.steps = stepsOf(this.trace);
      this.tabs.querySelectorAll(".tab").forEach((b) => b.classList.toggle("on", Number(b.dataset.index) === x.i));
      this.title.replaceChildren(...traceTitle(this.trace));
      this.section.dataset.spec = this.trace.spec;
      this.slider.max = this.steps.length - 1;
      const loop = isLasso(this.trace) ? this.trace.loop_start : null;
      this.buttons.loop.disabled = loop === null;
      this.strip.replaceChildren(...this.steps.map((s, k) => {
        const inLoop = loop !== null && s.kind === "tick" && s.index >= loop;
        const c = el("span", { class: "cell" + (inLoop ? " loop" : "") + (s.kind === "end" ? " end" : ""), title: s.kind === "end" ? "end" : `tick ${s.index}` });
        c.addEventListener("click", () => { this.stop(); this.show(k); });
        return c;
      }));
      this.show(0);
    }

    show(k) {
      this.k = Math.max(0, Math.min(this.steps.length - 1, k));
      const step = this.steps[this.k], trace = this.trace;
      this.slider.value = this.k;
      this.label.textContent = stepLabel(trace, step);
      this.strip.querySelectorAll(".cur").forEach((c) => c.classList.remove("cur"));
      if (this.strip.children[this.k]) this.strip.children[this.k].classList.add("cur");
      paintTree(this.tree, step);
      document.body.dataset.step = String(this.k);
      document.body.dataset.stepKind = step.kind;
      const views = (DATA.views || []).filter((v) => v.kind === "grid").map((v) => gridView(v, trace, this.steps, this.k));
      const choices = step.tick ? Object.entries(step.tick.choices) : step.kind === "end" ? Object.entries(trace.final_choices || {}) : [];
      this.side.replaceChildren(...views,
        el("h3", {}, "Variables"), varsTable(trace, step),
        el("h3", {}, step.kind === "end" ? "Choices in the final state" : "Choices of the tick"), kvTable("choices", choices, "no choice"),
        el("h3", {}, "Monitor steps"), monitorTable(step),
        el("h3", {}, "Nodes that ran"), tickLog(this.tree, step),
        el("h3", {}, "Selected node"), nodeInfo(this.tree, this.picked));
    }

    pick(id) {
      const parts = this.tree.parts;
      if (this.picked && parts[this.picked]) parts[this.picked].g.classList.remove("picked");
      this.picked = id;
      if (parts[id]) parts[id].g.classList.add("picked");
      this.side.querySelector("#node-info").replaceWith(nodeInfo(this.tree, id));
    }

    advance() {
      const last = this.trace.ticks.length - 1;
      if (isLasso(this.trace) && this.k >= last) return this.show(this.trace.loop_start);  // the run goes on there
      if (!isLasso(this.trace) && this.k >= this.steps.length - 1) return this.stop();
      this.show(this.k + 1);
    }

    stop() {
      if (this.timer) clearInterval(this.timer);
      this.timer = null;
      this.buttons.play.textContent = "\u25b6 play";
      this.buttons.loop.classList.remove("on");
    }

    togglePlay() {
      if (this.timer && !this.loopOnly) this.stop();
      else this.play(false);
    }

    play(loopOnly) {
      const wasLoop = this.loopOnly && this.timer;
      this.stop();
      if (loopOnly && wasLoop) return;  // the loop button toggles
      this.loopOnly = loopOnly;
      if (loopOnly) {
        this.buttons.loop.classList.add("on");
        if (this.k < this.trace.loop_start) this.show(this.trace.loop_start);
      } else {
        this.buttons.play.textContent = "\u25ae\u25ae pause";
        if (!isLasso(this.trace) && this.k >= this.steps.length - 1) this.show(0);
      }
      this.timer = setInterval(() => this.advance(), 700);
    }

    onKey(ev) {
      const t = ev.target;
      if (ev.altKey || ev.ctrlKey || ev.metaKey || (t.tagName === "INPUT" && t.type !== "range" && t.type !== "checkbox")) return;
      const lasso = isLasso(this.trace);
      const keys = {
        ArrowRight: () => { this.stop(); this.advance(); }, ArrowLeft: () => { this.stop(); this.show(this.k - 1); },
        Home: () => { this.stop(); this.show(0); }, End: () => { this.stop(); this.show(this.steps.length - 1); },
        " ": () => this.togglePlay(), l: () => lasso && this.play(true), L: () => lasso && this.play(true),
      };
      if (keys[ev.key]) { ev.preventDefault(); keys[ev.key](); }
    }
  }

  function viewer(root) {
    const traces = (DATA.results || []).map((r, i) => ({ r, i })).filter((x) => x.r.trace);
    if (!traces.length) {
      root.appendChild(el("section", { id: "viewer" }, el("h2", {}, "Counterexamples"), el("p", { class: "empty" }, "none: no spec is violated")));
      return () => {};
    }
    const v = new Viewer(root, traces);
    return (index) => v.select(index);
  }

  function main() {
    const root = document.getElementById("app");
    let select = () => {};
    root.append(header(), specTable((i) => { select(i); document.getElementById("viewer").scrollIntoView(); }));
    select = viewer(root);
    const first = (DATA.results || []).findIndex((r) => r.trace);
    if (first >= 0) select(first);
    window.btmReport = { ready: performance.now(), select, data: DATA };
    document.body.dataset.ready = "true";
  }
  main();
})();
