// The image viewer (docs/report.md, "Image viewer"): the reference and every variant at a
// chosen budget, each beside its error map (error_maps.js). Two images can be compared in
// place: image A (buttons, keys 1–9) and image B (the "compare with" list, Shift + 1–9) are
// shown on either side of a draggable divider (split), or flipped while a key is held; both
// sides share zoom, pan and exposure because one transform draws them. Hovering reads the
// pixel's values in every shown image; a crop drawn with the crop tool is shown for every
// image side by side (viewer_crops.js).
//
// For the reference itself the relMSE map shows its own estimated relMSE,
// variance-of-the-mean / (R² + ε), which is what its noise floor averages.

const BACKGROUND = '#202020';  // viewer panes
const PAPER = '#ffffff';       // plots and the colour bar
const DIVIDER_GRAB = 8;        // CSS pixels either side of the divider that grab it

class Viewer {
  constructor(root, scene) {
    this.root = root;
    this.scene = scene;
    this.width = scene.width;
    this.height = scene.height;
    this.exposure = 0;
    this.selected = 0;  // image A: 0 the reference, k variant k − 1
    this.compare = scene.variants.length > 0 ? 1 : 0;  // image B
    this.split = false;
    this.splitAt = 0.5;  // the divider, as a fraction of the pane's width
    this.flipped = false;  // while the flip key is held: A and B swap places
    this.errorKind = 'relmse';
    this.zoom = 1;  // relative to fit
    this.panX = 0;  // image pixels from the centre
    this.panY = 0;
    this.cropTool = false;
    this.crop = null;  // {x, y, w, h} in image pixels
    this.hover = null;  // {x, y}: the pixel the readout shows
    this.decoded = new Map();
    this.cache = new Map();  // per budget: tone-mapped images and error maps
    this.budget = this.defaultBudget();
    this.build();
    this.layout();
    this.update();
  }

  // An equal-time budget if there is one (the comparison that matters), else the largest.
  defaultBudget() {
    const budgets = this.scene.budgets;
    for (let b = budgets.length - 1; b >= 0; b--) if (budgets[b].equal_time) return b;
    return budgets.length - 1;
  }

  decode(key, values) {
    // unpackAllImages (hdr_image.js) has made each image a Float32Array already.
    if (!this.decoded.has(key)) this.decoded.set(key, values);
    return this.decoded.get(key);
  }
  cached(key, make) {
    if (!this.cache.has(key)) this.cache.set(key, make());
    return this.cache.get(key);
  }

  // What image k shows at the current budget.
  entry(k) {
    const scene = this.scene;
    if (k === 0) {
      return {
        label: 'reference', rgb: this.decode('reference', scene.reference.rgb),
        variance: scene.reference.variance ? this.decode('reference-variance',
                                                         scene.reference.variance) : null,
        sigma: null, exr: scene.reference.exr, note: '', relMse: null, seed: null,
      };
    }
    const image = scene.budgets[this.budget].images[k - 1];
    return {
      label: image.variant, rgb: image.rgb ? this.decode(this.budget + '/' + k, image.rgb) : null,
      sigma: image.sigma ? this.decode(this.budget + '/' + k + '/sigma', image.sigma) : null,
      sigmaSeeds: image.sigma_seeds, sigmaProblem: image.sigma_problem,
      exr: image.exr, note: image.problem, relMse: image.rel_mse, seed: image.seed,
      saturated: image.saturated,
    };
  }
  count() { return this.buttons.length; }
  // The images on the left (or only) side and on the right of the divider.
  shownA() { return this.flipped ? this.compare : this.selected; }
  shownB() { return this.flipped ? this.selected : this.compare; }

