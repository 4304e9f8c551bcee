// The deburr dashboard: the runs and jobs of a results database, kept up to
// date by polling; the selected run's convergence, best rules and best pass;
// the ticked runs compared; jobs submitted and cancelled with the token.
"use strict";

const POLL_MS = 2000;
const GENERATIONS_PAGE = 10000;  // the most the API answers at once
const TOKEN_KEY = "deburr.token";

const COLORS = {
  best: "#1f6fc5",
  mean: "#e08a1e",
  initial: "#d0862a",
  final: "#1f6fc5",
  line: "#2a9d4b",
  f1: "#c8372d",
  f2: "#6a4bc4",
};

const state = {
  runs: new Map(),         // id → run, as of the last poll
  jobs: new Map(),         // id → job, as of the last poll
  generations: new Map(),  // id → the run's generations fetched so far
  selected: null,          // the selected run's id
  firstView: false,        // whether the first runs listed still choose the selection
  compared: new Set(),     // ids of the runs ticked for the comparison
  passCase: 0,             // the case of the selected run's pass
  // What each view was last drawn from, so that a poll redraws only what changed.
  drawn: { convergence: null, comparison: null, best: null, pass: null },
};

// The charts, for whoever wants to inspect them (the browser test reads numRows()).
const charts = { convergence: null, surface: null, forces: null, comparison: null };
window.deburrCharts = charts;

const $ = (selector) => document.querySelector(selector);

// ---------------------------------------------------------------- the API

// A JSON answer of the API; a failure throws the server's error sentence.
async function api(path, options = {}) {
  const response = await fetch(path, options);
  const body = await response.json().catch(() => null);
  if (!response.ok) {
    throw new Error(body && body.error ? body.error : `${response.status} ${response.statusText}`);
  }
  return body;
}

function authHeaders(extra = {}) {
  const token = $("#token").value.trim();
  return token ? { ...extra, Authorization: `Bearer ${token}` } : extra;
}

function runPath(id) {
  return `/api/runs/${encodeURIComponent(id)}`;
}

// ---------------------------------------------------------------- formatting

// Like C's %g: `digits` significant digits, an exponent only for very small
// or large values, no trailing zeros; as the command line prints numbers.
function formatG(value, digits = 6) {
  if (value === null || value === undefined) return "–";
  if (!Number.isFinite(value)) return String(value);
  const [mantissa, exponentText] = value.toExponential(digits - 1).split("e");
  const exponent = Number(exponentText);
  if (exponent < -4 || exponent >= digits) {
    const sign = exponent < 0 ? "-" : "+";
    return `${trimZeros(mantissa)}e${sign}${String(Math.abs(exponent)).padStart(2, "0")}`;
  }
  return trimZeros(value.toFixed(digits - 1 - exponent));
}

function trimZeros(text) {
  return text.includes(".") ? text.replace(/\.?0+$/, "") : text;
}

// The generations after the initial population (generation 0) of a run or
// job that stores `stored`: 100 for a run of max_generations = 100, as
// `deburr runs` and `deburr jobs` count them.
function generationsAfterInitial(stored) {
  return Math.max(stored - 1, 0);
}

// `unit` follows the number; a table whose header names the unit passes "".
function formatPercent(fraction, unit = " %") {
  return fraction === null || fraction === undefined ? "–" : `${(fraction * 100).toFixed(1)}${unit}`;
}

function formatMm(metres, unit = " mm") {
  return metres === null || metres === undefined ? "–" : `${(metres * 1000).toFixed(3)}${unit}`;
}

// The tables' headers say the times are UTC.
function formatTime(iso) {
  return iso ? iso.replace("T", " ").replace(/(\.\d+)?Z$/, "") : "–";
}

// The header's clock, in the tables' time: UTC, 24-hour, saying so.
function formatClock(date) {
  return `${date.toISOString().slice(11, 19)} UTC`;
}

function formatBound(bound, open) {
  return bound === null ? open : formatG(bound);
}

// ---------------------------------------------------------------- DOM helpers

// An element with attributes (`class`, `data-*`, properties) and children.
function el(tag, attributes = {}, ...children) {
  const element = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (name === "class") element.className = value;
    else if (name.startsWith("data-") || name === "title") element.setAttribute(name, value);
    else element[name] = value;
  }
  element.append(...children);
  return element;
}

