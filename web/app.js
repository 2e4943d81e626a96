// facetdb's web page: query by upload, query by a stored model, browse the
// collection, and one page per model. Everything comes from the server's
// JSON API (docs/web.md); the views are hash routes:
//   #/                          search: drop or choose a mesh
//   #/similar/ID?k=10&kind=poly the models nearest to stored model ID
//   #/browse?label=&offset=&limit=
//   #/model/ID                  statistics, signature plot and 3D view
// Text from the server is only ever set as text (never parsed as HTML).

import { createViewer } from './viewer.js';

const FORMATS = ['off', 'ply', 'obj', 'stl'];
const $ = (id) => document.getElementById(id);
const VIEWS = ['search', 'browse', 'model', 'missing'];

const state = {
  info: null,
  labels: null,
  upload: null, // {file, name, size, k, kind, answer, answerError, glb, glbError, polygons, faces}
  route: 0, // bumped by every navigation: a slower answer for an older one is dropped
  viewers: { query: null, model: null },
  queryViewerKey: null,
  firstRoute: true,
};

// ------------------------------------------------------------ the API ----

const STATUS_WORDS = {
  400: 'The server could not use the request',
  404: 'Not found',
  405: 'The server does not allow this request',
  411: 'The server needs the size of the upload',
  413: 'The file is larger than the server accepts',
  503: 'The server is busy; try again in a moment',
  504: 'The server took too long to answer',
};

class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

/** fetch PATH; a failure of any kind becomes an ApiError with a sentence a
 *  person can read (the server's {"error": ...} message when it sent one). */
async function api(path, init) {
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, `The server cannot be reached (${e.message}).`);
  }
  if (!res.ok) {
    let detail = '';
    try {
      const body = await res.json();
      if (body && typeof body.error === 'string') detail = body.error;
    } catch {
      // not JSON: the status alone
    }
    const head = STATUS_WORDS[res.status] || `The server answered ${res.status} ${res.statusText}`.trim();
    throw new ApiError(res.status, detail ? `${head}: ${detail}` : `${head}.`);
  }
  return res;
}

async function getJSON(path, init) {
  const res = await api(path, init);
  try {
    return await res.json();
  } catch {
    throw new ApiError(res.status, `The server's answer to ${path.split('?')[0]} is not JSON.`);
  }
}

async function getBytes(path, init) {
  const res = await api(path, init);
  return { buffer: await res.arrayBuffer(), headers: res.headers };
}

// ------------------------------------------------------------ helpers ----

/** An element: h('p', {class: 'x', href: ...}, 'text', child, ...). */
function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else el.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children) {
    if (c !== null && c !== undefined) el.append(c);
  }
  return el;
}

/** A number for people: integers grouped, others to 4 significant digits. */
function num(x, digits = 4) {
  if (x === null || x === undefined || (typeof x === 'number' && Number.isNaN(x))) return '–';
  if (typeof x !== 'number') return String(x);
  if (x === 0) return '0';
  if (Number.isInteger(x) && Math.abs(x) < 1e15) return x.toLocaleString('en-US');
  const a = Math.abs(x);
  if (a >= 1e6 || a < 1e-3) return x.toExponential(2);
  return String(Number(x.toPrecision(digits)));
}

function pct(x) {
  return typeof x === 'number' ? `${num(100 * x, 3)} %` : '–';
}

function bytes(n) {
  if (n < 1024) return `${n} bytes`;
  if (n < 1024 * 1024) return `${num(n / 1024, 3)} KiB`;
  return `${num(n / 1024 / 1024, 3)} MiB`;
}

function ms(x) {
  return typeof x === 'number' ? `${num(x, 3)} ms` : null;
}

function extension(name) {
  const m = /\.([^./\\]+)$/.exec(name || '');
  return m ? m[1].toLowerCase() : '';
}

function thumbnailOf(id) {
  return `/api/models/${encodeURIComponent(id)}/thumbnail.png`;
}

function showError(message) {
  const box = $('error');
  box.replaceChildren(h('strong', { text: 'Error: ' }), message);
  box.hidden = false;
}

