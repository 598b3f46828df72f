// Browser page of the imr local web app: scene -> instruction -> goals -> plan and run.
// Scene text is user input: DOM is built with createElement/textContent only.
// The single exception is the server-escaped cell SVG, inserted into #cell.
"use strict";

const STAGES = ["plan", "graph", "schedule", "program", "execute", "report"];

// What the page remembers about the loaded scene.
const state = {
  scene: null,
  workpieces: [],
  machines: [],
  processes: [],
  description: "",
  examples: [],
  run: 0, // increases with each started run; stale job updates are ignored
};

const $ = (id) => document.getElementById(id);

function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (key === "dataset") Object.assign(node.dataset, value);
    else if (key === "className") node.className = value;
    else node[key] = value;
  }
  for (const child of children) {
    node.append(typeof child === "string" ? document.createTextNode(child) : child);
  }
  return node;
}

function clear(node) {
  node.replaceChildren();
}

// One line of error text; optional hint lines below it.
function showError(node, line, hints = []) {
  clear(node);
  if (!line) return;
  node.append(el("div", { textContent: line }));
  if (hints && hints.length) {
    node.append(el("ul", {}, hints.map((h) => el("li", { textContent: String(h) }))));
  }
}

// fetch wrapper: returns {ok, status, data}; data is the parsed JSON body or null.
// Throws an Error carrying one readable line on network failure.
async function request(method, url, body) {
  const options = { method, headers: {} };
  if (body !== undefined) {
    options.headers["Content-Type"] = "application/json";
    options.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(url, options);
  } catch (err) {
    throw new Error(`could not reach the server (${err.message})`);
  }
  let data = null;
  try {
    data = await response.json();
  } catch (_) {
    data = null;
  }
  return { ok: response.ok, status: response.status, statusText: response.statusText, data };
}

// The line to show for a failed response: the server's "error", else the HTTP status.
function errorLine(res) {
  if (res.data && typeof res.data.error === "string" && res.data.error) return res.data.error;
  return `HTTP ${res.status} ${res.statusText || ""}`.trim();
}

function itemText(item) {
  return typeof item === "string" ? item : JSON.stringify(item);
}

/* ---------- 1. Scene ---------- */

async function loadExamples() {
  const select = $("example-select");
  try {
    const res = await request("GET", "/api/examples");
    if (!res.ok || !res.data) throw new Error(errorLine(res));
    state.examples = res.data.examples || [];
    clear(select);
    for (const ex of state.examples) {
      select.append(el("option", { value: ex.name, textContent: ex.name }));
    }
    showExampleDescription();
  } catch (err) {
    showError($("scene-error"), err.message);
  }
}

function showExampleDescription() {
  const name = $("example-select").value;
  const ex = state.examples.find((e) => e.name === name);
  $("example-description").textContent = ex && ex.description ? ex.description : "";
}

async function loadExample() {
  const name = $("example-select").value;
  showError($("scene-error"), "");
  if (!name) {
    showError($("scene-error"), "choose an example first");
    return;
  }
  try {
    const res = await request("GET", `/api/examples/${encodeURIComponent(name)}`);
    if (!res.ok || !res.data) throw new Error(errorLine(res));
    $("instruction").value = res.data.instruction || "";
    await submitScene(res.data.scene);
  } catch (err) {
    showError($("scene-error"), err.message);
  }
}

function loadSceneFile() {
  const input = $("scene-file");
  const file = input.files && input.files[0];
  if (!file) return;
  showError($("scene-error"), "");
  const reader = new FileReader();
  reader.onload = () => {
    let scene;
    try {
      scene = JSON.parse(reader.result);
    } catch (err) {
      forgetScene();
      showProblems([`not JSON: ${err.message}`]);
      return;
    }
    submitScene(scene)
      .then(() => {
        // an uploaded scene is described by itself, not by the example shown before
        $("example-description").textContent = state.scene ? state.description : "";
      })
      .catch((err) => showError($("scene-error"), err.message));
  };
  reader.onerror = () => showError($("scene-error"), `could not read the file: ${file.name}`);
  reader.readAsText(file);
  input.value = ""; // so picking the same file again triggers "change"
}

function showProblems(lines) {
  const list = $("scene-problems");
  clear(list);
  for (const line of lines) list.append(el("li", { textContent: line }));
}

function forgetScene() {
  state.scene = null;
  state.workpieces = [];
  state.machines = [];
  state.processes = [];
  clear($("cell"));
  clear($("add-workpiece"));
}

// Validate the scene on the server; on success draw it and remember its parts.
async function submitScene(scene) {
  const res = await request("POST", "/api/scene", { scene });
  const data = res.data || {};
  if (data.ok === true) {
    state.scene = scene;
    state.workpieces = data.workpieces || [];
    state.machines = data.machines || [];
    state.processes = data.processes || [];
    state.description = data.description || "";
    showProblems([]);
    $("cell").innerHTML = data.svg || ""; // server-escaped SVG (the only innerHTML use)
    fillAddWorkpiece();
    // Goals of an earlier scene no longer apply.
    clear($("goal-rows"));
    clear($("understood-lines"));
    showReadings([]);
    showError($("understand-error"), "");
    showError($("goals-error"), "");
    return;
  }
  forgetScene();
  if (Array.isArray(data.problems)) {
    showProblems(data.problems.map((p) => `${p.path}: ${p.message}`));
  } else {
    showProblems([]);
    showError($("scene-error"), errorLine(res));
  }
}

