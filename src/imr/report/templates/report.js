// The step slider: redraws the cell's state from the frames the report embeds (workpiece
// discs, what robots hold, robots at work, the state panel) and moves the Gantt cursor.
(function () {
  "use strict";
  var data = document.getElementById("state-data");
  var slider = document.getElementById("step-slider");
  if (!data || !slider) { return; }
  var frames = JSON.parse(data.textContent);
  var svg = document.getElementById("state-cell");
  var panel = document.getElementById("state-panel");
  var label = document.getElementById("step-label");
  var cursor = document.getElementById("gantt-cursor");
  var NS = "http://www.w3.org/2000/svg";

  var discs = {};
  var all = svg ? svg.querySelectorAll("g.wp") : [];
  for (var d = 0; d < all.length; d++) { discs[all[d].getAttribute("data-wp")] = all[d]; }
  var placed = -1;  // the frame whose disc positions are drawn

  // Each frame after the first lists only the discs that moved since the frame before.
  function place(k) {
    var from = (k < placed || placed < 0) ? 0 : placed + 1;
    for (var j = from; j <= k; j++) {
      var ms = frames[j].markers;
      for (var w in ms) {
        if (!Object.prototype.hasOwnProperty.call(ms, w) || !discs[w]) { continue; }
        discs[w].setAttribute("transform", "translate(" + ms[w][0] + "," + ms[w][1] + ")");
        discs[w].querySelector("circle").setAttribute("fill", ms[w][2]);
      }
    }
    placed = k;
  }

  function show(k) {
    var f = frames[k];
    if (!f) { return; }
    label.textContent = f.label;
    panel.innerHTML = f.panel;
    place(k);
    var holds = svg.querySelectorAll("text.r-hold");
    for (var j = 0; j < holds.length; j++) {
      holds[j].textContent = f.hold[holds[j].getAttribute("data-key")] || "";
    }
    var activity = svg.querySelector("g.activity");
    while (activity.firstChild) { activity.removeChild(activity.firstChild); }
    f.lines.forEach(function (l) {
      var line = document.createElementNS(NS, "line");
      line.setAttribute("x1", l[0]); line.setAttribute("y1", l[1]);
      line.setAttribute("x2", l[2]); line.setAttribute("y2", l[3]);
      line.setAttribute("stroke", l[4]); line.setAttribute("stroke-width", "7");
      line.setAttribute("stroke-opacity", "0.55"); line.setAttribute("stroke-linecap", "round");
      activity.appendChild(line);
    });
    var cells = document.querySelectorAll("table.timeline td[data-step]");
    for (var c = 0; c < cells.length; c++) {
      cells[c].classList.toggle("now", cells[c].getAttribute("data-step") === String(f.i !== undefined ? f.i : k));
    }
    if (cursor) {
      var t = (f.t !== undefined) ? f.t : k;  // a timed run: the frame's time in seconds
      var x = parseFloat(cursor.getAttribute("data-left")) + t * parseFloat(cursor.getAttribute("data-step"));
      cursor.setAttribute("x1", x); cursor.setAttribute("x2", x);
    }
  }

  function go(k) {
    var v = Math.max(0, Math.min(frames.length - 1, k));
    slider.value = String(v);
    show(v);
  }

  slider.addEventListener("input", function () { show(parseInt(slider.value, 10)); });
  document.getElementById("step-prev").addEventListener("click", function () { go(parseInt(slider.value, 10) - 1); });
  document.getElementById("step-next").addEventListener("click", function () { go(parseInt(slider.value, 10) + 1); });
  show(parseInt(slider.value, 10) || 0);
}());

// The Gantt's zoom (timed runs): the chart widens inside its scroll box, axis and all.
(function () {
  "use strict";
  var bar = document.getElementById("gantt-zoom");
  var svg = document.getElementById("gantt");
  if (!bar || !svg) { return; }
  var base = parseFloat(svg.getAttribute("width"));
  var height = parseFloat(svg.getAttribute("height"));
  bar.addEventListener("click", function (event) {
    var z = parseFloat(event.target.getAttribute("data-zoom"));
    if (!z) { return; }
    svg.setAttribute("width", String(base * z));
    svg.setAttribute("height", String(height));
    svg.setAttribute("preserveAspectRatio", "none");
  });
}());
