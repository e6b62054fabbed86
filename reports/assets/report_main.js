// gibench report page, start-up: the image viewers and the plots are drawn from the JSON in
// #gibench-data (written by reports/report_html.cpp). No network, no library: the page must
// work from file:// in a paper's supplement years from now.
//
// The page's script is the assets concatenated in this order inside one function (see
// report_html.cpp): dom_helpers.js, hdr_image.js, image_viewer.js, plots.js, self_test.js,
// report_main.js. Only this last file runs anything at load.
//
// With #selftest in the URL, the page drives its own controls with real DOM events, reads
// the canvases back and writes a JSON verdict into #selftest-result (tests/browser_test.sh).

const pageErrors = [];
window.addEventListener('error', (event) => {
  pageErrors.push(String(event.message || event.error || 'error event'));
});
window.addEventListener('unhandledrejection', (event) => {
  pageErrors.push('unhandled rejection: ' + String(event.reason));
});

let data = null;
(async () => {
  try {
    data = JSON.parse(document.getElementById('gibench-data').textContent);
    await unpackAllImages(data);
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
    // Said on the page too: a browser without DecompressionStream shows tables but no images.
    document.body.prepend(element('p', {class: 'bad'},
                                  'The images could not be shown: ' + String(e && e.message || e)));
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
