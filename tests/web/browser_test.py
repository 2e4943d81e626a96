#!/usr/bin/env python3
"""The web page of `facetdb serve` in headless Chromium, driven through the
Chrome DevTools Protocol (Debian's chromium and python3-websocket; nothing
is downloaded).

    tests/web/browser_test.py URL --mesh FILE [--expect NAME]   a running server
    tests/web/browser_test.py --mock [--facetdb BIN]             starts and stops
                                                                 tests/web/mock_server.py

It uploads the mesh through the page's file input and checks that the grid
shows the server's own answer to that mesh (same models, same order) with
every thumbnail loaded and the query's polygonization drawn; clicks a result
and checks the grid is replaced by the server's answer for that model; opens a
model page and checks its statistics and signature plot against the API, that
the 3D view draws (pixels read back from the canvas) and turns and zooms with
the mouse; pages and filters the browse view; checks that a bad upload and an
unknown model show the server's message, that nothing overflows a phone-wide
window, and, in a second browser with WebGL off, that the model page falls
back to the thumbnail. It saves a screenshot of the search view
(--screenshot PNG).

Exit status: 0 all checks passed, 1 a check failed, 2 usage error, 77 skipped
(no Chromium, or no python3-websocket).
"""

import argparse
import base64
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request

try:
    import websocket  # Debian: python3-websocket
except ImportError:
    # Debian's package is on the system interpreter's path only; another
    # python3 earlier on PATH (pyenv, a venv) does not see it.
    system = "/usr/bin/python3"
    if (os.path.exists(system) and os.path.realpath(sys.executable) != os.path.realpath(system)
            and not os.environ.get("FCT_WEB_TEST_REEXEC")):
        os.environ["FCT_WEB_TEST_REEXEC"] = "1"
        os.execv(system, [system, os.path.abspath(__file__), *sys.argv[1:]])
    print("skipped: python3-websocket is not installed (apt-get install python3-websocket)")
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
MOCK_QUERY = "torus_004.off"  # the mock's fixture model uploaded by --mock
K = 10  # the page's default number of answers
CHROME_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", "--no-proxy-server", "--remote-debugging-port=0"]

NO_PROXY = urllib.request.build_opener(urllib.request.ProxyHandler({}))

passed = 0
failed = 0


def ok(cond, what, detail=""):
    """One check: counted, and printed with DETAIL when it fails."""
    global passed, failed
    if cond:
        passed += 1
        print(f"ok   {what}")
    else:
        failed += 1
        print(f"FAIL {what}" + (f": {detail}" if detail else ""), file=sys.stderr, flush=True)
    return cond


class Fatal(Exception):
    """A failure after which the remaining checks cannot run."""


# ------------------------------------------------------------------ API ----

def http(url, data=None, ctype="application/octet-stream"):
    """(status, body bytes) of GET (or POST DATA to) URL."""
    req = urllib.request.Request(url, data=data, method="POST" if data is not None else "GET")
    if data is not None:
        req.add_header("Content-Type", ctype)
    try:
        with NO_PROXY.open(req, timeout=60) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()
    except (urllib.error.URLError, OSError) as e:
        raise Fatal(f"{url}: {getattr(e, 'reason', e)}") from e


def form(filename, data):
    """(body, content type) of a multipart form whose field 'mesh' is the
    file FILENAME holding DATA: what the page sends."""
    boundary = "facetdb-test-" + os.urandom(12).hex()
    head = (f'--{boundary}\r\nContent-Disposition: form-data; name="mesh"; filename="{filename}"\r\n'
            "Content-Type: application/octet-stream\r\n\r\n").encode("utf-8")
    return head + data + f"\r\n--{boundary}--\r\n".encode("ascii"), f"multipart/form-data; boundary={boundary}"


def api_json(base, path, data=None, ctype="application/octet-stream"):
    status, body = http(urllib.parse.urljoin(base, path), data, ctype)
    try:
        return status, json.loads(body)
    except ValueError:
        return status, {"error": f"not JSON: {body[:200]!r}"}


def grouped(n):
    """An integer as the page writes it (en-US grouping)."""
    return f"{n:,}"


# ------------------------------------------------------------ Chromium ----