function fillAddWorkpiece() {
  const select = $("add-workpiece");
  clear(select);
  for (const wp of state.workpieces) select.append(el("option", { value: wp, textContent: wp }));
}

/* ---------- 2. Instruction ---------- */

async function understand() {
  const errorBox = $("understand-error");
  showError(errorBox, "");
  if (!state.scene) {
    showError(errorBox, "load a valid scene first (section 1)");
    return;
  }
  const button = $("understand");
  button.disabled = true;
  try {
    const res = await request("POST", "/api/understand", {
      scene: state.scene,
      instruction: $("instruction").value,
    });
    const data = res.data || {};
    if (data.ok === true) {
      renderGoals(data.goals || [], data.lines || []);
      showReadings([]);
    } else if (data.readings && data.readings.length) {
      // Unsure: reading 1 goes into the rows, the others are one click away.
      renderGoals(data.readings[0].goals, data.readings[0].lines);
      showReadings(data.readings);
    } else {
      showReadings([]);
      showError(errorBox, errorLine(res), data.hints || []);
    }
  } catch (err) {
    showError(errorBox, err.message);
  } finally {
    button.disabled = false;
  }
}

/* ---------- 3. What was understood ---------- */

// The readings of an unsure instruction: a plain note, and a button per reading that
// puts it into the rows (reading 1 is there already).
function showReadings(readings) {
  const box = $("readings");
  clear(box);
  box.hidden = readings.length === 0;
  if (!readings.length) return;
  box.append(
    el("p", {
      className: "note",
      textContent:
        "This reading needs checking: the instruction could be read more than one way. " +
        "Check the rows below before running, or pick another reading.",
    }),
  );
  readings.forEach((reading, index) => {
    const unused = reading.unused.length ? ` (not used: ${reading.unused.join(", ")})` : "";
    const button = el("button", {
      type: "button",
      className: "reading",
      textContent: `${index + 1}. ${reading.wording}${unused}`,
    });
    button.setAttribute("aria-pressed", index === 0 ? "true" : "false");
    button.addEventListener("click", () => {
      renderGoals(reading.goals, reading.lines);
      for (const other of box.querySelectorAll("button.reading")) {
        other.setAttribute("aria-pressed", other === button ? "true" : "false");
      }
    });
    box.append(button);
  });
}

function renderGoals(goals, lines) {
  const list = $("understood-lines");
  clear(list);
  for (const line of lines) list.append(el("li", { textContent: line }));
  const rows = $("goal-rows");
  clear(rows);
  for (const goal of goals) rows.append(goalRow(goal));
  showError($("goals-error"), "");
}

// One editable row for a goal.
function goalRow(goal) {
  const row = el("div", { className: "goal-row", dataset: { workpiece: goal.workpiece } });
  if (goal.onto !== null && goal.onto !== undefined) row.dataset.onto = goal.onto;

  row.append(el("span", { className: "workpiece", textContent: goal.workpiece }));

  // Checkboxes follow the scene's process order; a goal process the scene
  // does not list is still shown (after them) so it is never dropped silently.
  const wanted = goal.processes || [];
  const names = state.processes.concat(wanted.filter((p) => !state.processes.includes(p)));
  const processes = el("span", { className: "processes" });
  for (const name of names) {
    const box = el("input", {
      type: "checkbox",
      className: "process",
      checked: wanted.includes(name),
      defaultChecked: wanted.includes(name), // also sets the checked attribute
      dataset: { process: name },
    });
    processes.append(el("label", {}, [box, name]));
  }
  row.append(processes);

  const destination = el("select", { className: "destination", title: "Destination" });
  destination.append(el("option", { value: "", textContent: "(where its processes leave it)" }));
  const ids = state.machines.map((m) => m.id);
  if (goal.destination && !ids.includes(goal.destination)) ids.push(goal.destination);
  for (const id of ids) {
    const chosen = id === goal.destination;
    destination.append(el("option", { value: id, textContent: id, defaultSelected: chosen, selected: chosen }));
  }
  destination.value = goal.destination || "";
  row.append(el("label", {}, ["to ", destination]));

  const stays = el("input", {
    type: "checkbox",
    className: "stays",
    checked: Boolean(goal.stays),
    defaultChecked: Boolean(goal.stays),
  });
  row.append(el("label", {}, [stays, "stays where it is"]));

  const remove = el("button", { type: "button", className: "remove-row", textContent: "Remove" });
  remove.addEventListener("click", () => row.remove());
  row.append(remove);
  return row;
}

