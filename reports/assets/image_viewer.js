// The image viewer: the reference and every variant at a chosen budget, switched by buttons
// and number keys, tone-mapped with an exposure control, zoomed and panned, each beside its
// false-colour relMSE map.
//
// Error maps are computed here from the decoded halves: per pixel, the mean over R, G, B of
// (I − R)² / (R² + ε) with ε from common/metrics.h (data.epsilon), the per-pixel term of
// the relMSE the tables report. For the reference itself the map shows its own estimated
// relMSE, variance-of-the-mean / (R² + ε), which is what its noise floor averages.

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
