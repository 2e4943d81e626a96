// The page's 3D view: a binary glTF (.glb) parser and a small WebGL viewer.
//
// parseGLB reads what facetdb's mesh.glb and /api/polygonize write (and any
// plain glTF 2.0 triangle mesh stored in the GLB's own binary chunk):
// POSITION, COLOR_0 (float, or normalised unsigned byte/short; VEC3 or VEC4)
// and indices (unsigned byte, short or int) of every triangle primitive of
// every mesh. Node transforms, textures, sparse accessors and external
// buffers are not used: facetdb writes none of them.
//
// createViewer draws the triangles flat per polygon (normals averaged over
// the triangles that share a vertex; facetdb gives each polygon its own
// vertices, so a polygon is lit as the plane it is), lit by a light that
// follows the camera, both sides of every face lit alike. Drag to orbit,
// wheel or pinch to zoom, arrow keys and +/- from the keyboard, double-click
// or Home to reset. Without WebGL it shows the fallback picture it is given.

const GLB_MAGIC = 0x46546c67; // "glTF"
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;
const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
const TYPED = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};
const NORMALIZE = { 5120: 127, 5121: 255, 5122: 32767, 5123: 65535 };
const GREY = [0.72, 0.74, 0.78];

/** Parse a .glb. Returns {positions: Float32Array (xyz), colors: Float32Array
 *  (rgb) | null, indices: Uint32Array (three per triangle), triangles,
 *  vertices}. Throws an Error naming the byte offset or the glTF object at
 *  fault for anything it cannot read. */
