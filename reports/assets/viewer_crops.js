// Crops (docs/report.md, "Image viewer"): the region drawn with the crop tool, shown for the
// reference and every variant side by side at the viewer's exposure and budget — the usual
// paper figure — each above its error-map crop, with the crop's mean relMSE, and saved as
// PNG files (links with a download name; pixels enlarged by a whole factor, no smoothing).

const CROP_SIZE = 192;  // CSS pixels of a crop's longer side, at most

function safeFileName(text) { return String(text).replace(/[^A-Za-z0-9._-]+/g, '_'); }

// A canvas with `source`'s crop region enlarged by a whole factor, nearest neighbour.
function cropCanvas(source, crop, factor, cls) {
  const canvas = element('canvas', {class: cls, width: String(crop.w * factor),
                                    height: String(crop.h * factor), 'data-background': BACKGROUND});
  const ctx = canvas.getContext('2d');
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(source, crop.x, crop.y, crop.w, crop.h, 0, 0, crop.w * factor, crop.h * factor);
  return canvas;
}

// A link that saves `canvas` as a PNG file; the PNG is encoded when the link is clicked, so
// dragging the exposure slider does not encode every crop.
function pngLink(canvas, name, text) {
  const a = element('a', {class: 'crop-png', download: name, href: '#'}, text);
  a.addEventListener('click', () => { a.href = canvas.toDataURL('image/png'); });
  a.pngCanvas = canvas;
  return a;
}

Viewer.prototype.renderCrops = function () {
  const root = this.cropsRoot;
  root.textContent = '';
  const crop = this.crop;
  if (!crop) {
    root.appendChild(element('p', {class: 'crop-hint'},
                             'Crops: choose the crop tool (key c) or hold Shift, then drag on the ' +
                             'image; the crop is shown here for every image side by side and can ' +
                             'be saved as PNG. Escape removes it.'));
    return;
  }
  const budget = this.scene.budgets[this.budget];
  const head = element('div', {class: 'crop-head'},
                       'Crop x ' + crop.x + '–' + (crop.x + crop.w - 1) + ', y ' + crop.y + '–' +
                       (crop.y + crop.h - 1) + ' (' + crop.w + ' × ' + crop.h + ' pixels) at ' +
                       budget.label + ', exposure ' + (this.exposure >= 0 ? '+' : '') +
                       this.exposure.toFixed(2) + ' EV, error map: ' + ERROR_KIND_NAMES[this.errorKind] + ' ');
  const saveAll = element('button', {type: 'button', class: 'save-crops'}, 'save all as PNG');
  saveAll.addEventListener('click', () => {
    root.querySelectorAll('a.crop-png').forEach((a) => a.click());
  });
  head.appendChild(saveAll);
  const clear = element('button', {type: 'button', class: 'clear-crop'}, 'remove crop (Esc)');
  clear.addEventListener('click', () => this.setCrop(null));
  head.appendChild(clear);
  root.appendChild(head);

  const factor = Math.max(1, Math.floor(CROP_SIZE / Math.max(crop.w, crop.h)));
  const strip = element('div', {class: 'crop-strip'});
  const eps = data.epsilon;
  const reference = this.entry(0);
  const base = safeFileName(this.scene.key) + '-' + safeFileName(budget.label);
  const where = crop.x + '_' + crop.y + '_' + crop.w + 'x' + crop.h;
  for (let k = 0; k < this.count(); k++) {
    const e = this.entry(k);
    const figure = element('figure', {class: 'crop'});
    const image = this.imageCanvas(k);
    if (!image) {
      figure.appendChild(element('p', {class: 'crop-missing'}, e.note || 'no image'));
    } else {
      const canvas = cropCanvas(image, crop, factor, 'crop-image');
      figure.appendChild(canvas);
      const map = this.errorCanvas(k);
      const mapCanvas = map ? cropCanvas(map, crop, factor, 'crop-error') : null;
      if (mapCanvas) figure.appendChild(mapCanvas);
      else figure.appendChild(element('p', {class: 'crop-missing'},
                                      this.errorValues(this.errorKind, k).why));
      let caption = e.label;
      if (k > 0) {
        let sum = 0;
        for (let y = crop.y; y < crop.y + crop.h; y++)
          for (let x = crop.x; x < crop.x + crop.w; x++)
            sum += relErrorAt(e.rgb, reference.rgb, y * this.width + x, eps);
        caption += ': relMSE over the crop ' + formatNumber(sum / (crop.w * crop.h));
      }
      const figcaption = element('figcaption', {}, caption + ' ');
      const name = base + '-' + safeFileName(e.label) + '-crop-' + where;
      figcaption.appendChild(pngLink(canvas, name + '.png', 'PNG'));
      if (mapCanvas) {
        figcaption.appendChild(document.createTextNode(' '));
        figcaption.appendChild(pngLink(mapCanvas, name + '-' + this.errorKind + '.png', 'error PNG'));
      }
      figure.appendChild(figcaption);
    }
    if (!image) figure.appendChild(element('figcaption', {}, e.label));
    strip.appendChild(figure);
  }
  root.appendChild(strip);
};