  build() {
    const scene = this.scene;
    this.root.tabIndex = 0;
    const controls = element('div', {class: 'controls'});
    const row2 = element('div', {class: 'controls'});

    const budgetLabel = element('label', {}, 'budget ');
    this.budgetSelect = element('select', {class: 'budget'});
    scene.budgets.forEach((b, i) => {
      this.budgetSelect.appendChild(element('option', {value: String(i)},
                                            (b.equal_time ? 'equal time ' : 'equal samples ') + b.label));
    });
    this.budgetSelect.value = String(this.budget);
    this.budgetSelect.addEventListener('change', () => {
      this.setBudget(Number(this.budgetSelect.value));
    });
    budgetLabel.appendChild(this.budgetSelect);
    controls.appendChild(budgetLabel);

    controls.appendChild(element('span', {class: 'control-name'}, 'A:'));
    this.buttons = [];
    const names = ['reference'].concat(scene.variants.map((v) => v.label));
    names.forEach((name, k) => {
      const button = element('button', {type: 'button', class: 'image-button'},
                             (k < 9 ? (k + 1) + ' ' : '') + name);
      button.addEventListener('click', () => this.select(k));
      this.buttons.push(button);
      controls.appendChild(button);
    });

    const compareLabel = element('label', {}, 'B (compare with) ');
    this.compareSelect = element('select', {class: 'compare'});
    names.forEach((name, k) => {
      this.compareSelect.appendChild(element('option', {value: String(k)}, name));
    });
    this.compareSelect.addEventListener('change', () => {
      this.setCompare(Number(this.compareSelect.value));
    });
    compareLabel.appendChild(this.compareSelect);
    row2.appendChild(compareLabel);

    const splitLabel = element('label', {}, ' split A | B');
    this.splitInput = element('input', {type: 'checkbox', class: 'split'});
    this.splitInput.addEventListener('change', () => {
      this.setSplit(this.splitInput.checked);
    });
    splitLabel.insertBefore(this.splitInput, splitLabel.firstChild);
    row2.appendChild(splitLabel);

    this.flipButton = element('button', {type: 'button', class: 'flip',
                                         title: 'shows B in place of A while held (key f)'},
                              'hold to flip (f)');
    this.flipButton.addEventListener('pointerdown', () => this.setFlip(true));
    for (const type of ['pointerup', 'pointerleave', 'pointercancel'])
      this.flipButton.addEventListener(type, () => this.setFlip(false));
    row2.appendChild(this.flipButton);

    const kindLabel = element('label', {}, 'error map ');
    this.kindSelect = element('select', {class: 'error-kind'});
    for (const kind of ERROR_KINDS)
      this.kindSelect.appendChild(element('option', {value: kind}, ERROR_KIND_NAMES[kind]));
    this.kindSelect.addEventListener('change', () => {
      this.setErrorKind(this.kindSelect.value);
    });
    kindLabel.appendChild(this.kindSelect);
    row2.appendChild(kindLabel);

    const exposureLabel = element('label', {}, 'exposure ');
    this.exposureInput = element('input', {type: 'range', min: '-10', max: '10', step: '0.25',
                                           value: '0', class: 'exposure'});
    this.exposureOutput = element('output', {}, '+0.00 EV');
    this.exposureInput.addEventListener('input', () => {
      this.setExposure(Number(this.exposureInput.value));
    });
    exposureLabel.appendChild(this.exposureInput);
    exposureLabel.appendChild(this.exposureOutput);
    row2.appendChild(exposureLabel);

    // Zoom: the buttons and the keys + and − do the same (exposure has e and Shift+E).
    const zoomButtons = [['fit', 'fit (key 0)', () => this.resetView()],
                         ['1:1', 'one image pixel per screen pixel', () => this.actualSize()],
                         ['+', 'zoom in (key +)', () => this.zoomBy(2)],
                         ['−', 'zoom out (key −)', () => this.zoomBy(0.5)]];
    row2.appendChild(element('span', {class: 'control-name'}, 'zoom'));
    for (const [text, title, action] of zoomButtons) {
      const button = element('button', {type: 'button', class: 'zoom', title}, text);
      button.addEventListener('click', action);
      row2.appendChild(button);
    }
    this.cropButton = element('button', {type: 'button', class: 'crop-tool',
                                         title: 'drag on the image to choose a crop (key c)'},
                              'crop tool (c)');
    this.cropButton.addEventListener('click', () => this.setCropTool(!this.cropTool));
    row2.appendChild(this.cropButton);
    this.root.appendChild(controls);
    this.root.appendChild(row2);

    const panes = element('div', {class: 'panes'});
    this.view = element('canvas', {class: 'view', 'data-background': BACKGROUND});
    this.error = element('canvas', {class: 'error-map', 'data-background': BACKGROUND});
    this.colourBar = element('canvas', {width: '86', class: 'colour-bar',
                                        'data-background': PAPER});
    const left = element('figure', {});
    left.appendChild(this.view);
    this.viewCaption = element('figcaption', {});
    left.appendChild(this.viewCaption);
    const right = element('figure', {});
    right.appendChild(this.error);
    this.errorCaption = element('figcaption', {});
    right.appendChild(this.errorCaption);
    const bar = element('figure', {class: 'bar'});
    bar.appendChild(this.colourBar);
    this.colourBarTitle = element('figcaption', {class: 'colour-bar-title'});
    bar.appendChild(this.colourBarTitle);
    panes.appendChild(left);
    panes.appendChild(right);
    panes.appendChild(bar);
    this.root.appendChild(panes);
    this.readout = element('div', {class: 'pixel-readout'},
                           'Hover the image for the pixel\'s values in every shown image.');
    this.root.appendChild(this.readout);
    this.cropsRoot = element('div', {class: 'crops'});
    this.root.appendChild(this.cropsRoot);

    for (const canvas of [this.view, this.error]) this.attachPointer(canvas);
    this.root.addEventListener('pointerdown', () => activate(this));
    this.root.addEventListener('focusin', () => activate(this));
  }