function clearError() {
  $('error').hidden = true;
  $('error').replaceChildren();
}

function setStatus(el, text, isError = false) {
  el.textContent = text;
  el.classList.toggle('is-error', isError);
}

/** A picture that says so when it does not load, instead of a broken icon. */
function thumbnail(src, eager) {
  const img = h('img', {
    src, alt: '', width: 256, height: 256, decoding: 'async', loading: eager ? 'eager' : 'lazy',
  });
  img.addEventListener('error', () => {
    img.replaceWith(h('span', { class: 'thumb-missing', text: 'no picture' }));
  }, { once: true });
  return img;
}

// -------------------------------------------------------------- cards ----

/** One model as a card. mode 'result': the picture queries by the model
 *  (rank and distance shown); mode 'browse': the picture opens its page. */
function card(m, mode, query = '') {
  const name = m.name || (m.path ? m.path.split('/').pop() : `model ${m.id}`);
  const page = `#/model/${m.id}`;
  const similar = `#/similar/${m.id}${query}`;
  const pic = mode === 'result'
    ? h('a', { class: 'thumb', href: similar, 'aria-label': `Find the models similar to ${name}` },
      thumbnail(m.thumbnail || thumbnailOf(m.id), true))
    : h('a', { class: 'thumb', href: page, tabindex: '-1', 'aria-hidden': 'true' }, thumbnail(thumbnailOf(m.id), false));
  const body = h('div', { class: 'card-body' });
  if (mode === 'result') {
    body.append(h('p', { class: 'rank' }, h('span', { text: `#${m.rank}` }),
      h('span', { class: 'distance', text: `distance ${num(m.distance)}` })));
  }
  body.append(
    h('h3', { class: 'name' }, h('a', { href: page, text: name })),
    h('p', { class: m.label ? 'label' : 'label unlabelled', text: m.label || 'unlabelled' }),
  );
  if (mode === 'browse') {
    body.append(h('p', { class: 'counts', text: `${num(m.faces)} faces · ${num(m.polygons)} polygons` }));
  }
  body.append(h('p', { class: 'path', title: m.path || '', text: m.path || '' }));
  if (mode === 'browse') body.append(h('p', { class: 'card-actions' }, h('a', { href: similar, text: 'Similar models' })));
  return h('li', { class: 'card', 'data-id': m.id }, pic, body);
}

// ---------------------------------------------------------- navigation ----

