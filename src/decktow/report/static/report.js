// decktow report: the top-view animation of the deck and the small time-series plots with a cursor.
// Plain canvas, no library; the data is the JSON in <script id="anim-data">.
(function () {
  "use strict";
  var el = document.getElementById("anim-data");
  if (!el) return;
  var D = JSON.parse(el.textContent);
  var nf = D.t.length;
  var deck = document.getElementById("deck");
  var slider = document.getElementById("slider");
  var clock = document.getElementById("clock");
  var play = document.getElementById("play");
  var speedSel = document.getElementById("speed");
  var plots = Array.prototype.slice.call(document.querySelectorAll("canvas.ts"));
  var frame = 0, playing = false, last = null, simTime = 0;
  var COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"];

  // Cardan x-y-z rotation, body to deck axes (decktow.physics.frames.cardan_matrix)
  function toDeck(pose, k, p) {
    var x = pose[0][k], y = pose[1][k], r = pose[3][k], q = pose[4][k], w = pose[5][k];
    var c1 = Math.cos(r), s1 = Math.sin(r), c2 = Math.cos(q), s2 = Math.sin(q), c3 = Math.cos(w), s3 = Math.sin(w);
    var X = c2 * c3 * p[0] - c2 * s3 * p[1] + s2 * p[2];
    var Y = (c1 * s3 + s1 * s2 * c3) * p[0] + (c1 * c3 - s1 * s2 * s3) * p[1] - s1 * c2 * p[2];
    return [x + X, y + Y];
  }

  // plan view from above: deck x (forward) to the right, deck y (port) up the page
  var dk = D.deck, W = deck.width, pad = 30, right = 80;
  var scale = (W - pad - right) / (dk.xmax - dk.xmin);
  var H = Math.round(2 * pad + (dk.ymax - dk.ymin) * scale);
  if (H > 560) { H = 560; scale = (H - 2 * pad) / (dk.ymax - dk.ymin); }
  if (H < 260) H = 260;
  deck.height = H;
  var zoomBox = document.getElementById("zoom"), ZOOM_M = 30;
  var view = { x0: dk.xmin, yc: (dk.ymin + dk.ymax) / 2, s: scale };
  function setView(k) {
    var body = D.bodies[0];
    if (zoomBox && zoomBox.checked && body) {  // a 30 m wide window that follows the aircraft
      var s = (W - pad - right) / ZOOM_M;
      view = { x0: body.pose[0][k] - ZOOM_M / 2, yc: body.pose[1][k], s: s };
    } else {
      view = { x0: dk.xmin, yc: (dk.ymin + dk.ymax) / 2, s: scale };
    }
  }
  function px(X, Y) {
    return [pad + (X - view.x0) * view.s, H / 2 - (Y - view.yc) * view.s];
  }
  function forceColor(f) {
    var fm = Math.max(D.force_max, 1), s = Math.min(Math.abs(f) / fm, 1);
    var r = Math.round(40 + 215 * s), g = Math.round(160 - 120 * s), b = Math.round(220 - 200 * s);
    return "rgb(" + r + "," + g + "," + b + ")";
  }
  function forceWidth(f) {
    return 1.5 + 6 * Math.min(Math.abs(f) / Math.max(D.force_max, 1), 1);
  }
  function line(ctx, a, b, color, width, dash) {
    ctx.beginPath();
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // labels of bodies and fittings, drawn last and kept whole inside the drawing (never cut by its edges):
  // to the right of their point, or to its left where the right has no room
  function drawLabels(ctx, labels) {
    var boxes = [], xmax = W - right + 4, ymin = 36, ymax = H - 4;
    ctx.font = "10px sans-serif";
    ctx.fillStyle = "#000";
    labels.forEach(function (L) {
      var ax = L[1], ay = L[2];
      if (ax < 0 || ax > W - right + 6 || ay < 24 || ay > H) return;  // its point is out of the view
      var w = ctx.measureText(L[0]).width, x = ax + 6, y = ay + L[3];
      if (x + w > xmax) x = ax - 6 - w;
      x = Math.max(2, Math.min(x, xmax - w));
      y = Math.max(ymin, Math.min(y, ymax));
      ctx.fillText(L[0], x, y);
      boxes.push([L[0], Math.round(x), Math.round(y - 9), Math.ceil(w), 11]);
    });
    deck.dataset.labels = JSON.stringify(boxes);
  }

  function drawDeck(k) {
    var ctx = deck.getContext("2d"), labels = [];
    setView(k);
    ctx.clearRect(0, 0, W, H);
    ctx.save();
    ctx.beginPath();
    ctx.rect(0, 24, W - right + 6, H - 24);
    ctx.clip();
    var a = px(dk.xmin, dk.ymax), b = px(dk.xmax, dk.ymin);
    deck.dataset.viewX0 = view.x0.toFixed(2);
    ctx.fillStyle = "#e9ecef";
    ctx.fillRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
    ctx.strokeStyle = "#868e96";
    ctx.lineWidth = 1;
    ctx.strokeRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
    ctx.strokeStyle = "#d0d5da";
    ctx.fillStyle = "#868e96";
    ctx.font = "10px sans-serif";
    var span = (W - pad - right) / view.s, step = span > 60 ? 10 : span > 12 ? 5 : 1;
    for (var gx = Math.ceil(dk.xmin / step) * step; gx <= dk.xmax; gx += step) {
      line(ctx, px(gx, dk.ymin), px(gx, dk.ymax), "#d0d5da", 1);
      var q = px(gx, dk.ymin);
      ctx.fillStyle = "#868e96";
      ctx.fillText(gx + " m", q[0] - 8, Math.min(q[1], H - 18) + 12);
    }
    for (var gy = Math.ceil(dk.ymin / step) * step; gy <= dk.ymax; gy += step) {
      line(ctx, px(dk.xmin, gy), px(dk.xmax, gy), "#d0d5da", 1);
      var r = px(dk.xmin, gy);
      ctx.fillStyle = "#868e96";
      ctx.fillText(gy + "", Math.max(r[0], pad) - 22, r[1] + 3);
    }
    ctx.fillText("deck x [m] \u2192", W - right - 70, Math.min(px(dk.xmax, dk.ymin)[1] + 24, H - 3));
    ctx.fillText("y [m] \u2191", 2, Math.max(px(dk.xmin, dk.ymax)[1], 36) - 6);
    // the deck's edges (ship.deck_outline), when the scenario gives them
    if (D.deck_outline) {
      ctx.beginPath();
      D.deck_outline.forEach(function (q, i) {
        var s = px(q[0], q[1]);
        if (i === 0) ctx.moveTo(s[0], s[1]);
        else ctx.lineTo(s[0], s[1]);
      });
      ctx.closePath();
      ctx.fillStyle = "rgba(250, 252, 255, 0.75)";
      ctx.fill();
      ctx.strokeStyle = "#1c3d5a";
      ctx.lineWidth = 3;
      ctx.stroke();
      deck.dataset.outlinePoints = String(D.deck_outline.length);
    }
    // paths and deck surface zones, clipped to the deck area shown
    ctx.save();
    ctx.beginPath();
    ctx.rect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
    ctx.clip();
    // deck surface zones (their own tire friction): hatched blue polygons, named at their first corner
    (D.areas || []).forEach(function (z) {
      ctx.beginPath();
      z.polygon.forEach(function (q, i) {
        var s = px(q[0], q[1]);
        if (i === 0) ctx.moveTo(s[0], s[1]);
        else ctx.lineTo(s[0], s[1]);
      });
      ctx.closePath();
      ctx.fillStyle = "rgba(51, 154, 240, 0.22)";
      ctx.fill();
      ctx.strokeStyle = "#1971c2";
      ctx.lineWidth = 1.5;
      ctx.setLineDash([3, 2]);
      ctx.stroke();
      ctx.setLineDash([]);
      var c = px(z.polygon[0][0], z.polygon[0][1]);
      labels.push([z.name + " (" + z.label + ")", c[0], c[1], -4]);
    });
    deck.dataset.areas = String((D.areas || []).length);
    D.paths.forEach(function (p) {
      ctx.beginPath();
      ctx.strokeStyle = "#5c7cfa";
      ctx.lineWidth = 1.5;
      ctx.setLineDash([6, 4]);
      p.points.forEach(function (q, i) {
        var s = px(q[0], q[1]);
        if (i === 0) ctx.moveTo(s[0], s[1]);
        else ctx.lineTo(s[0], s[1]);
      });
      ctx.stroke();
      ctx.setLineDash([]);
    });
    ctx.restore();
    // CG tracks: the whole run faint, up to now solid
    D.bodies.forEach(function (body) {
      [[nf - 1, "#adb5bd", 1], [k, "#343a40", 2]].forEach(function (spec) {
        ctx.beginPath();
        ctx.strokeStyle = spec[1];
        ctx.lineWidth = spec[2];
        for (var i = 0; i <= spec[0]; i++) {
          var s = px(body.pose[0][i], body.pose[1][i]);
          if (i === 0) ctx.moveTo(s[0], s[1]);
          else ctx.lineTo(s[0], s[1]);
        }
        ctx.stroke();
      });
    });
    // bodies: footprint and CG
    var stops = 0;
    D.bodies.forEach(function (body) {
      var stopped = body.stop !== undefined && k >= body.stop;  // a tractor after its emergency stop: red
      if (stopped) stops++;
      if (body.outline) {
        ctx.beginPath();
        body.outline.forEach(function (p, i) {
          var s = px.apply(null, toDeck(body.pose, k, p));
          if (i === 0) ctx.moveTo(s[0], s[1]);
          else ctx.lineTo(s[0], s[1]);
        });
        ctx.closePath();
        ctx.fillStyle = body.kind === "aircraft" ? "rgba(73,80,87,0.35)" : "rgba(240,140,0,0.45)";
        ctx.fill();
        ctx.strokeStyle = stopped ? "#c92a2a" : body.kind === "aircraft" ? "#212529" : "#d9480f";
        ctx.lineWidth = stopped ? 3 : 1.5;
        ctx.stroke();
      }
      var c = px(body.pose[0][k], body.pose[1][k]);
      ctx.beginPath();
      ctx.fillStyle = "#000";
      ctx.arc(c[0], c[1], 3, 0, 2 * Math.PI);
      ctx.fill();
      labels.push([stopped ? body.name + " (" + body.stop_label + ")" : body.name, c[0], c[1], -5]);
    });
    // the elements' links (ropes, chains: deck to body; tow bars: body to body), coloured and widened
    // by their force, a body link dashed while its force is negative (compression)
    // a link that parted (its event's "until" frame) is not drawn from then on, its deck fitting labelled
    // "parted"; one hooked on by an event ("since") only from then on
    var parted = 0;
    D.links.forEach(function (l) {
      var body = D.bodies[l.body], from = l.kind === "body" ? D.bodies[l.from] : null;
      if (!body || (l.kind === "body" && !from)) return;
      if (l.since !== undefined && k < l.since) return;
      if (l.until !== undefined && k >= l.until) {
        parted++;
        if (l.kind === "deck") {
          var d = px(l.deck[0], l.deck[1]);
          ctx.strokeStyle = "#c92a2a";
          ctx.lineWidth = 2;
          ctx.strokeRect(d[0] - 4, d[1] - 4, 8, 8);
          labels.push([l.name + " (parted)", d[0], d[1], 12]);
        }
        return;
      }
      var q = px.apply(null, toDeck(body.pose, k, l.att));
      if (l.kind === "body") {
        var p = px.apply(null, toDeck(from.pose, k, l.from_att));
        line(ctx, p, q, forceColor(l.f[k]), forceWidth(l.f[k]), l.f[k] < 0 ? [4, 3] : null);
        return;
      }
      var a = px(l.deck[0], l.deck[1]);
      line(ctx, a, q, forceColor(l.f[k]), forceWidth(l.f[k]));
      ctx.fillStyle = "#000";
      ctx.fillRect(a[0] - 4, a[1] - 4, 8, 8);
      labels.push([l.name, a[0], a[1], 12]);
    });
    // points (tires): filled dark, red while flagged "warn" (sliding sideways), a hollow orange ring
    // while flagged "lifted" (off the deck)
    D.points.forEach(function (pt) {
      var body = D.bodies[pt.body];
      if (!body) return;
      var s = px.apply(null, toDeck(body.pose, k, pt.at));
      var slide = pt.flags.warn && pt.flags.warn[k] === "1", lifted = pt.flags.lifted && pt.flags.lifted[k] === "1";
      ctx.beginPath();
      ctx.arc(s[0], s[1], lifted ? 6 : 4.5, 0, 2 * Math.PI);
      if (lifted) {
        ctx.strokeStyle = "#f08c00";
        ctx.lineWidth = 2.5;
        ctx.stroke();
      } else {
        ctx.fillStyle = slide ? "#e03131" : "#212529";
        ctx.fill();
      }
      if (slide && lifted) {
        ctx.fillStyle = "#e03131";
        ctx.fill();
      }
    });
    ctx.restore();
    drawLabels(ctx, labels);
    drawScale(ctx);
    // clock
    ctx.fillStyle = "#000";
    ctx.font = "bold 14px sans-serif";
    ctx.fillText("t = " + D.t[k].toFixed(2) + " s", pad, 18);
    // what happened so far: the events up to this frame, and a run's stop at its last frame
    var said = (D.events || []).filter(function (e) { return e.frame <= k; }).map(function (e) { return e.label; });
    if (!D.complete && k === nf - 1) said.push("run stopped: " + D.status + " at " + D.final_time.toFixed(2) + " s");
    if (said.length) {
      ctx.fillStyle = "#c92a2a";
      ctx.font = "bold 12px sans-serif";
      ctx.fillText(said.join("; "), pad + 110, 18);
    }
    deck.dataset.events = String(said.length);
    deck.dataset.parted = String(parted);
    deck.dataset.stopped = String(stops);
  }

  function drawScale(ctx) {
    if (!(D.force_max > 0)) return;
    var x0 = W - 50, y0 = 40, h = Math.min(160, H - 80);
    for (var i = 0; i <= h; i++) {
      ctx.fillStyle = forceColor(D.force_max * (1 - i / h));
      ctx.fillRect(x0, y0 + i, 14, 1);
    }
    ctx.strokeStyle = "#495057";
    ctx.lineWidth = 1;
    ctx.strokeRect(x0, y0, 14, h);
    ctx.fillStyle = "#000";
    ctx.font = "10px sans-serif";
    ctx.fillText((D.force_max / 1000).toFixed(1) + " kN", x0 - 6, y0 - 6);
    ctx.fillText("0", x0 + 18, y0 + h);
    ctx.fillText("force", x0 - 4, y0 + h + 14);
    if (D.force_limit && D.force_limit < D.force_max) {
      var yl = y0 + h * (1 - D.force_limit / D.force_max);
      line(ctx, [x0 - 4, yl], [x0 + 18, yl], "#000", 1.5);
      ctx.fillText("limit", x0 + 20, yl + 3);
    }
  }

  function drawPlot(cv, k) {
    var P = D.plots[+cv.dataset.plot], ctx = cv.getContext("2d"), w = cv.width, h = cv.height;
    var l = 46, r = 8, t = 18, b = 18;
    ctx.clearRect(0, 0, w, h);
    var lo = Infinity, hi = -Infinity;
    P.lines.forEach(function (L) {
      L.y.forEach(function (v) {
        if (v === null) return;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      });
    });
    if (P.limit !== null && P.limit !== undefined) {
      lo = Math.min(lo, P.limit);
      hi = Math.max(hi, P.limit);
    }
    if (!(hi > lo)) { hi = lo + 1; lo = lo - 1; }
    var t0 = D.t[0], t1 = D.t[nf - 1] > t0 ? D.t[nf - 1] : t0 + 1;
    function X(tt) { return l + (tt - t0) / (t1 - t0) * (w - l - r); }
    function Y(v) { return t + (hi - v) / (hi - lo) * (h - t - b); }
    ctx.strokeStyle = "#ced4da";
    ctx.lineWidth = 1;
    ctx.strokeRect(l, t, w - l - r, h - t - b);
    ctx.fillStyle = "#000";
    ctx.font = "10px sans-serif";
    ctx.fillText(P.title + " [" + P.unit + "]", l, 11);
    var lx = l + ctx.measureText(P.title + " [" + P.unit + "]").width + 12;
    P.lines.forEach(function (L, j) {
      ctx.fillStyle = COLORS[j % COLORS.length];
      ctx.fillRect(lx, 5, 10, 3);
      ctx.fillText(L.label, lx + 13, 11);
      lx += ctx.measureText(L.label).width + 24;
    });
    ctx.fillStyle = "#000";
    ctx.fillText(hi.toPrecision(3), 2, t + 8);
    ctx.fillText(lo.toPrecision(3), 2, h - b);
    // time ticks: 1, 2 or 5 times a power of ten, about six over the run
    var raw = (t1 - t0) / 6, p10 = Math.pow(10, Math.floor(Math.log10(raw))), dt = p10;
    [1, 2, 5, 10].forEach(function (m) { if (m * p10 <= raw * 1.5) dt = m * p10; });
    var ticks = [];
    ctx.textAlign = "center";
    for (var tt = Math.ceil(t0 / dt) * dt; tt <= t1 + 1e-9; tt += dt) {
      var xt = X(tt);
      line(ctx, [xt, h - b], [xt, h - b + 3], "#495057", 1);
      if (xt < w - 60) ctx.fillText(String(+tt.toFixed(6)), xt, h - 4);
      ticks.push(+tt.toFixed(6));
    }
    ctx.textAlign = "left";
    cv.dataset.ticks = ticks.join(",");
    ctx.fillText("time [s]", w - 48, h - 4);
    P.lines.forEach(function (L, j) {
      ctx.beginPath();
      ctx.strokeStyle = COLORS[j % COLORS.length];
      ctx.lineWidth = 1.2;
      var started = false;
      for (var i = 0; i < nf; i++) {
        if (L.y[i] === null) { started = false; continue; }
        if (!started) { ctx.moveTo(X(D.t[i]), Y(L.y[i])); started = true; }
        else ctx.lineTo(X(D.t[i]), Y(L.y[i]));
      }
      ctx.stroke();
    });
    if (P.limit !== null && P.limit !== undefined) line(ctx, [l, Y(P.limit)], [w - r, Y(P.limit)], "#c92a2a", 1, [4, 3]);
    // the run's events: a dash-dotted vertical line each, its name at the top
    (D.events || []).forEach(function (e) {
      var xe = X(e.time_s), colour = e.color || "#c92a2a";
      line(ctx, [xe, t], [xe, h - b], colour, 1, e.kind === "manoeuvre" ? [2, 3] : [6, 2, 2, 2]);
      ctx.fillStyle = colour;
      ctx.fillText(e.name, Math.min(xe + 2, w - r - ctx.measureText(e.name).width), t + 9);
    });
    cv.dataset.events = String((D.events || []).length);
    var cx = X(D.t[k]);
    line(ctx, [cx, t], [cx, h - b], "#000", 1.5);
    cv.dataset.cursorX = cx.toFixed(1);
    if (hover !== null && hover.cv === cv) line(ctx, [X(D.t[hover.i]), t], [X(D.t[hover.i]), h - b], "#868e96", 1, [2, 2]);
  }

  // a plot's time at a pointer's x: the frame nearest to it
  function frameAt(cv, clientX) {
    var rect = cv.getBoundingClientRect(), l = 46, r = 8;
    var x = (clientX - rect.left) * cv.width / Math.max(rect.width, 1);
    var t0 = D.t[0], t1 = D.t[nf - 1] > t0 ? D.t[nf - 1] : t0 + 1;
    var tt = t0 + (x - l) / (cv.width - l - r) * (t1 - t0), best = 0;
    for (var i = 1; i < nf; i++) if (Math.abs(D.t[i] - tt) < Math.abs(D.t[best] - tt)) best = i;
    return best;
  }
  function readout(cv, i) {
    var P = D.plots[+cv.dataset.plot], out = document.getElementById("readout" + cv.dataset.plot);
    if (!out) return;
    if (i === null) { out.textContent = ""; return; }
    var parts = P.lines.map(function (L) {
      return L.label + " " + (L.y[i] === null ? "n/a" : L.y[i].toPrecision(4));
    });
    out.textContent = "t = " + D.t[i].toFixed(2) + " s: " + parts.join(", ") + " " + P.unit;
  }
  var hover = null;
  plots.forEach(function (cv) {
    cv.addEventListener("mousemove", function (e) {
      hover = { cv: cv, i: frameAt(cv, e.clientX) };
      readout(cv, hover.i);
      drawPlot(cv, frame);
    });
    cv.addEventListener("mouseleave", function () {
      hover = null;
      readout(cv, null);
      drawPlot(cv, frame);
    });
    cv.addEventListener("click", function (e) {  // seek: the animation to the time clicked
      if (playing) setPlaying(false);
      show(frameAt(cv, e.clientX));
      simTime = D.t[frame];
    });
  });

  // side elevation: each body from aft (its roll) and from port (its pitch) relative to the deck, true to
  // scale: its footprint's points (wheel contacts, hard points) and CG rotated by its roll and pitch, over
  // the deck line; the hull of them shaded, a dashed drop line from the CG to the deck
  var elev = document.getElementById("elev");
  function hull2(pts) {
    pts = pts.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    if (pts.length < 3) return pts;
    function cross(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lo = [], up = [];
    pts.forEach(function (p) {
      while (lo.length >= 2 && cross(lo[lo.length - 2], lo[lo.length - 1], p) <= 0) lo.pop();
      lo.push(p);
    });
    pts.slice().reverse().forEach(function (p) {
      while (up.length >= 2 && cross(up[up.length - 2], up[up.length - 1], p) <= 0) up.pop();
      up.push(p);
    });
    return lo.slice(0, -1).concat(up.slice(0, -1));
  }
  function tilt(pose, k, p) {  // body to deck axes, roll and pitch only (Cardan x-y), plus the CG's height
    var r = pose[3][k], q = pose[4][k], c1 = Math.cos(r), s1 = Math.sin(r), c2 = Math.cos(q), s2 = Math.sin(q);
    return [c2 * p[0] + s2 * p[2], s1 * s2 * p[0] + c1 * p[1] - s1 * c2 * p[2],
      -c1 * s2 * p[0] + s1 * p[1] + c1 * c2 * p[2] + pose[2][k]];
  }
  function drawElev(k) {
    if (!elev) return;
    var ctx = elev.getContext("2d"), EW = elev.width, EH = elev.height, nb = D.bodies.length;
    ctx.clearRect(0, 0, EW, EH);
    if (!nb) return;
    var pw = EW / (2 * nb), top = 30, base = EH - 26, angles = [];
    D.bodies.forEach(function (body, b) {
      var pts = body.outline || [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1]];
      var ext = [0.5, 0.5], zmax = 0.5;
      pts.forEach(function (p) {
        ext = [Math.max(ext[0], Math.abs(p[0]) + 0.3), Math.max(ext[1], Math.abs(p[1]) + 0.3)];
        zmax = Math.max(zmax, -p[2]);
      });
      var roll = body.pose[3][k] * 180 / Math.PI, pitch = body.pose[4][k] * 180 / Math.PI;
      angles.push([body.name, +roll.toFixed(2), +pitch.toFixed(2)]);
      [[1, "from aft: roll " + roll.toFixed(1) + " deg", -1], [0, "from starboard: pitch " + pitch.toFixed(1) + " deg", 1]]
        .forEach(function (v, j) {
          var x0 = (2 * b + j) * pw, cx = x0 + pw / 2, axis = v[0], sign = v[2];
          // room for the body turned over on its side: its half-length across the view, or its CG height
          var room = Math.max(ext[axis], zmax * 1.2), s = Math.min((pw - 16) / (2 * room), (base - top) / (1.8 * zmax));
          function P(q) { return [cx + sign * q[axis] * s, base - q[2] * s]; }
          var gp = pts.map(function (p) { return P(tilt(body.pose, k, p)); }), cg = P(tilt(body.pose, k, [0, 0, 0]));
          line(ctx, [x0 + 6, base], [x0 + pw - 6, base], "#1c3d5a", 2);  // the deck
          ctx.beginPath();
          hull2(gp.concat([cg])).forEach(function (q, i) { if (i === 0) ctx.moveTo(q[0], q[1]); else ctx.lineTo(q[0], q[1]); });
          ctx.closePath();
          ctx.fillStyle = body.kind === "aircraft" ? "rgba(73,80,87,0.35)" : "rgba(240,140,0,0.45)";
          ctx.fill();
          ctx.strokeStyle = body.kind === "aircraft" ? "#212529" : "#d9480f";
          ctx.lineWidth = 1.5;
          ctx.stroke();
          gp.forEach(function (q) { ctx.beginPath(); ctx.fillStyle = "#212529"; ctx.arc(q[0], q[1], 2.5, 0, 2 * Math.PI); ctx.fill(); });
          line(ctx, cg, [cg[0], base], "#868e96", 1, [3, 3]);
          ctx.beginPath();
          ctx.fillStyle = "#000";
          ctx.arc(cg[0], cg[1], 3.5, 0, 2 * Math.PI);
          ctx.fill();
          ctx.font = "10px sans-serif";
          ctx.fillText(body.name, x0 + 6, 12);
          ctx.fillText(v[1], x0 + 6, 24);
          if (j === 1) line(ctx, [x0 + pw, 4], [x0 + pw, EH - 4], "#dee2e6", 1);
        });
    });
    ctx.fillStyle = "#868e96";
    ctx.fillText("deck", 8, base + 12);
    ctx.fillText("each view true to scale", EW - 130, EH - 4);
    elev.dataset.angles = JSON.stringify(angles);
  }

  function show(k) {
    frame = Math.max(0, Math.min(nf - 1, k));
    slider.value = String(frame);
    clock.textContent = "t = " + D.t[frame].toFixed(2) + " s";
    drawDeck(frame);
    drawElev(frame);
    plots.forEach(function (cv) { drawPlot(cv, frame); });
  }

  function tick(now) {
    if (!playing) return;
    if (last !== null) simTime += (now - last) / 1000 * parseFloat(speedSel.value);
    last = now;
    var k = frame;
    while (k < nf - 1 && D.t[k + 1] <= simTime) k++;
    if (k !== frame) show(k);
    if (frame >= nf - 1) { setPlaying(false); return; }
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    play.textContent = on ? "pause" : "play";
    if (on) {
      if (frame >= nf - 1) show(0);
      simTime = D.t[frame];
      last = null;
      requestAnimationFrame(tick);
    }
  }
  if (zoomBox) zoomBox.addEventListener("change", function () { show(frame); });
  slider.max = String(nf - 1);
  slider.addEventListener("input", function () { show(parseInt(slider.value, 10)); simTime = D.t[frame]; });
  play.addEventListener("click", function () { setPlaying(!playing); });
  show(0);
})();
