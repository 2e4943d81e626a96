#!/usr/bin/env python3
"""A stand-in for `facetdb serve` that speaks the HTTP API of docs/web.md, for
developing and testing the page in web/ before (and independently of) the C
server.

It makes its own small collection with the facetdb command: `facetdb synth`
writes 14 parametric shapes in 7 classes plus one model with a very long path
and label (to exercise the page's layout), `facetdb index` stores them in a
fresh SQLite database, and every answer is real:

- /api/info, /api/labels, /api/models, /api/models/{id}: read from that
  database (Python's sqlite3, read only);
- /api/query, /api/models/{id}/similar: `facetdb query --json`;
- /api/models/{id}/thumbnail.png: `facetdb render`, rendered once and cached;
- /api/models/{id}/mesh.glb, /api/polygonize: `facetdb polygonize
  --triangulate --colors`, turned into binary glTF by glb_from_off() below.

Only the Python 3 standard library is used. Nothing outside the working
folder is written, and nothing of /work/data is read.

    tests/web/mock_server.py [--facetdb BIN] [--port 0] [--workdir DIR]

prints "listening on http://127.0.0.1:PORT/" once it accepts connections,
and ends cleanly (exit 0) on SIGTERM or SIGINT.
"""

import argparse
import email.parser
import email.policy
import json
import os
import re
import shutil
import signal
import sqlite3
import struct
import subprocess
import sys
import tempfile
import threading
import urllib.parse
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
MESH_FORMATS = ("off", "ply", "obj", "stl")
K_MAX = 1000
LIMIT_MAX = 500
SIGNATURE_MAX = 128

# The one model whose path and label are far longer than any real one.
LONG_DIR = "a-folder-whose-name-goes-on-and-on-without-a-single-space/and_a_second_level_of_nesting"
LONG_FILE = "dumbbell_with_an_exceptionally_long_file_name_that_must_wrap_in_every_view_0099.off"
LONG_LABEL = "dumbbell-with-a-label-much-longer-than-any-real-class-name"

STATIC_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".svg": "image/svg+xml",
    ".png": "image/png",
}

# What the real server is asked to send with the page (docs/web.md): the page
# needs nothing else, so anything else (an injected script, an outside
# host) is refused by the browser.
PAGE_CSP = ("default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
            "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'")


class ApiError(Exception):
    """An answer other than 200: HTTP status and the message for {"error": ...}."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.message = message


def find_facetdb(given):
    """The facetdb binary: --facetdb, $FACETDB, the repository's build/, or PATH."""
    for cand in (given, os.environ.get("FACETDB"), os.path.join(REPO, "build", "facetdb")):
        if cand and os.access(cand, os.X_OK):
            return os.path.abspath(cand)
    found = shutil.which("facetdb")
    if found:
        return found
    sys.exit("mock_server: no facetdb binary (give --facetdb BIN or build the repository)")


# ---------------------------------------------------------------- glTF ----