export function parseGLB(buffer) {
  const n = buffer.byteLength;
  if (n < 20) throw new Error(`not a binary glTF file: ${n} bytes`);
  const dv = new DataView(buffer);
  if (dv.getUint32(0, true) !== GLB_MAGIC) throw new Error('not a binary glTF file: byte 0 is not "glTF"');
  const version = dv.getUint32(4, true);
  if (version !== 2) throw new Error(`binary glTF version ${version}: only version 2 is read`);
  const total = dv.getUint32(8, true);
  if (total > n) throw new Error(`binary glTF declares ${total} bytes at byte 8, but ${n} arrived`);
  const jsonLen = dv.getUint32(12, true);
  if (dv.getUint32(16, true) !== CHUNK_JSON) throw new Error('binary glTF: the chunk at byte 12 is not JSON');
  if (20 + jsonLen > total) throw new Error(`binary glTF: the JSON chunk at byte 12 runs past the end (${jsonLen} bytes)`);
  let gltf;
  try {
    gltf = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 20, jsonLen)));
  } catch (e) {
    throw new Error(`binary glTF: the JSON chunk at byte 20 does not parse (${e.message})`);
  }
  let bin = null;
  const binAt = 20 + jsonLen + ((4 - (jsonLen % 4)) % 4);
  if (binAt + 8 <= total) {
    const binLen = dv.getUint32(binAt, true);
    if (dv.getUint32(binAt + 4, true) !== CHUNK_BIN) throw new Error(`binary glTF: the chunk at byte ${binAt} is not BIN`);
    if (binAt + 8 + binLen > total) throw new Error(`binary glTF: the BIN chunk at byte ${binAt} runs past the end (${binLen} bytes)`);
    bin = new DataView(buffer, binAt + 8, binLen);
  }

  const accessors = gltf.accessors || [];
  const views = gltf.bufferViews || [];
  // One accessor as a flat typed array: a view of the file when its
  // elements are packed and aligned (facetdb writes them so), a copy
  // otherwise; normalised integers become floats in [-1, 1].
  function read(index, what) {
    const acc = accessors[index];
    if (!acc) throw new Error(`glTF: ${what} names accessor ${index}, which does not exist`);
    if (acc.sparse) throw new Error(`glTF: accessor ${index} (${what}) is sparse, which this viewer does not read`);
    const comps = COMPONENTS[acc.type];
    const Typed = TYPED[acc.componentType];
    if (!comps || !Typed) throw new Error(`glTF: accessor ${index} (${what}) has type ${acc.type}/${acc.componentType}`);
    const size = Typed.BYTES_PER_ELEMENT;
    const count = acc.count;
    if (!Number.isInteger(count) || count < 0) throw new Error(`glTF: accessor ${index} (${what}) has count ${count}`);
    const view = views[acc.bufferView];
    if (!view) throw new Error(`glTF: accessor ${index} (${what}) has no buffer view`);
    if ((view.buffer || 0) !== 0 || !bin) throw new Error(`glTF: accessor ${index} (${what}) is not in the file's binary chunk`);
    const elem = comps * size;
    const stride = view.byteStride || elem;
    const start = (view.byteOffset || 0) + (acc.byteOffset || 0);
    const viewEnd = (view.byteOffset || 0) + view.byteLength;
    if (viewEnd > bin.byteLength || (count > 0 && start + stride * (count - 1) + elem > viewEnd)) {
      throw new Error(`glTF: accessor ${index} (${what}) reads past the end of its buffer view`);
    }
    let out;
    const at = bin.byteOffset + start;
    if (stride === elem && at % size === 0) {
      out = new Typed(bin.buffer, at, count * comps);
    } else {
      out = new Typed(count * comps);
      const get = {
        5120: (o) => bin.getInt8(o), 5121: (o) => bin.getUint8(o),
        5122: (o) => bin.getInt16(o, true), 5123: (o) => bin.getUint16(o, true),
        5125: (o) => bin.getUint32(o, true), 5126: (o) => bin.getFloat32(o, true),
      }[acc.componentType];
      for (let i = 0, k = 0; i < count; i++) {
        const base = start + i * stride;
        for (let c = 0; c < comps; c++) out[k++] = get(base + c * size);
      }
    }
    if (acc.normalized && NORMALIZE[acc.componentType]) {
      const scale = NORMALIZE[acc.componentType];
      const f = new Float32Array(out.length);
      for (let i = 0; i < out.length; i++) f[i] = Math.max(out[i] / scale, -1);
      out = f;
    }
    return { data: out, comps, count };
  }

  // Every triangle primitive, checked, then copied into one mesh.
  const prims = [];
  let nv = 0;
  let ni = 0;
  let anyColor = false;
  (gltf.meshes || []).forEach((mesh, mi) => {
    (mesh.primitives || []).forEach((prim, pi) => {
      const where = `mesh ${mi} primitive ${pi}`;
      if (prim.mode !== undefined && prim.mode !== 4) return; // points, lines, strips: not drawn
      const attrs = prim.attributes || {};
      if (attrs.POSITION === undefined) throw new Error(`glTF: ${where} has no POSITION`);
      const p = read(attrs.POSITION, `${where} POSITION`);
      if (p.comps !== 3) throw new Error(`glTF: ${where} POSITION is not VEC3`);
      for (let i = 0; i < p.data.length; i++) {
        if (!Number.isFinite(p.data[i])) throw new Error(`glTF: ${where} POSITION ${Math.floor(i / 3)} is not finite`);
      }
      let c = null;
      if (attrs.COLOR_0 !== undefined) {
        c = read(attrs.COLOR_0, `${where} COLOR_0`);
        if (c.count !== p.count || c.comps < 3) throw new Error(`glTF: ${where} COLOR_0 does not match POSITION`);
        anyColor = true;
      }
      let ix = null;
      if (prim.indices !== undefined) {
        ix = read(prim.indices, `${where} indices`);
        if (ix.comps !== 1) throw new Error(`glTF: ${where} indices are not SCALAR`);
      }
      const n = ix ? ix.count - (ix.count % 3) : p.count - (p.count % 3);
      for (let i = 0; ix && i < n; i++) {
        if (ix.data[i] >= p.count) throw new Error(`glTF: ${where} index ${i} is ${ix.data[i]}, past its ${p.count} vertices`);
      }
      prims.push({ p, c, ix, n });
      nv += p.count;
      ni += n;
    });
  });
  if (ni === 0) throw new Error('glTF: the file holds no triangles');
  const positions = new Float32Array(3 * nv);
  const colors = anyColor ? new Float32Array(3 * nv) : null;
  const indices = new Uint32Array(ni);
  let vb = 0;
  let ib = 0;
  for (const { p, c, ix, n } of prims) {
    positions.set(p.data, 3 * vb);
    if (colors) {
      for (let i = 0; i < p.count; i++) {
        for (let k = 0; k < 3; k++) colors[3 * (vb + i) + k] = c ? c.data[c.comps * i + k] : GREY[k];
      }
    }
    for (let i = 0; i < n; i++) indices[ib + i] = vb + (ix ? ix.data[i] : i);
    vb += p.count;
    ib += n;
  }
  return { positions, colors, indices, triangles: ni / 3, vertices: nv };
}