class Browser:
    """One headless Chromium with a fresh profile, and a CDP session on its page."""

    def __init__(self, chromium, tmp, name, extra=()):
        self.profile = tempfile.mkdtemp(prefix=f"{name}-profile.", dir=tmp)
        self.log_path = os.path.join(tmp, f"{name}-chromium.log")
        self.log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(
            [chromium, *CHROME_FLAGS, f"--user-data-dir={self.profile}", "--window-size=1280,860",
             *extra, "about:blank"],
            stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log, start_new_session=True)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 60
        port = None
        while time.time() < deadline and port is None:
            if self.proc.poll() is not None:
                raise Fatal(f"chromium exited with {self.proc.returncode} (log: {self.log_path})")
            try:
                with open(port_file, encoding="ascii") as f:
                    port = int(f.readline().strip())
            except (OSError, ValueError):
                time.sleep(0.1)
        if port is None:
            raise Fatal(f"chromium wrote no DevToolsActivePort in 60 s (log: {self.log_path})")
        ws_url = None
        while time.time() < deadline and ws_url is None:
            try:
                with NO_PROXY.open(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
                    pages = [t for t in json.load(r) if t.get("type") == "page"]
                ws_url = pages[0]["webSocketDebuggerUrl"] if pages else None
            except (OSError, ValueError, KeyError):
                pass
            if ws_url is None:
                time.sleep(0.1)
        if ws_url is None:
            raise Fatal("chromium lists no page to drive")
        self.ws = websocket.create_connection(ws_url, timeout=60, suppress_origin=True)
        self.next_id = 0
        self.events = []
        for domain in ("Page", "Runtime", "Log", "DOM"):
            self.call(f"{domain}.enable")

    def call(self, method, **params):
        self.next_id += 1
        mid = self.next_id
        self.ws.send(json.dumps({"id": mid, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == mid:
                if "error" in msg:
                    raise Fatal(f"{method}: {msg['error'].get('message')}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def js(self, expr):
        """The value of the JavaScript expression EXPR (promises awaited)."""
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise Fatal(f"script failed: {d.get('exception', {}).get('description') or d.get('text')}")
        return r["result"].get("value")

    def wait(self, expr, what, timeout=30):
        """The first truthy value of EXPR, polled; Fatal after TIMEOUT seconds."""
        deadline = time.time() + timeout
        while True:
            v = self.js(expr)
            if v:
                return v
            if time.time() > deadline:
                raise Fatal(f"timed out after {timeout} s waiting for {what}")
            time.sleep(0.1)

    def settle(self, expr, want, timeout=20):
        """EXPR's value once it equals WANT, or its last value after TIMEOUT
        seconds (the caller's check then fails with it)."""
        deadline = time.time() + timeout
        while True:
            v = self.js(expr)
            if v == want or time.time() > deadline:
                return v
            time.sleep(0.1)

    def goto(self, url):
        self.call("Page.navigate", url=url)
        self.wait("document.readyState === 'complete' && !!document.getElementById('main')", f"{url} to load")

    def click(self, selector):
        """A real mouse click at the middle of the first element matching SELECTOR."""
        box = self.wait(f"""(() => {{
            const el = document.querySelector({json.dumps(selector)});
            if (!el) return null;
            el.scrollIntoView({{block: 'center'}});
            const r = el.getBoundingClientRect();
            return r.width > 0 && r.height > 0 ? {{x: r.left + r.width / 2, y: r.top + r.height / 2}} : null;
        }})()""", f"{selector} to be visible")
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=box["x"], y=box["y"], button="left",
                      buttons=1 if kind == "mousePressed" else 0, clickCount=1)

    def center(self, selector):
        return self.js(f"""(() => {{ const r = document.querySelector({json.dumps(selector)})
            .getBoundingClientRect(); return {{x: r.left + r.width / 2, y: r.top + r.height / 2}}; }})()""")

    def drag(self, selector, dx, dy, steps=8):
        c = self.center(selector)
        self.call("Input.dispatchMouseEvent", type="mousePressed", x=c["x"], y=c["y"], button="left",
                  buttons=1, clickCount=1)
        for i in range(1, steps + 1):
            self.call("Input.dispatchMouseEvent", type="mouseMoved", x=c["x"] + dx * i / steps,
                      y=c["y"] + dy * i / steps, button="left", buttons=1)
        self.call("Input.dispatchMouseEvent", type="mouseReleased", x=c["x"] + dx, y=c["y"] + dy,
                  button="left", buttons=0, clickCount=1)

    def wheel(self, selector, delta_y):
        c = self.center(selector)
        self.call("Input.dispatchMouseEvent", type="mouseWheel", x=c["x"], y=c["y"], deltaX=0,
                  deltaY=delta_y)

    def key(self, key, code, vk, text=None, modifiers=0):
        """Press and release one key (to the focused element); MODIFIERS 8: Shift."""
        self.call("Input.dispatchKeyEvent", type="keyDown", key=key, code=code, windowsVirtualKeyCode=vk,
                  modifiers=modifiers, **({"text": text} if text else {}))
        self.call("Input.dispatchKeyEvent", type="keyUp", key=key, code=code, windowsVirtualKeyCode=vk,
                  modifiers=modifiers)

    def set_files(self, selector, paths):
        root = self.call("DOM.getDocument", depth=1)["root"]["nodeId"]
        node = self.call("DOM.querySelector", nodeId=root, selector=selector)["nodeId"]
        if not node:
            raise Fatal(f"no {selector} on the page")
        self.call("DOM.setFileInputFiles", nodeId=node, files=[os.path.abspath(p) for p in paths])

    def select(self, selector, value):
        """Choose VALUE in the <select> SELECTOR as a user would (change event)."""
        found = self.js(f"""(() => {{ const s = document.querySelector({json.dumps(selector)});
            if (![...s.options].some(o => o.value === {json.dumps(value)})) return false;
            s.value = {json.dumps(value)}; s.dispatchEvent(new Event('change', {{bubbles: true}}));
            return true; }})()""")
        if not found:
            raise Fatal(f"{selector} has no option {value!r}")

    def screenshot(self, path, scale=0.75):
        """The viewport as PNG, scaled (the docs want a small file)."""
        size = self.js("[window.innerWidth, window.innerHeight]")
        data = self.call("Page.captureScreenshot", format="png",
                         clip={"x": 0, "y": 0, "width": size[0], "height": size[1], "scale": scale})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def page_errors(self):
        """Uncaught exceptions and security (CSP) messages of the page so far."""
        self.js("0")  # collect pending events
        out = []
        for e in self.events:
            if e["method"] == "Runtime.exceptionThrown":
                d = e["params"]["exceptionDetails"]
                out.append(d.get("exception", {}).get("description") or d.get("text"))
            elif e["method"] == "Log.entryAdded" and e["params"]["entry"].get("source") == "security":
                out.append(e["params"]["entry"].get("text"))
        return out

    def close(self):
        try:
            self.ws.close()
        except Exception:
            pass
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGTERM)
                self.proc.wait(timeout=15)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.proc.wait()
        self.log.close()


# What the page shows, read from its DOM.
GRID_NAMES = "[...document.querySelectorAll('#{grid} .card .name')].map(e => e.textContent)"
# Every card's picture settled: loaded, or replaced by the page's "no picture".
THUMBS_LOADED = """(() => {{ const cards = [...document.querySelectorAll('#{grid} .card')];
    const imgs = cards.map(c => c.querySelector('img'));
    return cards.length && cards.every((c, i) => (imgs[i] && imgs[i].complete) || c.querySelector('.thumb-missing')) ?
        {{total: cards.length, loaded: imgs.filter(i => i && i.naturalWidth > 0).length}} : null; }})()"""
# The canvas read back through a 2D canvas: pixels that differ from the corner
# (background), their distinct colours (quantised) and a hash of the picture.
CANVAS_PIXELS = """(() => {{ const c = document.querySelector('{sel}'); if (!c || !c.width) return null;
    const t = document.createElement('canvas'); t.width = c.width; t.height = c.height;
    const g = t.getContext('2d'); g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    const bg = [d[0], d[1], d[2]]; let n = 0, hash = 0; const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {{
      const diff = Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]);
      if (diff > 30) {{ n++; colours.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | (d[i + 2] >> 4)); }}
      if (i % 1021 === 0) hash = (hash * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) | 0;
    }}
    return {{n, total: d.length / 4, colours: colours.size, hash}}; }})()"""
WEBGL_PROBE = """(() => { const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl')); })()"""
NO_OVERFLOW = "document.documentElement.scrollWidth <= window.innerWidth + 1"


def read_glb(data):
    """The test's own reading of a .glb (independent of the page's parser):
    {triangles, vertices, index_sum, position_sum, color_sum} over every
    triangle primitive, indices offset per primitive as the page does."""
    magic, version, _total = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2:
        raise Fatal(f"not a glTF 2 binary: {data[:12]!r}")
    jlen, _ = struct.unpack_from("<I4s", data, 12)
    gltf = json.loads(data[20:20 + jlen])
    at = 20 + jlen + (-jlen % 4)
    blen, _ = struct.unpack_from("<I4s", data, at)
    binary = data[at + 8:at + 8 + blen]
    fmt = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
    scale = {5120: 127, 5121: 255, 5122: 32767, 5123: 65535}
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}

    def accessor(i, keep=None):
        a = gltf["accessors"][i]
        v = gltf["bufferViews"][a["bufferView"]]
        comps, size = width[a["type"]], struct.calcsize(fmt[a["componentType"]])
        stride = v.get("byteStride") or comps * size
        start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        out = []
        for e in range(a["count"]):
            vals = struct.unpack_from(f"<{comps}{fmt[a['componentType']]}", binary, start + e * stride)
            if a.get("normalized"):
                vals = [max(x / scale[a["componentType"]], -1.0) for x in vals]
            out.append(vals[:keep] if keep else vals)
        return out

    tri = verts = isum = 0
    psum = csum = 0.0
    for mesh in gltf.get("meshes", []):
        for prim in mesh.get("primitives", []):
            if prim.get("mode", 4) != 4:
                continue
            pos = accessor(prim["attributes"]["POSITION"])
            psum += sum(x for p in pos for x in p)
            if "COLOR_0" in prim["attributes"]:
                csum += sum(x for c in accessor(prim["attributes"]["COLOR_0"], 3) for x in c)
            idx = [i[0] for i in accessor(prim["indices"])] if "indices" in prim else list(range(len(pos)))
            idx = idx[:len(idx) - len(idx) % 3]
            tri += len(idx) // 3
            isum += sum(verts + i for i in idx)
            verts += len(pos)
    return {"triangles": tri, "vertices": verts, "index_sum": isum, "position_sum": psum, "color_sum": csum}


# The page's own parser (web/viewer.js, as the page loads it) on the bytes
# the expression {source} gives: the sums read_glb makes, or the Error's message.
PAGE_GLB = """(async () => {{ const m = await import('/static/viewer.js');
    let g;
    try {{ g = m.parseGLB({source}); }} catch (e) {{ return {{error: e.message}}; }}
    let isum = 0, psum = 0, csum = 0;
    for (const i of g.indices) isum += i;
    for (const p of g.positions) psum += p;
    if (g.colors) for (const c of g.colors) csum += c;
    return {{triangles: g.triangles, vertices: g.vertices, index_sum: isum, position_sum: psum, color_sum: csum}};
}})()"""


def js_fetched(url):
    return f"await (await fetch({json.dumps(url)})).arrayBuffer()"


def js_bytes(data):
    b64 = json.dumps(base64.b64encode(data).decode("ascii"))
    return f"Uint8Array.from(atob({b64}), c => c.charCodeAt(0)).buffer"


def glb_bytes(gltf, blob):
    """A .glb of the glTF JSON object GLTF and the binary chunk BLOB."""
    js = json.dumps(gltf).encode("utf-8")
    js += b" " * (-len(js) % 4)
    blob += b"\0" * (-len(blob) % 4)
    return (struct.pack("<4sII", b"glTF", 2, 28 + len(js) + len(blob)) + struct.pack("<I4s", len(js), b"JSON")
            + js + struct.pack("<I4s", len(blob), b"BIN\0") + blob)


def grid_glbs():
    """Two files in layouts facetdb's writer may not use, to read with the
    page's parser: 'wide', a 130 x 130 grid of quads with their own vertices
    (67600: 32-bit indices, float VEC3 colours); 'interleaved', a 4 x 4 grid as
    an unindexed triangle list with position and unsigned-byte colour in one
    buffer view (byteStride 16)."""
    def quads(n):
        for i in range(n):
            for j in range(n):
                yield [(i, j, 0), (i + 1, j, 0), (i + 1, j + 1, 0.3), (i, j + 1, 0.3)], (i + j) % 2

    pos, col, idx = bytearray(), bytearray(), bytearray()
    nv = 0
    for corners, odd in quads(130):
        for c in corners:
            pos += struct.pack("<3f", *c)
            col += struct.pack("<3f", *((0.9, 0.3, 0.1) if odd else (0.1, 0.4, 0.9)))
        idx += struct.pack("<6I", nv, nv + 1, nv + 2, nv, nv + 2, nv + 3)
        nv += 4
    lo, hi = [0, 0, 0], [130, 130, 0.3]
    wide = glb_bytes({
        "asset": {"version": "2.0"},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": nv, "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": nv, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": len(idx) // 4, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(col)},
                        {"buffer": 0, "byteOffset": len(pos) + len(col), "byteLength": len(idx)}],
        "buffers": [{"byteLength": len(pos) + len(col) + len(idx)}]}, bytes(pos + col + idx))

    inter = bytearray()
    n = 0
    for corners, odd in quads(4):
        for k in (0, 1, 2, 0, 2, 3):
            inter += struct.pack("<3f4B", *corners[k], *((230, 80, 20, 255) if odd else (20, 100, 230, 255)))
            n += 1
    interleaved = glb_bytes({
        "asset": {"version": "2.0"},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": [0, 0, 0], "max": [4, 4, 0.3]},
            {"bufferView": 0, "byteOffset": 12, "componentType": 5121, "normalized": True, "count": n,
             "type": "VEC4"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(inter), "byteStride": 16}],
        "buffers": [{"byteLength": len(inter)}]}, bytes(inter))
    return {"wide": wide, "interleaved": interleaved}