def read_colored_off(path):
    """Vertices and triangles of a `polygonize --triangulate --colors` OFF file:
    ([(x, y, z)], [(a, b, c, (r, g, b))]) with colours as read (0..255)."""
    with open(path, "r", encoding="ascii") as f:
        words = [line.split("#", 1)[0].split() for line in f]
    words = [w for w in words if w]
    if not words or words[0][0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    head = words[0][1:] if len(words[0]) > 1 else words[1]
    first = 1 if len(words[0]) > 1 else 2
    nv, nf = int(head[0]), int(head[1])
    verts = [tuple(float(x) for x in w[:3]) for w in words[first:first + nv]]
    tris = []
    for w in words[first + nv:first + nv + nf]:
        n = int(w[0])
        if n != 3:
            raise ValueError(f"{path}: a face with {n} vertices in a triangulated output")
        idx = tuple(int(x) for x in w[1:4])
        rgb = tuple(int(float(x)) for x in w[4:7]) if len(w) >= 7 else (200, 200, 200)
        tris.append(idx + (rgb,))
    return verts, tris


def glb_from_off(off_path):
    """Binary glTF 2.0 of a polygonization written as coloured triangles.

    Triangles of one polygon come out consecutively with the polygon's colour,
    so a run of equal colours is one region. Each region gets its own copies
    of its vertices, so that COLOR_0 (one colour per polygon) and _REGION
    (the region's number, FLOAT: glTF allows UNSIGNED_INT only for indices)
    are per vertex as the API describes. Indices are UNSIGNED_SHORT when they
    fit, UNSIGNED_INT otherwise; COLOR_0 is normalised UNSIGNED_BYTE VEC4.
    Returns (glb bytes, number of regions)."""
    verts, tris = read_colored_off(off_path)
    remap = {}
    pos, col, reg, idx = [], [], [], []
    region, last = -1, None
    for a, b, c, rgb in tris:
        if rgb != last:
            region += 1
            last = rgb
        for v in (a, b, c):
            key = (v, region)
            if key not in remap:
                remap[key] = len(pos)
                pos.append(verts[v])
                col.append(rgb)
                reg.append(region)
            idx.append(remap[key])
    n = len(pos)
    if n == 0:
        raise ValueError(f"{off_path}: no triangles")
    lo = [min(p[i] for p in pos) for i in range(3)]
    hi = [max(p[i] for p in pos) for i in range(3)]
    pos_bytes = struct.pack(f"<{3 * n}f", *(x for p in pos for x in p))
    col_bytes = b"".join(struct.pack("<4B", r, g, b, 255) for r, g, b in col)
    reg_bytes = struct.pack(f"<{n}f", *reg)
    if n <= 65535:
        idx_bytes, idx_type = struct.pack(f"<{len(idx)}H", *idx), 5123
    else:
        idx_bytes, idx_type = struct.pack(f"<{len(idx)}I", *idx), 5125

    blob = bytearray()
    views = []

    def view(data, target):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        return len(views) - 1

    accessors = [
        {"bufferView": view(pos_bytes, 34962), "componentType": 5126, "count": n, "type": "VEC3",
         "min": lo, "max": hi},
        {"bufferView": view(col_bytes, 34962), "componentType": 5121, "normalized": True, "count": n,
         "type": "VEC4"},
        {"bufferView": view(reg_bytes, 34962), "componentType": 5126, "count": n, "type": "SCALAR"},
        {"bufferView": view(idx_bytes, 34963), "componentType": idx_type, "count": len(idx),
         "type": "SCALAR"},
    ]
    while len(blob) % 4:
        blob.append(0)
    gltf = {
        "asset": {"version": "2.0", "generator": "facetdb tests/web/mock_server.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1, "_REGION": 2},
                                    "indices": 3, "mode": 4}]}],
        "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(blob)}],
    }
    js = json.dumps(gltf, separators=(",", ":")).encode("utf-8")
    js += b" " * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    out = struct.pack("<4sII", b"glTF", 2, total)
    out += struct.pack("<I4s", len(js), b"JSON") + js
    out += struct.pack("<I4s", len(blob), b"BIN\0") + bytes(blob)
    return out, region + 1


# ----------------------------------------------------------- collection ----