/** Area-weighted vertex normals of an indexed triangle mesh. */
function vertexNormals(pos, idx) {
  const nrm = new Float32Array(pos.length);
  for (let t = 0; t < idx.length; t += 3) {
    const a = 3 * idx[t], b = 3 * idx[t + 1], c = 3 * idx[t + 2];
    const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
    const vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    nrm[a] += nx; nrm[a + 1] += ny; nrm[a + 2] += nz;
    nrm[b] += nx; nrm[b + 1] += ny; nrm[b + 2] += nz;
    nrm[c] += nx; nrm[c + 1] += ny; nrm[c + 2] += nz;
  }
  for (let i = 0; i < nrm.length; i += 3) {
    const l = Math.hypot(nrm[i], nrm[i + 1], nrm[i + 2]) || 1;
    nrm[i] /= l; nrm[i + 1] /= l; nrm[i + 2] /= l;
  }
  return nrm;
}

// Column-major 4x4 matrices, as WebGL takes them.
function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
}
function multiply(a, b) {
  const o = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      o[c * 4 + r] = s;
    }
  }
  return o;
}
// Camera at distance d looking at the origin after turning the model by yaw
// (about y) then pitch (about x).
function viewMatrix(yaw, pitch, d) {
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  return new Float32Array([cy, sp * sy, -cp * sy, 0, 0, cp, sp, 0, sy, -sp * cy, cp * cy, 0, 0, 0, -d, 1]);
}

const VERTEX_SHADER = `
attribute vec3 aPos;
attribute vec3 aNormal;
attribute vec3 aColor;
uniform mat4 uProj;
uniform mat4 uView;
varying vec3 vNormal;
varying vec3 vColor;
void main() {
  vec4 p = uView * vec4(aPos, 1.0);
  vNormal = (uView * vec4(aNormal, 0.0)).xyz;
  vColor = aColor;
  gl_Position = uProj * p;
}`;
const FRAGMENT_SHADER = `
precision mediump float;
varying vec3 vNormal;
varying vec3 vColor;
void main() {
  vec3 n = normalize(vNormal);
  float d = abs(dot(n, normalize(vec3(0.35, 0.45, 1.0))));
  gl_FragColor = vec4(vColor * (0.38 + 0.62 * d), 1.0);
}`;

function compile(gl, type, src) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`WebGL shader: ${gl.getShaderInfoLog(s)}`);
  return s;
}

/** Whether this browser gives the page a WebGL context at all. */
export function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    const gl = c.getContext('webgl2') || c.getContext('webgl');
    if (gl) gl.getExtension('WEBGL_lose_context')?.loseContext();
    return !!gl;
  } catch {
    return false;
  }
}

/** A viewer inside the element HOST (emptied). Options: label (the
 *  canvas's accessible name), fallbackSrc (a picture shown when WebGL is
 *  unavailable or the model cannot be drawn; none: a message only).
 *  HOST's data-state tells what it shows: loading, drawn, fallback, error.
 *  Returns {show(arrayBuffer) -> summary, fail(message), destroy()}. */
