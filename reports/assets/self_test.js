// The page's self-test (#selftest): real DOM events drive a viewer, canvases are read back
// with getImageData, and the verdict goes into #selftest-result for tests/browser_test.sh.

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