function setMessage(element, text, outcome) {
  element.textContent = text;
  element.dataset.outcome = outcome;
}

function statusBadge(cell, status, title = "") {
  cell.replaceChildren(el("span", { class: `badge status-${status}`, title }, status));
}

// Rows are updated in place, keyed by `keyAttribute`, so that a poll keeps
// ticked checkboxes and does not swallow a click in progress.
function syncRows(tbody, items, keyAttribute, makeRow, fillRow) {
  const old = new Map([...tbody.rows].map((row) => [row.getAttribute(keyAttribute), row]));
  items.forEach((item, i) => {
    const key = String(item.id);
    const row = old.get(key) || makeRow(item);
    old.delete(key);
    fillRow(row, item);
    if (tbody.rows[i] !== row) tbody.insertBefore(row, tbody.rows[i] || null);
  });
  old.forEach((row) => row.remove());
}

// A time as formatTime writes it, which may wrap between its date and its
// clock but never inside either.
function timeNodes(iso) {
  const [date, clock] = formatTime(iso).split(" ");
  if (!clock) return [date];
  return [el("span", { class: "nowrap" }, date), " ", el("span", { class: "nowrap" }, clock)];
}

// Text that may also wrap after each colon (a worker's host:pid:random).
function breakingAfterColons(text) {
  return text.split(/(?<=:)/).flatMap((part, i) => (i === 0 ? [part] : [el("wbr"), part]));
}

// Live work first, newest (the highest id) first within each group: the
// groups named in `liveGroups`, in their order, then everything else.
function liveFirst(items, groupOf, liveGroups) {
  const rank = (item) => {
    const i = liveGroups.indexOf(groupOf(item));
    return i < 0 ? liveGroups.length : i;
  };
  return [...items].sort((a, b) => rank(a) - rank(b) || b.id - a.id);
}

function cellsRow(count, attributes) {
  const row = el("tr", attributes);
  for (let i = 0; i < count; ++i) row.append(el("td"));
  return row;
}

// ---------------------------------------------------------------- charts

// Draws chart `name` into its container (#name-chart, its legend below in
// #name-legend), or a note when there is nothing to plot (dygraphs refuses an
// empty data set). A chart whose series changed is made anew rather than
// updated, so that no option of its old series lingers.
function drawChart(name, data, options, emptyNote) {
  const container = $(`#${name}-chart`);
  const legend = $(`#${name}-legend`);
  const chart = charts[name];
  const sameSeries = chart && JSON.stringify(chart.getLabels()) === JSON.stringify(options.labels);
  if (chart && (!sameSeries || data.length === 0)) {
    chart.destroy();
    charts[name] = null;
  }
  if (data.length === 0) {
    container.replaceChildren(el("p", { class: "empty" }, emptyNote));
    legend.replaceChildren();
    return;
  }
  if (charts[name]) {
    charts[name].updateOptions({ ...options, file: data });
    return;
  }
  if (typeof Dygraph === "undefined") {
    throw new Error("dygraphs did not load from /lib/dygraph.min.js");
  }
  container.replaceChildren();
  charts[name] = new Dygraph(container, data, {
    legend: "always",
    labelsDiv: legend,
    labelsSeparateLines: false,
    strokeWidth: 1.5,
    gridLineColor: "#e3e6ea",
    axisLineColor: "#9aa3ad",
    ...options,
  });
}

function xAxis() {
  return $("#x-evaluations").checked
    ? { key: "evaluations", label: "evaluations" }
    : { key: "gen", label: "generation" };
}

// One row per stored generation: the mean's band of ± one standard deviation
// and the best (a band of zero width, since dygraphs' customBars wants every
// series as [low, middle, high]).
function convergenceData(generations, x) {
  const band = (low, middle, high) => (middle === null ? null : [low, middle, high]);
  return generations.map((g) => [
    g[x.key],
    band(g.best, g.best, g.best),
    band(g.mean - g.stddev, g.mean, g.mean + g.stddev),
  ]);
}