  // The panes fill the viewer's width: two panes and the colour bar side by side.
  layout() {
    // The viewer's padding, the colour bar's figure (150 px, report.css) and two gaps.
    const available = Math.max(this.root.clientWidth - 24, 320);
    const paneWidth = Math.min(Math.max(Math.floor((available - 150 - 48) / 2), 160), 1100);
    const limitHeight = Math.max(window.innerHeight * 0.8, 240);
    let w = paneWidth, h = Math.round(paneWidth * this.height / this.width);
    if (h > limitHeight) {
      h = Math.round(limitHeight);
      w = Math.round(h * this.width / this.height);
    }
    w = Math.max(1, w);
    h = Math.max(1, h);
    if (this.view.width === w && this.view.height === h) return false;
    for (const canvas of [this.view, this.error]) {
      canvas.width = w;
      canvas.height = h;
      canvas.parentElement.style.width = w + 'px';  // captions wrap to the pane's width
    }
    this.colourBar.height = Math.max(h, 160);
    return true;
  }

  // Canvas pixels of an event on `canvas` (its CSS size may differ from its pixel size).
  canvasPoint(canvas, event) {
    const box = canvas.getBoundingClientRect();
    return {x: (event.clientX - box.left) * canvas.width / (box.width || canvas.width),
            y: (event.clientY - box.top) * canvas.height / (box.height || canvas.height)};
  }
  // The image pixel (fractional) under canvas point q, and back.
  toImage(q) {
    const s = this.scale();
    return {x: (q.x - this.view.width / 2) / s + this.width / 2 + this.panX,
            y: (q.y - this.view.height / 2) / s + this.height / 2 + this.panY};
  }
  toCanvas(x, y) {
    const s = this.scale();
    return {x: this.view.width / 2 + (x - this.width / 2 - this.panX) * s,
            y: this.view.height / 2 + (y - this.height / 2 - this.panY) * s};
  }
  dividerX() { return Math.round(this.splitAt * this.view.width); }

