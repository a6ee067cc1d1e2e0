// sbp view: the player of one self-contained page (a sliding-puzzle solution or a MAPF plan).
// Data: #sbp-meta (JSON) and base64 blocks #d-moves / #d-map / #d-steps written by src/view.
// URL hash options: step=N|end, shot (no controls, board at the top left, integer cells),
// follow=ID, layer=usage|field, self (play-yourself mode), speed=STEPS_PER_SECOND, play.
"use strict";
(function () {
  const errors = [];
  function fail(msg) {
    errors.push(String(msg));
    document.title = "sbp-error: " + errors[0];
    const e = document.getElementById("sbp-errors");
    if (e) { e.textContent = errors.join("\n"); e.hidden = false; }
  }
  window.addEventListener("error", (ev) => fail(ev.message + " (line " + ev.lineno + ":" + ev.colno + ")"));
  window.addEventListener("unhandledrejection", (ev) => fail("unhandled rejection: " + ev.reason));
  const consoleError = console.error.bind(console);
  console.error = function (...a) { fail(a.join(" ")); consoleError(...a); };

  function bytes(id) {
    const el = document.getElementById(id);
    if (!el) return new Uint8Array(0);
    const s = atob(el.textContent);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }
  function u32(b) {
    if (b.length % 4 !== 0) throw new Error("packed data is not a whole number of 32-bit words");
    return new Uint32Array(b.buffer, b.byteOffset, b.length / 4);
  }

  const meta = JSON.parse(document.getElementById("sbp-meta").textContent);
  const R = meta.rows, C = meta.cols, CELLS = R * C;
  const PUZZLE = meta.kind === "puzzle";
  const WALL = -2, BLANK = -1;
  const D = [-C, C, -1, 1]; // U D L R: the cell offset of a slide
  const DIRS = "UDLR";

  // Colours. Agents: a hash of the id. Puzzle tiles: their goal cell's place on the board.
  // tests/view.rs computes the same colours to check screenshots pixel by pixel.
  const RGB_WALL = [40, 40, 48], RGB_FREE = [238, 238, 232], RGB_BG = [250, 250, 250];
  function agentRGB(id) {
    let h = Math.imul(id + 1, 0x9E3779B1) >>> 0;
    h = (h ^ (h >>> 15)) >>> 0;
    h = Math.imul(h, 0x85EBCA77) >>> 0;
    h = (h ^ (h >>> 13)) >>> 0;
    return [60 + (h & 0xff) % 180, 60 + ((h >>> 8) & 0xff) % 180, 60 + ((h >>> 16) & 0xff) % 180];
  }
  function goalRGB(cell) {
    const r = Math.floor(cell / C), c = cell % C;
    return [70 + Math.floor(150 * c / Math.max(1, C - 1)), 80 + Math.floor(120 * r / Math.max(1, R - 1)),
      210 - Math.floor(110 * (r + c) / Math.max(1, R + C - 2))];
  }
  const css = (rgb) => "rgb(" + rgb[0] + "," + rgb[1] + "," + rgb[2] + ")";
  const ink = (rgb) => (rgb[0] * 0.299 + rgb[1] * 0.587 + rgb[2] * 0.114 > 140 ? "#111" : "#fff");

  // ---------------------------------------------------------------- the timeline
  // A timeline has `len` steps; frame k (0..=len) is the state after k steps.
  let T; // the model: puzzle or plan, with the same interface
  if (PUZZLE) T = puzzleModel(); else T = planModel();

  function puzzleModel() {
    const labels = meta.labels;
    const start = Int32Array.from(meta.start), goal = Int32Array.from(meta.goal);
    const n = labels.length;
    const raw = bytes("d-moves");
    const slot = meta.encoding === "slot";
    const code = slot ? raw : u32(raw);
    const len = code.length;
    const goalOf = new Int32Array(n).fill(-1);
    for (let i = 0; i < CELLS; i++) if (goal[i] >= 0) goalOf[goal[i]] = i;
    const tileRGB = [], tileCSS = [], tileInk = [];
    for (let t = 0; t < n; t++) { const c = goalRGB(goalOf[t]); tileRGB.push(c); tileCSS.push(css(c)); tileInk.push(ink(c)); }
    const cells = new Int32Array(CELLS), pos = new Int32Array(n), blanks = [];
    function reset(from) {
      cells.set(from); blanks.length = 0;
      for (let i = 0; i < CELLS; i++) { if (cells[i] >= 0) pos[cells[i]] = i; else if (cells[i] === BLANK) blanks.push(i); }
    }
    reset(start);
    const startBlanks = Int32Array.from(blanks);
    let cur = 0;
    function legal(from, to, d) {
      if (to < 0 || to >= CELLS) return false;
      if ((d === 2 || d === 3) && Math.floor(from / C) !== Math.floor(to / C)) return false;
      return cells[to] === BLANK;
    }
    // The move `i` as {tile, from, to, d} on the current board (which must be frame i).
    function peek(i) {
      const x = code[i];
      const d = x & 3;
      if (slot) { const to = blanks[x >> 2], from = to - D[d]; return { tile: cells[from], from, to, d, b: x >> 2 }; }
      const tile = x >>> 2, from = pos[tile];
      return { tile, from, to: from + D[d], d, b: -1 };
    }
    function forward() {
      const m = peek(cur);
      if (m.tile < 0 || m.tile >= n || !legal(m.from, m.to, m.d)) throw new Error("move " + (cur + 1) + " is illegal");
      cells[m.to] = m.tile; cells[m.from] = BLANK; pos[m.tile] = m.to;
      if (slot) blanks[m.b] = m.from; // (tile mode: blanks are recomputed by reset when needed)
      cur++;
      return m;
    }
    function back() {
      cur--;
      const x = code[cur], d = x & 3;
      let tile, now;
      if (slot) { now = blanks[x >> 2] + D[d]; tile = cells[now]; blanks[x >> 2] = now; }
      else { tile = x >>> 2; now = pos[tile]; }
      const was = now - D[d];
      cells[was] = tile; cells[now] = BLANK; pos[tile] = was;
    }
    // Checkpoints: a copy of the board every `every` moves (at most ~16 MB in all).
    const every = Math.max(2048, Math.ceil(len * CELLS * 4 / 16e6));
    const marks = [];
    const usage = new Float64Array(CELLS);
    const moved = new Int32Array(n);
    for (let i = 0; i < CELLS; i++) if (start[i] >= 0) usage[i] = 1;
    while (cur < len) {
      if (cur % every === 0) marks.push({ cells: Int32Array.from(cells), blanks: blanks.slice() });
      const m = forward();
      usage[m.to] += 1; moved[m.tile] += 1;
    }
    let solved = true;
    for (let i = 0; i < CELLS; i++) if (cells[i] !== goal[i]) solved = false;
    const endCells = Int32Array.from(cells), endBlanks = blanks.slice();
    reset(start); cur = 0; // the page opens on the start board
    function restore(mark, at) { reset(mark.cells); blanks.length = 0; for (const b of mark.blanks) blanks.push(b); cur = at; }
    function seek(k) {
      k = Math.max(0, Math.min(len, k));
      if (k === cur) return;
      if (k === len && len - cur > every) { reset(endCells); blanks.length = 0; for (const b of endBlanks) blanks.push(b); cur = len; return; }
      const mi = Math.floor(k / every), base = mi * every;
      if (mi < marks.length && k - base + CELLS / 8 < Math.abs(k - cur)) restore(marks[mi], base);
      while (cur < k) forward();
      while (cur > k) back();
    }
    // A tile's path: [step, cell] at the start and after each of its moves.
    function path(tile) {
      const keep = cur;
      restore(marks.length ? marks[0] : { cells: start, blanks: Array.from(startBlanks) }, 0);
      const out = [0, pos[tile]];
      while (cur < len) { const m = forward(); if (m.tile === tile) out.push(cur, m.to); }
      seek(keep);
      return out;
    }
    return {
      len, solved, usage, labels, cells, pos, blanks, start, goal, goalOf, tileRGB, tileCSS, tileInk, moved, n,
      get cur() { return cur; }, seek, peek, path, forward, back, reset, startBlanks,
      atGoal() { let k = 0; for (let t = 0; t < n; t++) if (pos[t] === goalOf[t]) k++; return k; },
      who(cell) { return cells[cell] >= 0 ? cells[cell] : -1; },
      where(id) { return pos[id]; },
      goalCell(id) { return goalOf[id]; },
      isWall(cell) { return start[cell] === WALL; },
      name(id) { return "tile " + labels[id]; },
    };
  }

  function planModel() {
    const n = meta.agents, steps = meta.steps; // steps = number of frames (plan lines)
    const map = bytes("d-map");
    const starts = Int32Array.from(meta.starts), goals = Int32Array.from(meta.goals);
    const P = new Int32Array(n * steps);
    const raw = bytes("d-steps");
    if (meta.encoding === "dir") {
      if (raw.length !== n * Math.max(0, steps - 1)) throw new Error("plan data has the wrong length");
      P.set(starts, 0);
      const OFF = [0, -C, C, -1, 1];
      for (let t = 1; t < steps; t++) {
        const a = (t - 1) * n, p = (t - 1) * n, q = t * n;
        for (let i = 0; i < n; i++) P[q + i] = P[p + i] + OFF[raw[a + i]];
      }
    } else {
      const w = u32(raw);
      if (w.length !== n * steps) throw new Error("plan data has the wrong length");
      P.set(w);
    }
    const rgb = [], fill = [];
    for (let i = 0; i < n; i++) { const c = agentRGB(i); rgb.push(c); fill.push(css(c)); }
    const usage = new Float64Array(CELLS);
    for (let i = 0; i < n; i++) usage[P[i]] += 1;
    for (let t = 1; t < steps; t++) for (let i = 0; i < n; i++) if (P[t * n + i] !== P[(t - 1) * n + i]) usage[P[t * n + i]] += 1;
    let cur = 0;
    const len = Math.max(0, steps - 1);
    return {
      len, n, P, rgb, fill, usage, goals, starts, map,
      solved: (() => { for (let i = 0; i < n; i++) if (P[len * n + i] !== goals[i]) return false; return true; })(),
      get cur() { return cur; },
      seek(k) { cur = Math.max(0, Math.min(len, k)); },
      at(t, i) { return P[t * n + i]; },
      atGoal() { let k = 0; const o = cur * n; for (let i = 0; i < n; i++) if (P[o + i] === goals[i]) k++; return k; },
      who(cell) { const o = cur * n; for (let i = 0; i < n; i++) if (P[o + i] === cell) return i; return -1; },
      where(id) { return P[cur * n + id]; },
      goalCell(id) { return goals[id]; },
      isWall(cell) { return map[cell] === 1; },
      name(id) { return "agent " + id; },
      path(id) { const out = [0, P[id]]; for (let t = 1; t < steps; t++) { const c = P[t * n + id]; if (c !== P[(t - 1) * n + id]) out.push(t, c); } return out; },
    };
  }

  // ---------------------------------------------------------------- fields
  // The purpose field of one agent as if alone on the map: the harmonic potential (unit
  // conductances, 4-neighbours) with its cell at 1 and its goal at 0, solved by conjugate
  // gradients on the open cells connected to both. Cells elsewhere stay NaN.
  function purposeField(src, dst) {
    const V = new Float64Array(CELLS).fill(NaN);
    if (src === dst) { V[src] = 0; return V; }
    const idx = new Int32Array(CELLS).fill(-1), order = [];
    const open = (c) => !T.isWall(c);
    idx[dst] = 0; order.push(dst);
    for (let h = 0; h < order.length; h++) {
      const c = order[h], r = Math.floor(c / C), k = c % C;
      const nb = [r > 0 ? c - C : -1, r < R - 1 ? c + C : -1, k > 0 ? c - 1 : -1, k < C - 1 ? c + 1 : -1];
      for (const x of nb) if (x >= 0 && idx[x] < 0 && open(x)) { idx[x] = order.length; order.push(x); }
    }
    if (idx[src] < 0) return V;
    const m = order.length;
    const nbs = new Int32Array(m * 4).fill(-1), deg = new Float64Array(m);
    for (let j = 0; j < m; j++) {
      const c = order[j], r = Math.floor(c / C), k = c % C;
      const nb = [r > 0 ? c - C : -1, r < R - 1 ? c + C : -1, k > 0 ? c - 1 : -1, k < C - 1 ? c + 1 : -1];
      let q = 0;
      for (const x of nb) if (x >= 0 && idx[x] >= 0) nbs[j * 4 + q++] = idx[x];
      deg[j] = q;
    }
    const s = idx[src], t = 0;
    const fixed = (j) => j === s || j === t;
    const v = new Float64Array(m); v[s] = 1;
    // Unknowns: every vertex but s and t. A x = b with A = L restricted, b = flow from s.
    const b = new Float64Array(m);
    for (let q = 0; q < 4; q++) { const j = nbs[s * 4 + q]; if (j >= 0 && !fixed(j)) b[j] += 1; }
    const Ax = (x, out) => {
      for (let j = 0; j < m; j++) {
        if (fixed(j)) { out[j] = 0; continue; }
        let a = deg[j] * x[j];
        for (let q = 0; q < 4; q++) { const i = nbs[j * 4 + q]; if (i >= 0 && !fixed(i)) a -= x[i]; }
        out[j] = a;
      }
    };
    const x = new Float64Array(m), r0 = Float64Array.from(b), p = Float64Array.from(b), Ap = new Float64Array(m);
    let rr = 0; for (let j = 0; j < m; j++) rr += r0[j] * r0[j];
    const tol = 1e-20 * Math.max(1, rr);
    for (let it = 0; it < 4 * m && rr > tol; it++) {
      Ax(p, Ap);
      let pAp = 0; for (let j = 0; j < m; j++) pAp += p[j] * Ap[j];
      const alpha = rr / pAp;
      let rr2 = 0;
      for (let j = 0; j < m; j++) { x[j] += alpha * p[j]; r0[j] -= alpha * Ap[j]; rr2 += r0[j] * r0[j]; }
      const beta = rr2 / rr; rr = rr2;
      for (let j = 0; j < m; j++) p[j] = r0[j] + beta * p[j];
    }
    for (let j = 0; j < m; j++) v[j] = fixed(j) ? (j === s ? 1 : 0) : x[j];
    for (let j = 0; j < m; j++) V[order[j]] = v[j];
    return V;
  }

  // ---------------------------------------------------------------- view state
  const cv = document.getElementById("cv");
  const ctx = cv.getContext("2d", { alpha: false });
  const opts = parseHash();
  if (opts.shot) document.body.classList.add("shot");
  let W = 0, H = 0, dpr = 1;
  let scale = 1, ox = 0, oy = 0;
  let playing = false, speed = PUZZLE ? Math.min(2e5, Math.max(4, T.len / 30)) : Math.min(30, Math.max(2, T.len / 20));
  let frac = 0, lastTime = 0;
  let follow = -1, followPath = null;
  let layer = "off", fieldOf = -1, fieldV = null;
  let self = null; // play-yourself state (puzzles)
  let handover = null; // queued moves of a hand-over
  let msgTimer = 0;
  let readyMs = 0; // navigation start to the first frame drawn (performance.now())

  // One pixel per cell: the map, and (when the cells are small) the tiles.
  const baseCanvas = document.createElement("canvas");
  baseCanvas.width = C; baseCanvas.height = R;
  const bctx = baseCanvas.getContext("2d");
  const baseImg = bctx.createImageData(C, R);
  const layerCanvas = document.createElement("canvas");
  layerCanvas.width = C; layerCanvas.height = R;
  const lctx = layerCanvas.getContext("2d");

  function paintCellPixel(i) {
    let rgb;
    if (T.isWall(i)) rgb = RGB_WALL;
    else if (PUZZLE && T.cells[i] >= 0) rgb = T.tileRGB[T.cells[i]];
    else rgb = RGB_FREE;
    const o = i * 4; baseImg.data[o] = rgb[0]; baseImg.data[o + 1] = rgb[1]; baseImg.data[o + 2] = rgb[2]; baseImg.data[o + 3] = 255;
  }
  function paintBase(withTiles) {
    for (let i = 0; i < CELLS; i++) {
      if (withTiles) paintCellPixel(i);
      else { const rgb = T.isWall(i) ? RGB_WALL : RGB_FREE, o = i * 4; baseImg.data[o] = rgb[0]; baseImg.data[o + 1] = rgb[1]; baseImg.data[o + 2] = rgb[2]; baseImg.data[o + 3] = 255; }
    }
    bctx.putImageData(baseImg, 0, 0);
  }

  function heatRGB(x) { // 0..1 -> dark blue, teal, yellow
    x = Math.max(0, Math.min(1, x));
    const a = [[30, 40, 120], [30, 150, 160], [250, 230, 60]];
    const s = x < 0.5 ? x * 2 : (x - 0.5) * 2, p = x < 0.5 ? a[0] : a[1], q = x < 0.5 ? a[1] : a[2];
    return [p[0] + (q[0] - p[0]) * s, p[1] + (q[1] - p[1]) * s, p[2] + (q[2] - p[2]) * s];
  }
  function paintLayer() {
    if (layer === "off") return;
    const img = lctx.createImageData(C, R);
    let vals = null;
    if (layer === "usage") {
      vals = new Float64Array(CELLS); let mx = 0;
      for (let i = 0; i < CELLS; i++) { vals[i] = Math.log1p(T.usage[i]); mx = Math.max(mx, vals[i]); }
      for (let i = 0; i < CELLS; i++) vals[i] = T.usage[i] > 0 ? vals[i] / (mx || 1) : NaN;
    } else {
      const id = follow >= 0 ? follow : 0;
      if (fieldOf !== id || !fieldV) { fieldOf = id; fieldV = purposeField(T.where(id), T.goalCell(id)); }
      vals = fieldV;
    }
    for (let i = 0; i < CELLS; i++) {
      const v = vals[i]; if (!(v >= 0) || T.isWall(i)) continue;
      const c = heatRGB(v), o = i * 4; img.data[o] = c[0]; img.data[o + 1] = c[1]; img.data[o + 2] = c[2]; img.data[o + 3] = 255;
    }
    lctx.putImageData(img, 0, 0);
  }

  function resize() {
    dpr = opts.shot ? 1 : (window.devicePixelRatio || 1);
    W = window.innerWidth; H = window.innerHeight - (opts.shot ? 0 : 64);
    cv.style.width = W + "px"; cv.style.height = H + "px";
    cv.width = Math.round(W * dpr); cv.height = Math.round(H * dpr);
  }
  function fit() {
    scale = Math.min(W / C, H / R);
    if (opts.shot) { scale = Math.max(1, Math.floor(scale)); ox = 0; oy = 0; return; }
    ox = (W - scale * C) / 2; oy = (H - scale * R) / 2;
  }

  // ---------------------------------------------------------------- drawing
  function draw() {
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = css(RGB_BG); ctx.fillRect(0, 0, W, H);
    ctx.imageSmoothingEnabled = false;
    const s = scale;
    const shapes = s >= 5;
    if (PUZZLE && !shapes) { bctx.putImageData(baseImg, 0, 0); }
    ctx.drawImage(baseCanvas, ox, oy, C * s, R * s);
    if (layer !== "off") { ctx.globalAlpha = 0.85; ctx.drawImage(layerCanvas, ox, oy, C * s, R * s); ctx.globalAlpha = 1; }
    // visible cell range
    const c0 = Math.max(0, Math.floor(-ox / s)), c1 = Math.min(C - 1, Math.floor((W - ox) / s));
    const r0 = Math.max(0, Math.floor(-oy / s)), r1 = Math.min(R - 1, Math.floor((H - oy) / s));
    if (PUZZLE) drawTiles(shapes, c0, c1, r0, r1); else drawAgents(c0, c1, r0, r1);
    if (follow >= 0) drawFollow();
    updateText();
  }

  function drawTiles(shapes, c0, c1, r0, r1) {
    if (!shapes) return;
    const s = scale, g = Math.max(1, Math.floor(s * 0.04)), inset = layer !== "off" ? Math.floor(s * 0.22) : g;
    let moving = null;
    if (!self && frac > 0 && T.cur < T.len && speed <= 60) moving = T.peek(T.cur);
    const labels = s >= 14;
    ctx.font = Math.floor(s * 0.38) + "px system-ui, sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
    const one = (t, x, y) => {
      ctx.fillStyle = T.tileCSS[t];
      ctx.fillRect(Math.round(ox + x * s) + inset, Math.round(oy + y * s) + inset, Math.round(s) - 2 * inset, Math.round(s) - 2 * inset);
      if (labels) { ctx.fillStyle = T.tileInk[t]; ctx.fillText(T.labels[t], Math.round(ox + x * s) + s / 2, Math.round(oy + y * s) + s / 2 + 1); }
    };
    for (let r = r0; r <= r1; r++) {
      for (let c = c0; c <= c1; c++) {
        const i = r * C + c, t = T.cells[i];
        if (t < 0 || (moving && t === moving.tile)) continue;
        one(t, c, r);
      }
    }
    if (moving) {
      const fx = moving.from % C, fy = Math.floor(moving.from / C), tx = moving.to % C, ty = Math.floor(moving.to / C);
      one(moving.tile, fx + (tx - fx) * frac, fy + (ty - fy) * frac);
    }
    if (self && self.blank >= 0 && self.blank < T.blanks.length) {
      const b = T.blanks[self.blank];
      ctx.strokeStyle = "#c33"; ctx.lineWidth = Math.max(1, s * 0.06);
      ctx.strokeRect(ox + (b % C) * s + 2, oy + Math.floor(b / C) * s + 2, s - 4, s - 4);
    }
  }

  function drawAgents(c0, c1, r0, r1) {
    const s = scale, n = T.n, t = T.cur, P = T.P;
    const t1 = Math.min(T.len, t + 1), f = playing ? frac : 0;
    const o0 = t * n, o1 = t1 * n;
    const vis = (x, y) => x >= c0 - 1 && x <= c1 + 1 && y >= r0 - 1 && y <= r1 + 1;
    if (s >= 6) { // goals: outlined squares in the agent's colour
      ctx.lineWidth = Math.max(1, s * 0.08);
      for (let i = 0; i < n; i++) {
        const gcell = T.goals[i], x = gcell % C, y = Math.floor(gcell / C);
        if (!vis(x, y)) continue;
        ctx.strokeStyle = T.fill[i];
        ctx.strokeRect(ox + x * s + s * 0.1, oy + y * s + s * 0.1, s * 0.8, s * 0.8);
      }
    }
    const round = s >= 8, rad = s * 0.36;
    for (let i = 0; i < n; i++) {
      const a = P[o0 + i], b = P[o1 + i];
      let x = a % C, y = Math.floor(a / C);
      if (f > 0 && a !== b) { x += ((b % C) - x) * f; y += (Math.floor(b / C) - y) * f; }
      if (!vis(x, y)) continue;
      ctx.fillStyle = T.fill[i];
      if (round) { ctx.beginPath(); ctx.arc(ox + (x + 0.5) * s, oy + (y + 0.5) * s, rad, 0, 6.2832); ctx.fill(); }
      else { const w = Math.max(1, s * 0.8); ctx.fillRect(ox + x * s + (s - w) / 2, oy + y * s + (s - w) / 2, w, w); }
    }
  }

  function drawFollow() {
    const s = scale, p = followPath;
    if (p && p.length >= 2) {
      ctx.lineJoin = "round"; ctx.lineCap = "round";
      const pt = (k) => [ox + (p[k + 1] % C + 0.5) * s, oy + (Math.floor(p[k + 1] / C) + 0.5) * s];
      ctx.strokeStyle = "rgba(40,40,40,0.4)"; ctx.lineWidth = Math.min(5, Math.max(1.5, s * 0.12));
      ctx.beginPath(); let q = pt(0); ctx.moveTo(q[0], q[1]);
      for (let k = 2; k < p.length; k += 2) { q = pt(k); ctx.lineTo(q[0], q[1]); }
      ctx.stroke();
      ctx.strokeStyle = "rgba(200,30,30,0.85)"; ctx.lineWidth = Math.min(7, Math.max(2, s * 0.16));
      ctx.beginPath(); q = pt(0); ctx.moveTo(q[0], q[1]);
      for (let k = 2; k < p.length && p[k] <= T.cur; k += 2) { q = pt(k); ctx.lineTo(q[0], q[1]); }
      ctx.stroke();
    }
    const at = T.where(follow), g = T.goalCell(follow);
    const lw = Math.min(4, Math.max(2, s * 0.1));
    ctx.lineWidth = lw;
    ctx.strokeStyle = "#d22";
    ctx.strokeRect(ox + (at % C) * s - 1, oy + Math.floor(at / C) * s - 1, s + 2, s + 2);
    // The goal's dashed square inside its cell, so that it is whole at the board's edge.
    ctx.setLineDash([Math.max(2, s * 0.2), Math.max(2, s * 0.15)]);
    const gi = lw / 2 + 1;
    ctx.strokeRect(ox + (g % C) * s + gi, oy + Math.floor(g / C) * s + gi, s - 2 * gi, s - 2 * gi);
    ctx.setLineDash([]);
  }

  // ---------------------------------------------------------------- text and controls
  const $ = (id) => document.getElementById(id);
  const slider = $("slider");
  slider.max = String(T.len);
  const fmt = (x) => (Math.round(x * 100) / 100).toLocaleString("en-US");
  $("info").textContent = meta.title + " · " + (meta.info || []).map((kv) => kv[0] + " " + kv[1]).join(" · ") +
    (T.solved ? " · ends on the goal" : " · does NOT end on the goal");
  if (!PUZZLE) { $("b-self").style.display = "none"; $("b-hand").style.display = "none"; }
  function updateText() {
    const unit = PUZZLE ? "move" : "step";
    let s = unit + " " + T.cur.toLocaleString("en-US") + " / " + T.len.toLocaleString("en-US") + " · at goal " + T.atGoal() + "/" + T.n;
    if (self) s = "your moves " + self.moves.length + " · solver " + T.len.toLocaleString("en-US") + " · at goal " + T.atGoal() + "/" + T.n;
    $("step").textContent = s;
    $("speed").textContent = fmt(speed) + "/s";
    $("b-play").textContent = playing ? "pause" : "play";
    $("b-play").classList.toggle("on", playing);
    $("b-self").classList.toggle("on", !!self);
    $("b-hand").style.display = PUZZLE && self ? "" : "none";
    if (!self) slider.value = String(T.cur);
    slider.disabled = !!self;
    $("hint").textContent = follow >= 0 ? T.name(follow) + (PUZZLE ? " (" + T.moved[follow] + " moves)" : "") + " · Esc unfollows" :
      "space play · ←→ step · +− speed · f layer · 0 fit · click to follow" + (PUZZLE ? " · p play yourself" : "");
    const st = { kind: meta.kind, step: T.cur, steps: T.len, atGoal: T.atGoal(), agents: T.n, solved: T.solved, errors: errors.length, readyMs };
    $("sbp-state").textContent = JSON.stringify(st);
    if (errors.length === 0) document.title = "sbp-ok " + meta.kind + " step=" + T.cur + "/" + T.len + " at_goal=" + st.atGoal + "/" + T.n + (self ? " self=" + self.moves.length : "") + " ready_ms=" + Math.round(readyMs);
  }
  function say(text, ms) {
    const m = $("msg"); m.textContent = text; m.style.display = "block";
    clearTimeout(msgTimer); if (ms) msgTimer = setTimeout(() => { m.style.display = "none"; }, ms);
  }

  let tilesInPixels = false;
  function syncPixels() {
    // Below 5 px a cell the tiles are drawn from the one-pixel-per-cell image.
    const want = PUZZLE && scale < 5;
    if (want) paintBase(true);
    else if (tilesInPixels) paintBase(false);
    tilesInPixels = want;
  }
  function seek(k) {
    T.seek(k); frac = 0;
    if (tilesInPixels) paintBase(true);
  }
  function setPlaying(on) {
    playing = on; frac = 0;
    if (on) { if (T.cur >= T.len && !handover) seek(0); lastTime = performance.now(); nextFrame(); }
    draw();
  }
  // The next frame of the animation loop: on the browser's frame clock, and on a timer as well,
  // whichever comes first, so that playing goes on where frames are not drawn (a hidden tab, a
  // headless browser that only dumps the page); the clock is read here, never taken from the
  // frame's timestamp (which can lie before the last reading: a negative step).
  let frameToken = 0;
  function nextFrame() {
    const token = ++frameToken;
    const run = () => { if (token === frameToken) { frameToken++; tick(performance.now()); } };
    requestAnimationFrame(run);
    setTimeout(run, 50);
  }
  function tick(now) {
    if (!playing) return;
    const dt = Math.min(0.25, Math.max(0, now - lastTime) / 1000); lastTime = now;
    if (handover) { tickHandover(dt); nextFrame(); return; }
    frac += dt * speed;
    const whole = Math.floor(frac);
    if (whole > 0) { const rest = frac - whole; seek(T.cur + whole); frac = rest; }
    if (T.cur >= T.len) { playing = false; frac = 0; }
    if (follow >= 0 && playing) keepInView(T.where(follow));
    draw();
    if (playing) nextFrame();
  }
  function keepInView(cell) {
    const x = ox + (cell % C + 0.5) * scale, y = oy + (Math.floor(cell / C) + 0.5) * scale;
    if (x < W * 0.1 || x > W * 0.9 || y < H * 0.1 || y > H * 0.9) { ox += W / 2 - x; oy += H / 2 - y; }
  }
  function setFollow(id) {
    follow = id;
    followPath = id >= 0 ? T.path(id) : null;
    if (tilesInPixels) paintBase(true);
    if (layer === "field") paintLayer();
    draw();
  }
  function cycleLayer() {
    layer = layer === "off" ? "usage" : layer === "usage" ? "field" : "off";
    $("b-layer").textContent = "layer: " + (layer === "field" ? "purpose field" : layer === "usage" ? "cell usage" : "off");
    $("b-layer").classList.toggle("on", layer !== "off");
    if (layer === "field") { fieldV = null; say("purpose field of " + T.name(follow >= 0 ? follow : 0) + " (its cell 1, its goal 0; alone on the board)", 4000); }
    paintLayer(); draw();
  }

  // ---------------------------------------------------------------- play it yourself
  function enterSelf() {
    if (!PUZZLE) return;
    setPlaying(false); seek(0); T.reset(T.start); handover = null;
    self = { moves: [], blank: 0 };
    if (tilesInPixels) paintBase(true);
    say("Play it yourself: click a tile next to a blank, or use the arrow keys (Tab picks the blank). u undoes. " +
      "h hands over to the solver. 'save board' downloads this position as a puzzle file for sbp solve.", 9000);
    updateSave(); draw();
  }
  function leaveSelf() { self = null; handover = null; seek(0); $("save").style.display = "none"; draw(); }
  function slideSelf(from, to) {
    const d = D.indexOf(to - from);
    const t = T.cells[from];
    if (t < 0 || d < 0 || T.cells[to] !== BLANK) return false;
    if ((d === 2 || d === 3) && Math.floor(from / C) !== Math.floor(to / C)) return false;
    T.cells[to] = t; T.cells[from] = BLANK; T.pos[t] = to;
    const k = T.blanks.indexOf(to); if (k >= 0) T.blanks[k] = from;
    self.moves.push({ tile: t, d });
    if (tilesInPixels) { paintCellPixel(from); paintCellPixel(to); }
    if (T.atGoal() === T.n) say("Solved in " + self.moves.length + " moves; the solver's solution has " + T.len + ".", 0);
    updateSave();
    return true;
  }
  function undoSelf() {
    const m = self.moves.pop(); if (!m) return;
    const now = T.pos[m.tile], was = now - D[m.d];
    T.cells[was] = m.tile; T.cells[now] = BLANK; T.pos[m.tile] = was;
    const k = T.blanks.indexOf(was); if (k >= 0) T.blanks[k] = now;
    if (tilesInPixels) { paintCellPixel(was); paintCellPixel(now); }
    updateSave();
  }
  function arrowSelf(d) {
    // The tile that slides in direction d into a blank: the active blank first, then any.
    const order = [self.blank].concat(T.blanks.map((_, i) => i).filter((i) => i !== self.blank));
    for (const b of order) {
      const to = T.blanks[b], from = to - D[d];
      if (from >= 0 && from < CELLS && T.cells[from] >= 0 && slideSelf(from, to)) return;
    }
  }
  function boardText(cells) {
    const lines = [];
    for (let r = 0; r < R; r++) {
      const row = [];
      for (let c = 0; c < C; c++) { const v = cells[r * C + c]; row.push(v === WALL ? "#" : v === BLANK ? "." : T.labels[v]); }
      lines.push(row.join(" "));
    }
    return lines.join("\n") + "\n";
  }
  function updateSave() {
    const a = $("save");
    if (!self) { a.style.display = "none"; return; }
    const text = "; saved from sbp view after " + self.moves.length + " moves of your own\n; solve it: sbp solve board.txt --view board.html\n" +
      boardText(T.cells) + "\n" + boardText(T.goal);
    if (a.dataset.url) URL.revokeObjectURL(a.dataset.url);
    const url = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
    a.href = url; a.dataset.url = url; a.style.display = "";
  }
  function handOver() {
    if (!self) return;
    // Moves of the player that repeat the solver's opening are kept; the rest are undone.
    let keep = 0;
    const mine = self.moves.slice();
    const shadow = puzzleShadow();
    while (keep < mine.length && keep < T.len) {
      const m = shadow.peek(keep);
      if (m.tile !== mine[keep].tile || m.d !== mine[keep].d) break;
      shadow.step(); keep++;
    }
    const undo = mine.length - keep;
    say("Hand-over: " + undo + " of your " + mine.length + " moves undone, then the solver's " + (T.len - keep) +
      " from move " + keep + ": " + (undo + T.len - keep) + " more moves.", 8000);
    handover = { undo, keep, acc: 0 };
    playing = true; lastTime = performance.now(); nextFrame();
  }
  function puzzleShadow() {
    // An independent replay of the solver's moves from the start (for comparing openings).
    const cells = Int32Array.from(T.start), blanks = Array.from(T.startBlanks), pos = new Int32Array(T.n);
    for (let i = 0; i < CELLS; i++) if (cells[i] >= 0) pos[cells[i]] = i;
    const raw = bytes("d-moves"), slot = meta.encoding === "slot", code = slot ? raw : u32(raw);
    let cur = 0;
    function peek(i) {
      const x = code[i], d = x & 3;
      if (slot) { const to = blanks[x >> 2]; return { tile: cells[to - D[d]], d, to, from: to - D[d], b: x >> 2 }; }
      const tile = x >>> 2; return { tile, d, from: pos[tile], to: pos[tile] + D[d], b: -1 };
    }
    return { peek, step() { const m = peek(cur); cells[m.to] = m.tile; cells[m.from] = BLANK; pos[m.tile] = m.to; if (slot) blanks[m.b] = m.from; cur++; } };
  }
  function tickHandover(dt) {
    const h = handover;
    h.acc += dt * speed;
    while (h.acc >= 1 && h.undo > 0) { h.acc -= 1; undoSelf(); h.undo--; }
    if (h.undo === 0) {
      // The board is now the solver's frame `keep`: continue on the solver's timeline.
      self = null; handover = null; $("save").style.display = "none";
      T.reset(T.start); seek(0); T.seek(h.keep); if (tilesInPixels) paintBase(true);
      frac = 0; playing = true;
    }
    draw();
  }

  // ---------------------------------------------------------------- input
  function cellAt(ev) {
    const rect = cv.getBoundingClientRect();
    const x = Math.floor((ev.clientX - rect.left - ox) / scale), y = Math.floor((ev.clientY - rect.top - oy) / scale);
    return x >= 0 && x < C && y >= 0 && y < R ? y * C + x : -1;
  }
  let drag = null;
  cv.addEventListener("mousedown", (ev) => { drag = { x: ev.clientX, y: ev.clientY, ox, oy, moved: false }; });
  window.addEventListener("mousemove", (ev) => {
    if (!drag) return;
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
    if (drag.moved) { ox = drag.ox + dx; oy = drag.oy + dy; draw(); }
  });
  window.addEventListener("mouseup", (ev) => {
    const d = drag; drag = null;
    if (!d || d.moved) return;
    const cell = cellAt(ev);
    if (cell < 0) return;
    if (self) {
      for (const b of T.blanks) if (Math.abs(b - cell) === 1 && Math.floor(b / C) === Math.floor(cell / C) || Math.abs(b - cell) === C) { if (slideSelf(cell, b)) break; }
      draw(); return;
    }
    const id = T.who(cell);
    setFollow(id);
  });
  cv.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const rect = cv.getBoundingClientRect();
    const mx = ev.clientX - rect.left, my = ev.clientY - rect.top;
    const k = Math.exp(-ev.deltaY * 0.0015);
    const ns = Math.max(0.2, Math.min(400, scale * k));
    ox = mx - (mx - ox) * ns / scale; oy = my - (my - oy) * ns / scale; scale = ns;
    syncPixels(); draw();
  }, { passive: false });
  window.addEventListener("resize", () => { resize(); fit(); syncPixels(); draw(); });
  document.addEventListener("keydown", (ev) => {
    if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const k = ev.key;
    let used = true;
    if (self && (k === "ArrowUp" || k === "ArrowDown" || k === "ArrowLeft" || k === "ArrowRight")) {
      arrowSelf({ ArrowUp: 0, ArrowDown: 1, ArrowLeft: 2, ArrowRight: 3 }[k]);
    } else if (self && k === "Tab") { self.blank = (self.blank + 1) % Math.max(1, T.blanks.length); }
    else if (self && (k === "u" || k === "Backspace")) undoSelf();
    else if (k === " ") setPlaying(!playing);
    else if (k === "ArrowRight") { playing = false; seek(T.cur + 1); }
    else if (k === "ArrowLeft") { playing = false; seek(T.cur - 1); }
    else if (k === "PageDown") { playing = false; seek(T.cur + Math.max(1, Math.round(T.len / 20))); }
    else if (k === "PageUp") { playing = false; seek(T.cur - Math.max(1, Math.round(T.len / 20))); }
    else if (k === "+" || k === "=") speed = Math.min(1e6, speed * 1.5);
    else if (k === "-" || k === "_" || k === "\u2212") speed = Math.max(0.1, speed / 1.5);
    else if (k === "Home") { playing = false; seek(0); }
    else if (k === "End") { playing = false; seek(T.len); }
    else if (k === "f" || k === "F") cycleLayer();
    else if (k === "0") { fit(); syncPixels(); }
    else if (k === "Escape") setFollow(-1);
    else if (k === "p" || k === "P") { if (self) leaveSelf(); else enterSelf(); }
    else if (k === "h" || k === "H") handOver();
    else used = false;
    if (used) { ev.preventDefault(); draw(); }
  });
  const click = (id, f) => $(id).addEventListener("click", (ev) => { ev.currentTarget.blur(); f(); draw(); });
  click("b-start", () => { playing = false; seek(0); });
  click("b-back", () => { playing = false; seek(T.cur - 1); });
  click("b-play", () => setPlaying(!playing));
  click("b-fwd", () => { playing = false; seek(T.cur + 1); });
  click("b-end", () => { playing = false; seek(T.len); });
  click("b-slower", () => { speed = Math.max(0.1, speed / 1.5); });
  click("b-faster", () => { speed = Math.min(1e6, speed * 1.5); });
  click("b-layer", cycleLayer);
  click("b-fit", () => { fit(); syncPixels(); });
  click("b-self", () => { if (self) leaveSelf(); else enterSelf(); });
  click("b-hand", handOver);
  slider.addEventListener("input", () => { playing = false; seek(Number(slider.value)); draw(); });

  function parseHash() {
    const o = {};
    for (const part of location.hash.replace(/^#/, "").split("&")) {
      if (!part) continue;
      const [k, v] = part.split("=");
      o[decodeURIComponent(k)] = v === undefined ? true : decodeURIComponent(v);
    }
    return o;
  }
  function applyHash(o) {
    if (o.step !== undefined) seek(o.step === "end" ? T.len : Number(o.step) || 0);
    if (o.follow !== undefined) { // a puzzle tile by its label, an agent by its index
      const id = PUZZLE ? T.labels.indexOf(o.follow) : Number(o.follow);
      setFollow(id >= 0 && id < T.n ? id : -1);
    }
    if (o.layer === "usage" || o.layer === "field") { layer = o.layer === "usage" ? "off" : "usage"; cycleLayer(); }
    if (o.self) enterSelf();
    if (self && typeof o.keys === "string") { // scripted play: L R U D slide, u undoes
      for (const ch of o.keys) { if ("UDLR".includes(ch)) arrowSelf("UDLR".indexOf(ch)); else if (ch === "u") undoSelf(); }
    }
    if (o.speed !== undefined && Number(o.speed) > 0) speed = Math.max(0.1, Math.min(1e6, Number(o.speed)));
    if (o.play) setPlaying(true);
  }
  window.addEventListener("hashchange", () => { applyHash(parseHash()); draw(); });

  // A hook for scripted use: window.sbp.seek(k), .state().
  window.sbp = { seek: (k) => { seek(k); draw(); }, state: () => JSON.parse($("sbp-state").textContent), meta };

  resize(); fit(); syncPixels(); paintBase(tilesInPixels);
  if (!T.solved) say("This " + (PUZZLE ? "solution" : "plan") + " does not end on the goal.", 6000);
  applyHash(opts);
  draw();
  readyMs = performance.now();
  updateText();
})();