function drawConvergence(run) {
  const x = xAxis();
  const generations = run ? state.generations.get(run.id) || [] : [];
  const key = run ? `${run.id}:${generations.length}:${x.key}` : "";
  if (key === state.drawn.convergence) return;
  drawChart("convergence", convergenceData(generations, x), {
    labels: [x.label, "best", "mean ± sd"],
    customBars: true,
    colors: [COLORS.best, COLORS.mean],
    xlabel: x.label,
    ylabel: "fitness",
  }, run ? "No generation stored yet." : "Select a run.");
  state.drawn.convergence = key;
}

// The ticked runs' best per generation (or per evaluation) on one x axis: a
// row per x value any of them has, null where a run has none.
function comparisonData(runs, x) {
  const rows = new Map();
  runs.forEach((run, i) => {
    for (const g of state.generations.get(run.id) || []) {
      const value = g[x.key];
      if (!rows.has(value)) rows.set(value, [value, ...runs.map(() => null)]);
      rows.get(value)[i + 1] = g.best;
    }
  });
  return [...rows.values()].sort((a, b) => a[0] - b[0]);
}

function comparedRuns() {
  return [...state.compared].filter((id) => state.runs.has(id)).sort((a, b) => a - b)
    .map((id) => state.runs.get(id));
}

function drawComparison() {
  const x = xAxis();
  const runs = comparedRuns();
  const held = (run) => (state.generations.get(run.id) || []).length;
  const key = runs.map((r) => `${r.id}:${held(r)}`).join(",") + x.key;
  if (key === state.drawn.comparison) return;
  drawChart("comparison", comparisonData(runs, x), {
    labels: [x.label, ...runs.map((r) => `#${r.id} ${r.name}`)],
    connectSeparatedPoints: true,
    xlabel: x.label,
    ylabel: "best fitness",
  }, "Tick runs in the table to compare them.");
  $("#comparison-chart").dataset.runs = runs.map((r) => r.id).join(",");
  state.drawn.comparison = key;
}

// Heights above the desired line in mm (above 0: burr left; below: gouge)
// against x2 in mm, the surface before and after the pass.
function surfaceData(pass) {
  const { x2, initial, final } = pass.surface;
  const height = (s) => (pass.desired_line - s) * 1000;
  return x2.map((x, i) => [x * 1000, height(initial[i]), height(final[i]), 0]);
}

function drawPass(pass) {
  drawChart("surface", surfaceData(pass), {
    labels: ["x2 (mm)", "initial", "final", "desired line"],
    colors: [COLORS.initial, COLORS.final, COLORS.line],
    series: { "desired line": { strokePattern: [6, 4] } },
    yRangePad: 8,  // keeps the desired line clear of the x axis
    xlabel: "x2 (mm)",
    ylabel: "height above the line (mm)",
  }, "The pass has no surface.");
  const { t, F1, F2 } = pass.trace;
  drawChart("forces", t.map((time, i) => [time, F1[i], F2[i]]), {
    labels: ["t (s)", "F1 (N)", "F2 (N)"],
    colors: [COLORS.f1, COLORS.f2],
    includeZero: true,
    yRangePad: 8,
    xlabel: "t (s)",
    ylabel: "force (N)",
  }, "The pass has no trace.");
}

// Until the selected run's best arrives, nothing of another run's stays shown.
function clearBest(note) {
  for (const name of ["surface", "forces"]) drawChart(name, [], {}, note);
  $("#pass-summary").textContent = "";
  $("#pass-case-label").hidden = true;
  $("#rules").replaceChildren(el("p", { class: "empty" }, note));
  $("#rules-source").textContent = "";
  renderHeldOut(null);
}

// ---------------------------------------------------------------- runs

// The status to show: a run the API calls stale (running, but its lease not
// held: its process is gone) shows as such.
function runStatus(run) {
  return run.stale ? "stale" : run.status;
}

function makeRunRow(run) {
  const row = cellsRow(14, { "data-run-id": run.id });
  const tick = el("input", { type: "checkbox", title: "Compare this run" });
  tick.addEventListener("change", () => {
    if (tick.checked) state.compared.add(run.id);
    else state.compared.delete(run.id);
    refresh();
  });
  row.cells[0].append(tick);
  for (const i of [7, 8, 9, 10, 11, 12]) row.cells[i].className = "num";
  row.cells[2].className = "name";
  for (const i of [6, 13]) row.cells[i].className = "text";
  row.addEventListener("click", (event) => {
    if (event.target !== tick) location.hash = `run=${run.id}`;
  });
  return row;
}