export function createViewer(host, options = {}) {
  host.replaceChildren();
  host.classList.add('viewer-host');
  host.dataset.state = 'loading';
  const note = document.createElement('p');
  note.className = 'viewer-note';
  note.setAttribute('role', 'status');
  note.textContent = 'Loading the 3D view…';
  host.append(note);

  let gl = null;
  let canvas = null;
  let destroyed = false;
  let frame = 0;
  let observer = null;
  const cam = { yaw: -0.6, pitch: 0.45, dist: 2.9 };
  let prog = null;
  let count = 0;
  let indexType = 0;
  const dark = window.matchMedia && window.matchMedia('(prefers-color-scheme: dark)').matches;
  const bg = dark ? [0.13, 0.15, 0.19] : [0.95, 0.96, 0.97];

  function fallback(message) {
    if (destroyed) return;
    if (canvas) canvas.remove();
    note.textContent = message;
    host.dataset.state = options.fallbackSrc ? 'fallback' : 'error';
    if (options.fallbackSrc && !host.querySelector('img')) {
      const img = document.createElement('img');
      img.className = 'viewer-fallback';
      img.src = options.fallbackSrc;
      img.alt = options.label ? `${options.label} (picture)` : 'picture of the model';
      img.width = 256;
      img.height = 256;
      img.addEventListener('error', () => img.remove(), { once: true }); // the message alone, not a broken icon
      host.prepend(img);
    }
  }

  function draw() {
    frame = 0;
    if (!gl || destroyed) return;
    const w = canvas.width, h = canvas.height;
    gl.viewport(0, 0, w, h);
    gl.clearColor(bg[0], bg[1], bg[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.useProgram(prog.program);
    gl.uniformMatrix4fv(prog.uProj, false, perspective(0.7, w / Math.max(h, 1), 0.05, 100));
    gl.uniformMatrix4fv(prog.uView, false, viewMatrix(cam.yaw, cam.pitch, cam.dist));
    gl.drawElements(gl.TRIANGLES, count, indexType, 0);
  }
  function redraw() {
    if (!frame) frame = requestAnimationFrame(draw);
  }
  function resize() {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.min(2048, Math.round(canvas.clientWidth * dpr)));
    const h = Math.max(1, Math.min(2048, Math.round(canvas.clientHeight * dpr)));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    redraw();
  }
  function reset() {
    cam.yaw = -0.6; cam.pitch = 0.45; cam.dist = 2.9;
    redraw();
  }
  function zoom(factor) {
    cam.dist = Math.min(12, Math.max(0.6, cam.dist * factor));
    redraw();
  }
  function turn(dyaw, dpitch) {
    cam.yaw += dyaw;
    cam.pitch = Math.max(-1.55, Math.min(1.55, cam.pitch + dpitch));
    redraw();
  }

  function attachControls() {
    const pointers = new Map();
    canvas.addEventListener('pointerdown', (e) => {
      canvas.setPointerCapture(e.pointerId);
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      canvas.focus({ preventScroll: true });
    });
    canvas.addEventListener('pointermove', (e) => {
      const last = pointers.get(e.pointerId);
      if (!last) return;
      if (pointers.size === 1) {
        turn((e.clientX - last.x) * 0.01, (e.clientY - last.y) * 0.01);
      } else if (pointers.size === 2) {
        // Pinch: the distance between the two pointers before and after this move.
        const [a, b] = [...pointers.values()];
        const before = Math.hypot(a.x - b.x, a.y - b.y);
        const other = a === last ? b : a;
        const after = Math.hypot(e.clientX - other.x, e.clientY - other.y);
        if (before > 0 && after > 0) zoom(before / after);
      }
      last.x = e.clientX;
      last.y = e.clientY;
    });
    const up = (e) => { pointers.delete(e.pointerId); };
    canvas.addEventListener('pointerup', up);
    canvas.addEventListener('pointercancel', up);
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      const dy = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
      zoom(Math.exp(dy * 0.0015));
    }, { passive: false });
    canvas.addEventListener('dblclick', reset);
    canvas.addEventListener('keydown', (e) => {
      const step = 0.12;
      const keys = {
        ArrowLeft: () => turn(-step, 0), ArrowRight: () => turn(step, 0),
        ArrowUp: () => turn(0, -step), ArrowDown: () => turn(0, step),
        '+': () => zoom(0.9), '=': () => zoom(0.9), '-': () => zoom(1.1), Home: reset, 0: reset,
      };
      if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
    });
  }

  function upload(mesh) {
    // Centre on the bounding box and scale its half diagonal to 1.
    const p = mesh.positions;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < p.length; i += 3) {
      for (let c = 0; c < 3; c++) { lo[c] = Math.min(lo[c], p[i + c]); hi[c] = Math.max(hi[c], p[i + c]); }
    }
    const mid = [0, 1, 2].map((c) => (lo[c] + hi[c]) / 2);
    const r = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
    const unit = new Float32Array(p.length);
    for (let i = 0; i < p.length; i += 3) {
      for (let c = 0; c < 3; c++) unit[i + c] = (p[i + c] - mid[c]) / r;
    }
    const normals = vertexNormals(unit, mesh.indices);
    const colors = mesh.colors || new Float32Array(p.length).fill(0.75);
    const buffer = (data, loc) => {
      const b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
    };
    buffer(unit, prog.aPos);
    buffer(normals, prog.aNormal);
    buffer(colors, prog.aColor);
    const ib = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
    const wide = mesh.vertices > 65535;
    if (wide && !(typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext)
        && !gl.getExtension('OES_element_index_uint')) {
      throw new Error(`this browser's WebGL cannot index ${mesh.vertices} vertices`);
    }
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, wide ? mesh.indices : new Uint16Array(mesh.indices), gl.STATIC_DRAW);
    indexType = wide ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
    count = mesh.indices.length;
  }

  return {
    /** Draw the .glb in BUFFER; returns the parsed mesh's counts, or null
     *  when only the fallback could be shown (HOST says why). */
    show(buffer) {
      if (destroyed) return null;
      let mesh;
      try {
        mesh = parseGLB(buffer);
      } catch (e) {
        fallback(`The 3D view cannot be drawn: ${e.message}`);
        return null;
      }
      canvas = document.createElement('canvas');
      canvas.className = 'viewer-canvas';
      canvas.tabIndex = 0;
      canvas.setAttribute('role', 'img');
      canvas.setAttribute('aria-label', `${options.label || 'model'}: 3D view, ${mesh.triangles} triangles. ` +
        'Drag or use the arrow keys to turn it, the wheel or + and - to zoom, Home to reset.');
      const attrs = { antialias: true, preserveDrawingBuffer: true, alpha: false };
      try {
        gl = canvas.getContext('webgl2', attrs) || canvas.getContext('webgl', attrs);
      } catch {
        gl = null;
      }
      if (!gl) {
        canvas = null;
        fallback('WebGL is not available in this browser: the picture is shown instead of the 3D view.');
        return null;
      }
      try {
        const program = gl.createProgram();
        gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
        gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
        gl.linkProgram(program);
        if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`WebGL program: ${gl.getProgramInfoLog(program)}`);
        prog = {
          program,
          aPos: gl.getAttribLocation(program, 'aPos'),
          aNormal: gl.getAttribLocation(program, 'aNormal'),
          aColor: gl.getAttribLocation(program, 'aColor'),
          uProj: gl.getUniformLocation(program, 'uProj'),
          uView: gl.getUniformLocation(program, 'uView'),
        };
        gl.useProgram(program);
        upload(mesh);
        gl.enable(gl.DEPTH_TEST);
      } catch (e) {
        gl = null;
        fallback(`The 3D view cannot be drawn: ${e.message}`);
        return null;
      }
      canvas.addEventListener('webglcontextlost', (e) => {
        e.preventDefault();
        gl = null;
        fallback('The 3D view was lost (the browser reclaimed its WebGL context).');
      });
      host.prepend(canvas);
      note.textContent = 'Drag to turn, wheel to zoom, double-click to reset.';
      note.classList.add('viewer-help');
      attachControls();
      observer = new ResizeObserver(resize);
      observer.observe(canvas);
      resize();
      draw();
      host.dataset.state = 'drawn';
      return { triangles: mesh.triangles, vertices: mesh.vertices };
    },
    /** Show MESSAGE (and the fallback picture) instead of a 3D view. */
    fail(message) {
      fallback(message);
    },
    destroy() {
      destroyed = true;
      if (frame) cancelAnimationFrame(frame);
      if (observer) observer.disconnect();
      if (gl) gl.getExtension('WEBGL_lose_context')?.loseContext();
      gl = null;
    },
  };
}