# A viewer of its own (outside the page's views) showing the bytes of {source}.
PAGE_VIEWER = """(async () => {{ const m = await import('/static/viewer.js');
    const buf = {source};
    const host = document.createElement('div'); host.className = 'viewer'; host.id = 'test-viewer';
    document.getElementById('main').prepend(host);
    const v = m.createViewer(host, {{label: 'test grid'}});
    window.__testViewer = v;
    return v.show(buf); }})()"""


def same_mesh(a, b):
    return (a.get("triangles") == b["triangles"] and a.get("vertices") == b["vertices"]
            and a.get("index_sum") == b["index_sum"]
            and abs(a["position_sum"] - b["position_sum"]) <= 1e-6 * max(1, abs(b["position_sum"]))
            and abs(a["color_sum"] - b["color_sum"]) <= 1e-6 * max(1, b["color_sum"]))


def check_parser(b, webgl):
    """The page's parser on layouts and damage facetdb's writer may not produce."""
    files = grid_glbs()
    for name, data in files.items():
        got = b.js(PAGE_GLB.format(source=js_bytes(data)))
        want = read_glb(data)
        what = {"wide": "a .glb with 32-bit indices", "interleaved": "an interleaved, unindexed .glb"}[name]
        ok(same_mesh(got, want), f"the page reads {what} ({want['vertices']} vertices)",
           f"page {got}, test {want}")
    bad = {"a truncated file": (files["wide"][:5000], "declares"),
           "a file that is not glTF": (b"solid cube\nfacet normal 0 0 1\n", "not a binary glTF"),
           "an index past the vertices": (files["wide"][:-4] + struct.pack("<I", 999999), "past its")}
    for what, (data, words) in bad.items():
        got = b.js(PAGE_GLB.format(source=js_bytes(data)))
        msg = got.get("error", "")
        ok(msg and (words is None or words in msg), f"the parser refuses {what} with a message", str(got)[:300])
    if webgl:
        shown = b.js(PAGE_VIEWER.format(source=js_bytes(files["wide"])))
        ok(shown and shown.get("vertices") == 67600, "the viewer takes 67600 vertices (32-bit indices)", str(shown))
        b.wait("document.getElementById('test-viewer').dataset.state !== 'loading'", "the test viewer")
        px = check_drawn(b, "#test-viewer canvas", "32-bit index view")
        b.js("window.__testViewer.destroy(); document.getElementById('test-viewer').remove()")
        return px


