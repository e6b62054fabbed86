// HDR images on the page: IEEE half RGB (packed, reports/half_float.h) decoded to floats, the sRGB
// transfer function for tone mapping (display = sRGB_OETF(linear × 2^exposure)), and the
// viridis colour map of the error maps.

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

// The packing of reports/half_float.h undone: base64, then zlib inflate by the browser's own
// DecompressionStream (no library, works from file://), then the low-byte and high-byte
// planes joined into halves.
async function unpackHalves(text) {
  const binary = atob(text);
  const deflated = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) deflated[i] = binary.charCodeAt(i);
  const stream = new Blob([deflated]).stream().pipeThrough(new DecompressionStream('deflate'));
  const planes = new Uint8Array(await new Response(stream).arrayBuffer());
  const n = planes.length >> 1;
  const out = new Float32Array(n);
  for (let i = 0; i < n; i++) out[i] = HALF_TO_FLOAT[planes[i] | (planes[n + i] << 8)];
  return out;
}

// Every packed image of the page's data unpacked in place (a Float32Array where the text
// was), before any viewer draws.
async function unpackAllImages(data) {
  const jobs = [];
  const unpack = (owner, key) => {
    if (typeof owner[key] === 'string' && owner[key] !== '')
      jobs.push(unpackHalves(owner[key]).then((values) => { owner[key] = values; }));
  };
  for (const scene of data.scenes) {
    if (!scene.reference) continue;
    unpack(scene.reference, 'rgb');
    unpack(scene.reference, 'variance');
    for (const budget of scene.budgets || [])
      for (const image of budget.images || []) {
        unpack(image, 'rgb');
        unpack(image, 'sigma');
      }
  }
  await Promise.all(jobs);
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