class Collection:
    """The fixture database and what is derived from it (thumbnails, .glb)."""

    def __init__(self, facetdb, workdir):
        self.bin = facetdb
        self.dir = workdir
        self.models_dir = os.path.join(workdir, "models")
        self.db = os.path.join(workdir, "shapes.db")
        self.cache = os.path.join(workdir, "cache")
        self.lock = threading.Lock()
        os.makedirs(self.cache, exist_ok=True)
        if not os.path.exists(self.db):
            self._build()
        with self._sql() as c:
            self.kinds = [r[0] for r in c.execute("SELECT DISTINCT kind FROM descriptors ORDER BY rowid")]
            eps = c.execute("SELECT eps FROM polygonizations WHERE level = 0 LIMIT 1").fetchone()
        self.first_eps = eps[0] if eps else 0.985
        if not self.kinds:
            raise RuntimeError(f"{self.db}: no descriptors stored")

    def run(self, *args, timeout=120):
        """facetdb ARGS: (stdout, stderr); ApiError 400 with its message when it fails."""
        p = subprocess.run([self.bin, *args], capture_output=True, timeout=timeout)
        err = p.stderr.decode("utf-8", "replace").strip()
        if p.returncode != 0:
            raise ApiError(400, err.splitlines()[0] if err else f"facetdb {args[0]} failed")
        return p.stdout.decode("utf-8"), err

    def _build(self):
        self.run("synth", self.models_dir, "--count", "14", "--seed", "1")
        extra = os.path.join(self.dir, "extra")
        self.run("synth", extra, "--count", "1", "--seed", "5", "--classes", "dumbbell")
        src = next(f for f in sorted(os.listdir(extra)) if f.endswith(".off"))
        os.makedirs(os.path.join(self.models_dir, LONG_DIR))
        shutil.move(os.path.join(extra, src), os.path.join(self.models_dir, LONG_DIR, LONG_FILE))
        shutil.rmtree(extra)
        with open(os.path.join(self.models_dir, "labels.csv"), "a", encoding="utf-8") as f:
            f.write(f"{LONG_DIR}/{LONG_FILE},{LONG_LABEL}\n")
        self.run("index", self.models_dir, "--db", self.db, "--labels",
                 os.path.join(self.models_dir, "labels.csv"), "--jobs", "2")

    def _sql(self):
        c = sqlite3.connect(f"file:{self.db}?mode=ro", uri=True)
        c.row_factory = sqlite3.Row
        return c

    # -- read routes --

    def health(self):
        info = self.info()
        return {"status": "ok", "generation": info["generation"], "models": info["models"],
                "version": "mock"}

    def info(self):
        out, _ = self.run("info", "--db", self.db, "--json")
        info = json.loads(out)
        info["kinds"] = list(self.kinds)
        info["default_kind"] = self.kinds[0]
        return info

    def labels(self):
        with self._sql() as c:
            rows = c.execute("SELECT label, COUNT(*) FROM models WHERE label IS NOT NULL "
                             "GROUP BY label ORDER BY label").fetchall()
            unl = c.execute("SELECT COUNT(*) FROM models WHERE label IS NULL").fetchone()[0]
        return {"labels": [{"label": r[0], "models": r[1]} for r in rows], "unlabelled": unl}

    @staticmethod
    def _summary(r):
        return {"id": r["id"], "path": r["path"], "name": os.path.basename(r["path"]),
                "label": r["label"], "vertices": r["n_vertices"], "faces": r["n_faces"],
                "area": r["area"], "polygons": r["polygons"]}

    def models(self, offset, limit, label):
        where, args = "", []
        if label is not None:
            where, args = "WHERE m.label = ?", [label]
        with self._sql() as c:
            total = c.execute(f"SELECT COUNT(*) FROM models m {where}", args).fetchone()[0]
            rows = c.execute(
                "SELECT m.*, (SELECT n_polygons FROM polygonizations p WHERE p.model_id = m.id "
                f"AND p.level = 0) AS polygons FROM models m {where} ORDER BY m.id LIMIT ? OFFSET ?",
                args + [limit, offset]).fetchall()
        return {"total": total, "offset": offset, "limit": limit,
                "models": [self._summary(r) for r in rows]}

    def model_row(self, mid):
        with self._sql() as c:
            r = c.execute("SELECT * FROM models WHERE id = ?", (mid,)).fetchone()
        if r is None:
            raise ApiError(404, f"no model with id {mid}")
        return r

    def model(self, mid):
        r = self.model_row(mid)
        with self._sql() as c:
            reps = c.execute("SELECT * FROM polygonizations WHERE model_id = ? ORDER BY level",
                             (mid,)).fetchall()
            sig = c.execute("SELECT * FROM polygons WHERE model_id = ? AND level = 0 ORDER BY rank "
                            "LIMIT ?", (mid, SIGNATURE_MAX)).fetchall()
        return {
            "id": r["id"], "path": r["path"], "name": os.path.basename(r["path"]), "label": r["label"],
            "vertices": r["n_vertices"], "faces": r["n_faces"], "area": r["area"],
            "volume": r["volume"], "hash": format(r["hash"] & 0xFFFFFFFFFFFFFFFF, "016x"),
            "reports": [{"eps": p["eps"], "polygons": p["n_polygons"], "vertices": p["v_out"],
                         "A": p["area_out"], "V": p["volume_out"], "dA_percent": p["dA_pct"],
                         "dV_percent": p["dV_pct"], "Ps": p["polygon_space"], "C": p["compression"]}
                        for p in reps],
            "signature": [{"rank": s["rank"] + 1, "area_share": s["area_share"],
                           "perimeter": s["perimeter"], "vertices": s["n_vertices"],
                           "holes": s["n_holes"], "compactness": s["compactness"],
                           "elongation": s["elongation"]} for s in sig],
        }

    def _answer(self, out, query_name):
        ans = json.loads(out)
        if query_name is not None:
            ans["query"] = query_name
        ans.setdefault("reason", "exact scan: fewer than 2000 vectors" if ans.get("method") == "exact"
                       else "approximate index")
        ans.pop("open_ms", None)
        for r in ans["results"]:
            r["name"] = os.path.basename(r["path"])
            r["thumbnail"] = f"/api/models/{r['id']}/thumbnail.png"
        return ans

    def similar(self, mid, k, kind):
        self.model_row(mid)
        out, _ = self.run("query", "--id", str(mid), "--db", self.db, "--json", "-k", str(k),
                          "--kind", kind)
        return self._answer(out, None)

    def _cached(self, name, make):
        path = os.path.join(self.cache, name)
        with self.lock:
            if not os.path.exists(path):
                tmp = path + ".part"
                make(tmp)
                os.replace(tmp, path)
        with open(path, "rb") as f:
            return f.read()

    def thumbnail(self, mid):
        r = self.model_row(mid)

        def make(tmp):
            self.run("render", r["path"], "-o", tmp + ".png", "--size", "256x256",
                     "--eps", str(self.first_eps))
            os.replace(tmp + ".png", tmp)
        return self._cached(f"{mid}.png", make)

    def _polygonize(self, mesh, eps, workdir):
        """(glb bytes, polygons, input faces) of MESH at EPS."""
        off = os.path.join(workdir, "poly.off")
        out, _ = self.run("polygonize", mesh, "-e", str(eps), "--triangulate", "--colors",
                          "-o", off, "--json")
        rep = json.loads(out)
        glb, _regions = glb_from_off(off)
        return glb, rep["polygons"], rep["faces_in"]

    def mesh_glb(self, mid):
        r = self.model_row(mid)

        def make(tmp):
            with tempfile.TemporaryDirectory(dir=self.dir) as d:
                glb, _, _ = self._polygonize(r["path"], self.first_eps, d)
            with open(tmp, "wb") as f:
                f.write(glb)
        return self._cached(f"{mid}.glb", make)

    # -- uploads --

    def with_upload(self, body, fmt, name, fn):
        """fn(path) on BODY saved as a mesh file; facetdb's messages name NAME,
        never the temporary file."""
        with tempfile.TemporaryDirectory(dir=self.dir) as d:
            path = os.path.join(d, "upload." + fmt)
            with open(path, "wb") as f:
                f.write(body)
            try:
                return fn(path, d)
            except ApiError as e:
                e.message = e.message.replace(path, name).replace("facetdb: ", "", 1)
                raise

    def query(self, body, fmt, name, k, kind):
        def go(path, _d):
            out, _ = self.run("query", path, "--db", self.db, "--json", "-k", str(k), "--kind", kind)
            return self._answer(out, name)
        return self.with_upload(body, fmt, name, go)

    def polygonize(self, body, fmt, name, eps):
        return self.with_upload(body, fmt, name, lambda path, d: self._polygonize(path, eps, d))