  attachPointer(canvas) {
    let drag = null;
    canvas.addEventListener('pointerdown', (event) => {
      const q = this.canvasPoint(canvas, event);
      const grab = DIVIDER_GRAB * canvas.width / (canvas.getBoundingClientRect().width || canvas.width);
      if (this.split && Math.abs(q.x - this.dividerX()) <= grab) drag = {mode: 'divider'};
      else if (this.cropTool || event.shiftKey) drag = {mode: 'crop', from: this.toImage(q)};
      else drag = {mode: 'pan', x: event.clientX, y: event.clientY};
      if (canvas.setPointerCapture && event.pointerId !== undefined) {
        try { canvas.setPointerCapture(event.pointerId); } catch (e) { /* synthetic pointer */ }
      }
    });
    canvas.addEventListener('pointermove', (event) => {
      const q = this.canvasPoint(canvas, event);
      if (drag && drag.mode === 'divider') {
        this.setSplitAt(q.x / canvas.width);
      } else if (drag && drag.mode === 'pan') {
        const box = canvas.getBoundingClientRect();
        const s = this.scale() * (box.width || canvas.width) / canvas.width;
        this.panX -= (event.clientX - drag.x) / s;
        this.panY -= (event.clientY - drag.y) / s;
        drag.x = event.clientX;
        drag.y = event.clientY;
        this.draw();
      } else if (drag && drag.mode === 'crop') {
        drag.to = this.toImage(q);
        this.pendingCrop = this.cropRect(drag.from, drag.to);
        this.draw();
      }
      const p = this.toImage(q);
      this.setHover(Math.floor(p.x), Math.floor(p.y));
    });
    const end = (event) => {
      if (drag && drag.mode === 'crop') {
        const to = drag.to || this.toImage(this.canvasPoint(canvas, event));
        this.pendingCrop = null;
        this.setCrop(this.cropRect(drag.from, to));
      }
      drag = null;
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', () => { drag = null; this.pendingCrop = null; });
    canvas.addEventListener('wheel', (event) => {
      event.preventDefault();
      this.zoomBy(event.deltaY < 0 ? 1.25 : 0.8);
    }, {passive: false});
  }

  // Whole pixels covered by the drag from a to b, inside the image; null when empty.
  cropRect(a, b) {
    const clampX = (v) => Math.min(Math.max(v, 0), this.width);
    const clampY = (v) => Math.min(Math.max(v, 0), this.height);
    const x0 = Math.floor(clampX(Math.min(a.x, b.x))), x1 = Math.ceil(clampX(Math.max(a.x, b.x)));
    const y0 = Math.floor(clampY(Math.min(a.y, b.y))), y1 = Math.ceil(clampY(Math.max(a.y, b.y)));
    if (x1 - x0 < 1 || y1 - y0 < 1) return null;
    return {x: x0, y: y0, w: x1 - x0, h: y1 - y0};
  }

  fitScale() { return Math.min(this.view.width / this.width, this.view.height / this.height); }
  scale() { return this.fitScale() * this.zoom; }

  select(k) {
    if (k < 0 || k >= this.count()) return;
    this.selected = k;
    this.update();
  }
  setCompare(k) {
    if (k < 0 || k >= this.count()) return;
    this.compare = k;
    this.update();
  }
  setBudget(b) {
    this.budget = b;
    this.budgetSelect.value = String(b);
    this.cache.clear();
    this.update();
  }
  setSplit(on) {
    this.split = Boolean(on);
    this.splitInput.checked = this.split;
    this.draw();
  }
  setSplitAt(fraction) {
    this.splitAt = Math.min(Math.max(fraction, 0), 1);
    this.draw();
  }
  setFlip(on) {
    if (this.flipped === Boolean(on)) return;
    this.flipped = Boolean(on);
    this.flipButton.classList.toggle('selected', this.flipped);
    this.update();
  }
  setErrorKind(kind) {
    if (!ERROR_KINDS.includes(kind)) return;
    this.errorKind = kind;
    this.kindSelect.value = kind;
    this.update();
  }
  setExposure(stops) {
    this.exposure = Math.min(Math.max(stops, -10), 10);
    // Tone-mapped images are kept for the current exposure only (a slider drag would keep
    // one set per step otherwise).
    for (const key of Array.from(this.cache.keys()))
      if (key.startsWith('image/') && !key.endsWith('/' + this.exposure)) this.cache.delete(key);
    this.exposureInput.value = String(this.exposure);
    this.exposureOutput.textContent = (this.exposure >= 0 ? '+' : '') +
                                      this.exposure.toFixed(2) + ' EV';
    this.updateCaption();
    this.draw();
    this.renderCrops();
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
  setCropTool(on) {
    this.cropTool = Boolean(on);
    this.cropButton.classList.toggle('selected', this.cropTool);
    for (const canvas of [this.view, this.error]) canvas.classList.toggle('cropping', this.cropTool);
  }
  setCrop(rect) {
    this.crop = rect;
    this.draw();
    this.renderCrops();
  }
  setHover(x, y) {
    if (x < 0 || y < 0 || x >= this.width || y >= this.height) return;
    this.hover = {x, y};
    this.renderReadout();
  }

  update() {
    this.buttons.forEach((b, k) => {
      b.classList.toggle('selected', k === this.selected);
      b.classList.toggle('unavailable', k > 0 && !this.entry(k).rgb);
      b.setAttribute('aria-pressed', k === this.selected ? 'true' : 'false');
    });
    this.compareSelect.value = String(this.compare);
    this.updateErrorCaption();
    drawColourBar(this.colourBar, this.errorScaleNow());
    this.colourBarTitle.textContent = this.errorScaleNow().title;
    this.draw();
    this.renderReadout();
    this.renderCrops();
  }

  // The tone-mapped image k at the current exposure, as a canvas at image resolution.
  imageCanvas(k) {
    const e = this.entry(k);
    if (!e.rgb) return null;
    return this.cached('image/' + k + '/' + this.exposure, () => {
      const gain = Math.pow(2, this.exposure);
      const out = new ImageData(this.width, this.height);
      for (let p = 0; p < this.width * this.height; p++) {
        out.data[4 * p] = srgbByte(e.rgb[3 * p] * gain);
        out.data[4 * p + 1] = srgbByte(e.rgb[3 * p + 1] * gain);
        out.data[4 * p + 2] = srgbByte(e.rgb[3 * p + 2] * gain);
        out.data[4 * p + 3] = 255;
      }
      return toCanvas(out);
    });
  }

  // Per-pixel values of metric `kind` for image k, or {values: null, why}.
  errorValues(kind, k) {
    return this.cached('values/' + kind + '/' + k, () => {
      const e = this.entry(k);
      const reference = this.entry(0);
      const pixels = this.width * this.height;
      const eps = data.epsilon;
      if (k > 0 && !e.rgb) return {values: null, why: e.note || 'no image'};
      if (k === 0 && kind === 'relmse' && !e.variance)
        return {values: null, why: 'the reference has no variance channels'};
      if (k === 0 && kind !== 'relmse')
        return {values: null, why: 'the reference against itself: no ' + ERROR_KIND_NAMES[kind] + ' map'};
      if (kind === 'z' && !e.sigma)
        return {values: null, why: 'Z not known: σ of ' + e.label + ' is not known (' +
                                   (e.sigmaProblem || 'no spread over seeds') + ')'};
      const out = new Float32Array(pixels);
      for (let p = 0; p < pixels; p++) {
        if (kind === 'relmse') {
          if (k === 0) {
            let sum = 0;
            for (let c = 0; c < 3; c++) {
              const r = reference.rgb[3 * p + c];
              sum += e.variance[3 * p + c] / (r * r + eps);
            }
            out[p] = sum / 3;
          } else {
            out[p] = relErrorAt(e.rgb, reference.rgb, p, eps);
          }
        } else if (kind === 'diff') {
          out[p] = diffAt(e.rgb, reference.rgb, p);
        } else {
          out[p] = zAt(e.rgb, reference.rgb, e.sigma, reference.variance, p);
        }
      }
      return {values: out, why: ''};
    });
  }

  // One scale per scene, budget and metric, so maps of different algorithms compare by
  // colour: relMSE over whole decades around the 2nd…98th percentiles of every map at this
  // budget; the difference symmetric at the 98th percentile of |I − R| (1, 2, 5 × 10^k);
  // Z fixed at ±4.
  errorScaleNow() {
    const kind = this.errorKind;
    return this.cached('scale/' + kind, () => {
      const samples = [];
      if (kind !== 'z') {
        for (let k = 0; k < this.count(); k++) {
          const values = this.errorValues(kind, k).values;
          if (!values) continue;
          for (let p = 0; p < values.length; p++) {
            const v = kind === 'relmse' ? values[p] : Math.abs(values[p]);
            if (v > 0 && isFinite(v)) samples.push(v);
          }
        }
        samples.sort((a, b) => a - b);
      }
      if (kind === 'relmse') {
        let lo = -4, hi = 1;
        if (samples.length > 0) {
          lo = Math.floor(Math.log10(percentile(samples, 0.02)));
          hi = Math.ceil(Math.log10(percentile(samples, 0.98)));
        }
        if (hi - lo < 2) lo = hi - 2;
        return errorScale(kind, [lo, hi]);
      }
      if (kind === 'diff')
        return errorScale(kind, samples.length > 0 ? niceCeil(percentile(samples, 0.98)) : 1);
      return errorScale(kind, null);
    });
  }

  errorCanvas(k) {
    return this.cached('map/' + this.errorKind + '/' + k, () => {
      const values = this.errorValues(this.errorKind, k).values;
      if (!values) return null;
      const scale = this.errorScaleNow();
      const out = new ImageData(this.width, this.height);
      for (let p = 0; p < values.length; p++) {
        const [r, g, b] = scale.colour(values[p]);
        out.data[4 * p] = r;
        out.data[4 * p + 1] = g;
        out.data[4 * p + 2] = b;
        out.data[4 * p + 3] = 255;
      }
      return toCanvas(out);
    });
  }

  // The caption names what each side shows; a missing image says why, and nothing of the
  // image shown before stays in it.
  updateCaption() {
    const describe = (k) => {
      const e = this.entry(k);
      if (!e.rgb) return e.label + ': ' + (e.note || 'no image');
      let text = e.label;
      if (e.seed !== null) text += ', seed ' + e.seed;
      if (e.relMse !== null) text += ', relMSE ' + formatNumber(e.relMse);
      if (e.saturated) text += ', ' + e.saturated + ' values above 65504 shown as 65504';
      return text;
    };
    const a = this.shownA(), b = this.shownB();
    this.viewCaption.textContent = '';
    const parts = this.split ? [['left: ', a], [' | right: ', b]] : [['', a]];
    for (const [prefix, k] of parts) {
      this.viewCaption.appendChild(document.createTextNode(prefix + describe(k)));
      const e = this.entry(k);
      if (e.rgb && e.exr) {
        this.viewCaption.appendChild(document.createTextNode(' — '));
        this.viewCaption.appendChild(element('a', {href: e.exr}, 'EXR'));
      }
    }
    if (this.flipped) this.viewCaption.appendChild(document.createTextNode(' (flipped: B shown as A)'));
  }

  updateErrorCaption() {
    const k = this.shownA();
    const {values, why} = this.errorValues(this.errorKind, k);
    if (!values) {
      this.errorCaption.textContent = why;
      return;
    }
    let mean = 0, n = 0;
    for (let p = 0; p < values.length; p++) if (isFinite(values[p])) { mean += values[p]; n++; }
    mean /= Math.max(n, 1);
    const label = this.entry(k).label;
    const text = {
      relmse: k === 0
          ? 'reference: its own estimated relMSE (variance of the mean / (R² + ε)), mean '
          : label + ': relMSE per pixel, (I − R)² / (R² + ε) over R, G, B; mean ',
      diff: label + ': signed difference I − R of the RGB mean; mean ',
      z: label + ': Z of the RGB mean, σ over ' + this.entry(k).sigmaSeeds + ' seeds (' +
         (this.entry(k).sigmaSeeds - 1) + ' degrees of freedom: heavy-tailed, roughly Student t; ' +
         'with few seeds of a firefly-prone estimator most pixels lie below their mean with σ ' +
         'underestimated, so Z leans negative without bias); mean ',
    }[this.errorKind];
    this.errorCaption.textContent = text + formatNumber(mean) + ' (from half floats)' +
                                    (this.split ? '; split like the image' : '');
  }

  draw() {
    this.updateCaption();
    const a = this.shownA(), b = this.shownB();
    const sides = this.split ? [[a, 0, this.dividerX()], [b, this.dividerX(), this.view.width]]
                             : [[a, 0, this.view.width]];
    for (const [canvas, sourceOf, noteOf] of [
      [this.view, (k) => this.imageCanvas(k), (k) => this.entry(k).note || 'no image'],
      [this.error, (k) => this.errorCanvas(k), (k) => this.errorValues(this.errorKind, k).why]]) {
      const ctx = canvas.getContext('2d');
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.fillStyle = BACKGROUND;
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      canvas.messageLines = [];
      for (const [k, x0, x1] of sides) {
        ctx.save();
        ctx.beginPath();
        ctx.rect(x0, 0, x1 - x0, canvas.height);
        ctx.clip();
        const source = sourceOf(k);
        if (source) {
          ctx.imageSmoothingEnabled = false;  // show pixels as pixels when zoomed in
          const s = this.scale();
          const origin = this.toCanvas(0, 0);
          ctx.drawImage(source, origin.x, origin.y, this.width * s, this.height * s);
        } else {
          this.drawMessage(canvas, ctx, this.entry(k).label + ': ' + noteOf(k), x0, x1);
        }
        ctx.restore();
      }
      this.drawOverlay(ctx, canvas);
    }
  }

  // A message wrapped to the width it has, so none of it is cut off.
  drawMessage(canvas, ctx, text, x0, x1) {
    ctx.fillStyle = '#e0e0e0';
    ctx.font = '13px sans-serif';
    ctx.textBaseline = 'top';
    const width = Math.max(x1 - x0 - 20, 40);
    const lines = [];
    let line = '';
    for (const word of text.split(/\s+/)) {
      const candidate = line ? line + ' ' + word : word;
      if (ctx.measureText(candidate).width <= width || !line) line = candidate;
      else {
        lines.push(line);
        line = word;
      }
    }
    if (line) lines.push(line);
    // A single word longer than the width is broken by characters.
    const out = [];
    for (const l of lines) {
      let rest = l;
      while (ctx.measureText(rest).width > width && rest.length > 1) {
        let n = rest.length - 1;
        while (n > 1 && ctx.measureText(rest.slice(0, n)).width > width) n--;
        out.push(rest.slice(0, n));
        rest = rest.slice(n);
      }
      out.push(rest);
    }
    out.forEach((l, i) => {
      ctx.fillText(l, x0 + 10, 10 + 17 * i);
      canvas.messageLines.push({text: l, width: ctx.measureText(l).width, room: x1 - x0 - 10});
    });
  }

  // The divider and the crop (or the crop being drawn), on both panes.
  drawOverlay(ctx, canvas) {
    if (this.split) {
      const x = this.dividerX();
      ctx.fillStyle = '#ffffff';
      ctx.fillRect(x - 1, 0, 2, canvas.height);
      ctx.fillStyle = '#1f5fa8';
      ctx.fillRect(x - 5, canvas.height / 2 - 14, 10, 28);
    }
    const crop = this.pendingCrop || this.crop;
    if (crop) {
      const a = this.toCanvas(crop.x, crop.y), b = this.toCanvas(crop.x + crop.w, crop.y + crop.h);
      ctx.strokeStyle = '#ffd400';
      ctx.lineWidth = 2;
      ctx.setLineDash([5, 3]);
      ctx.strokeRect(a.x, a.y, b.x - a.x, b.y - a.y);
      ctx.setLineDash([]);
    }
  }

  // The pixel under the pointer in every shown image: RGB, the standard error where known,
  // the relative error, I − R and Z, and which of A and B is closer there and by how much.
  renderReadout() {
    if (!this.hover) return;
    const {x, y} = this.hover;
    const p = y * this.width + x;
    const reference = this.entry(0);
    const eps = data.epsilon;
    this.readout.textContent = '';
    this.readout.appendChild(element('div', {class: 'pixel-name'},
                                     'pixel (' + x + ', ' + y + ') of ' + this.width + ' × ' + this.height +
                                     ' (x right, y down, from 0)'));
    const table = element('table', {class: 'pixel-values'});
    const head = element('tr', {});
    for (const h of ['image', 'R', 'G', 'B', 'σ (standard error)', 'relative error e(p)',
                     'I − R (RGB mean)', 'Z'])
      head.appendChild(element('th', {}, h));
    table.appendChild(head);
    const rows = [[0, 'reference']];
    const a = this.shownA(), b = this.shownB();
    if (a !== 0) rows.push([a, 'A: ']);
    if (b !== 0 && b !== a) rows.push([b, 'B: ']);
    const facts = new Map();
    for (const [k, prefix] of rows) {
      const e = this.entry(k);
      const tr = element('tr', {});
      tr.appendChild(element('th', {}, k === 0 ? 'reference' : prefix + e.label));
      if (!e.rgb) {
        tr.appendChild(element('td', {colspan: '7'}, e.note || 'no image'));
        table.appendChild(tr);
        continue;
      }
      for (let c = 0; c < 3; c++) tr.appendChild(element('td', {class: 'num'}, formatNumber(e.rgb[3 * p + c])));
      let sigma = 'not known', rel = '—', diff = '—', z = '—';
      const fact = {label: e.label, seeds: e.sigmaSeeds};
      if (k === 0) {
        if (e.variance) {
          sigma = '±' + [0, 1, 2].map((c) => formatNumber(Math.sqrt(Math.max(e.variance[3 * p + c], 0))))
                                 .join(', ') + ' (R, G, B; variance channels)';
        } else {
          sigma = 'not known (no variance channels)';
        }
      } else {
        fact.rel = relErrorAt(e.rgb, reference.rgb, p, eps);
        fact.diff = diffAt(e.rgb, reference.rgb, p);
        rel = formatNumber(fact.rel);
        diff = (fact.diff > 0 ? '+' : '') + formatNumber(fact.diff);
        if (e.sigma) {
          sigma = '±' + formatNumber(e.sigma[p]) + ' (RGB mean, over ' + e.sigmaSeeds + ' seeds)';
          fact.z = zAt(e.rgb, reference.rgb, e.sigma, reference.variance, p);
          z = isFinite(fact.z) ? (fact.z > 0 ? '+' : '') + fact.z.toFixed(2) : 'not known';
        } else {
          sigma = 'not known (' + (e.sigmaProblem || 'no spread over seeds') + ')';
          z = 'not known';
        }
        facts.set(k, fact);
      }
      for (const v of [sigma, rel, diff, z]) tr.appendChild(element('td', {class: 'num'}, v));
      table.appendChild(tr);
    }
    this.readout.appendChild(table);
    this.readout.appendChild(element('p', {class: 'verdict'}, this.verdict(facts, a, b)));
  }

  // One sentence answering "which is better on this pixel, and by how much".
  verdict(facts, a, b) {
    const noise = (f) => {
      if (f.z === undefined || !isFinite(f.z)) return f.label + '\'s σ is not known, so whether its ' +
                                                     'difference exceeds its noise cannot be said';
      return f.label + ' is ' + Math.abs(f.z).toFixed(1) + ' σ from the reference' +
             (Math.abs(f.z) < 2 ? ' (within its noise)' : '') +
             (f.seeds < 8 ? ' (σ from ' + f.seeds + ' seeds: a rough estimate)' : '');
    };
    const fa = facts.get(a), fb = facts.get(b);
    if (fa && fb && a !== b) {
      const [better, worse] = fa.rel <= fb.rel ? [fa, fb] : [fb, fa];
      const ratio = better.rel > 0 ? worse.rel / better.rel : Infinity;
      const head = fa.rel === fb.rel
          ? 'On this pixel ' + fa.label + ' and ' + fb.label + ' are equally close to the reference'
          : 'On this pixel ' + better.label + ' is closer to the reference than ' + worse.label +
            ': relative error ' + formatNumber(better.rel) + ' vs ' + formatNumber(worse.rel) +
            (isFinite(ratio) ? ' (' + formatNumber(ratio) + '× lower)' : '');
      return head + '; ' + noise(fa) + ', ' + noise(fb) +
             '. One pixel is noisy: a crop gives each image\'s relMSE over a region.';
    }
    const only = fa || fb;
    if (only) {
      return 'On this pixel ' + only.label + ' differs from the reference by ' +
             (only.diff > 0 ? '+' : '') + formatNumber(only.diff) + ' (relative error ' +
             formatNumber(only.rel) + '); ' + noise(only) +
             '. Choose two variants as A and B to compare them.';
    }
    return 'Choose a variant as A or B to compare it with the reference.';
  }

  key(event) {
    const digit = /^Digit([1-9])$/.exec(event.code || '');
    if (digit && event.shiftKey) this.setCompare(Number(digit[1]) - 1);
    else if (event.key >= '1' && event.key <= '9') this.select(Number(event.key) - 1);
    else if (event.key === '+' || event.key === '=') this.zoomBy(2);
    else if (event.key === '-' || event.key === '_' || event.key === '−') this.zoomBy(0.5);
    else if (event.key === 'e') this.setExposure(this.exposure + 0.5);
    else if (event.key === 'E') this.setExposure(this.exposure - 0.5);
    else if (event.key === '0') this.resetView();
    else if (event.key === 's') this.setSplit(!this.split);
    else if (event.key === 'f') this.setFlip(true);
    else if (event.key === 'm') this.setErrorKind(ERROR_KINDS[(ERROR_KINDS.indexOf(this.errorKind) + 1) % ERROR_KINDS.length]);
    else if (event.key === 'c') this.setCropTool(!this.cropTool);
    else if (event.key === 'Escape' && this.crop) this.setCrop(null);
    else return false;
    return true;
  }
  keyUp(event) {
    if (event.key !== 'f' && event.key !== 'F') return false;
    this.setFlip(false);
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
function viewerKeyTarget(event) {
  const target = event.target;
  // Typing into a form control keeps its own meaning.
  if (target && (target.tagName === 'SELECT' || target.tagName === 'TEXTAREA' ||
                 (target.tagName === 'INPUT' && target.type !== 'range' && target.type !== 'checkbox'))) return null;
  if (event.ctrlKey || event.metaKey || event.altKey) return null;
  return activeViewer;
}
document.addEventListener('keydown', (event) => {
  const viewer = viewerKeyTarget(event);
  if (!viewer) return;
  if (event.repeat && event.key === 'f') {
    event.preventDefault();
    return;
  }
  if (viewer.key(event)) event.preventDefault();
});
document.addEventListener('keyup', (event) => {
  const viewer = activeViewer;
  if (viewer && viewer.keyUp(event)) event.preventDefault();
});
// A key released outside the page would leave the flip on.
window.addEventListener('blur', () => { if (activeViewer) activeViewer.setFlip(false); });
let resizeTimer = null;
window.addEventListener('resize', () => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => {
    for (const v of viewers) if (v.layout()) v.update();
  }, 100);
});