def viewer_state(b, host, what, timeout):
    """The state the viewer in #HOST settles in: drawn, fallback or error."""
    return b.wait(f"['drawn', 'fallback', 'error'].includes(document.getElementById('{host}').dataset.state)"
                  f" && document.getElementById('{host}').dataset.state", what, timeout=timeout)


def names_of(answer):
    return [r.get("name") or os.path.basename(r.get("path", "")) for r in answer.get("results", [])]


def check_drawn(b, sel, what):
    """The canvas SEL shows a model: a good share of non-background pixels in
    more than one colour. Returns the pixel summary (or None)."""
    px = b.js(CANVAS_PIXELS.format(sel=sel))
    if not ok(px is not None, f"{what}: a canvas is shown", f"no canvas {sel}"):
        return None
    share = px["n"] / px["total"]
    ok(0.02 < share < 0.98, f"{what}: the model covers part of the canvas ({share:.1%} of its pixels)",
       f"{px['n']} of {px['total']} pixels differ from the background")
    ok(px["colours"] >= 2, f"{what}: polygons in more than one colour ({px['colours']})")
    return px


def run(args, base, mesh, expect, tmp, screenshot):
    # The server's own answers, which the page must show.
    upload = os.path.join(tmp, "query-" + os.path.basename(mesh))
    shutil.copyfile(mesh, upload)
    with open(upload, "rb") as f:
        body, ctype = form(os.path.basename(upload), f.read())
    fmt = os.path.splitext(mesh)[1][1:].lower()
    status, answer = api_json(base, f"/api/query?k={K}&format={fmt}", body, ctype)
    if not ok(status == 200 and answer.get("results"), "the API answers the query mesh",
              f"HTTP {status}: {answer}"):
        raise Fatal("no answer to compare the page with")
    expected = names_of(answer)
    if expect:
        ok(expected[0] == expect, f"the API's nearest model is {expect}", f"got {expected[0]}")
    status, info = api_json(base, "/api/info")
    ok(status == 200, "GET /api/info", f"HTTP {status}")

    b = Browser(args.chromium, tmp, "main", ["--enable-unsafe-swiftshader"])
    try:
        b.goto(base)
        b.wait("document.getElementById('db-info').textContent.length > 0", "the database summary")
        ok(b.js("document.getElementById('error').hidden"), "the page opens without an error",
           b.js("document.getElementById('error').textContent"))
        db_info = b.js("document.getElementById('db-info').textContent")
        ok(grouped(info.get("models", -1)) + " models" in db_info, "the header counts the models",
           f"{db_info!r}, info says {info.get('models')}")
        webgl = b.js(WEBGL_PROBE)
        print(f"note: WebGL is {'available' if webgl else 'NOT available'} in this Chromium")

        # --- upload through the file input ---
        b.set_files("#mesh-file", [upload])
        b.wait(f"document.querySelectorAll('#results-grid .card').length > 0 || "
               f"document.getElementById('query-status').classList.contains('is-error')",
               "the results grid", timeout=90)
        shown = b.js(GRID_NAMES.format(grid="results-grid"))
        ok(shown == expected, "the grid shows the API's answer, in order", f"page {shown}, API {expected}")
        title = b.js("document.getElementById('results-title').textContent")
        ok(os.path.basename(upload) in title, "the results are titled with the uploaded file's name", title)
        first = b.js("document.querySelector('#results-grid .card .distance').textContent")
        ok(first.startswith("distance ") and (answer["results"][0]["distance"] != 0 or first == "distance 0"),
           "rank 1 shows its distance", first)
        labels = b.js("[...document.querySelectorAll('#results-grid .card .label')].map(e => e.textContent)")
        ok(labels == [r.get("label") or "unlabelled" for r in answer["results"]], "every card shows its label",
           str(labels))
        paths = b.js("[...document.querySelectorAll('#results-grid .card .path')].map(e => e.textContent)")
        ok(paths == [r["path"] for r in answer["results"]], "every card shows its path")
        thumbs = b.wait(THUMBS_LOADED.format(grid="results-grid"), "the thumbnails to load")
        ok(thumbs["loaded"] == thumbs["total"] == len(expected),
           f"every thumbnail loads ({thumbs['loaded']} of {thumbs['total']})")
        state = viewer_state(b, 'query-viewer', "the query's polygonization", 90)
        if webgl:
            ok(state == "drawn", "the query's polygonization is drawn", f"state {state}: "
               + b.js("document.getElementById('query-viewer').textContent"))
            check_drawn(b, "#query-viewer canvas", "query view")
        else:
            ok(state == "error", "without WebGL the query view says so", state)
        caption = b.js("document.getElementById('query-caption').textContent")
        ok("polygons" in caption, "the caption counts the query's polygons", caption)
        if screenshot:
            b.js("window.scrollTo(0, 0)")
            time.sleep(0.3)
            b.screenshot(screenshot)
            ok(os.path.getsize(screenshot) > 20000, f"screenshot {screenshot} ({os.path.getsize(screenshot)} bytes)")

        # --- click a result: query by it ---
        pick = b.js("(() => { const c = document.querySelectorAll('#results-grid .card')[1];"
                    " return c ? {id: c.dataset.id, name: c.querySelector('.name').textContent} : null; })()")
        if pick is None:
            pick = b.js("(() => { const c = document.querySelector('#results-grid .card');"
                        " return {id: c.dataset.id, name: c.querySelector('.name').textContent}; })()")
        status, sim = api_json(base, f"/api/models/{pick['id']}/similar?k={K}&kind={answer.get('kind', '')}")
        ok(status == 200, f"the API answers similar-to {pick['id']}", f"HTTP {status}: {sim}")
        b.click(f"#results-grid .card[data-id='{pick['id']}'] .thumb")
        b.wait(f"location.hash.startsWith('#/similar/{pick['id']}') && "
               f"document.getElementById('results-title').textContent.includes({json.dumps(pick['name'])})",
               "the similar-to query", timeout=60)
        b.wait("document.querySelectorAll('#results-grid .card').length > 0", "the new grid")
        shown = b.js(GRID_NAMES.format(grid="results-grid"))
        ok(shown == names_of(sim), "clicking a result replaces the grid by the API's answer for it",
           f"page {shown}, API {names_of(sim)}")
        ok(shown != expected, "the new grid differs from the upload's")
        if expect:
            ok(shown and shown[0] == pick["name"], "a stored model is its own nearest model", str(shown[:1]))
        thumbs = b.wait(THUMBS_LOADED.format(grid="results-grid"), "the thumbnails to load")
        ok(thumbs["loaded"] == thumbs["total"], f"every thumbnail loads ({thumbs['loaded']} of {thumbs['total']})")
        if webgl:
            b.wait("document.getElementById('query-viewer').dataset.state === 'drawn'", "the model's view")
            check_drawn(b, "#query-viewer canvas", "similar-to view")

        # --- a model page ---
        mid = b.js("document.querySelector('#results-grid .card').dataset.id")
        status, model = api_json(base, f"/api/models/{mid}")
        ok(status == 200, f"GET /api/models/{mid}", f"HTTP {status}")
        b.click("#results-grid .card .name a")
        b.wait(f"location.hash === '#/model/{mid}' && document.getElementById('model-title').textContent"
               f" === {json.dumps(model['name'])}", "the model page", timeout=30)
        ok(b.js("document.getElementById('model-path').textContent") == model["path"], "the model page shows its path")
        stats = b.js("Object.fromEntries([...document.querySelectorAll('#model-stats dt')]"
                     ".map(dt => [dt.textContent, dt.nextElementSibling.textContent]))")
        ok(stats.get("faces") == grouped(model["faces"]) and stats.get("vertices") == grouped(model["vertices"]),
           "the statistics are the API's", f"{stats}")
        rows = b.js("document.querySelectorAll('#model-reports tbody tr').length")
        ok(rows == len(model.get("reports", [])), f"one row per polygonization ({rows})")
        bars = b.js("document.querySelectorAll('#sig-plot svg .sig-bars rect').length")
        ok(bars == len(model.get("signature", [])) and bars > 0, f"the signature plot has a bar per polygon ({bars})")
        heights = b.js("[...document.querySelectorAll('#sig-plot svg .sig-bars rect')].slice(0, 2)"
                       ".map(r => Number(r.getAttribute('height')))")
        ok(len(heights) < 2 or heights[0] >= heights[1] > 0 or model["signature"][1]["area_share"] == 0,
           "the largest polygon has the tallest bar", str(heights))
        glb_path = f"/api/models/{mid}/mesh.glb"
        status, glb = http(urllib.parse.urljoin(base, glb_path))
        ok(status == 200 and glb[:4] == b"glTF", f"GET {glb_path}", f"HTTP {status}")
        mine = read_glb(glb)
        theirs = b.js(PAGE_GLB.format(source=js_fetched(glb_path)))
        ok(same_mesh(theirs, mine), f"the page reads mesh.glb as the test does ({mine['triangles']} triangles)",
           f"page {theirs}, test {mine}")
        state = viewer_state(b, 'model-viewer', "the 3D view", 60)
        if webgl:
            ok(state == "drawn", "the 3D view is drawn", f"state {state}")
            before = check_drawn(b, "#model-viewer canvas", "3D view")
            if before:
                b.drag("#model-viewer canvas", 120, 40)
                time.sleep(0.3)
                turned = b.js(CANVAS_PIXELS.format(sel="#model-viewer canvas"))
                ok(turned["hash"] != before["hash"], "dragging turns the model")
                b.wheel("#model-viewer canvas", -600)
                time.sleep(0.3)
                zoomed = b.js(CANVAS_PIXELS.format(sel="#model-viewer canvas"))
                ok(zoomed["n"] > turned["n"] * 1.1, "the wheel zooms in",
                   f"{turned['n']} -> {zoomed['n']} model pixels")
                b.js("document.querySelector('#model-viewer canvas').focus()")
                for _ in range(4):
                    b.key("ArrowLeft", "ArrowLeft", 37)
                time.sleep(0.3)
                keyed = b.js(CANVAS_PIXELS.format(sel="#model-viewer canvas"))
                ok(keyed["hash"] != zoomed["hash"], "the arrow keys turn the model")
        else:
            ok(state == "fallback", "without WebGL the model page shows the thumbnail", state)

        check_parser(b, webgl)

        # --- browse: paging and the label filter ---
        names = GRID_NAMES.format(grid="browse-grid")
        b.click("a[data-nav='browse']")
        b.wait("location.hash.startsWith('#/browse')", "the browse view")
        limit = int(b.js("document.getElementById('browse-limit').value"))
        status, page = api_json(base, f"/api/models?offset=0&limit={limit}")
        want = [m["name"] for m in page["models"]]
        got = b.settle(names, want)
        ok(got == want, f"the first page lists the API's first {limit} models", f"page {got}, API {want}")
        small = 6
        b.select("#browse-limit", str(small))
        status, page1 = api_json(base, f"/api/models?offset=0&limit={small}")
        want = [m["name"] for m in page1["models"]]
        got = b.settle(names, want)
        ok(got == want, f"pages of {small}: the first is the API's", f"page {got}, API {want}")
        ok(f"limit={small}" in b.js("location.hash"), "the page size is in the address")
        ok(b.js("document.getElementById('browse-prev').disabled"), "no previous page before the first")
        if page1["total"] > small:
            b.click("#browse-next")
            status, page2 = api_json(base, f"/api/models?offset={small}&limit={small}")
            want = [m["name"] for m in page2["models"]]
            got = b.settle(names, want)
            ok(got == want, "Next shows the API's second page", f"page {got}, API {want}")
            summary = b.js("document.getElementById('browse-summary').textContent")
            ok(summary.startswith(f"Models {small + 1}–{small + len(page2['models'])} of "
                                  f"{grouped(page2['total'])}"), "the summary counts the second page", summary)
            ok(not b.js("document.getElementById('browse-prev').disabled"), "a previous page after the first")
        else:
            print(f"note: only {page1['total']} models: no second page to check")
        status, labels = api_json(base, "/api/labels")
        choice = sorted(labels["labels"], key=lambda l: (-l["models"], l["label"]))[0]["label"]
        b.select("#browse-label", choice)
        status, lpage = api_json(base, "/api/models?offset=0&limit=%d&label=%s" % (small, urllib.parse.quote(choice)))
        want = [m["name"] for m in lpage["models"]]
        got = b.settle(names, want)
        ok(got == want and got, f"the label filter '{choice}' lists the API's models", f"page {got}, API {want}")
        ok(set(b.js("[...document.querySelectorAll('#browse-grid .label')].map(e => e.textContent)")) == {choice},
           "every listed model has that label")
        ok(b.js("location.hash").find("label=") > 0 and b.js("document.getElementById('browse-summary')"
           f".textContent").endswith(f"labelled “{choice}”."), "the summary names the label",
           b.js("document.getElementById('browse-summary').textContent"))
        thumbs = b.wait(THUMBS_LOADED.format(grid="browse-grid"), "the browse thumbnails to load")
        ok(thumbs["loaded"] == thumbs["total"], f"browse thumbnails load ({thumbs['loaded']} of {thumbs['total']})")

        # --- errors are shown as readable messages ---
        b.js("location.hash = '#/'")
        b.wait("!document.getElementById('view-search').hidden", "the search view")
        bad = os.path.join(tmp, "broken.off")
        with open(bad, "w", encoding="ascii") as f:
            f.write("this is not a mesh\n")
        with open(bad, "rb") as f:
            status, err = api_json(base, "/api/query?format=off", *form("broken.off", f.read()))
        ok(status == 400 and err.get("error"), "the API refuses a broken mesh with 400", f"HTTP {status}: {err}")
        b.set_files("#mesh-file", [bad])
        text = b.wait("document.getElementById('query-status').classList.contains('is-error') && "
                      "document.getElementById('query-status').textContent", "the upload's error")
        ok(err.get("error", "?") in text, "a bad upload shows the server's message", text)
        notes = os.path.join(tmp, "notes.txt")
        with open(notes, "w", encoding="ascii") as f:
            f.write("hello\n")
        b.set_files("#mesh-file", [notes])
        text = b.wait("document.getElementById('query-status').textContent.includes('notes.txt') && "
                      "document.getElementById('query-status').textContent", "the refusal of a .txt file")
        ok("OFF, PLY, OBJ and STL" in text, "a file of another kind is refused by name", text)
        status, err = api_json(base, "/api/models/999999999")
        ok(status == 404, "the API answers 404 for an unknown model", f"HTTP {status}")
        b.js("location.hash = '#/model/999999999'")
        text = b.wait("!document.getElementById('error').hidden && document.getElementById('error').textContent",
                      "the unknown model's error")
        ok(err.get("error", "?") in text, "an unknown model shows the server's message", text)

        # --- a phone-wide window: nothing overflows, even the longest path ---
        status, allm = api_json(base, "/api/models?offset=0&limit=500")
        longest = max(allm["models"], key=lambda m: len(m["path"]) + len(m.get("label") or ""))
        b.call("Emulation.setDeviceMetricsOverride", width=360, height=740, deviceScaleFactor=1, mobile=True)
        for h, what in ((f"#/model/{longest['id']}", "the model page of the longest path"),
                        (f"#/similar/{longest['id']}", "results"),
                        ("#/browse?limit=24&label=" + urllib.parse.quote_plus(longest.get("label") or ""), "browse")):
            b.js(f"location.hash = {json.dumps(h)}")
            b.wait("document.readyState === 'complete' && !document.querySelector('[aria-busy]') && "
                   "!document.getElementById('query-status').textContent.startsWith('Looking')", what)
            time.sleep(0.5)
            width = b.js("[document.documentElement.scrollWidth, window.innerWidth]")
            ok(b.js(NO_OVERFLOW), f"360 px wide: {what} does not overflow", f"scrollWidth {width[0]} > {width[1]}")
        b.call("Emulation.clearDeviceMetricsOverride")

        b.js("location.hash = '#/browse'")
        b.wait("!document.getElementById('view-browse').hidden", "the browse view")
        b.js("document.querySelector('.brand').focus()")
        b.key("Tab", "Tab", 9, modifiers=8)
        ok(b.js("document.activeElement.classList.contains('skip')"), "the skip link comes first in the Tab order",
           b.js("document.activeElement.outerHTML.slice(0, 80)"))
        b.key("Enter", "Enter", 13, "\r")
        ok(b.js("location.hash === '#/browse' && document.activeElement === document.getElementById('main')"),
           "the skip link moves the focus to the content and keeps the view", b.js("location.hash"))

        errors = b.page_errors()
        ok(not errors, "no script error or refused resource on the page", "; ".join(errors[:5]))
    finally:
        b.close()

    # --- a browser without WebGL: the model page falls back to the thumbnail ---
    b = Browser(args.chromium, tmp, "nogl", ["--disable-webgl", "--disable-3d-apis"])
    try:
        b.goto(urllib.parse.urljoin(base, f"/#/model/{mid}"))
        ok(not b.js(WEBGL_PROBE), "--disable-webgl leaves the page no WebGL")
        state = viewer_state(b, 'model-viewer', "the 3D view's fallback", 60)
        ok(state == "fallback", "without WebGL the model page falls back", state)
        ok(b.js("!document.querySelector('#model-viewer canvas')"), "no canvas is left")
        loaded = b.wait("(() => { const i = document.querySelector('#model-viewer img');"
                        " return i && i.complete ? {w: i.naturalWidth} : null; })()", "the fallback picture")
        ok(loaded["w"] > 0, "the fallback thumbnail loads")
        note = b.js("document.querySelector('#model-viewer .viewer-note').textContent")
        ok("WebGL" in note, "the fallback says why", note)
    finally:
        b.close()