function parseHash() {
  const raw = location.hash.replace(/^#/, '') || '/';
  const [path, qs] = raw.split('?');
  return { parts: path.split('/').filter(Boolean), params: new URLSearchParams(qs || '') };
}

function showView(name) {
  for (const v of VIEWS) $(`view-${v}`).hidden = v !== name;
  for (const a of document.querySelectorAll('[data-nav]')) {
    const on = a.dataset.nav === name || (name === 'model' && a.dataset.nav === 'browse');
    if (on) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
  if (name !== 'search') dropViewer('query');
  if (name !== 'model') dropViewer('model');
}

function dropViewer(which) {
  if (state.viewers[which]) state.viewers[which].destroy();
  state.viewers[which] = null;
  if (which === 'query') state.queryViewerKey = null;
}

function focusTitle(id) {
  if (state.firstRoute) return; // the first view: leave focus where the browser put it
  $(id).focus();
}

async function route() {
  const token = ++state.route;
  clearError();
  const { parts, params } = parseHash();
  const first = parts[0] || '';
  try {
    if (first === '' || first === 'search') {
      showView('search');
      document.title = 'facetdb';
      renderUpload();
      focusTitle('search-title');
    } else if (first === 'similar' && /^[0-9]+$/.test(parts[1] || '') && parts.length === 2) {
      showView('search');
      focusTitle('search-title');
      await showSimilar(Number(parts[1]), params, token);
    } else if (first === 'browse' && parts.length === 1) {
      showView('browse');
      document.title = 'Browse — facetdb';
      focusTitle('browse-title');
      await showBrowse(params, token);
    } else if (first === 'model' && /^[0-9]+$/.test(parts[1] || '') && parts.length === 2) {
      showView('model');
      focusTitle('model-title');
      await showModel(Number(parts[1]), token);
    } else {
      showView('missing');
      document.title = 'No such page — facetdb';
      focusTitle('missing-title');
    }
  } catch (e) {
    if (token === state.route) showError(e.message);
  } finally {
    state.firstRoute = false;
  }
}

function queryOptions(params) {
  const k = params && params.get('k') ? params.get('k') : $('k').value;
  const kind = params && params.has('kind') ? params.get('kind') : $('kind').value;
  if ([...$('k').options].some((o) => o.value === k)) $('k').value = k;
  if ([...$('kind').options].some((o) => o.value === kind)) $('kind').value = kind;
  const q = new URLSearchParams({ k });
  if (kind) q.set('kind', kind);
  return q;
}

// ------------------------------------------------------ query results ----

/** The query panel: viewer on one side, result grid on the other. */
function renderAnswer({ title, answer, error, loading, optionsQuery }) {
  $('query-layout').hidden = false;
  $('results-title').textContent = title;
  const grid = $('results-grid');
  grid.removeAttribute('aria-busy');
  if (error) {
    setStatus($('query-status'), error, true);
    $('results-meta').textContent = '';
    grid.replaceChildren();
    return;
  }
  if (loading || !answer) {
    $('results-meta').textContent = '';
    grid.replaceChildren();
    grid.setAttribute('aria-busy', 'true');
    return;
  }
  const meta = [
    answer.kind ? `descriptor ${answer.kind}` : null,
    answer.method ? `${answer.method} search${answer.reason ? ` (${answer.reason})` : ''}` : null,
    typeof answer.models === 'number' ? `${num(answer.models)} models` : null,
    ms(answer.analyse_ms) && answer.analyse_ms > 0 ? `analysis ${ms(answer.analyse_ms)}` : null,
    ms(answer.search_ms) ? `search ${ms(answer.search_ms)}` : null,
  ].filter(Boolean);
  $('results-meta').textContent = meta.join(' · ');
  const results = Array.isArray(answer.results) ? answer.results : [];
  grid.replaceChildren(...results.map((r) => card(r, 'result', optionsQuery)));
  setStatus($('query-status'), results.length ? `${results.length} nearest models.` : 'The collection holds no models to compare with.');
}

/** (Re)create the query panel's viewer when KEY differs from the shown one. */
function queryViewer(key, label, fallbackSrc) {
  if (state.queryViewerKey === key && state.viewers.query) return null;
  dropViewer('query');
  state.viewers.query = createViewer($('query-viewer'), { label, fallbackSrc });
  state.queryViewerKey = key;
  return state.viewers.query;
}

function renderUpload() {
  const u = state.upload;
  if (!u) {
    $('query-layout').hidden = true;
    setStatus($('query-status'), '');
    return;
  }
  const title = `Nearest to ${u.name}`;
  if (u.answerError) {
    renderAnswer({ title, error: u.answerError });
  } else if (!u.answer) {
    setStatus($('query-status'), `Analysing ${u.name} (${bytes(u.size)})…`);
    renderAnswer({ title, loading: true });
  } else {
    renderAnswer({ title, answer: u.answer, optionsQuery: `?${u.options}` });
  }
  queryViewer(`upload:${u.serial}`, u.name, null);
  const viewer = state.viewers.query;
  if (!viewer.given && (u.glb || u.glbError)) {
    viewer.given = true;
    if (u.glb) viewer.show(u.glb);
    else viewer.fail(`The polygonization cannot be shown: ${u.glbError}`);
  }
  $('query-caption').replaceChildren(u.polygons !== null && u.polygons !== undefined
    ? `${u.name}: ${num(Number(u.polygons))} polygons from ${num(Number(u.faces))} faces.`
    : `${u.name}: its polygonization.`);
}

let uploadSerial = 0;

function startUpload(file) {
  clearError();
  const ext = extension(file.name);
  if (!FORMATS.includes(ext)) {
    setStatus($('query-status'), `${file.name}: facetdb reads OFF, PLY, OBJ and STL files (.off, .ply, .obj, .stl).`, true);
    return;
  }
  const options = queryOptions(null);
  const u = {
    file, name: file.name, size: file.size, serial: ++uploadSerial, options: options.toString(),
    answer: null, answerError: null, glb: null, glbError: null, polygons: null, faces: null,
  };
  state.upload = u;
  const onSearch = () => parseHash().parts.length === 0 || parseHash().parts[0] === 'search';
  const update = () => {
    if (state.upload === u && onSearch()) renderUpload();
  };
  // The mesh as the form field 'mesh': its file name reaches the server,
  // whose answer and messages then name the user's file.
  const form = new FormData();
  form.append('mesh', file, file.name);
  const body = { method: 'POST', body: form };
  options.set('format', ext);
  getJSON(`/api/query?${options}`, body)
    .then((a) => { u.answer = a; }, (e) => { u.answerError = e.message; })
    .finally(update);
  getBytes(`/api/polygonize?format=${ext}`, body)
    .then((r) => {
      u.glb = r.buffer;
      u.polygons = r.headers.get('X-Facetdb-Polygons');
      u.faces = r.headers.get('X-Facetdb-Faces');
    }, (e) => { u.glbError = e.message; })
    .finally(update);
  if (onSearch()) {
    renderUpload();
  } else {
    location.hash = '#/';
  }
}

async function showSimilar(id, params, token) {
  const options = queryOptions(params);
  const optionsQuery = `?${options}`;
  document.title = `Similar to model ${id} — facetdb`;
  setStatus($('query-status'), `Looking for the models similar to model ${id}…`);
  renderAnswer({ title: `Similar to model ${id}`, loading: true });
  const viewer = queryViewer(`model:${id}`, `model ${id}`, thumbnailOf(id));
  const modelP = getJSON(`/api/models/${id}`);
  const answerP = getJSON(`/api/models/${id}/similar?${options}`);
  if (viewer) {
    getBytes(`/api/models/${id}/mesh.glb`).then((r) => viewer.show(r.buffer), (e) => viewer.fail(e.message));
  }
  let model = null;
  let answer = null;
  try {
    [model, answer] = await Promise.all([modelP, answerP]);
  } catch (e) {
    if (token !== state.route) return;
    renderAnswer({ title: `Similar to model ${id}`, error: e.message });
    $('query-caption').textContent = '';
    return;
  }
  if (token !== state.route) return;
  document.title = `Similar to ${model.name} — facetdb`;
  renderAnswer({ title: `Similar to ${model.name}`, answer, optionsQuery });
  const rep = (model.reports || [])[0];
  $('query-caption').replaceChildren(
    h('a', { href: `#/model/${id}`, text: model.name }),
    rep ? `: ${num(rep.polygons)} polygons at eps ${rep.eps}, from ${num(model.faces)} faces.` : '.',
  );
}

// -------------------------------------------------------------- browse ----

async function loadLabels() {
  if (state.labels) return state.labels;
  const ans = await getJSON('/api/labels');
  state.labels = ans;
  const sel = $('browse-label');
  const keep = sel.value;
  const total = ans.labels.reduce((s, l) => s + l.models, 0) + (ans.unlabelled || 0);
  sel.replaceChildren(h('option', { value: '', text: `all labels (${num(total)})` }),
    ...ans.labels.map((l) => h('option', { value: l.label, text: `${l.label} (${num(l.models)})` })));
  sel.value = keep;
  return ans;
}

function browseHash(label, offset, limit) {
  const q = new URLSearchParams();
  if (label) q.set('label', label);
  if (offset) q.set('offset', String(offset));
  q.set('limit', String(limit));
  return `#/browse?${q}`;
}

async function showBrowse(params, token) {
  const label = params.get('label') || '';
  const limitWanted = params.get('limit') || $('browse-limit').value;
  const limit = /^[0-9]+$/.test(limitWanted) && Number(limitWanted) > 0 ? Math.min(Number(limitWanted), 500) : 24;
  const offset = /^[0-9]+$/.test(params.get('offset') || '') ? Number(params.get('offset')) : 0;
  if (![...$('browse-limit').options].some((o) => Number(o.value) === limit)) {
    $('browse-limit').append(h('option', { text: String(limit) }));
  }
  $('browse-limit').value = String(limit);
  setStatus($('browse-summary'), 'Loading…');
  $('browse-grid').setAttribute('aria-busy', 'true');
  try {
    await loadLabels();
  } catch (e) {
    if (token === state.route) showError(e.message);
  }
  if (token !== state.route) return;
  const sel = $('browse-label');
  if (label && ![...sel.options].some((o) => o.value === label)) sel.append(h('option', { value: label, text: label }));
  sel.value = label;
  const q = new URLSearchParams({ offset: String(offset), limit: String(limit) });
  if (label) q.set('label', label);
  let ans;
  try {
    ans = await getJSON(`/api/models?${q}`);
  } catch (e) {
    if (token !== state.route) return;
    $('browse-grid').replaceChildren();
    $('browse-grid').removeAttribute('aria-busy');
    setStatus($('browse-summary'), e.message, true);
    return;
  }
  if (token !== state.route) return;
  const models = ans.models || [];
  $('browse-grid').replaceChildren(...models.map((m) => card(m, 'browse')));
  $('browse-grid').removeAttribute('aria-busy');
  const of = label ? ` labelled “${label}”` : '';
  if (ans.total === 0) {
    setStatus($('browse-summary'), `No models${of}.`);
  } else if (models.length === 0) {
    setStatus($('browse-summary'), `No models on this page: there are ${num(ans.total)}${of}.`);
  } else {
    setStatus($('browse-summary'), `Models ${num(offset + 1)}–${num(offset + models.length)} of ${num(ans.total)}${of}.`);
  }
  const pages = Math.max(1, Math.ceil(ans.total / limit));
  $('browse-page').textContent = `Page ${num(Math.floor(offset / limit) + 1)} of ${num(pages)}`;
  $('browse-prev').disabled = offset === 0;
  $('browse-next').disabled = offset + limit >= ans.total;
  $('browse-prev').dataset.target = browseHash(label, Math.max(0, Math.min(offset - limit, (pages - 1) * limit)), limit);
  $('browse-next').dataset.target = browseHash(label, offset + limit, limit);
}

// --------------------------------------------------------------- model ----

function niceStep(max, count) {
  const raw = max / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

const SVG_NS = 'http://www.w3.org/2000/svg';
function s(tag, attrs = {}, text) {
  const el = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, String(v));
  if (text !== undefined) el.textContent = text;
  return el;
}

/** The signature as an SVG bar chart: each polygon's share of the area by
 *  rank (left axis), and the cumulative share (line, right axis). */
function signaturePlot(sig, name) {
  const W = 720, H = 260, L = 56, R = 56, T = 14, B = 42;
  const pw = W - L - R, ph = H - T - B;
  const shares = sig.map((p) => Math.max(0, Number(p.area_share) || 0));
  const n = shares.length;
  const max = Math.max(...shares, 1e-9);
  const step = niceStep(max, 4);
  const top = Math.ceil(max / step - 1e-9) * step;
  const y = (v) => T + ph - (v / top) * ph;
  const bw = pw / n;
  let cum = 0;
  const cums = shares.map((v) => (cum += v));
  const ten = cums[Math.min(9, n - 1)];
  const svg = s('svg', {
    viewBox: `0 0 ${W} ${H}`, class: 'sig-svg', role: 'img', 'aria-labelledby': 'sig-svg-title sig-svg-desc',
  });
  svg.append(
    s('title', { id: 'sig-svg-title' }, `Signature of ${name}`),
    s('desc', { id: 'sig-svg-desc' }, `${n} polygons, largest first: the largest holds ${pct(shares[0])} of the area, ` +
      `the largest ${Math.min(10, n)} hold ${pct(ten)}, all ${n} hold ${pct(cums[n - 1])}.`),
  );
  const grid = s('g', { class: 'sig-grid' });
  for (let v = 0; v <= top + 1e-12; v += step) {
    grid.append(s('line', { x1: L, x2: L + pw, y1: y(v), y2: y(v) }));
    grid.append(s('text', { x: L - 6, y: y(v) + 4, 'text-anchor': 'end' }, pct(v)));
  }
  for (let v = 0; v <= 1.0001; v += 0.25) {
    grid.append(s('text', { x: L + pw + 6, y: T + ph - v * ph + 4, 'text-anchor': 'start', class: 'sig-cum-label' }, `${v * 100} %`));
  }
  svg.append(grid);
  const bars = s('g', { class: 'sig-bars' });
  shares.forEach((v, i) => {
    const r = s('rect', {
      x: L + i * bw + Math.min(0.5, bw * 0.1), y: y(v), width: Math.max(0.5, bw - Math.min(1, bw * 0.2)),
      height: Math.max(0, T + ph - y(v)),
    });
    r.append(s('title', {}, `polygon ${sig[i].rank ?? i + 1}: ${pct(v)} of the area`));
    bars.append(r);
  });
  svg.append(bars);
  const pts = cums.map((c, i) => `${(L + (i + 0.5) * bw).toFixed(1)},${(T + ph - c * ph).toFixed(1)}`).join(' ');
  svg.append(s('polyline', { class: 'sig-cum', points: pts }));
  const axes = s('g', { class: 'sig-axes' });
  axes.append(s('line', { x1: L, x2: L + pw, y1: T + ph, y2: T + ph }), s('line', { x1: L, x2: L, y1: T, y2: T + ph }));
  const tickEvery = niceStep(n, 8);
  for (let r = 1; r <= n; r += r === 1 && tickEvery > 1 ? tickEvery - 1 : tickEvery) {
    axes.append(s('text', { x: L + (r - 0.5) * bw, y: T + ph + 16, 'text-anchor': 'middle' }, String(r)));
  }
  axes.append(
    s('text', { x: L + pw / 2, y: H - 6, 'text-anchor': 'middle' }, 'polygon rank (largest first)'),
    s('text', { x: 14, y: T + ph / 2, 'text-anchor': 'middle', transform: `rotate(-90 14 ${T + ph / 2})` }, 'area share'),
    s('text', { x: W - 10, y: T + ph / 2, 'text-anchor': 'middle', transform: `rotate(90 ${W - 10} ${T + ph / 2})`, class: 'sig-cum-label' }, 'cumulative'),
  );
  svg.append(axes);
  return svg;
}

async function showModel(id, token) {
  document.title = `Model ${id} — facetdb`;
  $('model-title').textContent = `Model ${id}`;
  $('model-path').textContent = 'Loading…';
  $('model-body').hidden = true;
  $('model-similar').href = `#/similar/${id}`;
  for (const el of [$('model-stats'), $('sig-plot'), $('sig-meta')]) el.replaceChildren();
  for (const t of ['model-reports', 'sig-table']) $(t).tBodies[0].replaceChildren();
  $('model-caption').textContent = '';
  dropViewer('model');
  const host = $('model-viewer');
  host.replaceChildren();
  let m;
  try {
    m = await getJSON(`/api/models/${id}`);
  } catch (e) {
    if (token !== state.route) return;
    $('model-path').textContent = '';
    throw e;
  }
  if (token !== state.route) return;
  document.title = `${m.name} — facetdb`;
  $('model-body').hidden = false;
  $('model-title').textContent = m.name;
  $('model-path').textContent = m.path;
  $('model-path').title = m.path;

  const viewer = createViewer(host, { label: m.name, fallbackSrc: thumbnailOf(id) });
  state.viewers.model = viewer;
  getBytes(`/api/models/${id}/mesh.glb`).then(
    (r) => { if (state.viewers.model === viewer) viewer.show(r.buffer); },
    (e) => { if (state.viewers.model === viewer) viewer.fail(`The 3D view cannot be loaded: ${e.message}`); },
  );
  const rep = (m.reports || [])[0];
  $('model-caption').textContent = rep
    ? `Polygonization at eps ${rep.eps}: ${num(rep.polygons)} polygons from ${num(m.faces)} faces.`
    : 'Its polygonization.';

  const stats = [
    ['label', m.label || 'unlabelled'], ['id', m.id], ['vertices', num(m.vertices)], ['faces', num(m.faces)],
    ['area', num(m.area)], ['volume', m.volume === null || m.volume === undefined ? 'none (not a closed, oriented mesh)' : num(m.volume)],
    ['hash', m.hash || '–'],
  ];
  $('model-stats').replaceChildren(...stats.flatMap(([k, v]) => [h('dt', { text: k }), h('dd', { text: String(v) })]));
  $('model-reports').tBodies[0].replaceChildren(...(m.reports || []).map((r) => h('tr', {},
    ...[r.eps, r.polygons, r.vertices, r.A, r.V, r.dA_percent, r.dV_percent, r.Ps, r.C].map((v) => h('td', { text: num(v) })))));

  const sig = Array.isArray(m.signature) ? m.signature : [];
  if (sig.length === 0) {
    $('sig-meta').textContent = 'No signature is stored for this model.';
  } else {
    $('sig-meta').textContent = `The ${num(sig.length)} largest polygons${rep ? ` at eps ${rep.eps}` : ''}, ` +
      'each one\'s share of the total area, and the running sum.';
    $('sig-plot').replaceChildren(signaturePlot(sig, m.name));
    $('sig-table').tBodies[0].replaceChildren(...sig.map((p) => h('tr', {},
      ...[p.rank, pct(p.area_share), num(p.perimeter), num(p.vertices), num(p.holes), num(p.compactness),
        num(p.elongation)].map((v) => h('td', { text: String(v) })))));
  }
}

// ---------------------------------------------------------------- start ----

async function loadInfo() {
  try {
    const info = await getJSON('/api/info');
    state.info = info;
    const parts = [`${num(info.models)} models`];
    if (typeof info.classes === 'number') parts.push(`${num(info.classes)} labels`);
    if (info.generation !== undefined) parts.push(`generation ${info.generation}`);
    $('db-info').textContent = parts.join(' · ');
    const kinds = info.kinds || Object.keys(info.index_files || {});
    const sel = $('kind');
    const keep = sel.value;
    if (kinds.length) {
      sel.replaceChildren(...kinds.map((k) => h('option', { value: k, text: k })));
      sel.value = kinds.includes(keep) ? keep : (info.default_kind || kinds[0]);
    }
  } catch (e) {
    $('db-info').textContent = 'database unavailable';
    showError(e.message);
  }
}

function wire() {
  // The skip link must not change the hash: the hash is the route.
  document.querySelector('.skip').addEventListener('click', (e) => {
    e.preventDefault();
    $('main').focus();
  });
  const input = $('mesh-file');
  input.addEventListener('change', () => {
    const f = input.files && input.files[0];
    if (f) startUpload(f);
    input.value = ''; // choosing the same file again is a new query
  });
  const drop = $('drop');
  const over = (on) => (e) => {
    e.preventDefault();
    drop.classList.toggle('over', on);
  };
  drop.addEventListener('dragenter', over(true));
  drop.addEventListener('dragover', over(true));
  drop.addEventListener('dragleave', over(false));
  // A file dropped anywhere on the page is a query (not a navigation to it).
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const f = e.dataTransfer && e.dataTransfer.files[0];
    if (f) startUpload(f);
  });
  $('query-form').addEventListener('submit', (e) => e.preventDefault());
  for (const id of ['k', 'kind']) {
    $(id).addEventListener('change', () => {
      const { parts } = parseHash();
      if (parts[0] === 'similar') {
        location.hash = `#/similar/${parts[1]}?${queryOptions(null)}`;
      } else if (state.upload) {
        startUpload(state.upload.file);
      }
    });
  }
  $('browse-form').addEventListener('submit', (e) => e.preventDefault());
  const browseTo = () => {
    location.hash = browseHash($('browse-label').value, 0, Number($('browse-limit').value));
  };
  $('browse-label').addEventListener('change', browseTo);
  $('browse-limit').addEventListener('change', browseTo);
  for (const id of ['browse-prev', 'browse-next']) {
    $(id).addEventListener('click', () => {
      if ($(id).dataset.target) location.hash = $(id).dataset.target;
    });
  }
  window.addEventListener('hashchange', route);
}

wire();
loadInfo().then(route);