# ----------------------------------------------------------------- HTTP ----

def int_param(q, name, default, lo, hi):
    v = q.get(name, [None])[-1]
    if v is None or v == "":
        return default
    if not re.fullmatch(r"[0-9]{1,9}", v) or not lo <= int(v) <= hi:
        raise ApiError(400, f"{name} must be an integer from {lo} to {hi}, not '{v[:40]}'")
    return int(v)


class Handler(BaseHTTPRequestHandler):
    server_version = "facetdb-mock"
    protocol_version = "HTTP/1.1"

    # set by main()
    col = None
    web = None
    max_upload = 0
    quiet = True

    def log_message(self, fmt, *args):
        if not self.quiet:
            sys.stderr.write("mock: " + (fmt % args) + "\n")

    def send(self, status, body, ctype, extra=None):
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def send_json(self, obj, status=200):
        self.send(status, json.dumps(obj).encode("utf-8"), "application/json",
                  {"Cache-Control": "no-store"})

    def do_GET(self):
        self.route("GET")

    def do_HEAD(self):
        self.route("GET")

    def do_POST(self):
        self.route("POST")

    def do_PUT(self):
        self.route("PUT")

    def do_DELETE(self):
        self.route("DELETE")

    def route(self, method):
        url = urllib.parse.urlsplit(self.path)
        q = urllib.parse.parse_qs(url.query, keep_blank_values=True)
        path = url.path
        try:
            if not path.startswith("/api/"):
                self.need(method, "GET")
                return self.static(path)
            m = re.fullmatch(r"/api/models/([0-9]{1,9})(/similar|/thumbnail\.png|/mesh\.glb)?", path)
            if path in ("/api/health", "/api/info", "/api/labels", "/api/models"):
                self.need(method, "GET")
                if path == "/api/health":
                    return self.send_json(self.col.health())
                if path == "/api/info":
                    return self.send_json(self.col.info())
                if path == "/api/labels":
                    return self.send_json(self.col.labels())
                label = q.get("label", [None])[-1]
                return self.send_json(self.col.models(int_param(q, "offset", 0, 0, 10 ** 9),
                                                      int_param(q, "limit", 50, 1, LIMIT_MAX),
                                                      label if label else None))
            if m:
                self.need(method, "GET")
                mid, what = int(m.group(1)), m.group(2)
                if what is None:
                    return self.send_json(self.col.model(mid))
                if what == "/similar":
                    return self.send_json(self.col.similar(mid, int_param(q, "k", 10, 1, K_MAX),
                                                           self.kind(q)))
                if what == "/thumbnail.png":
                    return self.send(200, self.col.thumbnail(mid), "image/png",
                                     {"Cache-Control": "max-age=3600"})
                return self.send(200, self.col.mesh_glb(mid), "model/gltf-binary",
                                 {"Cache-Control": "max-age=3600"})
            if path in ("/api/query", "/api/polygonize"):
                self.need(method, "POST")
                return self.upload(path, q)
            raise ApiError(404, f"no such route: {path[:100]}")
        except ApiError as e:
            # A refused request's body may be unread: never read it as the next request.
            self.close_connection = True
            self.send_json({"error": e.message}, e.status)
        except subprocess.TimeoutExpired:
            self.send_json({"error": "the request took too long"}, 504)

    def need(self, method, allowed):
        if method != allowed:
            raise ApiError(405, f"{self.path.split('?')[0][:100]} takes {allowed}, not {method}")

    def kind(self, q):
        kind = q.get("kind", [""])[-1] or self.col.kinds[0]
        if kind not in self.col.kinds:
            raise ApiError(400, f"unknown descriptor kind '{kind[:40]}' ({', '.join(self.col.kinds)})")
        return kind

    def static(self, path):
        if path == "/":
            name = "index.html"
        elif path.startswith("/static/") and re.fullmatch(r"[A-Za-z0-9_-]+\.[a-z]+", path[8:]):
            name = path[8:]
        else:
            raise ApiError(404, f"no such page: {path[:100]}")
        ext = os.path.splitext(name)[1]
        file = os.path.join(self.web, name)
        if ext not in STATIC_TYPES or not os.path.isfile(file):
            raise ApiError(404, f"no such page: {path[:100]}")
        with open(file, "rb") as f:
            body = f.read()
        extra = {"Cache-Control": "no-cache"}
        if name == "index.html":
            extra["Content-Security-Policy"] = PAGE_CSP
        self.send(200, body, STATIC_TYPES[ext], extra)

    def read_body(self):
        length = self.headers.get("Content-Length")
        if length is None or not length.isdigit():
            raise ApiError(411, "send the mesh with a Content-Length")
        n = int(length)
        if n > self.max_upload:
            raise ApiError(413, f"the upload is {n} bytes; the limit is {self.max_upload}")
        if n == 0:
            raise ApiError(400, "the request has no mesh: send it as the body or as the form field 'mesh'")
        return self.rfile.read(n)

    def upload(self, path, q):
        body = self.read_body()
        fmt = (q.get("format", [""])[-1] or "").lower()
        name = None
        ctype = self.headers.get("Content-Type", "")
        if ctype.startswith("multipart/form-data"):
            msg = email.parser.BytesParser(policy=email.policy.HTTP).parsebytes(
                b"Content-Type: " + ctype.encode("latin-1") + b"\r\n\r\n" + body)
            part = next((p for p in msg.iter_parts() if p.get_param("name", header="content-disposition")
                         == "mesh"), None) if msg.is_multipart() else None
            if part is None:
                raise ApiError(400, "the form has no field 'mesh'")
            body = part.get_payload(decode=True) or b""
            name = os.path.basename(part.get_filename() or "") or None
            if name and not fmt:
                fmt = os.path.splitext(name)[1][1:].lower()
        if fmt not in MESH_FORMATS:
            raise ApiError(400, f"format: name the mesh format ({', '.join(MESH_FORMATS)}), "
                                f"not '{fmt[:20]}'" if fmt else
                           f"format: name the mesh format ({', '.join(MESH_FORMATS)})")
        name = name or ("upload." + fmt)
        if path == "/api/query":
            return self.send_json(self.col.query(body, fmt, name, int_param(q, "k", 10, 1, K_MAX),
                                                 self.kind(q)))
        eps_s = q.get("eps", [""])[-1]
        eps = self.col.first_eps
        if eps_s:
            try:
                eps = float(eps_s)
            except ValueError:
                eps = -1
            if not 0 <= eps <= 1:
                raise ApiError(400, f"eps must be a number from 0 to 1, not '{eps_s[:20]}'")
        glb, polygons, faces = self.col.polygonize(body, fmt, name, eps)
        self.send(200, glb, "model/gltf-binary",
                  {"X-Facetdb-Polygons": str(polygons), "X-Facetdb-Faces": str(faces),
                   "Cache-Control": "no-store"})


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--facetdb", help="the facetdb binary (default: $FACETDB, build/facetdb, PATH)")
    ap.add_argument("--bind", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8765, help="0: any free port")
    ap.add_argument("--workdir", help="fixture folder (default: a temporary one, removed at exit)")
    ap.add_argument("--web", default=os.path.join(REPO, "web"), help="the page's folder")
    ap.add_argument("--max-upload", type=int, default=64 << 20, help="bytes (default 64 MiB)")
    ap.add_argument("--verbose", action="store_true", help="log every request")
    args = ap.parse_args()

    tmp = None
    workdir = args.workdir
    if workdir is None:
        tmp = tempfile.mkdtemp(prefix="facetdb-mock.")
        workdir = tmp
    os.makedirs(workdir, exist_ok=True)
    try:
        Handler.col = Collection(find_facetdb(args.facetdb), os.path.abspath(workdir))
        Handler.web = os.path.abspath(args.web)
        Handler.max_upload = args.max_upload
        Handler.quiet = not args.verbose
        httpd = ThreadingHTTPServer((args.bind, args.port), Handler)
        httpd.daemon_threads = True

        def stop(_sig, _frame):
            threading.Thread(target=httpd.shutdown, daemon=True).start()
        signal.signal(signal.SIGTERM, stop)
        signal.signal(signal.SIGINT, stop)
        host, port = httpd.server_address[:2]
        print(f"listening on http://{host}:{port}/", flush=True)
        httpd.serve_forever()
        httpd.server_close()
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