function fillRunRow(row, run) {
  const status = runStatus(run);
  // The checkbox (0), the status badge (5) and the time (13) are not plain text.
  const texts = [null, run.id, run.name, run.optimizer, run.objective, null, run.cases.join(", "),
    run.seed, run.generations > 0 ? generationsAfterInitial(run.generations) : "–",
    run.evaluations, formatG(run.best),
    formatPercent(run.best_removed_frac, ""), formatMm(run.best_max_burr_left, "")];
  texts.forEach((text, i) => {
    if (text !== null && row.cells[i].textContent !== String(text)) row.cells[i].textContent = text;
  });
  if (row.cells[13].textContent !== formatTime(run.updated_at)) {
    row.cells[13].replaceChildren(...timeNodes(run.updated_at));
  }
  if (row.dataset.status !== status) {
    const title = status === "stale"
      ? "Its process died without stopping it: 'deburr resume' continues it"
      : run.stop_reason || "";
    statusBadge(row.cells[5], status, title);
    row.dataset.status = status;
  }
  row.cells[0].firstChild.checked = state.compared.has(run.id);
  row.classList.toggle("selected", run.id === state.selected);
}

// Running runs, then stale ones (which 'deburr resume' would continue), then
// the rest (the hint under the table says so).
function renderRuns(runs) {
  state.runs = new Map(runs.map((run) => [run.id, run]));
  const ordered = liveFirst(runs, runStatus, ["running", "stale"]);
  syncRows($("#runs tbody"), ordered, "data-run-id", makeRunRow, fillRunRow);
}

function runSummary(run) {
  const parts = [
    `${run.optimizer}, ${run.objective} objective`,
    `seed ${run.seed}`,
    `cases ${run.cases.join(", ")}`,
    `${generationsAfterInitial(run.generations)} generations after the initial one, ` +
      `${run.evaluations} evaluations`,
    `best ${formatG(run.best)} (burr removed ${formatPercent(run.best_removed_frac)}, ` +
      `max burr left ${formatMm(run.best_max_burr_left)})`,
    `${runStatus(run)}${run.stop_reason ? ` (${run.stop_reason})` : ""}`,
    `started ${formatTime(run.started_at)} UTC`,
  ];
  if (run.ended_at) parts.push(`ended ${formatTime(run.ended_at)} UTC`);
  return parts.join(" · ");
}

// ---------------------------------------------------------------- jobs

function makeJobRow(job) {
  const row = cellsRow(10, { "data-job-id": job.id });
  for (const i of [3, 6]) row.cells[i].className = "num";
  row.cells[1].className = "name";
  for (const i of [5, 7, 8]) row.cells[i].className = "text";
  const cancel = el("button", { type: "button", class: "cancel" }, "Cancel");
  cancel.addEventListener("click", () => cancelJob(job.id));
  row.cells[9].append(cancel);
  return row;
}

function fillJobRow(row, job) {
  const max = job.max_generations;
  const done = generationsAfterInitial(job.generations);
  // Of max_generations; a job of none is done once generation 0 is stored.
  const known = max !== null && max !== undefined;
  const progress = !known ? null : max > 0 ? done / max : Math.min(job.generations, 1);
  row.cells[0].textContent = job.id;
  row.cells[1].textContent = job.name;
  if (row.dataset.state !== job.state) {
    statusBadge(row.cells[2], job.state, job.reason || "");
    row.dataset.state = job.state;
  }
  row.cells[3].textContent = job.priority;
  row.cells[4].replaceChildren(job.run === null ? "–" : runLink(job.run));
  row.cells[5].replaceChildren(
    ...(progress === null ? [] : [el("progress", { max: 1, value: progress })]),
    ` ${done}${progress === null ? "" : `\u00a0/\u00a0${max}`}`);
  row.cells[6].textContent = formatG(job.best);
  row.cells[7].replaceChildren(...breakingAfterColons(job.worker || "–"));
  row.cells[7].title = heartbeat(job);
  row.cells[8].replaceChildren(...timeNodes(job.submitted_at));
  const cancel = row.cells[9].firstChild;
  cancel.hidden = !["queued", "running"].includes(job.state);
  cancel.disabled = job.cancel_requested;
  cancel.textContent = job.cancel_requested ? "Stopping…" : "Cancel";
}