function addRow() {
  const workpiece = $("add-workpiece").value;
  if (!workpiece) {
    showError($("goals-error"), "load a scene with workpieces first");
    return;
  }
  showError($("goals-error"), "");
  $("goal-rows").append(
    goalRow({ workpiece, processes: [], destination: null, stays: false, onto: null })
  );
}

// Read the goal rows back into goal objects.
function collectGoals() {
  return Array.from(document.querySelectorAll("#goal-rows .goal-row")).map((row) => ({
    workpiece: row.dataset.workpiece,
    processes: Array.from(row.querySelectorAll("input.process"))
      .filter((box) => box.checked)
      .map((box) => box.dataset.process),
    destination: row.querySelector("select.destination").value || null,
    stays: row.querySelector("input.stays").checked,
    onto: row.dataset.onto !== undefined ? row.dataset.onto : null,
  }));
}

/* ---------- 4. Plan and run ---------- */

function resetOutcome() {
  showError($("run-error"), "");
  const outcome = $("outcome");
  outcome.textContent = "";
  outcome.className = "";
  const download = $("download");
  download.hidden = true;
  download.removeAttribute("href");
  const report = $("report");
  report.hidden = true;
  report.removeAttribute("src");
  renderStages({});
}

function renderStages(stages) {
  const list = $("stages");
  clear(list);
  for (const name of STAGES) {
    const status = (stages && stages[name]) || "waiting";
    list.append(el("li", { className: status, dataset: { stage: name }, textContent: `${name}: ${status}` }));
  }
}

async function startRun() {
  const runError = $("run-error");
  const button = $("run");
  resetOutcome();
  if (!state.scene) {
    showError(runError, "load a valid scene first (section 1)");
    return;
  }
  const run = ++state.run;
  button.disabled = true;
  try {
    const res = await request("POST", "/api/jobs", {
      scene: state.scene,
      goals: collectGoals(),
      solver: $("solver").value,
    });
    if (!res.ok || !res.data || !res.data.job) throw new Error(errorLine(res));
    followJob(res.data.job, run);
  } catch (err) {
    showError(runError, err.message);
    button.disabled = false;
  }
}

// Follow a job through its event stream; fall back to polling if the stream fails.
function followJob(jobId, run) {
  const base = `/api/jobs/${encodeURIComponent(jobId)}`;
  let finished = false;
  const source = new EventSource(`${base}/events`);

  const handle = (job) => {
    if (run !== state.run || finished) return;
    showJob(job);
    if (job.state === "done" || job.state === "failed") {
      finished = true;
      source.close();
      $("run").disabled = false;
    }
  };

  source.onmessage = (event) => {
    let job;
    try {
      job = JSON.parse(event.data);
    } catch (_) {
      return;
    }
    handle(job);
  };

  source.onerror = () => {
    source.close();
    if (!finished && run === state.run) poll(base, run, handle, () => finished);
  };
}

async function poll(base, run, handle, isFinished) {
  while (!isFinished() && run === state.run) {
    try {
      const res = await request("GET", base);
      if (!res.ok || !res.data) throw new Error(errorLine(res));
      handle(res.data);
    } catch (err) {
      if (run === state.run) {
        showError($("run-error"), err.message);
        $("run").disabled = false;
      }
      return;
    }
    if (!isFinished()) await new Promise((resolve) => setTimeout(resolve, 1000));
  }
}

function showJob(job) {
  renderStages(job.stages || {});
  if (job.state === "failed") {
    showError($("run-error"), job.error || "the run failed");
    return;
  }
  if (job.state !== "done") return;

  const outcome = $("outcome");
  const summary = job.summary;
  if (summary) {
    const reached = (summary.reached || []).length;
    const total = (summary.goal || []).length;
    let text = `goal reached ${reached}/${total}`;
    const missed = summary.missed || [];
    if (missed.length) text += `; missed: ${missed.map(itemText).join(", ")}`;
    if (summary.cycle_time_s !== null && summary.cycle_time_s !== undefined) {
      text += `; cycle time ${summary.cycle_time_s} s`; // a timed cell: in seconds
    } else if (summary.makespan !== null && summary.makespan !== undefined) {
      text += `; makespan ${summary.makespan} steps`;
    }
    outcome.textContent = text;
    outcome.className = summary.ok ? "ok" : "error";
  } else {
    outcome.textContent = "done";
    outcome.className = "ok";
  }
  if (job.download) {
    const download = $("download");
    download.href = job.download;
    download.hidden = false;
  }
  if (job.report) {
    const report = $("report");
    report.src = job.report;
    report.hidden = false;
  }
}

/* ---------- wiring ---------- */

document.addEventListener("DOMContentLoaded", () => {
  $("example-select").addEventListener("change", showExampleDescription);
  $("load-example").addEventListener("click", loadExample);
  $("scene-file").addEventListener("change", loadSceneFile);
  $("understand").addEventListener("click", understand);
  $("add-row").addEventListener("click", addRow);
  $("run").addEventListener("click", startRun);
  renderStages({});
  loadExamples();
});
