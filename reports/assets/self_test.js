// The page's self-test (#selftest): real DOM events drive a viewer, canvases are read back
// with getImageData, and the verdict goes into #selftest-result for tests/browser_test.sh.
// Every control has checks that fail when the control is broken (the test breaks each one in
// a copy of the page and expects exactly its checks to fail).

function pixelsOf(canvas) {
  return canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
}
function fingerprint(canvas) {
  return regionFingerprint(canvas, 0, canvas.width);
}
// FNV-1a over every byte of the columns x0 ≤ x < x1.
function regionFingerprint(canvas, x0, x1) {
  x0 = Math.max(0, Math.round(x0));
  x1 = Math.min(canvas.width, Math.round(x1));
  if (x1 <= x0) return 0;
  const d = canvas.getContext('2d').getImageData(x0, 0, x1 - x0, canvas.height).data;
  let hash = 2166136261;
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
// Client coordinates of canvas pixel (x, y).
function clientAt(canvas, x, y) {
  const box = canvas.getBoundingClientRect();
  return {clientX: box.left + x * box.width / canvas.width,
          clientY: box.top + y * box.height / canvas.height};
}
// The width and height a PNG data URL declares (its IHDR chunk), or null.
function pngSize(url) {
  const prefix = 'data:image/png;base64,';
  if (typeof url !== 'string' || !url.startsWith(prefix)) return null;
  const bytes = atob(url.slice(prefix.length, prefix.length + 44));
  const u32 = (i) => ((bytes.charCodeAt(i) << 24) | (bytes.charCodeAt(i + 1) << 16) |
                      (bytes.charCodeAt(i + 2) << 8) | bytes.charCodeAt(i + 3)) >>> 0;
  if (bytes.slice(1, 4) !== 'PNG' || bytes.slice(12, 16) !== 'IHDR') return null;
  return {width: u32(16), height: u32(20)};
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
  const available = (v) => v.buttons.map((b, k) => k).filter((k) => k > 0 && v.entry(k).rgb);
  let viewer = null, best = -1;
  for (const v of viewers) {
    const d = pixelsOf(v.view);
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    const score = Math.min(available(v).length, 2) * 1e9 + seen.size;
    if (score > best) {
      best = score;
      viewer = v;
    }
  }
  check('a viewer with two algorithm images to drive', viewer && available(viewer).length >= 2,
        viewer ? viewer.scene.key + ', images ' + available(viewer).join(', ') : 'no viewer');
  if (viewer && available(viewer).length >= 2) driveViewer(viewer, available(viewer), check);
  checkPlots(check);
  checkLayout(check, viewer);
  check('no script errors', pageErrors.length === 0, pageErrors.join(' | '));
  const verdict = {ok: checks.every((c) => c.ok), checks};
  const out = document.getElementById('selftest-result');
  out.textContent = 'SELFTEST ' + (verdict.ok ? 'PASS ' : 'FAIL ') + JSON.stringify(verdict);
  out.hidden = false;
}

function driveViewer(viewer, images, check) {
  const [shown, other] = images;
  const send = (target, event) => target.dispatchEvent(event);
  const key = (k, extra) => send(document.body, new KeyboardEvent('keydown',
                                                                  Object.assign({key: k, bubbles: true}, extra || {})));
  const keyUp = (k) => send(document.body, new KeyboardEvent('keyup', {key: k, bubbles: true}));
  const pointer = (type, canvas, x, y, extra) => send(canvas, new PointerEvent(type,
      Object.assign({bubbles: true}, clientAt(canvas, x, y), extra || {})));
  const atPixel = (x, y) => viewer.toCanvas(x + 0.5, y + 0.5);
  const view = viewer.view;
  viewer.root.dispatchEvent(new Event('pointerdown', {bubbles: true}));

  // Image A: number keys and buttons.
  let before = fingerprint(view);
  const digit = String(Math.min(shown + 1, 9));
  key(digit);
  check('key ' + digit + ' selects ' + viewer.entry(shown).label,
        viewer.selected === Number(digit) - 1, 'selected ' + viewer.selected);
  check('the key changes the image', fingerprint(view) !== before);
  before = fingerprint(view);
  send(viewer.buttons[0], new MouseEvent('click', {bubbles: true}));
  check('clicking the reference button selects it', viewer.selected === 0);
  check('clicking changes the image', fingerprint(view) !== before);

  // Exposure: the slider and the keys e / Shift+E; error maps do not depend on it.
  send(viewer.buttons[shown], new MouseEvent('click', {bubbles: true}));
  before = fingerprint(view);
  const errorBefore = fingerprint(viewer.error);
  viewer.exposureInput.value = '2';
  send(viewer.exposureInput, new Event('input', {bubbles: true}));
  check('exposure input changes the image', fingerprint(view) !== before);
  check('exposure leaves the error map alone', fingerprint(viewer.error) === errorBefore);
  before = fingerprint(view);
  key('E', {shiftKey: true});
  check('key Shift+E lowers the exposure', viewer.exposure === 1.5 && fingerprint(view) !== before,
        'exposure ' + viewer.exposure);
  before = fingerprint(view);
  const exposureBefore = viewer.exposure;
  key('e');
  check('key e raises the exposure', viewer.exposure === exposureBefore + 0.5 &&
        fingerprint(view) !== before, 'exposure ' + viewer.exposure);

  // Zoom: wheel, the + and − keys (which zoom, as the + and − buttons do), pan by dragging.
  before = fingerprint(view);
  send(view, new WheelEvent('wheel', {deltaY: -100, bubbles: true, cancelable: true}));
  check('wheel zooms in', viewer.zoom > 1 && fingerprint(view) !== before, 'zoom ' + viewer.zoom);
  key('0');
  const exposureKept = viewer.exposure;
  before = fingerprint(view);
  key('+');
  check('key + zooms in, as the + button does', viewer.zoom === 2 && fingerprint(view) !== before,
        'zoom ' + viewer.zoom);
  key('-');
  check('key − zooms out, as the − button does', viewer.zoom === 1, 'zoom ' + viewer.zoom);
  check('the + and − keys leave the exposure alone', viewer.exposure === exposureKept,
        'exposure ' + viewer.exposure);
  const plus = Array.from(viewer.root.querySelectorAll('button.zoom')).find((b) => b.textContent === '+');
  send(plus, new MouseEvent('click', {bubbles: true}));
  check('the + button zooms in', viewer.zoom === 2, 'zoom ' + viewer.zoom);
  before = fingerprint(view);
  pointer('pointerdown', view, 100, 100);
  pointer('pointermove', view, 160, 130);
  pointer('pointerup', view, 160, 130);
  check('dragging pans', fingerprint(view) !== before && viewer.panX !== 0,
        'pan ' + viewer.panX + ',' + viewer.panY);
  check('error map is drawn', drawnPixels(viewer.error) > 0);

  // Split A | B: the left of the divider is exactly A's image, the right exactly B's, with
  // one zoom and pan (the view is zoomed and panned here).
  viewer.compareSelect.value = String(other);
  send(viewer.compareSelect, new Event('change', {bubbles: true}));
  check('the compare list chooses image B', viewer.compare === other, 'compare ' + viewer.compare);
  const mid = view.width / 2;
  const leftOf = (c) => regionFingerprint(c, 0, mid - 7);
  const rightOf = (c) => regionFingerprint(c, mid + 7, c.width);
  send(viewer.buttons[other], new MouseEvent('click', {bubbles: true}));
  const bRight = rightOf(view), bLeft = leftOf(view);
  send(viewer.buttons[shown], new MouseEvent('click', {bubbles: true}));
  const aLeft = leftOf(view), aRight = rightOf(view);
  const aErrorLeft = leftOf(viewer.error);
  send(viewer.splitInput, new MouseEvent('click', {bubbles: true}));
  check('the split checkbox splits A | B', viewer.split === true && rightOf(view) !== aRight,
        'split ' + viewer.split);
  check('split: A left of the divider, B right of it, same zoom and pan',
        leftOf(view) === aLeft && rightOf(view) === bRight && aRight !== bRight);
  check('split: the error map is split the same way', leftOf(viewer.error) === aErrorLeft &&
        drawnPixels(viewer.error) > 0);
  before = [leftOf(view), rightOf(view)];
  key('e');
  check('exposure changes both sides of the split',
        leftOf(view) !== before[0] && rightOf(view) !== before[1]);
  key('E', {shiftKey: true});

  // The flip key: while f is held B takes A's place (and A B's); released, it flips back.
  before = fingerprint(view);
  key('f');
  check('holding f flips A and B', viewer.flipped && leftOf(view) === bLeft,
        'flipped ' + viewer.flipped);
  keyUp('f');
  check('releasing f flips back', !viewer.flipped && fingerprint(view) === before);
  send(viewer.flipButton, new PointerEvent('pointerdown', {bubbles: true}));
  const flippedByButton = viewer.flipped && leftOf(view) === bLeft;
  send(viewer.flipButton, new PointerEvent('pointerup', {bubbles: true}));
  check('the hold-to-flip button flips while pressed', flippedByButton && !viewer.flipped);

  // The divider: dragged from where it is, it moves, and the view does not pan.
  const pan = [viewer.panX, viewer.panY];
  before = fingerprint(view);
  pointer('pointerdown', view, viewer.dividerX(), view.height / 2);
  pointer('pointermove', view, view.width * 0.25, view.height / 2);
  pointer('pointerup', view, view.width * 0.25, view.height / 2);
  check('dragging the divider moves it', Math.abs(viewer.splitAt - 0.25) < 0.02 &&
        fingerprint(view) !== before, 'divider at ' + viewer.splitAt.toFixed(3));
  check('dragging the divider does not pan', viewer.panX === pan[0] && viewer.panY === pan[1]);

  // Hover: the pixel's coordinates and values in A, B and the reference.
  key('0');
  // A pixel where A and B differ from the reference by different amounts.
  const a = viewer.entry(shown), b = viewer.entry(other), r = viewer.entry(0);
  const rel = (e, i) => relErrorAt(e.rgb, r.rgb, i, data.epsilon);
  let p = 0;
  for (let i = 0; i < viewer.width * viewer.height; i++) {
    if (rel(a, i) > 0 && rel(b, i) > 0 && rel(a, i) !== rel(b, i)) {
      p = i;
      break;
    }
  }
  const px = p % viewer.width, py = Math.floor(p / viewer.width);
  const q = atPixel(px, py);
  pointer('pointermove', view, q.x, q.y);
  const readout = viewer.readout.textContent;
  const relA = rel(a, p), relB = rel(b, p);
  check('hovering names the pixel', readout.includes('pixel (' + px + ', ' + py + ')'), readout.slice(0, 80));
  check('hovering shows the RGB of A, B and the reference',
        [a, b, r].every((e) => readout.includes(formatNumber(e.rgb[3 * p]))) &&
        readout.includes('A: ' + a.label) && readout.includes('B: ' + b.label), readout.slice(0, 300));
  check('hovering shows relative errors, σ and Z', readout.includes(formatNumber(relA)) &&
        readout.includes(formatNumber(relB)) &&
        (a.sigma ? readout.includes(zAt(a.rgb, r.rgb, a.sigma, r.variance, p).toFixed(2)) &&
                   readout.includes('over ' + a.sigmaSeeds + ' seeds')
                 : readout.includes('not known')), readout);
  const verdict = viewer.readout.querySelector('.verdict');
  const better = relA <= relB ? a.label : b.label;
  check('hovering says which image is closer on the pixel, and by how much',
        verdict && verdict.textContent.includes(better + ' is closer to the reference') &&
        verdict.textContent.includes('× lower'), verdict ? verdict.textContent : 'no verdict');

  // Error maps: the signed difference (diverging, symmetric) and the Z-score.
  const kind = (k) => {
    viewer.kindSelect.value = k;
    send(viewer.kindSelect, new Event('change', {bubbles: true}));
  };
  send(viewer.splitInput, new MouseEvent('click', {bubbles: true}));  // split off
  before = fingerprint(viewer.error);
  kind('diff');
  const title = viewer.colourBarTitle.textContent;
  check('the error-map list shows the signed difference', viewer.errorKind === 'diff' &&
        fingerprint(viewer.error) !== before, viewer.errorKind);
  check('the colour bar states the difference and its symmetric scale',
        title.includes('signed difference') && title.includes('±'), title);
  // The colour of the brightest and darkest difference: red above, blue below.
  const diffs = viewer.errorValues('diff', shown).values;
  let hi = 0, lo = 0;
  for (let i = 0; i < diffs.length; i++) {
    if (diffs[i] > diffs[hi]) hi = i;
    if (diffs[i] < diffs[lo]) lo = i;
  }
  const colourAt = (i) => {
    const c = atPixel(i % viewer.width, Math.floor(i / viewer.width));
    return viewer.error.getContext('2d').getImageData(Math.floor(c.x), Math.floor(c.y), 1, 1).data;
  };
  const hot = colourAt(hi), cold = colourAt(lo);
  check('positive differences are red, negative blue',
        (diffs[hi] <= 0 || hot[0] > hot[2]) && (diffs[lo] >= 0 || cold[2] > cold[0]) &&
        (diffs[hi] > 0 || diffs[lo] < 0), 'max ' + diffs[hi] + ' ' + Array.from(hot).join(',') +
        ', min ' + diffs[lo] + ' ' + Array.from(cold).join(','));
  before = fingerprint(viewer.error);
  kind('z');
  check('the error-map list shows the Z-score', viewer.errorKind === 'z' &&
        fingerprint(viewer.error) !== before &&
        viewer.colourBarTitle.textContent.includes('Z ='), viewer.colourBarTitle.textContent);
  key('m');
  check('key m switches the error map', viewer.errorKind === 'relmse', viewer.errorKind);

  // Crops: drawn with the crop tool, shown for every image, saved as PNG.
  const panBefore = [viewer.panX, viewer.panY];
  send(viewer.cropButton, new MouseEvent('click', {bubbles: true}));
  check('the crop button turns the crop tool on', viewer.cropTool);
  const c0 = atPixel(2, 3), c1 = atPixel(Math.min(9, viewer.width - 1), Math.min(8, viewer.height - 1));
  pointer('pointerdown', view, c0.x - 0.4 * viewer.scale(), c0.y - 0.4 * viewer.scale());
  pointer('pointermove', view, c1.x, c1.y);
  pointer('pointerup', view, c1.x, c1.y);
  const crop = viewer.crop;
  check('dragging with the crop tool defines the crop', crop && crop.x === 2 && crop.y === 3 &&
        crop.w === Math.min(9, viewer.width - 1) - 1 && crop.h === Math.min(8, viewer.height - 1) - 2,
        JSON.stringify(crop));
  check('drawing a crop does not pan', viewer.panX === panBefore[0] && viewer.panY === panBefore[1]);
  if (crop) checkCrops(viewer, check, send, key);
  send(viewer.cropButton, new MouseEvent('click', {bubbles: true}));
  checkMissingImage(viewer, shown, check, send);
  checkUnknownSigma(viewer, shown, check, send, pointer, kind, q);
}

function checkCrops(viewer, check, send, key) {
  const cropCanvases = Array.from(viewer.cropsRoot.querySelectorAll('canvas.crop-image'));
  const withImage = viewer.buttons.filter((bt, k) => viewer.entry(k).rgb).length;
  check('the crop shows for every image side by side',
        viewer.cropsRoot.querySelectorAll('figure.crop').length === viewer.count() &&
        cropCanvases.length === withImage && cropCanvases.every((c) => drawnPixels(c) > 0),
        cropCanvases.length + ' crops of ' + withImage + ' images');
  check('each crop states its relMSE', viewer.cropsRoot.textContent.includes('relMSE over the crop'));
  const links = Array.from(viewer.cropsRoot.querySelectorAll('a.crop-png'));
  if (links.length === 0) {
    check('a crop saves as a PNG of its pixels', false, 'no PNG links');
    return;
  }
  // The test keeps the browser from saving files: the links' own handlers still run.
  const noDownload = (event) => event.preventDefault();
  window.addEventListener('click', noDownload, true);
  send(links[0], new MouseEvent('click', {bubbles: true, cancelable: true}));
  const size = pngSize(links[0].href);
  check('a crop saves as a PNG of its pixels', size && size.width === links[0].pngCanvas.width &&
        size.height === links[0].pngCanvas.height && links[0].download.endsWith('.png'),
        JSON.stringify(size) + ' ' + links[0].download);
  send(viewer.cropsRoot.querySelector('button.save-crops'), new MouseEvent('click', {bubbles: true}));
  const saved = Array.from(viewer.cropsRoot.querySelectorAll('a.crop-png'));
  check('save all prepares a PNG for every crop', saved.length > 0 && saved.every((l) => pngSize(l.href)),
        saved.filter((l) => pngSize(l.href)).length + ' of ' + saved.length);
  window.removeEventListener('click', noDownload, true);
  const before = fingerprint(viewer.cropsRoot.querySelector('canvas.crop-image'));
  key('e');
  check('crops follow the exposure',
        fingerprint(viewer.cropsRoot.querySelector('canvas.crop-image')) !== before);
  key('Escape');
  check('Escape removes the crop', viewer.crop === null &&
        viewer.cropsRoot.querySelectorAll('canvas').length === 0);
}

function checkMissingImage(viewer, shown, check, send) {
  const view = viewer.view;
  // An image that could not run: its caption says why, nothing of the image before stays,
  // and the message on the pane is wrapped to fit.
  const missing = viewer.buttons.findIndex((bt, k) => k > 0 && !viewer.entry(k).rgb);
  if (missing > 0) {
    send(viewer.buttons[shown], new MouseEvent('click', {bubbles: true}));
    send(viewer.buttons[missing], new MouseEvent('click', {bubbles: true}));
    const caption = viewer.viewCaption.textContent;
    const note = viewer.entry(missing).note;
    check('a variant that could not run says why, without the stale caption',
          caption.includes(note) && !caption.includes('seed') && !caption.includes('relMSE'), caption);
    // In the narrow left side of a split the message must wrap.
    viewer.compareSelect.value = String(shown);
    send(viewer.compareSelect, new Event('change', {bubbles: true}));
    send(viewer.splitInput, new MouseEvent('click', {bubbles: true}));
    const lines = view.messageLines || [];
    check('its message fits the pane', lines.length > 0 && lines.every((l) => l.width <= l.room) &&
          lines.map((l) => l.text).join(' ').replace(/\s+/g, '') ===
          (viewer.entry(missing).label + ': ' + note).replace(/\s+/g, ''),
          lines.map((l) => l.text).join(' / '));
    send(viewer.splitInput, new MouseEvent('click', {bubbles: true}));
  }

}

function checkUnknownSigma(viewer, shown, check, send, pointer, kind, q) {
  const view = viewer.view;
  // σ not known (fewer than two seeds with an image): the readout says so, the Z map says why.
  send(viewer.buttons[shown], new MouseEvent('click', {bubbles: true}));
  const image = viewer.scene.budgets[viewer.budget].images[shown - 1];
  const kept = [image.sigma, image.sigma_problem];
  image.sigma = '';
  image.sigma_problem = 'one seed with an image: no spread over seeds';
  viewer.decoded.clear();
  viewer.cache.clear();
  kind('z');
  pointer('pointermove', view, q.x, q.y);
  check('without σ the readout says "not known"', viewer.readout.textContent.includes('not known (one seed'),
        viewer.readout.textContent);
  check('without σ the Z map says why', viewer.errorCaption.textContent.includes('Z not known'),
        viewer.errorCaption.textContent);
  [image.sigma, image.sigma_problem] = kept;
  viewer.decoded.clear();
  viewer.cache.clear();
  kind('relmse');
}

function checkPlots(check) {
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
  // Label placement on crowded points, independent of the measured data (whose timings
  // differ per run): five labels on points 3 px apart must land apart or be left out.
  const crowded = document.createElement('canvas');
  crowded.width = 240;
  crowded.height = 120;
  const crowdedLabels = [0, 1, 2, 3, 4].map((i) => ({text: 'variant ' + i + ' 8 spp',
                                                      x: 100 + 3 * i, y: 60 + 3 * i}));
  placeLabels(crowded, crowded.getContext('2d'), crowdedLabels,
              {left: 0, top: 0, right: crowded.width, bottom: crowded.height});
  const placed = crowded.labelBoxes || [];
  const clash = placed.some((a, i) => placed.slice(i + 1).some((b) =>
      a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom)) ||
      placed.some((b) => crowdedLabels.some((l) =>
          b.left < l.x + 4 && l.x - 4 < b.right && b.top < l.y + 4 && l.y - 4 < b.bottom));
  check('labels around crowded points neither overlap nor cover a point',
        placed.length > 0 && !clash && placed.length + crowded.labelsLeftOut === 5,
        placed.length + ' placed, ' + crowded.labelsLeftOut + ' left out');
  if (!data) return;
  // Speed–accuracy labels name variant and budget and never overlap.
  document.querySelectorAll('canvas.plot[data-plot="speed"]').forEach((canvas) => {
    const scene = data.scenes[Number(canvas.dataset.scene)];
    const boxes = canvas.labelBoxes || [];
    const names = scene.variants.map((v) => v.label);
    const budgets = scene.budgets.map((b) => b.label);
    let overlap = '';
    boxes.forEach((a, i) => boxes.slice(i + 1).forEach((b) => {
      if (a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom)
        overlap = a.text + ' / ' + b.text;
    }));
    check('speed–accuracy labels of scene ' + scene.key + ' do not overlap',
          boxes.length > 0 && !overlap, overlap || boxes.length + ' labels');
    check('speed–accuracy labels of scene ' + scene.key + ' name variant and budget',
          boxes.every((b) => names.some((n) => b.text.startsWith(n + ' ')) &&
                             budgets.some((l) => b.text.endsWith(' ' + l))),
          boxes.map((b) => b.text).join(', '));
  });
  // The legend names the colours of all three plots: above them, across their width.
  document.querySelectorAll('div.plots').forEach((plots, i) => {
    const legend = plots.previousElementSibling;
    const ok = legend && legend.classList.contains('legend') &&
               legend.getBoundingClientRect().bottom <= plots.getBoundingClientRect().top &&
               legend.getBoundingClientRect().width >= 0.9 * plots.getBoundingClientRect().width;
    check('the legend of plots ' + i + ' spans all three plots', ok);
  });
}

// The page uses a wide screen, the robustness table neither scrolls sideways nor has tall rows,
// and stress failures are explained at the top.
function checkLayout(check, viewer) {
  const page = document.documentElement;
  check('the page does not scroll sideways', page.scrollWidth <= window.innerWidth + 1,
        page.scrollWidth + ' px in a ' + window.innerWidth + ' px window');
  if (viewer) {
    const used = viewer.view.getBoundingClientRect().width + viewer.error.getBoundingClientRect().width;
    check('the viewer uses the width of the window', used >= 0.6 * window.innerWidth,
          Math.round(used) + ' of ' + window.innerWidth + ' px');
    const row = viewer.view.getBoundingClientRect();
    check('image, error map and colour bar sit side by side',
          [viewer.error, viewer.colourBar].every((c) => Math.abs(c.getBoundingClientRect().top - row.top) < 2),
          [viewer.view, viewer.error, viewer.colourBar].map((c) => Math.round(c.getBoundingClientRect().top)).join(', '));
  }
  const table = document.querySelector('table.stress');
  if (table) {
    const rows = Array.from(table.querySelectorAll('tr'));
    const tallest = rows.reduce((a, r) => (r.getBoundingClientRect().height >
                                            a.getBoundingClientRect().height ? r : a), rows[0]);
    const height = tallest.getBoundingClientRect().height;
    check('robustness rows are at most a few lines tall', height <= 100,
          Math.round(height) + ' px: ' + tallest.textContent.slice(0, 80));
    const overflowing = Array.from(table.querySelectorAll('td, th'))
                            .filter((c) => c.scrollWidth > c.clientWidth + 1).length;
    check('the robustness table fits the page',
          table.getBoundingClientRect().right <= window.innerWidth + 1 && overflowing === 0,
          Math.round(table.getBoundingClientRect().right) + ' of ' + window.innerWidth + ' px, ' +
          overflowing + ' cells overflowing');
    const fails = table.querySelectorAll('tr.stress-fail').length;
    const known = table.querySelectorAll('tr.stress-known_limit').length;
    const banner = document.getElementById('stress-banner');
    const first = document.querySelector('section');
    check('the stress banner comes first and counts known limits and new failures',
          banner && first && (banner.compareDocumentPosition(first) & Node.DOCUMENT_POSITION_FOLLOWING) &&
          banner.textContent.includes((fails + known) + ' of ' + (rows.filter((r) => r.className.startsWith('stress-') && r.className !== 'stress-case').length) + ' stress rows fail') &&
          banner.textContent.includes(known + (known === 1 ? ' is a known limit' : ' are known limits')) &&
          banner.textContent.includes(fails + (fails === 1 ? ' is not a known limit' : ' are not known limits')) &&
          banner.textContent.includes('docs/stress.md'), banner ? banner.textContent : 'no banner');
  }
}