function heartbeat(job) {
  return job.heartbeat_age === null || job.state !== "running"
    ? "" : `last heartbeat ${job.heartbeat_age.toFixed(0)} s ago`;
}

function runLink(id) {
  return el("a", { href: `#run=${id}` }, `#${id}`);
}

// Running jobs, then queued ones, then those that ended (the hint under the
// table says so).
function renderJobs(jobs) {
  state.jobs = new Map(jobs.map((job) => [job.id, job]));
  const ordered = liveFirst(jobs, (job) => job.state, ["running", "queued"]);
  syncRows($("#jobs tbody"), ordered, "data-job-id", makeJobRow, fillJobRow);
}

async function refreshJobs() {
  renderJobs(await api("/api/jobs"));
}

// What cancelling does to the job, asked before it is done.
function confirmCancel(job) {
  const effect = job.state === "queued"
    ? "It is queued: it is cancelled at once and never runs."
    : "It is running: it stops at its next generation boundary, keeping the generations it stored.";
  return window.confirm(`Cancel job ${job.id} (${job.name})?\n\n${effect}`);
}

async function cancelJob(id) {
  if (!confirmCancel(state.jobs.get(id))) return;
  const message = $("#jobs-message");
  try {
    const answer = await api(`/api/jobs/${id}/cancel`, { method: "POST", headers: authHeaders() });
    setMessage(message, answer.cancelled
      ? `Job ${id} cancelled.`
      : `Job ${id} will stop at its next generation boundary.`, "ok");
  } catch (error) {
    setMessage(message, `Job ${id}: ${error.message}`, "error");
  }
  await refreshJobs().catch(reportConnection);
}

async function submitJob(event) {
  event.preventDefault();
  const result = $("#submit-result");
  const query = new URLSearchParams();
  for (const field of ["name", "priority", "seeds"]) {
    const value = $(`#job-${field}`).value.trim();
    if (value) query.set(field, value);
  }
  const search = query.toString();
  setMessage(result, "Submitting…", "pending");
  delete result.dataset.ids;
  try {
    const answer = await api(`/api/jobs${search ? `?${search}` : ""}`, {
      method: "POST",
      headers: authHeaders({ "Content-Type": "application/toml" }),
      body: $("#job-toml").value,
    });
    const ids = answer.ids.join(", ");
    setMessage(result, `Queued job${answer.ids.length === 1 ? "" : "s"} ${ids}.`, "ok");
    result.dataset.ids = answer.ids.join(",");
  } catch (error) {
    setMessage(result, error.message, "error");
  }
  await refreshJobs().catch(reportConnection);
}

// ---------------------------------------------------------------- the selected run

// Stored generations never change, so only those past the ones held are
// fetched, and nothing while a run's count has not grown.
async function loadGenerations(run) {
  let held = state.generations.get(run.id) || [];
  while (held.length < run.generations) {
    const query = `offset=${held.length}&limit=${GENERATIONS_PAGE}`;
    const page = await api(`${runPath(run.id)}/generations?${query}`);
    if (page.generations.length === 0) break;
    held = held.concat(page.generations);
    state.generations.set(run.id, held);
    if (held.length >= page.total) break;
  }
}

function ruleTable(table) {
  const rows = table.regions.map((region, i) => el("tr", {
    "data-region": i,
    "data-lower": region.lower === null ? "-inf" : String(region.lower),
    "data-upper": region.upper === null ? "inf" : String(region.upper),
  },
  el("td", { class: "num" }, String(i + 1)),
  el("td", {}, `[${formatBound(region.lower, "-inf")}, ${formatBound(region.upper, "inf")})`),
  el("td", { class: "num", "data-table-units": String(region.table_units) },
    formatG(region.table_units)),
  el("td", { class: "num", "data-si": String(region.si) }, `${formatG(region.si)} ${table.unit}`)));
  return el("table", {
    class: "rule-table",
    "data-table": table.table,
    "data-input": table.input,
    "data-unit": table.unit,
    "data-scale": String(table.scale),
  },
  el("caption", {}, el("strong", {}, table.table),
    ` by ${table.input_meaning}, 1 table unit = ${formatG(table.scale)} ${table.unit}`),
  el("thead", {}, el("tr", {},
    el("th", { class: "num" }, "#"),
    el("th", {}, `${table.input_meaning} range`),
    el("th", { class: "num" }, "table units"),
    el("th", { class: "num" }, `SI (${table.unit})`))),
  el("tbody", {}, ...rows));
}

