// gibench report: the image viewer and the plots, drawn from the JSON in #gibench-data
// (written by reports/report_html.cpp). No network, no library: the page must work from
// file:// in a paper's supplement years from now.
//
// Images arrive as little-endian IEEE half RGB (base64) and are tone-mapped here, so the
// exposure control works on the HDR data: display = sRGB_OETF(linear × 2^exposure).
// Error maps are computed here from the same halves: per pixel, the mean over R, G, B of
// (I − R)² / (R² + ε) with ε from common/metrics.h (data.epsilon), the per-pixel term of
// the relMSE the tables report. For the reference itself the map shows its own estimated
// relMSE, variance-of-the-mean / (R² + ε), which is what its noise floor averages.
//
// With #selftest in the URL, the page drives its own controls with real DOM events, reads
// the canvases back and writes a JSON verdict into #selftest-result (tests/browser_test.sh).
(function () {
  'use strict';

  const pageErrors = [];
  window.addEventListener('error', (event) => {
    pageErrors.push(String(event.message || event.error || 'error event'));
  });
  window.addEventListener('unhandledrejection', (event) => {
    pageErrors.push('unhandled rejection: ' + String(event.reason));
  });

  // ---- HDR decoding and display -------------------------------------------------------

  // All 65536 halves, decoded once (IEEE 754 binary16: 1 sign, 5 exponent, 10 mantissa bits).
  const HALF_TO_FLOAT = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const sign = h & 0x8000 ? -1 : 1;
    const exponent = (h >> 10) & 0x1f;
    const mantissa = h & 0x3ff;
    let value;
    if (exponent === 0) value = mantissa * Math.pow(2, -24);
    else if (exponent === 31) value = mantissa ? NaN : Infinity;
    else value = (1024 + mantissa) * Math.pow(2, exponent - 25);
    HALF_TO_FLOAT[h] = sign * value;
  }

  function decodeHalfBase64(text) {
    const bytes = atob(text);
    const out = new Float32Array(bytes.length >> 1);
    for (let i = 0; i < out.length; i++) {
      out[i] = HALF_TO_FLOAT[bytes.charCodeAt(2 * i) | (bytes.charCodeAt(2 * i + 1) << 8)];
    }
    return out;
  }

  // IEC 61966-2-1 sRGB transfer function, as common/image_io's PNG previews use.
  function srgbByte(linear) {
    if (!(linear > 0)) return 0;
    const v = linear <= 0.0031308 ? 12.92 * linear : 1.055 * Math.pow(linear, 1 / 2.4) - 0.055;
    return v >= 1 ? 255 : Math.round(v * 255);
  }

  // Viridis (perceptually uniform, colour-blind safe), 9 control points from matplotlib.
  const VIRIDIS = [
    [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
    [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
  ];
  function viridis(t) {
    const x = Math.min(Math.max(t, 0), 1) * (VIRIDIS.length - 1);
    const i = Math.min(Math.floor(x), VIRIDIS.length - 2);
    const f = x - i;
    const a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
  }

  function formatNumber(v) {
    if (!isFinite(v)) return '—';
    return Math.abs(v) >= 1e-3 && Math.abs(v) < 1e4 ? String(Number(v.toPrecision(3)))
                                                     : v.toExponential(1);
  }

  function element(tag, attributes, text) {
    const e = document.createElement(tag);
    for (const key in attributes || {}) e.setAttribute(key, attributes[key]);
    if (text !== undefined) e.textContent = text;  // never innerHTML: strings come from results
    return e;
  }

  // ---- The image viewer -----------------------------------------------------------------

  const VIEW_SIZE = 420;  // CSS pixels of each pane's longer side
  const BACKGROUND = '#202020';  // viewer panes
  const PAPER = '#ffffff';       // plots and the colour bar

  class Viewer {
    constructor(root, scene) {
      this.root = root;
      this.scene = scene;
      this.width = scene.width;
      this.height = scene.height;
      this.exposure = 0;
      this.selected = 0;  // 0: reference, k: variant k − 1
      this.zoom = 1;      // relative to fit
      this.panX = 0;      // image pixels from the centre
      this.panY = 0;
      this.decoded = new Map();
      this.budget = this.defaultBudget();
      this.build();
      this.update();
    }

    // An equal-time budget if there is one (the comparison that matters), else the largest.
    defaultBudget() {
      const budgets = this.scene.budgets;
      for (let b = budgets.length - 1; b >= 0; b--) if (budgets[b].equal_time) return b;
      return budgets.length - 1;
    }

    decode(key, text) {
      if (!this.decoded.has(key)) this.decoded.set(key, decodeHalfBase64(text));
      return this.decoded.get(key);
    }

    // What image k shows at the current budget: {label, rgb, error, note, exr, relMse}.
    entry(k) {
      const scene = this.scene;
      if (k === 0) {
        return {
          label: 'reference', rgb: this.decode('reference', scene.reference.rgb),
          variance: scene.reference.variance ? this.decode('reference-variance',
                                                           scene.reference.variance) : null,
          exr: scene.reference.exr, note: '', relMse: null, seed: null,
        };
      }
      const image = scene.budgets[this.budget].images[k - 1];
      return {
        label: image.variant, rgb: image.rgb ? this.decode(this.budget + '/' + k, image.rgb) : null,
        exr: image.exr, note: image.problem, relMse: image.rel_mse, seed: image.seed,
        saturated: image.saturated,
      };
    }

    build() {
      const scene = this.scene;
      this.root.tabIndex = 0;
      const controls = element('div', {class: 'controls'});

      const budgetLabel = element('label', {}, 'budget ');
      this.budgetSelect = element('select', {class: 'budget'});
      scene.budgets.forEach((b, i) => {
        const option = element('option', {value: String(i)},
                               (b.equal_time ? 'equal time ' : 'equal samples ') + b.label);
        this.budgetSelect.appendChild(option);
      });
      this.budgetSelect.value = String(this.budget);
      this.budgetSelect.addEventListener('change', () => {
        this.budget = Number(this.budgetSelect.value);
        this.update();
      });
      budgetLabel.appendChild(this.budgetSelect);
      controls.appendChild(budgetLabel);

      this.buttons = [];
      const names = ['reference'].concat(scene.variants.map((v) => v.label));
      names.forEach((name, k) => {
        const button = element('button', {type: 'button', class: 'image-button'},
                               (k < 9 ? (k + 1) + ' ' : '') + name);
        button.addEventListener('click', () => this.select(k));
        this.buttons.push(button);
        controls.appendChild(button);
      });

      const exposureLabel = element('label', {}, 'exposure ');
      this.exposureInput = element('input', {type: 'range', min: '-10', max: '10', step: '0.25',
                                             value: '0', class: 'exposure'});
      this.exposureOutput = element('output', {}, '+0.00 EV');
      this.exposureInput.addEventListener('input', () => {
        this.setExposure(Number(this.exposureInput.value));
      });
      exposureLabel.appendChild(this.exposureInput);
      exposureLabel.appendChild(this.exposureOutput);
      controls.appendChild(exposureLabel);

      const zoomButtons = [['fit', () => this.resetView()], ['1:1', () => this.actualSize()],
                           ['+', () => this.zoomBy(2)], ['−', () => this.zoomBy(0.5)]];
      for (const [text, action] of zoomButtons) {
        const button = element('button', {type: 'button', class: 'zoom'}, text);
        button.addEventListener('click', action);
        controls.appendChild(button);
      }
      this.root.appendChild(controls);

      const panes = element('div', {class: 'panes'});
      const scale = VIEW_SIZE / Math.max(this.width, this.height);
      const w = Math.max(1, Math.round(this.width * scale));
      const h = Math.max(1, Math.round(this.height * scale));
      const size = {width: String(w), height: String(h), 'data-background': BACKGROUND};
      this.view = element('canvas', Object.assign({class: 'view'}, size));
      this.error = element('canvas', Object.assign({class: 'error-map'}, size));
      this.colourBar = element('canvas', {width: '70', height: String(h), class: 'colour-bar',
                                          'data-background': PAPER});
      const left = element('figure', {});
      left.appendChild(this.view);
      this.viewCaption = element('figcaption', {});
      left.appendChild(this.viewCaption);
      const right = element('figure', {});
      right.appendChild(this.error);
      this.errorCaption = element('figcaption', {});
      right.appendChild(this.errorCaption);
      panes.appendChild(left);
      panes.appendChild(right);
      panes.appendChild(this.colourBar);
      this.root.appendChild(panes);

      for (const canvas of [this.view, this.error]) this.attachPanZoom(canvas);
      this.root.addEventListener('pointerdown', () => activate(this));
      this.root.addEventListener('focusin', () => activate(this));
    }

    attachPanZoom(canvas) {
      let drag = null;
      canvas.addEventListener('pointerdown', (event) => {
        drag = {x: event.clientX, y: event.clientY};
        if (canvas.setPointerCapture && event.pointerId !== undefined) {
          try { canvas.setPointerCapture(event.pointerId); } catch (e) { /* synthetic pointer */ }
        }
      });
      canvas.addEventListener('pointermove', (event) => {
        if (!drag) return;
        const s = this.scale();
        this.panX -= (event.clientX - drag.x) / s;
        this.panY -= (event.clientY - drag.y) / s;
        drag = {x: event.clientX, y: event.clientY};
        this.draw();
      });
      const end = () => { drag = null; };
      canvas.addEventListener('pointerup', end);
      canvas.addEventListener('pointercancel', end);
      canvas.addEventListener('wheel', (event) => {
        event.preventDefault();
        this.zoomBy(event.deltaY < 0 ? 1.25 : 0.8);
      }, {passive: false});
    }

    fitScale() { return Math.min(this.view.width / this.width, this.view.height / this.height); }
    scale() { return this.fitScale() * this.zoom; }

    select(k) {
      if (k < 0 || k >= this.buttons.length) return;
      this.selected = k;
      this.update();
    }
    setExposure(stops) {
      this.exposure = Math.min(Math.max(stops, -10), 10);
      this.exposureInput.value = String(this.exposure);
      this.exposureOutput.textContent = (this.exposure >= 0 ? '+' : '') +
                                        this.exposure.toFixed(2) + ' EV';
      this.renderImage();
      this.draw();
    }
    zoomBy(factor) {
      this.zoom = Math.min(Math.max(this.zoom * factor, 0.25), 256);
      this.draw();
    }
    resetView() {
      this.zoom = 1;
      this.panX = this.panY = 0;
      this.draw();
    }
    actualSize() {
      this.zoom = 1 / this.fitScale();
      this.draw();
    }

    // The tone-mapped image and the error map into offscreen canvases at image resolution.
    update() {
      this.buttons.forEach((b, k) => {
        b.classList.toggle('selected', k === this.selected);
        b.classList.toggle('unavailable', k > 0 && !this.entry(k).rgb);
        b.setAttribute('aria-pressed', k === this.selected ? 'true' : 'false');
      });
      this.updateErrorRange();
      this.renderImage();
      this.renderErrorMap();
      this.draw();
    }

    renderImage() {
      const e = this.entry(this.selected);
      this.imageCanvas = null;
      if (!e.rgb) return;
      const gain = Math.pow(2, this.exposure);
      const pixels = this.width * this.height;
      const out = new ImageData(this.width, this.height);
      for (let p = 0; p < pixels; p++) {
        out.data[4 * p] = srgbByte(e.rgb[3 * p] * gain);
        out.data[4 * p + 1] = srgbByte(e.rgb[3 * p + 1] * gain);
        out.data[4 * p + 2] = srgbByte(e.rgb[3 * p + 2] * gain);
        out.data[4 * p + 3] = 255;
      }
      this.imageCanvas = toCanvas(out);
      let caption = e.label;
      if (e.seed !== null) caption += ', seed ' + e.seed;
      if (e.relMse !== null) caption += ', relMSE ' + formatNumber(e.relMse);
      if (e.saturated) caption += ', ' + e.saturated + ' values above 65504 shown as 65504';
      this.viewCaption.textContent = caption + ' — ';
      const link = element('a', {href: e.exr}, 'EXR');
      this.viewCaption.appendChild(link);
    }

    // Per-pixel relMSE of entry k against the reference, or the reference's own.
    errorValues(k) {
      const e = this.entry(k);
      const reference = this.entry(0).rgb;
      const pixels = this.width * this.height;
      const eps = data.epsilon;
      if (k === 0 && !e.variance) return null;
      if (k > 0 && !e.rgb) return null;
      const out = new Float32Array(pixels);
      for (let p = 0; p < pixels; p++) {
        let sum = 0;
        for (let c = 0; c < 3; c++) {
          const r = reference[3 * p + c];
          const d = k === 0 ? e.variance[3 * p + c] : (e.rgb[3 * p + c] - r) * (e.rgb[3 * p + c] - r);
          sum += d / (r * r + eps);
        }
        out[p] = sum / 3;
      }
      return out;
    }

    // One log range per scene and budget, so maps of different algorithms compare by colour:
    // whole decades around the 2nd…98th percentiles of every map at this budget.
    updateErrorRange() {
      const samples = [];
      for (let k = 0; k < this.buttons.length; k++) {
        const values = this.errorValues(k);
        if (!values) continue;
        for (let p = 0; p < values.length; p++) if (values[p] > 0) samples.push(values[p]);
      }
      samples.sort((a, b) => a - b);
      let lo = -4, hi = 1;
      if (samples.length > 0) {
        lo = Math.floor(Math.log10(samples[Math.floor(0.02 * (samples.length - 1))]));
        hi = Math.ceil(Math.log10(samples[Math.floor(0.98 * (samples.length - 1))]));
      }
      if (hi - lo < 2) lo = hi - 2;
      this.errorRange = [lo, hi];
    }

    renderErrorMap() {
      const values = this.errorValues(this.selected);
      this.errorCanvas = null;
      const [lo, hi] = this.errorRange;
      if (values) {
        const out = new ImageData(this.width, this.height);
        let mean = 0;
        for (let p = 0; p < values.length; p++) {
          mean += values[p] / values.length;
          const t = values[p] > 0 ? (Math.log10(values[p]) - lo) / (hi - lo) : 0;
          const [r, g, b] = viridis(t);
          out.data[4 * p] = r;
          out.data[4 * p + 1] = g;
          out.data[4 * p + 2] = b;
          out.data[4 * p + 3] = 255;
        }
        this.errorCanvas = toCanvas(out);
        this.errorCaption.textContent = this.selected === 0
            ? 'reference: its own estimated relMSE (variance of the mean / (R² + ε)), mean ' +
              formatNumber(mean)
            : 'relMSE per pixel, (I − R)² / (R² + ε) over R, G, B; mean ' + formatNumber(mean) +
              ' (from half floats)';
      } else {
        this.errorCaption.textContent = this.selected === 0
            ? 'the reference has no variance channels' : 'no error map';
      }
      this.drawColourBar();
    }

    drawColourBar() {
      const ctx = this.colourBar.getContext('2d');
      const w = this.colourBar.width, h = this.colourBar.height;
      const [lo, hi] = this.errorRange;
      ctx.fillStyle = PAPER;
      ctx.fillRect(0, 0, w, h);
      const top = 8, bottom = h - 8;
      for (let y = top; y < bottom; y++) {
        const [r, g, b] = viridis(1 - (y - top) / (bottom - top));
        ctx.fillStyle = 'rgb(' + r + ',' + g + ',' + b + ')';
        ctx.fillRect(0, y, 16, 1);
      }
      ctx.fillStyle = '#000000';
      ctx.font = '11px sans-serif';
      ctx.textBaseline = 'middle';
      for (let d = lo; d <= hi; d++) {
        const y = bottom - (d - lo) / (hi - lo) * (bottom - top);
        ctx.fillRect(16, y, 4, 1);
        ctx.fillText('1e' + d, 22, y);
      }
    }

    draw() {
      const s = this.scale();
      for (const [canvas, source, note] of [[this.view, this.imageCanvas, this.entry(this.selected).note],
                                             [this.error, this.errorCanvas, '']]) {
        const ctx = canvas.getContext('2d');
        ctx.setTransform(1, 0, 0, 1, 0, 0);
        ctx.fillStyle = BACKGROUND;
        ctx.fillRect(0, 0, canvas.width, canvas.height);
        if (!source) {
          ctx.fillStyle = '#e0e0e0';
          ctx.font = '13px sans-serif';
          ctx.fillText(note || 'no image', 10, 20);
          continue;
        }
        ctx.imageSmoothingEnabled = false;  // show pixels as pixels when zoomed in
        const x = canvas.width / 2 - (this.width / 2 + this.panX) * s;
        const y = canvas.height / 2 - (this.height / 2 + this.panY) * s;
        ctx.drawImage(source, x, y, this.width * s, this.height * s);
      }
    }

    key(event) {
      if (event.key >= '1' && event.key <= '9') this.select(Number(event.key) - 1);
      else if (event.key === '+' || event.key === '=') this.setExposure(this.exposure + 0.5);
      else if (event.key === '-' || event.key === '_') this.setExposure(this.exposure - 0.5);
      else if (event.key === '0') this.resetView();
      else return false;
      return true;
    }
  }

  function toCanvas(imageData) {
    const canvas = document.createElement('canvas');
    canvas.width = imageData.width;
    canvas.height = imageData.height;
    canvas.getContext('2d').putImageData(imageData, 0, 0);
    return canvas;
  }

  const viewers = [];
  let activeViewer = null;
  function activate(viewer) {
    if (activeViewer) activeViewer.root.classList.remove('active');
    activeViewer = viewer;
    viewer.root.classList.add('active');
  }
  document.addEventListener('keydown', (event) => {
    const target = event.target;
    // Typing into a form control keeps its own meaning.
    if (target && (target.tagName === 'SELECT' || target.tagName === 'TEXTAREA' ||
                   (target.tagName === 'INPUT' && target.type !== 'range'))) return;
    if (event.ctrlKey || event.metaKey || event.altKey || !activeViewer) return;
    if (activeViewer.key(event)) event.preventDefault();
  });

  // ---- Plots ------------------------------------------------------------------------------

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
    canvas.plotPoints = positions;
    ctx.save();
    ctx.beginPath();
    ctx.rect(margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
    ctx.clip();
    for (const line of spec.lines) {
      if (!(line.y > 0)) continue;
      ctx.strokeStyle = '#666666';
      ctx.setLineDash([5, 4]);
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
        // Hollow: below the reference's noise floor, so not a measured error.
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
        if (p.label) {
          ctx.fillStyle = '#333333';
          ctx.font = '10px sans-serif';
          ctx.textAlign = 'left';
          ctx.fillText(p.label, px(p.x) + 5, py(p.y) - 6);
        }
      }
    }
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

  // Hovering a plot names the nearest point's values below it (within 12 pixels).
  function attachReadout(canvas) {
    const readout = element('div', {class: 'readout'}, 'hover a point for its values');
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
    const floorNote = (below) => below ? ' (below the reference noise floor)' : '';
    const floorLine = [{y: scene.noise_floor}];
    if (kind === 'samples' || kind === 'time') {
      const series = scene.convergence.map((curve) => ({
        colour: colour(curve.variant), joined: true, band: true,
        points: curve.points.map((p) => ({
          x: kind === 'samples' ? p[0] : p[1], y: p[2], lo: p[3], hi: p[4], hollow: p[5],
          info: label(curve.variant) + ': ' + p[0] + ' passes, ' + formatNumber(p[1]) +
                ' s render, relMSE ' + formatNumber(p[2]) + ' (seeds ' + formatNumber(p[3]) +
                ' – ' + formatNumber(p[4]) + ')' + floorNote(p[5]),
        })),
      }));
      logLogPlot(canvas, {series, lines: floorLine, xLabel: kind === 'samples'
          ? 'passes (samples per pixel)' : 'render time (s)', yLabel: 'relMSE'});
    } else if (kind === 'speed') {
      const byVariant = new Map();
      scene.speed.points.forEach((p) => {
        if (!byVariant.has(p.variant)) byVariant.set(p.variant, []);
        const below = p.rel_mse < scene.noise_floor;
        byVariant.get(p.variant).push({
          x: p.seconds, y: p.rel_mse, label: p.budget, hollow: below,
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

  // ---- Start, and the self-test -------------------------------------------------------------

  let data = null;
  try {
    data = JSON.parse(document.getElementById('gibench-data').textContent);
    document.querySelectorAll('.viewer').forEach((root) => {
      const scene = data.scenes[Number(root.dataset.scene)];
      if (!scene.reference.rgb) {
        root.appendChild(element('p', {class: 'bad'},
                                 'No images: ' + (scene.problem || 'the reference is missing')));
        return;
      }
      viewers.push(new Viewer(root, scene));
    });
    if (viewers.length > 0) activate(viewers[0]);
    document.querySelectorAll('canvas.plot').forEach((canvas) => {
      drawPlot(canvas, data.scenes[Number(canvas.dataset.scene)]);
      attachReadout(canvas);
    });
  } catch (e) {
    pageErrors.push('start-up: ' + (e && e.stack ? e.stack : String(e)));
  }

  function pixelsOf(canvas) {
    return canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  }
  function fingerprint(canvas) {
    const d = pixelsOf(canvas);
    let hash = 2166136261;  // FNV-1a over every byte
    for (let i = 0; i < d.length; i++) hash = Math.imul(hash ^ d[i], 16777619);
    return hash >>> 0;
  }
  // Pixels that are drawn (opaque) and differ from the colour the canvas is cleared to
  // (data-background, "#rrggbb"): a canvas that was only cleared, or never drawn, has none.
  function drawnPixels(canvas) {
    const d = pixelsOf(canvas);
    const background = parseInt((canvas.dataset.background || '#000000').slice(1), 16);
    let count = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] > 0 && ((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]) !== background) count++;
    }
    return count;
  }

  function selfTest() {
    const checks = [];
    const check = (name, ok, detail) => checks.push({name, ok: Boolean(ok), detail: detail || ''});
    const canvases = Array.from(document.querySelectorAll('canvas'));
    check('page has canvases', canvases.length > 0, canvases.length + ' canvases');
    canvases.forEach((canvas, i) => {
      const drawn = drawnPixels(canvas);
      check('canvas ' + i + ' (' + canvas.className + ') is drawn', drawn > 0,
            drawn + ' of ' + canvas.width * canvas.height + ' pixels drawn');
    });
    check('the page data parsed', data !== null);
    if (data) {
      check('every scene with a reference has a viewer',
            viewers.length === data.scenes.filter((s) => s.reference.rgb).length,
            viewers.length + ' viewers');
    }
    // Drive the viewer whose reference shows the most structure among those with an
    // algorithm's image: in a uniform image (a white furnace) switching images or exposure
    // may rightly change no pixel, and a not-applicable image does not respond to exposure.
    const firstImage = (v) => v.buttons.findIndex((b, k) => k > 0 && v.entry(k).rgb);
    let viewer = null, best = -1;
    for (const v of viewers) {
      const d = pixelsOf(v.view);
      const seen = new Set();
      for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      const score = (firstImage(v) > 0 ? 1e9 : 0) + seen.size;
      if (score > best) {
        best = score;
        viewer = v;
      }
    }
    check('a viewer with an algorithm image to drive', viewer && firstImage(viewer) > 0,
          viewer ? viewer.scene.key + ', image ' + firstImage(viewer) : 'no viewer');
    if (viewer && firstImage(viewer) > 0) {
      const shown = firstImage(viewer);
      const send = (target, event) => target.dispatchEvent(event);
      viewer.root.dispatchEvent(new Event('pointerdown', {bubbles: true}));
      let before = fingerprint(viewer.view);
      const key = String(Math.min(shown + 1, 9));
      send(document.body, new KeyboardEvent('keydown', {key, bubbles: true}));
      check('key ' + key + ' selects ' + viewer.entry(shown).label,
            viewer.selected === Number(key) - 1, 'selected ' + viewer.selected);
      check('the key changes the image', fingerprint(viewer.view) !== before);

      before = fingerprint(viewer.view);
      send(viewer.buttons[0], new MouseEvent('click', {bubbles: true}));
      check('clicking the reference button selects it', viewer.selected === 0);
      check('clicking changes the image', fingerprint(viewer.view) !== before);

      send(viewer.buttons[shown], new MouseEvent('click', {bubbles: true}));
      before = fingerprint(viewer.view);
      const errorBefore = fingerprint(viewer.error);
      viewer.exposureInput.value = '2';
      send(viewer.exposureInput, new Event('input', {bubbles: true}));
      check('exposure input changes the image', fingerprint(viewer.view) !== before);
      check('exposure leaves the error map alone', fingerprint(viewer.error) === errorBefore);
      before = fingerprint(viewer.view);
      send(document.body, new KeyboardEvent('keydown', {key: '-', bubbles: true}));
      check('key − lowers the exposure', viewer.exposure === 1.5 && fingerprint(viewer.view) !== before,
            'exposure ' + viewer.exposure);

      before = fingerprint(viewer.view);
      send(viewer.view, new WheelEvent('wheel', {deltaY: -100, bubbles: true, cancelable: true}));
      check('wheel zooms in', viewer.zoom > 1 && fingerprint(viewer.view) !== before,
            'zoom ' + viewer.zoom);
      before = fingerprint(viewer.view);
      send(viewer.view, new PointerEvent('pointerdown', {clientX: 100, clientY: 100, bubbles: true}));
      send(viewer.view, new PointerEvent('pointermove', {clientX: 160, clientY: 130, bubbles: true}));
      send(viewer.view, new PointerEvent('pointerup', {clientX: 160, clientY: 130, bubbles: true}));
      check('dragging pans', fingerprint(viewer.view) !== before, 'pan ' + viewer.panX + ',' + viewer.panY);
      send(document.body, new KeyboardEvent('keydown', {key: '0', bubbles: true}));
      check('key 0 resets the view', viewer.zoom === 1 && viewer.panX === 0);
      check('error map is drawn', drawnPixels(viewer.error) > 0);
    }
    const plot = Array.from(document.querySelectorAll('canvas.plot'))
                     .find((c) => c.plotPoints && c.plotPoints.length > 0);
    check('a plot with points', plot);
    if (plot) {
      const p = plot.plotPoints[0];
      const box = plot.getBoundingClientRect();
      plot.dispatchEvent(new MouseEvent('mousemove', {
        clientX: box.left + p.x * box.width / plot.width,
        clientY: box.top + p.y * box.height / plot.height, bubbles: true}));
      check('hovering a point shows its values', plot.nextElementSibling.textContent === p.info,
            plot.nextElementSibling.textContent);
    }
    check('no script errors', pageErrors.length === 0, pageErrors.join(' | '));
    const verdict = {ok: checks.every((c) => c.ok), checks};
    const out = document.getElementById('selftest-result');
    out.textContent = 'SELFTEST ' + (verdict.ok ? 'PASS ' : 'FAIL ') + JSON.stringify(verdict);
    out.hidden = false;
  }

  if (window.location.hash === '#selftest') {
    try {
      selfTest();
    } catch (e) {
      const out = document.getElementById('selftest-result');
      out.textContent = 'SELFTEST FAIL ' + JSON.stringify({ok: false, exception: String(e && e.stack || e)});
      out.hidden = false;
    }
  }
})();
