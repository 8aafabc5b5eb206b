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

  function drawDeck(k) {
    var ctx = deck.getContext("2d");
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
    // paths, clipped to the deck area shown
    ctx.save();
    ctx.beginPath();
    ctx.rect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
    ctx.clip();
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
    D.bodies.forEach(function (body) {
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
        ctx.strokeStyle = body.kind === "aircraft" ? "#212529" : "#d9480f";
        ctx.lineWidth = 1.5;
        ctx.stroke();
      }
      var c = px(body.pose[0][k], body.pose[1][k]);
      ctx.beginPath();
      ctx.fillStyle = "#000";
      ctx.arc(c[0], c[1], 3, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillText(body.name, c[0] + 5, c[1] - 5);
    });
    // the elements' links (ropes, chains: deck to body; tow bars: body to body), coloured and widened
    // by their force, a body link dashed while its force is negative (compression)
    D.links.forEach(function (l) {
      var body = D.bodies[l.body], from = l.kind === "body" ? D.bodies[l.from] : null;
      if (!body || (l.kind === "body" && !from)) return;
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
      ctx.fillText(l.name, a[0] + 6, a[1] + 12);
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
    drawScale(ctx);
    // clock
    ctx.fillStyle = "#000";
    ctx.font = "bold 14px sans-serif";
    ctx.fillText("t = " + D.t[k].toFixed(2) + " s", pad, 18);
    if (!D.complete && k === nf - 1) {
      ctx.fillStyle = "#c92a2a";
      ctx.fillText("run stopped: " + D.status + " at " + D.final_time.toFixed(2) + " s", pad + 110, 18);
    }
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
    ctx.fillText("time [s]", w - 52, h - 4);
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
    var cx = X(D.t[k]);
    line(ctx, [cx, t], [cx, h - b], "#000", 1.5);
    cv.dataset.cursorX = cx.toFixed(1);
  }

  function show(k) {
    frame = Math.max(0, Math.min(nf - 1, k));
    slider.value = String(frame);
    clock.textContent = "t = " + D.t[frame].toFixed(2) + " s";
    drawDeck(frame);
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
