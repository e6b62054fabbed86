// The viewer's per-pixel metrics and their colour scales (docs/report.md, "Images and error
// maps"). Every metric compares an image I with the reference R pixel by pixel:
//
//   relMSE  e(p) = 1/3 Σ_c (I_c − R_c)² / (R_c² + ε), ε from common/metrics.h (data.epsilon):
//           the per-pixel term of the relMSE the tables report; viridis, log₁₀ scale.
//   diff    d(p) = 1/3 Σ_c (I_c − R_c): the signed difference of the RGB mean; blue where I is
//           darker than the reference, red where brighter, on a scale symmetric about 0.
//   z       z(p) = d(p) / √(σ_I(p)² + σ_R(p)²): the difference in standard errors. σ_I is the
//           standard deviation over the seeds of the RGB mean (the embedded `sigma`), σ_R the
//           reference's standard error of its RGB mean, bounded above by the mean over R, G, B
//           of √(variance of the mean) (exact when the channels are fully correlated, so |z| is
//           overstated by the reference's part). With k seeds σ_I has k − 1 degrees of freedom,
//           so z is heavy-tailed, roughly Student's t with k − 1 degrees of freedom.

const ERROR_KINDS = ['relmse', 'diff', 'z'];
const ERROR_KIND_NAMES = {
  relmse: 'relMSE (log)', diff: 'signed difference I − R', z: 'Z-score',
};
const Z_LIMIT = 4;  // the Z map's scale: ±4 standard errors, clipped beyond

function relErrorAt(image, reference, p, eps) {
  let sum = 0;
  for (let c = 0; c < 3; c++) {
    const r = reference[3 * p + c], d = image[3 * p + c] - r;
    sum += d * d / (r * r + eps);
  }
  return sum / 3;
}
function rgbMeanAt(image, p) { return (image[3 * p] + image[3 * p + 1] + image[3 * p + 2]) / 3; }
function diffAt(image, reference, p) { return rgbMeanAt(image, p) - rgbMeanAt(reference, p); }
// The reference's standard error of its RGB mean (an upper bound, see above), or NaN without
// variance channels.
function referenceSigmaAt(variance, p) {
  if (!variance) return NaN;
  let sum = 0;
  for (let c = 0; c < 3; c++) sum += Math.sqrt(Math.max(variance[3 * p + c], 0));
  return sum / 3;
}
function zAt(image, reference, sigma, variance, p) {
  if (!sigma) return NaN;
  const sr = variance ? referenceSigmaAt(variance, p) : 0;
  const s = Math.sqrt(sigma[p] * sigma[p] + sr * sr);
  const d = diffAt(image, reference, p);
  return s > 0 ? d / s : (d === 0 ? 0 : NaN);
}

// The smallest of 1, 2, 5 × 10^k at or above v (v > 0).
function niceCeil(v) {
  const decade = Math.pow(10, Math.floor(Math.log10(v)));
  for (const m of [1, 2, 5, 10]) if (m * decade >= v * (1 - 1e-9)) return m * decade;
  return 10 * decade;
}
function percentile(sorted, q) { return sorted[Math.floor(q * (sorted.length - 1))]; }

// ColorBrewer RdBu (11 classes), from blue (t = 0, negative) through white to red (t = 1):
// diverging, colour-blind safe, and white exactly at 0.
const RDBU = [
  [5, 48, 97], [33, 102, 172], [67, 147, 195], [146, 197, 222], [209, 229, 240],
  [247, 247, 247], [253, 219, 199], [244, 165, 130], [214, 96, 77], [178, 24, 43],
  [103, 0, 31],
];
function diverging(t) {
  const x = Math.min(Math.max(t, 0), 1) * (RDBU.length - 1);
  const i = Math.min(Math.floor(x), RDBU.length - 2);
  const f = x - i;
  const a = RDBU[i], b = RDBU[i + 1];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
}
const UNKNOWN_COLOUR = [128, 128, 128];  // a pixel whose metric is not known (NaN)

// A colour scale: how a value maps to a colour, its ticks, and what the bar says.
// relmse: {lo, hi} in decades; diff: {limit}; z: fixed ±Z_LIMIT.
function errorScale(kind, range) {
  if (kind === 'relmse') {
    const [lo, hi] = range;
    const ticks = [];
    for (let d = lo; d <= hi; d++) ticks.push({t: (d - lo) / (hi - lo), label: '1e' + d});
    return {
      kind, title: 'relMSE per pixel, log₁₀ scale', short: 'relMSE (log₁₀)', ticks,
      colour: (v) => viridis(v > 0 ? (Math.log10(v) - lo) / (hi - lo) : 0),
      bar: (t) => viridis(t),
    };
  }
  const limit = kind === 'z' ? Z_LIMIT : range;
  const fmt = (v) => (v === 0 ? '0' : (v > 0 ? '+' : '−') + formatNumber(Math.abs(v)));
  const ticks = [-1, -0.5, 0, 0.5, 1].map((f) => ({t: (f + 1) / 2, label: fmt(f * limit)}));
  return {
    kind, limit, ticks,
    title: kind === 'z'
        ? 'Z = (I − R) / √(σ_I² + σ_R²) of the RGB mean, linear, ±' + Z_LIMIT + ' (clipped)'
        : 'signed difference I − R of the RGB mean, linear, symmetric ±' + formatNumber(limit) +
          ' (blue: darker than the reference, red: brighter)',
    short: kind === 'z' ? 'Z, linear ±' + Z_LIMIT : 'I − R, linear ±' + formatNumber(limit),
    colour: (v) => (isNaN(v) ? UNKNOWN_COLOUR : diverging((v / limit + 1) / 2)),
    bar: (t) => diverging(t),
  };
}

// The colour bar: the scale's colours bottom (t = 0) to top, its ticks and its short title.
function drawColourBar(canvas, scale) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = PAPER;
  ctx.fillRect(0, 0, w, h);
  const top = 10, bottom = h - 10, left = 18;
  for (let y = top; y < bottom; y++) {
    const [r, g, b] = scale.bar(1 - (y - top) / (bottom - top));
    ctx.fillStyle = 'rgb(' + r + ',' + g + ',' + b + ')';
    ctx.fillRect(left, y, 16, 1);
  }
  ctx.fillStyle = '#000000';
  ctx.font = '11px sans-serif';
  ctx.textBaseline = 'middle';
  ctx.textAlign = 'left';
  for (const tick of scale.ticks) {
    const y = bottom - tick.t * (bottom - top);
    ctx.fillRect(left + 16, y, 4, 1);
    ctx.fillText(tick.label, left + 22, y);
  }
  // The metric, written along the bar so it is never read without its scale.
  ctx.save();
  ctx.translate(9, (top + bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText(scale.short, 0, 0);
  ctx.restore();
}