def start_mock(args, tmp):
    work = os.path.join(tmp, "mock")
    cmd = [sys.executable, os.path.join(HERE, "mock_server.py"), "--port", "0", "--workdir", work]
    if args.facetdb:
        cmd += ["--facetdb", args.facetdb]
    if args.web:
        cmd += ["--web", args.web]
    log = open(os.path.join(tmp, "mock.log"), "wb")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=log, stdin=subprocess.DEVNULL)
    line = proc.stdout.readline().decode("utf-8", "replace").strip()
    if not line.startswith("listening on "):
        proc.wait(timeout=30)
        with open(os.path.join(tmp, "mock.log"), "rb") as f:
            raise Fatal(f"the mock server did not start: {f.read().decode('utf-8', 'replace')[-2000:]}")
    return proc, line[len("listening on "):], os.path.join(work, "models", MOCK_QUERY)


def find_chromium(given):
    for c in [given] if given else ["chromium", "chromium-browser", "google-chrome"]:
        path = shutil.which(c)
        if path:
            return path
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("url", nargs="?", help="the server's base URL (not with --mock)")
    ap.add_argument("--mock", action="store_true", help="start tests/web/mock_server.py on a free port")
    ap.add_argument("--facetdb", help="with --mock: the facetdb binary the mock runs")
    ap.add_argument("--web", help="with --mock: the page's folder (default web/)")
    ap.add_argument("--mesh", help="the mesh to upload (with a URL; --mock uploads one of its models)")
    ap.add_argument("--expect", help="the name of the model expected at rank 1 for --mesh")
    ap.add_argument("--screenshot", help="save a screenshot of the search view there (PNG)")
    ap.add_argument("--chromium", help="the browser (default: chromium on PATH)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folder (logs, profiles)")
    args = ap.parse_args()
    if args.mock == bool(args.url):
        ap.error("give the server's URL or --mock, not both or neither")
    if args.url and not args.mesh:
        ap.error("with a URL, --mesh names the file to upload")
    args.chromium = find_chromium(args.chromium)
    if not args.chromium:
        print("skipped: chromium is not installed (apt-get install chromium)")
        return 77

    tmp = tempfile.mkdtemp(prefix="facetdb-web-test.")
    mock = None
    code = 1
    try:
        if args.mock:
            mock, base, mesh = start_mock(args, tmp)
            expect = args.expect or MOCK_QUERY
            mesh = args.mesh or mesh
            print(f"note: mock server at {base}")
        else:
            base, mesh, expect = args.url, args.mesh, args.expect
        if not base.endswith("/"):
            base += "/"
        run(args, base, mesh, expect, tmp, args.screenshot)
    except Fatal as e:
        ok(False, "the test ran to its end", str(e))
    except Exception as e:  # a broken page can make any step raise: a failure, not a crash
        ok(False, "the test ran to its end", f"{type(e).__name__}: {e}")
    finally:
        if mock:
            mock.send_signal(signal.SIGTERM)
            try:
                mock.wait(timeout=15)
            except subprocess.TimeoutExpired:
                mock.kill()
                mock.wait()
            ok(mock.returncode == 0, "the mock server ends cleanly on SIGTERM", f"exit {mock.returncode}")
        print(f"{passed} passed, {failed} failed")
        if failed and os.path.exists(os.path.join(tmp, "main-chromium.log")):
            print(f"logs: {tmp}", file=sys.stderr)
            args.keep = True
        if args.keep:
            print(f"kept: {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    code = 0 if failed == 0 and passed > 0 else 1
    return code


if __name__ == "__main__":
    sys.exit(main())
