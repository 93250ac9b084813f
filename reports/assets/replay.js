// The replay player: reads the run embedded in #replay-data (written by
// reports/src/replay_page.cpp) and draws the fleet at any simulated time.
// Everything drawn is a pure function of the time, so seeking, playing and
// the test hooks (window.agvsimReplay, data-replay-* on <body>) agree.
"use strict";

(function () {
  const SVG_NS = "http://www.w3.org/2000/svg";
  const SPEEDS = [1, 2, 5, 10, 20, 50, 100];
  const AUTOPLAY_SPEED = 100;
  // A conflict flashes for about this long on the wall clock, within bounds
  // of simulated time: at 1x a flash must not vanish at once, at 100x the
  // paper run's 300 conflicts must not cover the map. (The AGV that waits
  // keeps its own red ring for as long as it waits.)
  const CONFLICT_FLASH_WALL_S = 0.6;
  const CONFLICT_FLASH_MIN_S = 1.5;
  const CONFLICT_FLASH_MAX_S = 12;
  const MAX_FLASHES = 200;
  // Frames are timed with setTimeout, not requestAnimationFrame: headless
  // Chromium's virtual time (the browser test) runs timers but no frames.
  const FRAME_MS = 16;

  const body = document.body;
  const report = window.agvsimReportError || function (message) { console.error(message); };

  function setState(state) {
    body.dataset.replayState = state;
  }

  // Index of the last entry of `sorted` whose time (by `timeOf`) is <= t, or -1.
  function lastAtOrBefore(sorted, t, timeOf) {
    let lo = 0;
    let hi = sorted.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (timeOf(sorted[mid]) <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo - 1;
  }

  // What each event does to its AGV's state; kinds not listed leave it alone.
  // "waiting" is the safety layer's refusal (wait_begin), "halted" its
  // policy's halt: both are an AGV with work standing still, drawn in their
  // own colours and counted in "Waiting", never as idle. A halt lasts until
  // the AGV's next event, not for the halt's own duration: when it ends the
  // engine decides again at once, and an AGV stuck in a gridlock halts again
  // and again (ending each halt as "idle" drew stuck AGVs grey).
  // After a wait or a loading the AGV still has work: it is halted until it
  // moves. Only arriving, unloading, charging and a repair can leave it idle
  // (the engine emits nothing when an AGV with no errand turns idle).
  const STATE_AFTER = {
    wait_begin: "waiting",
    wait_end: "halted",
    halt: "halted",
    load_begin: "service",
    load_end: "halted",
    unload_begin: "service",
    unload_end: "idle",
    park: "parked",
    charge_begin: "charging",
    charge_end: "idle",
    breakdown: "broken",
    repaired: "idle",
    flat_battery: "flat",
    arrive: "idle",
    turn: "transit",
  };

  // Per AGV: its moves (depart..arrive), its states over time, and whether it
  // carries goods (load_end..unload_end).
  function buildTimelines(data) {
    let count = data.agvs.length;
    for (const e of data.events) count = Math.max(count, e[2]);
    const lines = [];
    for (let i = 0; i < count; ++i) lines.push({ start: -1, moves: [], states: [], loads: [] });
    for (const [t, k, agv, node, toNode] of data.events) {
      const kind = data.kinds[k];
      const line = lines[agv - 1];
      if (!line) continue;
      if (kind === "place") {
        line.start = node;
        line.states.push([t, data.nodes[node] && data.nodes[node].kind === "park" ? "parked" : "idle"]);
      } else if (kind === "depart") {
        line.moves.push({ t0: t, t1: Infinity, from: node, to: toNode });
      } else if (kind === "arrive") {
        const move = line.moves[line.moves.length - 1];
        if (move && move.t1 === Infinity) move.t1 = t;
      }
      if (STATE_AFTER[kind]) line.states.push([t, STATE_AFTER[kind]]);
      if (kind === "load_end") line.loads.push([t, true]);
      if (kind === "unload_end") line.loads.push([t, false]);
    }
    for (const line of lines) {
      if (line.start < 0 && line.moves.length) line.start = line.moves[0].from;
    }
    return lines;
  }

  function nodeXY(data, n) {
    const node = data.nodes[n];
    return node ? [node.x_px, node.y_px] : [0, 0];
  }

  // Where AGV `line` is at time t, and what it is doing.
  function agvAt(data, line, t, endS) {
    let x = 0;
    let y = 0;
    let moving = false;
    const m = lastAtOrBefore(line.moves, t, (move) => move.t0);
    if (m < 0) {
      [x, y] = nodeXY(data, line.start);
    } else {
      const move = line.moves[m];
      const t1 = move.t1 === Infinity ? endS : move.t1;
      const [x0, y0] = nodeXY(data, move.from);
      const [x1, y1] = nodeXY(data, move.to);
      const f = t < t1 && t1 > move.t0 ? (t - move.t0) / (t1 - move.t0) : 1;
      moving = f < 1;
      x = x0 + (x1 - x0) * f;
      y = y0 + (y1 - y0) * f;
    }
    const s = lastAtOrBefore(line.states, t, (entry) => entry[0]);
    const state = moving ? "transit" : s < 0 ? "idle" : line.states[s][1];
    const l = lastAtOrBefore(line.loads, t, (entry) => entry[0]);
    return { x_px: x, y_px: y, state: state, loaded: l >= 0 && line.loads[l][1] };
  }

  function svgElement(name, attributes, parent) {
    const element = document.createElementNS(SVG_NS, name);
    for (const [key, value] of Object.entries(attributes)) element.setAttribute(key, String(value));
    parent.appendChild(element);
    return element;
  }

  function makeMarkers(layer, count, radius) {
    const markers = [];
    for (let i = 0; i < count; ++i) {
      const g = svgElement("g", { class: "agv state-idle", "data-agv": i + 1 }, layer);
      svgElement("title", {}, g).textContent = "AGV " + (i + 1);
      svgElement("circle", { class: "agv-ring", r: radius * 1.45 }, g);
      svgElement("circle", { class: "agv-body", r: radius }, g);
      svgElement("rect", { class: "agv-load", x: -radius * 0.55, y: -radius * 0.55,
        width: radius * 1.1, height: radius * 1.1 }, g);
      const label = svgElement("text", { class: "agv-label", y: radius * 0.38, "font-size": radius * 1.05 }, g);
      label.textContent = String(i + 1);
      markers.push({ g: g, key: "" });
    }
    return markers;
  }

  function formatClock(t) {
    const whole = Math.floor(t);
    const h = Math.floor(whole / 3600);
    const m = Math.floor((whole % 3600) / 60);
    const s = t - h * 3600 - m * 60;
    const hms = h > 0 ? h + ":" + String(m).padStart(2, "0") + ":" + s.toFixed(1).padStart(4, "0")
      : m > 0 ? m + ":" + s.toFixed(1).padStart(4, "0") : null;
    return t.toFixed(1) + " s" + (hms ? " (" + hms + ")" : "");
  }

  function start() {
    const data = JSON.parse(document.getElementById("replay-data").textContent);
    const endS = Math.max(data.run.end_s, data.events.length ? data.events[data.events.length - 1][0] : 0);
    const lines = buildTimelines(data);
    const radius = data.agv_radius_px;
    const agvLayer = document.getElementById("replay-agvs");
    const flashLayer = document.getElementById("replay-conflicts");
    const markers = makeMarkers(agvLayer, lines.length, radius);
    const completions = data.tasks.map((task) => task.complete_s).filter((t) => t !== null).sort((a, b) => a - b);
    // Pages written before gridlocks were stored have none.
    const gridlocks = (data.gridlocks || []).slice().sort((a, b) => a.since_s - b.since_s);
    const conflicts = data.conflicts.slice().sort((a, b) => a.time_s - b.time_s);
    const initial = lines.map((line) => agvAt(data, line, 0, endS));
    const movedAgvs = new Set();

    const ui = {
      play: document.getElementById("replay-play"),
      slider: document.getElementById("replay-slider"),
      speed: document.getElementById("replay-speed"),
      clock: document.getElementById("replay-clock"),
      tasks: document.getElementById("total-tasks"),
      energy: document.getElementById("total-energy"),
      conflicts: document.getElementById("total-conflicts"),
      moving: document.getElementById("total-moving"),
      waiting: document.getElementById("total-waiting"),
      gridlock: document.getElementById("replay-gridlock"),
      gridlockTrack: document.getElementById("replay-gridlock-track"),
    };
    ui.slider.max = String(endS);
    drawGridlockTrack();

    const player = { timeS: 0, playing: false, speed: 10, frames: 0, lastWallMs: 0, timer: 0, snapshot: null };

    function energyAt(t) {
      let joules = 0;
      for (const [from, to, j] of data.energy_spans) {
        if (t >= to) joules += j;
        else if (t > from) joules += (j * (t - from)) / (to - from);
      }
      return joules;
    }

    // An episode holds the fleet from its last progress until it was freed,
    // or to the end of the run when it never was.
    function gridlockEnd(g) {
      return g.freed_s === null ? endS : g.freed_s;
    }

    function gridlocksAt(t) {
      return gridlocks.filter((g) => t >= g.since_s && t <= gridlockEnd(g));
    }

    function describeGridlock(g) {
      const stuck = g.agvs.map((agv, k) => "AGV " + agv + (g.nodes[k] >= 0 ? " at " + data.nodes[g.nodes[k]].id : ""));
      return "Gridlock: no task advanced since " + g.since_s.toFixed(1) + " s (watchdog at " + g.time_s.toFixed(1) +
        " s); " + (stuck.length ? stuck.join(", ") : "no AGV named") + "; " + g.orders_affected +
        " orders affected; " + (g.freed_s === null ? "never freed" : "freed at " + g.freed_s.toFixed(1) + " s");
    }

    // The episodes as bars under the slider, so they can be found without playing.
    function drawGridlockTrack() {
      if (!ui.gridlockTrack || !gridlocks.length || !(endS > 0)) return;
      ui.gridlockTrack.hidden = false;
      for (const g of gridlocks) {
        const bar = document.createElement("span");
        bar.className = "gridlock-bar";
        bar.style.left = ((100 * g.since_s) / endS).toFixed(3) + "%";
        bar.style.width = Math.max(0.3, (100 * (gridlockEnd(g) - g.since_s)) / endS).toFixed(3) + "%";
        bar.title = describeGridlock(g);
        ui.gridlockTrack.appendChild(bar);
      }
    }

    function drawFlashes(t) {
      const shownS = Math.min(CONFLICT_FLASH_MAX_S,
        Math.max(CONFLICT_FLASH_MIN_S, CONFLICT_FLASH_WALL_S * player.speed));
      flashLayer.replaceChildren();
      const last = lastAtOrBefore(conflicts, t, (c) => c.time_s);
      let drawn = 0;
      for (let i = last; i >= 0 && drawn < MAX_FLASHES; --i) {
        const c = conflicts[i];
        if (c.time_s < t - shownS) break;
        if (c.node < 0) continue;
        const phase = (t - c.time_s) / shownS;
        const [x, y] = nodeXY(data, c.node);
        const ring = svgElement("circle", { class: "conflict-flash", cx: x, cy: y,
          r: radius * (1.6 + 1.4 * phase), opacity: 1 - 0.7 * phase }, flashLayer);
        svgElement("title", {}, ring).textContent =
          c.kind + " conflict: AGV " + c.agv + " blocked by AGV " + c.blocker + " at " + data.nodes[c.node].id +
          ", waited " + c.duration_s.toFixed(1) + " s";
        ++drawn;
      }
    }

    function render() {
      const t = player.timeS;
      const agvs = [];
      let moving = 0;
      let waiting = 0;
      const active = gridlocksAt(t);
      const stuck = new Set();
      for (const g of active) for (const agv of g.agvs) stuck.add(agv);
      lines.forEach((line, i) => {
        const a = agvAt(data, line, t, endS);
        const gridlocked = stuck.has(i + 1);
        agvs.push({ agv: i + 1, x_px: a.x_px, y_px: a.y_px, state: a.state, loaded: a.loaded, gridlocked: gridlocked });
        if (a.state === "transit") ++moving;
        // Blocked by another AGV or halted by its policy: an AGV with work that stands.
        if (a.state === "waiting" || a.state === "halted") ++waiting;
        if (a.x_px !== initial[i].x_px || a.y_px !== initial[i].y_px) movedAgvs.add(i);
        const marker = markers[i];
        marker.g.setAttribute("transform", "translate(" + a.x_px.toFixed(2) + "," + a.y_px.toFixed(2) + ")");
        const key = a.state + (a.loaded ? " loaded" : "") + (gridlocked ? " gridlocked" : "");
        if (key !== marker.key) {
          marker.g.setAttribute("class", "agv state-" + key);
          marker.key = key;
        }
      });
      drawFlashes(t);
      const done = lastAtOrBefore(completions, t, (c) => c) + 1;
      const energyJ = energyAt(t);
      const conflictsSoFar = lastAtOrBefore(conflicts, t, (c) => c.time_s) + 1;
      ui.clock.textContent = formatClock(t) + " / " + endS.toFixed(1) + " s";
      ui.tasks.textContent = done + " / " + data.tasks.length;
      ui.energy.textContent = (energyJ / 1000).toFixed(1) + " kJ";
      ui.conflicts.textContent = String(conflictsSoFar);
      ui.moving.textContent = String(moving);
      ui.waiting.textContent = String(waiting);
      if (ui.gridlock) {
        ui.gridlock.hidden = active.length === 0;
        ui.gridlock.textContent = active.map(describeGridlock).join(" | ");
      }
      ui.slider.value = String(t);
      player.snapshot = { timeS: t, endS: endS, tasksDone: done, energyJ: energyJ, conflicts: conflictsSoFar,
        inTransit: moving, waiting: waiting, gridlocks: active.length, agvs: agvs };
      body.dataset.replayWaiting = String(waiting);
      body.dataset.replayGridlock = String(active.length);
      body.dataset.replayGridlockedAgvs = String(stuck.size);
      body.dataset.replayTimeS = t.toFixed(3);
      body.dataset.replayFrames = String(player.frames);
      body.dataset.replayMovedAgvs = String(movedAgvs.size);
    }

    function tick(nowMs) {
      if (!player.playing) return;
      const dtS = Math.max(0, nowMs - player.lastWallMs) / 1000;
      player.lastWallMs = nowMs;
      player.timeS = Math.min(endS, player.timeS + dtS * player.speed);
      ++player.frames;
      render();
      if (player.timeS >= endS) {
        pause("ended");
        return;
      }
      player.timer = setTimeout(() => tick(performance.now()), FRAME_MS);
    }

    function play() {
      if (player.playing) return;
      if (player.timeS >= endS) player.timeS = 0;
      player.playing = true;
      player.lastWallMs = performance.now();
      ui.play.textContent = "Pause";
      setState("playing");
      player.timer = setTimeout(() => tick(performance.now()), FRAME_MS);
    }

    function pause(state) {
      clearTimeout(player.timer);
      player.playing = false;
      ui.play.textContent = "Play";
      setState(state || (player.timeS >= endS ? "ended" : "paused"));
    }

    function seek(timeS) {
      player.timeS = Math.min(endS, Math.max(0, Number(timeS) || 0));
      render();
      if (!player.playing) setState(player.timeS >= endS ? "ended" : "paused");
    }

    function setSpeed(factor) {
      const speed = Number(factor);
      if (!(speed > 0)) throw new Error("speed must be a positive number, not " + factor);
      player.speed = speed;
      if (SPEEDS.includes(speed)) ui.speed.value = String(speed);
    }

    ui.play.addEventListener("click", () => (player.playing ? pause() : play()));
    ui.slider.addEventListener("input", () => seek(ui.slider.value));
    ui.speed.addEventListener("change", () => setSpeed(ui.speed.value));
    document.addEventListener("keydown", (event) => {
      if (event.key !== " " || event.target === ui.speed) return;
      event.preventDefault();
      if (player.playing) pause();
      else play();
    });

    window.agvsimReplay = {
      play: play,
      pause: () => pause(),
      seek: seek,
      setSpeed: setSpeed,
      state: () => Object.assign({ state: body.dataset.replayState, playing: player.playing,
        speed: player.speed, frames: player.frames }, player.snapshot),
    };
    body.dataset.replayAgvs = String(lines.length);
    body.dataset.replayEvents = String(data.events.length);
    render();
    setState("ready");

    // #t=SECONDS opens the run at that moment (a link to a situation);
    // #autoplay plays at once, as the browser test does.
    const hash = new URLSearchParams(window.location.hash.replace(/^#/, ""));
    if (hash.has("t")) seek(hash.get("t"));
    if (hash.has("autoplay")) {
      setSpeed(hash.get("speed") || AUTOPLAY_SPEED);
      play();
    }
  }

  try {
    start();
  } catch (error) {
    report(error && error.stack ? error.stack : String(error));
    setState("error");
  }
})();