// The rows of the held-out table: a label and how each set's figures show.
const HELD_OUT_ROWS = [
  ["fitness", (f) => formatG(f.fitness)],
  ["case mean", (f) => formatG(f.mean)],
  ["case min", (f) => formatG(f.min)],
  ["case cvar", (f) => formatG(f.cvar)],
  ["worst burr removed", (f) => formatPercent(f.worst_removed_frac)],
  ["max burr left", (f) => formatMm(f.max_burr_left)],
  ["max gouge", (f) => formatMm(f.max_gouge)],
  ["max force", (f) => `${formatG(f.max_force)} N`],
  ["workpieces", (f) => String(f.workpieces)],
];
const HELD_OUT_SETS = ["training", "validation", "test"];

// The API's held-out summary as a table of the three sets side by side,
// with the feasible workpieces under [constraints] and the training − test gap.
function heldOutTable(summary) {
  const rows = [...HELD_OUT_ROWS];
  if (summary.training.feasible !== null) {
    rows.push(["feasible", (f) => `${f.feasible} of ${f.workpieces}`]);
  }
  const body = rows.map(([label, show]) => el("tr", { "data-row": label },
    el("th", { scope: "row" }, label),
    ...HELD_OUT_SETS.map((set) => el("td", { class: "num", "data-set": set },
      summary[set] ? show(summary[set]) : "–"))));
  if (summary.gap) {
    body.push(el("tr", { "data-row": "gap" },
      el("th", { scope: "row" }, "training − test"),
      el("td", { colSpan: 3 },
        `fitness ${formatG(summary.gap.fitness)}, case cvar ${formatG(summary.gap.cvar)}`)));
  }
  return [el("thead", {}, el("tr", {}, el("th", {}, ""),
    ...HELD_OUT_SETS.map((set) => el("th", { class: "num", scope: "col" }, set)))),
  el("tbody", {}, ...body)];
}

function renderHeldOut(summary) {
  $("#held-out").hidden = !summary;
  $("#held-out-table").replaceChildren(...(summary ? heldOutTable(summary) : []));
  $("#held-out-source").textContent =
    summary ? `generation ${summary.gen}, individual ${summary.idx}` : "";
}

function renderBest(best) {
  $("#rules").replaceChildren(...best.rules.map(ruleTable));
  $("#rules-source").textContent =
    `generation ${best.gen}, individual ${best.idx}, fitness ${formatG(best.fitness)}`;
  renderHeldOut(best.held_out || null);
}

function caseSelector(run) {
  const select = $("#pass-case");
  const options = run.cases.map((name, i) => el("option", { value: String(i) }, name));
  select.replaceChildren(...options);
  select.value = String(state.passCase);
  $("#pass-case-label").hidden = run.cases.length < 2;
}

function passSummary(pass) {
  const r = pass.result;
  const failed = r.fail_reason && r.fail_reason !== "none" ? ` · failed: ${r.fail_reason}` : "";
  return `${pass.case}: score ${formatG(r.score)}` +
    ` · burr removed ${formatPercent(r.removed_frac)}` +
    ` · max burr left ${formatMm(r.max_burr_left)}` +
    ` · max gouge ${formatMm(r.max_gouge)}${failed}`;
}

async function loadPass(run) {
  const pass = await api(`${runPath(run.id)}/best/pass?case=${state.passCase}`);
  caseSelector(run);
  drawPass(pass);
  $("#pass-summary").textContent = passSummary(pass);
  $("#pass").dataset.loaded = `${run.id}:${state.passCase}`;
}

