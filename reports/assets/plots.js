// The report's plots on canvases: log–log convergence curves with bands over seeds, the
// speed–accuracy scatter with its Pareto front, and a readout of the point under the mouse.

// A log–log plot: series of points (optionally joined, with a band), horizontal
// reference lines, and an optional highlighted front.
function logLogPlot(canvas, spec) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  const margin = {left: 62, right: 14, top: 14, bottom: 44};
  canvas.dataset.background = PAPER;
  ctx.fillStyle = PAPER;
  ctx.fillRect(0, 0, w, h);
  const xs = [], ys = [];
  for (const series of spec.series) {
    for (const p of series.points) {
      if (p.x > 0) xs.push(Math.log10(p.x));
      for (const y of [p.y, p.lo, p.hi]) if (y > 0) ys.push(Math.log10(y));
    }
  }
  for (const line of spec.lines) if (line.y > 0) ys.push(Math.log10(line.y));
  ctx.fillStyle = '#000000';
  ctx.font = '12px sans-serif';
  if (xs.length === 0 || ys.length === 0) {
    ctx.fillText('no ok cells to plot', margin.left, h / 2);
    return;
  }
  const range = (values) => {
    let lo = Math.min(...values), hi = Math.max(...values);
    if (hi - lo < 0.3) { lo -= 0.15; hi += 0.15; }
    const pad = 0.08 * (hi - lo);
    return [lo - pad, hi + pad];
  };
  const [x0, x1] = range(xs), [y0, y1] = range(ys);
  const px = (x) => margin.left + (Math.log10(x) - x0) / (x1 - x0) * (w - margin.left - margin.right);
  const py = (y) => h - margin.bottom - (Math.log10(y) - y0) / (y1 - y0) * (h - margin.top - margin.bottom);

  // Axes with decade ticks (and 2, 5 within a decade when the span is short).
  ctx.strokeStyle = '#000000';
  ctx.lineWidth = 1;
  ctx.strokeRect(margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
  const ticks = (lo, hi) => {
    const out = [];
    const fine = hi - lo < 2;
    for (let d = Math.floor(lo); d <= Math.ceil(hi); d++) {
      for (const m of fine ? [1, 2, 5] : [1]) {
        const v = Math.log10(m) + d;
        if (v >= lo && v <= hi) out.push(Math.pow(10, v));
      }
    }
    return out;
  };
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const t of ticks(x0, x1)) {
    const x = px(t);
    ctx.fillStyle = '#e6e6e6';
    ctx.fillRect(x, margin.top, 1, h - margin.top - margin.bottom);
    ctx.fillStyle = '#000000';
    ctx.fillText(formatNumber(t), x, h - margin.bottom + 4);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const t of ticks(y0, y1)) {
    const y = py(t);
    ctx.fillStyle = '#e6e6e6';
    ctx.fillRect(margin.left, y, w - margin.left - margin.right, 1);
    ctx.fillStyle = '#000000';
    ctx.fillText(formatNumber(t), margin.left - 4, y);
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(spec.xLabel, margin.left + (w - margin.left - margin.right) / 2, h - 4);
  ctx.save();
  ctx.translate(12, margin.top + (h - margin.top - margin.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = 'middle';
  ctx.fillText(spec.yLabel, 0, 0);
  ctx.restore();

  // Where each point landed, for the readout under the plot.
  const positions = [];
  const labels = [];
  canvas.plotPoints = positions;
  ctx.save();
  ctx.beginPath();
  ctx.rect(margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
  ctx.clip();
  for (const line of spec.lines) {
    if (!(line.y > 0)) continue;
    ctx.strokeStyle = '#666666';
    ctx.setLineDash(line.dash || [5, 4]);
    ctx.beginPath();
    ctx.moveTo(margin.left, py(line.y));
    ctx.lineTo(w - margin.right, py(line.y));
    ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const series of spec.series) {
    const points = series.points.filter((p) => p.x > 0 && p.y > 0);
    if (series.band && points.length > 1) {
      ctx.fillStyle = series.colour;
      ctx.globalAlpha = 0.2;
      ctx.beginPath();
      points.forEach((p, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, px(p.x), py(p.hi)));
      for (let i = points.length - 1; i >= 0; i--) ctx.lineTo(px(points[i].x), py(points[i].lo));
      ctx.closePath();
      ctx.fill();
      ctx.globalAlpha = 1;
    }
    if (series.joined && points.length > 1) {
      ctx.strokeStyle = series.colour;
      ctx.lineWidth = 2;
      ctx.beginPath();
      points.forEach((p, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, px(p.x), py(p.y)));
      ctx.stroke();
    }
    for (const p of points) {
      if (p.info) positions.push({x: px(p.x), y: py(p.y), info: p.info});
      ctx.beginPath();
      ctx.arc(px(p.x), py(p.y), 3.5, 0, 2 * Math.PI);
      // Hollow: within 10× the reference's noise floor, so not a measured error.
      if (p.hollow) {
        ctx.fillStyle = '#ffffff';
        ctx.fill();
        ctx.strokeStyle = series.colour;
        ctx.lineWidth = 1.5;
        ctx.stroke();
      } else {
        ctx.fillStyle = series.colour;
        ctx.fill();
      }
      if (p.label) labels.push({text: p.label, x: px(p.x), y: py(p.y)});
    }
  }
  placeLabels(canvas, ctx, labels, {left: margin.left, top: margin.top, right: w - margin.right,
                                    bottom: h - margin.bottom});
  if (spec.front && spec.front.length > 0) {
    // The Pareto front as a staircase: below and left of it nothing was measured.
    ctx.strokeStyle = '#000000';
    ctx.lineWidth = 1.25;
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    spec.front.forEach((p, i) => {
      if (i === 0) ctx.moveTo(px(p.x), py(p.y));
      else {
        ctx.lineTo(px(p.x), py(spec.front[i - 1].y));
        ctx.lineTo(px(p.x), py(p.y));
      }
    });
    ctx.stroke();
    ctx.setLineDash([]);
    for (const p of spec.front) {
      ctx.beginPath();
      ctx.arc(px(p.x), py(p.y), 7, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }
  ctx.restore();
}

// Point labels placed so that none overlaps another label or a point: each tries eight
// places around its point and is left out when none is free (the readout still names every
// point). canvas.labelBoxes records what was drawn, canvas.labelsLeftOut what was not.
function placeLabels(canvas, ctx, labels, area) {
  ctx.font = '10px sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  const boxes = [];
  const points = labels.map((l) => ({left: l.x - 4, right: l.x + 4, top: l.y - 4, bottom: l.y + 4}));
  const overlaps = (a, b) => a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
  let leftOut = 0;
  for (const label of labels) {
    const w = ctx.measureText(label.text).width, h = 10;
    const places = [[6, -6], [6, 12], [-6 - w, -6], [-6 - w, 12], [-w / 2, -9], [-w / 2, 17],
                    [8, 3], [-8 - w, 3]];
    let placed = null;
    for (const [dx, dy] of places) {
      const box = {left: label.x + dx, right: label.x + dx + w, top: label.y + dy - h + 1,
                   bottom: label.y + dy + 2, text: label.text};
      if (box.left < area.left || box.right > area.right || box.top < area.top ||
          box.bottom > area.bottom) continue;
      if (boxes.some((b) => overlaps(b, box)) || points.some((q) => overlaps(q, box))) continue;
      placed = box;
      break;
    }
    if (!placed) {
      leftOut++;
      continue;
    }
    boxes.push(placed);
    ctx.fillStyle = '#333333';
    ctx.fillText(label.text, placed.left, placed.bottom - 2);
  }
  canvas.labelBoxes = boxes;
  canvas.labelsLeftOut = leftOut;
}

// Hovering a plot names the nearest point's values below it (within 12 pixels).
function attachReadout(canvas) {
  const leftOut = canvas.labelsLeftOut || 0;
  const readout = element('div', {class: 'readout'}, 'hover a point for its values' +
      (leftOut ? ' (' + leftOut + (leftOut === 1 ? ' label' : ' labels') +
                 ' left out where it would overlap)' : ''));
  canvas.insertAdjacentElement('afterend', readout);
  canvas.addEventListener('mousemove', (event) => {
    const box = canvas.getBoundingClientRect();
    const x = (event.clientX - box.left) * canvas.width / box.width;
    const y = (event.clientY - box.top) * canvas.height / box.height;
    let best = null, distance = 144;
    for (const p of canvas.plotPoints || []) {
      const d = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
      if (d < distance) {
        distance = d;
        best = p;
      }
    }
    if (best) readout.textContent = best.info;
  });
}

function drawPlot(canvas, scene) {
  const kind = canvas.dataset.plot;
  const colour = (v) => scene.variants[v].colour;
  const label = (v) => scene.variants[v].label;
  const floorNote = (below) => below ? ' (within 10× the reference noise floor)' : '';
  // The floor dashed, 10× the floor (below which errors tie) dotted.
  const floorLine = [{y: scene.noise_floor, dash: [5, 4]}, {y: scene.noise_tie_below, dash: [1, 3]}];
  if (kind === 'samples' || kind === 'time') {
    const series = scene.convergence.map((curve) => ({
      colour: colour(curve.variant), joined: true, band: true,
      points: curve.points.map((p) => ({
        x: kind === 'samples' ? p[0] : p[1], y: p[2], lo: p[3], hi: p[4], hollow: p[5],
        info: label(curve.variant) + ': ' + p[0] + ' passes, ' + formatNumber(p[1]) +
              ' s prepare + render, relMSE ' + formatNumber(p[2]) + ' (seeds ' + formatNumber(p[3]) +
              ' – ' + formatNumber(p[4]) + ')' + floorNote(p[5]),
      })),
    }));
    logLogPlot(canvas, {series, lines: floorLine, xLabel: kind === 'samples'
        ? 'passes' : 'prepare + render time (s)', yLabel: 'relMSE'});
  } else if (kind === 'speed') {
    const byVariant = new Map();
    scene.speed.points.forEach((p) => {
      if (!byVariant.has(p.variant)) byVariant.set(p.variant, []);
      const below = p.rel_mse < scene.noise_tie_below;
      byVariant.get(p.variant).push({
        x: p.seconds, y: p.rel_mse, label: label(p.variant) + ' ' + p.budget, hollow: below,
        info: label(p.variant) + ' at ' + p.budget + ': ' + formatNumber(p.seconds) +
              ' s, relMSE ' + formatNumber(p.rel_mse) + ' (mean of ' + p.seeds + ' seeds)' +
              (p.pareto ? ', on the Pareto front' : '') + floorNote(below),
      });
    });
    const series = [];
    for (const [v, points] of byVariant) {
      points.sort((a, b) => a.x - b.x);
      series.push({colour: colour(v), joined: false, band: false, points});
    }
    const front = scene.speed.front.map((i) => ({x: scene.speed.points[i].seconds,
                                                 y: scene.speed.points[i].rel_mse}));
    logLogPlot(canvas, {series, lines: floorLine, front, xLabel: 'prepare + render time (s)',
                        yLabel: 'final relMSE'});
  }
}