// The rules and the pass shown are the run's best; a running run's best can
// improve, so they are fetched again when its best fitness changes.
async function showBest(run) {
  const bestKey = `${run.id}:${run.generations > 0}:${run.best}`;
  const passKey = `${bestKey}:${state.passCase}`;
  if (run.generations === 0) {
    clearBest("No generation stored yet.");
  } else {
    if (bestKey !== state.drawn.best) renderBest(await api(`${runPath(run.id)}/best`));
    if (passKey !== state.drawn.pass) {
      delete $("#pass").dataset.loaded;
      await loadPass(run);
    }
  }
  state.drawn.best = bestKey;
  state.drawn.pass = passKey;
}

function showRunHeader(run) {
  $("#run-title").textContent = run ? `Run #${run.id} ${run.name}`
    : state.selected === null ? "No run selected" : `There is no run #${state.selected}`;
  $("#run-summary").textContent = run ? runSummary(run) : "";
}

// Redraws what the last poll or a click changed. Calls are chained, never
// overlapping, so two of them never fetch the same generations.
let refreshing = Promise.resolve();
function refresh() {
  refreshing = refreshing.then(refreshView).catch(reportConnection);
  return refreshing;
}

async function refreshView() {
  const run = state.runs.get(state.selected) || null;
  const wanted = comparedRuns();
  if (run) wanted.push(run);
  for (const r of wanted) await loadGenerations(r);
  showRunHeader(run);
  drawConvergence(run);
  drawComparison();
  if (run) {
    await showBest(run);
    $("#run-detail").dataset.loaded = run.id;
  } else if (state.selected !== null) {
    clearBest("No such run in this database.");
  }
}

// The selection lives in the address (#run=ID): a reload or a shared link
// shows the same run.
function selectedInHash() {
  const match = /run=(\d+)/.exec(location.hash);
  return match ? Number(match[1]) : null;
}

function selectFromHash() {
  state.firstView = false;
  const id = selectedInHash();
  if (id === state.selected) return;
  state.selected = id;
  state.passCase = 0;
  delete $("#run-detail").dataset.loaded;
  delete $("#pass").dataset.loaded;
  clearBest(id === null ? "Select a run." : "Loading…");
  state.drawn.best = state.drawn.pass = null;
  for (const row of $("#runs tbody").rows) {
    row.classList.toggle("selected", Number(row.dataset.runId) === id);
  }
  refresh();
}

// With no run in the address, the first view shows the newest running run,
// or else the newest run. The address is replaced, not added to, so that Back
// leaves the page instead of coming back to it with nothing selected.
function selectFirstView(runs) {
  if (!state.firstView || runs.length === 0) return;
  const [run] = liveFirst(runs, runStatus, ["running"]);
  history.replaceState(null, "", `#run=${run.id}`);
  selectFromHash();
}

// ---------------------------------------------------------------- polling

function reportConnection(error) {
  const connection = $("#connection");
  if (error) {
    setMessage(connection, `error: ${error.message}`, "error");
  } else {
    const now = new Date();
    connection.replaceChildren("updated ",
      el("time", { dateTime: now.toISOString() }, formatClock(now)));
    connection.dataset.outcome = "ok";
  }
}

async function poll() {
  try {
    const [runs, jobs] = await Promise.all([api("/api/runs"), api("/api/jobs")]);
    renderRuns(runs);
    selectFirstView(runs);
    renderJobs(jobs);
    reportConnection(null);
    await refresh();
  } catch (error) {
    reportConnection(error);
  }
  setTimeout(poll, POLL_MS);
}

function keepToken() {
  const token = $("#token");
  token.value = sessionStorage.getItem(TOKEN_KEY) || "";
  token.addEventListener("input", () => sessionStorage.setItem(TOKEN_KEY, token.value));
}

function start() {
  keepToken();
  $("#submit-form").addEventListener("submit", submitJob);
  $("#x-evaluations").addEventListener("change", refresh);
  $("#pass-case").addEventListener("change", (event) => {
    state.passCase = Number(event.target.value);
    delete $("#pass").dataset.loaded;
    refresh();
  });
  window.addEventListener("hashchange", selectFromHash);
  // The first poll draws the run selected in the address, once runs are
  // known, or else chooses one.
  state.selected = selectedInHash();
  state.firstView = state.selected === null;
  clearBest(state.selected === null ? "Select a run." : "Loading…");
  // Ready once the first poll has filled the tables (and drawn a selected run).
  window.deburrReady = poll().then(() => {
    document.body.dataset.loaded = "true";
  });
}

start();
