#!/usr/bin/env python3
"""OpenGL 2.1 fixed-function per-vertex lighting reference generator.

Renders random lit triangles through Mesa (OSMesa, off-screen) in
GL_FEEDBACK mode with GL_3D_COLOR, so Mesa returns the lit (and clamped)
per-vertex colours, and writes them to ``opengl_lighting.json`` beside this
script.  The lighting model is the one of the OpenGL 2.1 specification,
section 2.14.1; the script also evaluates that equation itself in numpy
(float64) for every vertex and prints the largest |Mesa - spec| per case and
overall.

Usage (from the repository root or anywhere):

    apt-get install -y libosmesa6
    python3 -m venv /work/.venv-gl
    /work/.venv-gl/bin/pip install -r tests/reference/requirements-opengl.txt
    /work/.venv-gl/bin/python tests/reference/generate_opengl.py

The platform is forced to OSMesa (PYOPENGL_PLATFORM=osmesa is set by the
script itself).  The run is seeded: running it again on the same Mesa build
rewrites the JSON byte-identically.  ``--check`` rebuilds and only compares
with the existing file (exit 1 if it differs).  ``--probe`` runs a few
experiments that are NOT written to the JSON, where Mesa 22 departs from the
spec (see probe()): shininess 0 together with an attenuation factor (an
attenuated positional light or any spot light), and two-sided lighting with
exactly one of the two shininesses 0 (Mesa takes 0^0 as 0 there).  The
reference cases avoid both; the shininess-0 cases are directional-only,
spot-free, with both materials at shininess 0.  Mesa's cone test is strict
(-L.D > cos cutoff, the spec has >=); no vertex lies on a cone's edge.
The generator exits with status 2 (after writing) if Mesa and the numpy
evaluation of the spec differ by more than 1e-5 anywhere.

Scene set-up (identical for every case)
---------------------------------------
* A fresh OSMesa context per case (so "defaults" really are GL's defaults).
* Projection: glOrtho(-10, 10, -10, 10, -10, 10); viewport 256 x 256.
  Every vertex lies inside the view volume: no clipping.
* GL_LIGHTING on, the listed lights on; GL_NORMALIZE and GL_RESCALE_NORMAL
  off, GL_COLOR_MATERIAL off, no culling, glFrontFace(GL_CCW).
  Normals are passed as unit vectors (float32-rounded) and every modelview is
  rigid (rotation + translation, or identity), so eye-space normals are unit
  up to float32 rounding.
* For each light: glLoadMatrixf(light.modelview), then glLightfv for all of
  its parameters (POSITION and SPOT_DIRECTION are thus transformed by that
  matrix: position by the full matrix, spot direction by its upper-left 3x3).
* Then glLoadMatrixf(case.modelview) and the vertices are drawn as
  GL_TRIANGLES (consecutive vertex triples are one triangle).

Positional lights have w = 1.  Directional (w = 0) lights may be spot
lights too: the spec's spot factor does not exempt w = 0 (there -L.D is the
same for every vertex) and Mesa applies it there as well.  Attenuation
values are set on directional lights too, where they must be ignored.

JSON layout (all numbers are full-precision floats; every input value is
exactly representable in float32, i.e. it is exactly what GL received)
------------------------------------------------------------------------
{
  "generator": "tests/reference/generate_opengl.py",
  "renderer": str,            # glGetString(GL_RENDERER)
  "version": str,             # glGetString(GL_VERSION)
  "seed": int,
  "cases": [
    {
      "name": str,
      "lights": [             # the enabled lights, GL_LIGHT0 + index
        {"index": int 0..7,
         "ambient": [r,g,b,a], "diffuse": [r,g,b,a], "specular": [r,g,b,a],
         "position": [x,y,z,w],      # as passed to glLightfv(GL_POSITION)
         "spot_direction": [x,y,z],  # as passed (not normalised)
         "spot_exponent": f, "spot_cutoff": f,   # cutoff 180 = no spot
         "constant_attenuation": f, "linear_attenuation": f,
         "quadratic_attenuation": f,
         "modelview": [16 floats, column-major]  # current when set
        }
        # or, for a light left at its GL defaults:
        {"index": int, "defaults": true}
        # (defaults: ambient (0,0,0,1); diffuse/specular (1,1,1,1) for
        #  light 0 and (0,0,0,1) otherwise; position (0,0,1,0) under the
        #  identity; spot direction (0,0,-1); exponent 0; cutoff 180;
        #  attenuation 1, 0, 0)
      ],
      "front": {"ambient": [4], "diffuse": [4], "specular": [4],
                "emission": [4], "shininess": f}
               or null (GL defaults: ambient (.2,.2,.2,1), diffuse
               (.8,.8,.8,1), specular (0,0,0,1), emission (0,0,0,1),
               shininess 0),
      "back": same as "front",
      "scene_ambient": [4] or null (GL default (.2,.2,.2,1)),
      "local_viewer": bool,   # GL_LIGHT_MODEL_LOCAL_VIEWER
      "two_side": bool,       # GL_LIGHT_MODEL_TWO_SIDE
      "modelview": [16 floats, column-major],  # current while drawing
      "vertices": [
        {"position": [x,y,z],     # object coordinates (glVertex3f)
         "normal": [x,y,z],       # object coordinates (glNormal3f)
         "face": "front"|"back",  # orientation of its triangle in window
                                  # coordinates (CCW = front), computed from
                                  # the recorded matrices and checked
                                  # against Mesa's feedback positions
         "color": [r,g,b,a]}      # Mesa's lit colour, clamped to [0, 1]
      ]
    }
  ]
}

With two_side true, vertices of back-facing triangles are lit with the back
material and the negated eye normal; with two_side false every vertex uses
the front material and its own normal, whatever "face" says.  Alpha is the
diffuse alpha of the material used.
"""

import argparse
import ctypes
import json
import math
import os
import sys

os.environ["PYOPENGL_PLATFORM"] = "osmesa"

import numpy as np  # noqa: E402
from OpenGL import GL  # noqa: E402
from OpenGL import arrays, osmesa  # noqa: E402
from OpenGL.raw.GL.VERSION import GL_1_0 as RAW  # noqa: E402

SEED = 20250614
N_CASES = 48
VIEWPORT = 256
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "opengl_lighting.json")

GL_DEFAULT_MATERIAL = {
    "ambient": [0.2, 0.2, 0.2, 1.0],
    "diffuse": [0.8, 0.8, 0.8, 1.0],
    "specular": [0.0, 0.0, 0.0, 1.0],
    "emission": [0.0, 0.0, 0.0, 1.0],
    "shininess": 0.0,
}
GL_DEFAULT_SCENE_AMBIENT = [0.2, 0.2, 0.2, 1.0]


def gl_default_light(index):
    on = 1.0 if index == 0 else 0.0
    return {
        "index": index,
        "ambient": [0.0, 0.0, 0.0, 1.0],
        "diffuse": [on, on, on, 1.0],
        "specular": [on, on, on, 1.0],
        "position": [0.0, 0.0, 1.0, 0.0],
        "spot_direction": [0.0, 0.0, -1.0],
        "spot_exponent": 0.0,
        "spot_cutoff": 180.0,
        "constant_attenuation": 1.0,
        "linear_attenuation": 0.0,
        "quadratic_attenuation": 0.0,
        "modelview": identity16(),
    }


# ---------------------------------------------------------------- helpers

def f32(x):
    """Round to float32 and back to Python floats (lists stay lists)."""
    a = np.asarray(x, dtype=np.float64).astype(np.float32).astype(np.float64)
    return a.tolist() if a.ndim else float(a)


def identity16():
    return f32(np.eye(4).T.reshape(16))


def mat_from16(m16):
    """Column-major 16 floats -> 4x4 float64 matrix (row-major maths)."""
    return np.array(m16, dtype=np.float64).reshape(4, 4).T


def random_rigid16(rng, max_t):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = rng.uniform(-max_t, max_t, size=3)
    return f32(m.T.reshape(16))


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def rand_unit(rng):
    return unit(rng.normal(size=3))


def rgba(rng, lo, hi, alpha=(1.0, 1.0)):
    c = list(rng.uniform(lo, hi, size=3)) + [rng.uniform(*alpha)]
    return f32(c)


# ------------------------------------------------------------- case design

def make_light(rng, index, n_lights, positional, spot, xform, center):
    s = 1.0 / n_lights ** 0.6
    light = {"index": index}
    light["ambient"] = rgba(rng, 0.0, 0.15 * s, (0.0, 1.0))
    light["diffuse"] = rgba(rng, 0.15 * s, 0.85 * s, (0.0, 1.0))
    light["specular"] = rgba(rng, 0.1 * s, 0.8 * s, (0.0, 1.0))
    mv16 = random_rigid16(rng, 3.0) if xform else identity16()
    m = mat_from16(mv16)
    minv = np.linalg.inv(m)
    if positional:
        eye_pos = rand_unit(rng) * rng.uniform(5.0, 15.0)
        given = minv @ np.append(eye_pos, 1.0)
        light["position"] = f32(list(given[:3]) + [1.0])
        eye_pos = (m @ np.array(light["position"]))[:3]
    else:
        d = rand_unit(rng) * rng.uniform(0.5, 2.0)
        given = minv[:3, :3] @ d
        light["position"] = f32(list(given) + [0.0])
    if spot:
        if positional:
            axis = unit(unit(center - eye_pos) + 0.35 * rng.normal(size=3))
        else:  # constant spot factor: -L.D is the same for every vertex
            axis = unit(-unit(d) + 0.5 * rng.normal(size=3))
        axis *= rng.uniform(0.5, 2.0)
        light["spot_direction"] = f32(minv[:3, :3] @ axis)
        light["spot_cutoff"] = f32(rng.uniform(10.0, 80.0))
        e = rng.choice([0.0, rng.uniform(0.0, 8.0), rng.uniform(8.0, 128.0)],
                       p=[0.2, 0.5, 0.3])
        light["spot_exponent"] = f32(e)
    else:
        # direction is ignored with cutoff 180, but set it anyway
        light["spot_direction"] = f32(rand_unit(rng))
        light["spot_cutoff"] = 180.0
        light["spot_exponent"] = f32(rng.uniform(0.0, 128.0))
    if positional:
        light["constant_attenuation"] = f32(rng.uniform(0.5, 1.3))
        light["linear_attenuation"] = f32(
            rng.choice([0.0, rng.uniform(0.0, 0.12)], p=[0.2, 0.8]))
        light["quadratic_attenuation"] = f32(
            rng.choice([0.0, rng.uniform(0.0, 0.012)], p=[0.2, 0.8]))
    else:
        # attenuation never applies to directional lights; set it anyway
        light["constant_attenuation"] = f32(rng.uniform(0.5, 2.0))
        light["linear_attenuation"] = f32(rng.uniform(0.0, 0.5))
        light["quadratic_attenuation"] = f32(rng.uniform(0.0, 0.1))
    light["modelview"] = mv16
    return light


def make_material(rng, shininess=None):
    mat = {
        "ambient": rgba(rng, 0.05, 0.4, (0.1, 1.0)),
        "diffuse": rgba(rng, 0.15, 0.75, (0.2, 0.95)),
        "specular": rgba(rng, 0.05, 0.7, (0.1, 1.0)),
        "emission": rgba(rng, 0.0, 0.12, (0.0, 1.0)),
    }
    if shininess is None:
        shininess = math.exp(rng.uniform(math.log(0.5), math.log(128.0)))
    mat["shininess"] = f32(shininess)
    return mat


def make_vertices(rng, mv16, n_tri):
    """n_tri non-degenerate triangles inside the view volume."""
    m = mat_from16(mv16)
    verts = []
    while len(verts) < 3 * n_tri:
        c = rng.uniform(-3.0, 3.0, size=3)
        tri = [f32(c + rng.uniform(-1.0, 1.0, size=3)) for _ in range(3)]
        eye = [(m @ np.append(p, 1.0))[:3] for p in tri]
        if max(np.max(np.abs(e)) for e in eye) > 9.5:
            continue
        area = signed_area(eye)
        if abs(area) < 0.05:
            continue
        face = "front" if area > 0 else "back"
        for p in tri:
            verts.append({"position": p, "normal": f32(rand_unit(rng)),
                          "face": face})
    return verts


def signed_area(eye3):
    """Signed area in eye x/y; the ortho projection and viewport preserve
    the orientation, so its sign is the window-space sign (CCW > 0)."""
    (x0, y0), (x1, y1), (x2, y2) = [(p[0], p[1]) for p in eye3]
    return 0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))


def design_cases(rng):
    cases = []
    # --- GL defaults, untouched
    cases.append(dict(name="defaults_light0", lights=[{"index": 0, "defaults": True}],
                      front=None, back=None, scene_ambient=None,
                      local_viewer=False, two_side=False, xform=False))
    cases.append(dict(name="defaults_light0_light1_two_side",
                      lights=[{"index": 0, "defaults": True},
                              {"index": 1, "defaults": True}],
                      front=None, back=None, scene_ambient=None,
                      local_viewer=False, two_side=True, xform=True))
    cases.append(dict(name="defaults_light0_local_viewer_materials",
                      lights=[{"index": 0, "defaults": True}],
                      front="random", back="random", scene_ambient=None,
                      local_viewer=True, two_side=True, xform=False))
    cases.append(dict(name="defaults_materials_random_lights",
                      lights="random", front=None, back=None,
                      scene_ambient="random", local_viewer=True,
                      two_side=False, xform=True, n_lights=3))
    # --- directional only, shininess 0
    cases.append(dict(name="directional_shininess0", lights="directional",
                      n_lights=2, front="shin0", back="shin0",
                      scene_ambient=None, local_viewer=False, two_side=True,
                      xform=False))
    cases.append(dict(name="directional_shininess0_xform", lights="directional",
                      n_lights=3, front="shin0", back="shin0",
                      scene_ambient="random", local_viewer=True,
                      two_side=True, xform=True))
    # (front shininess 0 with a non-zero back shininess is deliberately not
    #  here: Mesa then takes 0^0 as 0, see --probe)
    # --- random
    k = 0
    while len(cases) < N_CASES:
        n = 1 + (k % 8)
        cases.append(dict(name="random", lights="random", n_lights=n,
                          front="random", back="random",
                          scene_ambient=rng.choice(["default", "random"]),
                          local_viewer=bool(k % 2),
                          two_side=bool((k // 2) % 2),
                          xform=bool((k // 4) % 2)))
        k += 1
    return cases


def realise_case(rng, idx, d):
    light_xform = d["xform"]
    vert_xform = bool(idx % 2) if idx >= 6 else not d["xform"]
    mv16 = random_rigid16(rng, 1.5) if vert_xform else identity16()
    n_tri = int(rng.integers(22, 33))
    verts = make_vertices(rng, mv16, n_tri)
    m = mat_from16(mv16)
    center = np.mean([(m @ np.append(v["position"], 1.0))[:3] for v in verts],
                     axis=0)

    if isinstance(d["lights"], list):
        lights = d["lights"]
    else:
        n = d["n_lights"]
        indices = sorted(rng.choice(8, size=n, replace=False).tolist())
        lights = []
        for i in indices:
            positional = d["lights"] != "directional" and rng.uniform() < 0.6
            # no spot in the shininess-0 cases: any spot (or attenuated
            # positional) light sends Mesa down a non-spec path, see --probe
            spot = d["lights"] != "directional" and \
                rng.uniform() < (0.55 if positional else 0.25)
            lights.append(make_light(rng, i, n, positional, spot,
                                     light_xform, center))
    any_pos = any(l.get("position", [0, 0, 1, 0])[3] != 0.0 for l in lights)

    def material(kind):
        if kind is None:
            return None
        if kind == "shin0":
            assert not any_pos
            return make_material(rng, 0.0)
        return make_material(rng)

    front = material(d["front"])
    back = material(d["back"])
    sa = d["scene_ambient"]
    if sa is None or sa == "default":
        scene = None
    else:
        scene = rgba(rng, 0.0, 0.3, (0.0, 1.0))

    flags = []
    nd = sum(1 for l in lights if l.get("position", [0, 0, 1, 0])[3] == 0.0)
    ns = sum(1 for l in lights if l.get("spot_cutoff", 180.0) != 180.0)
    name = d["name"]
    if name == "random":
        name = "random_l%d" % len(lights)
    flags.append("dir%d_pos%d_spot%d" % (nd, len(lights) - nd, ns))
    if d["local_viewer"]:
        flags.append("lv")
    if d["two_side"]:
        flags.append("ts")
    if light_xform:
        flags.append("lxf")
    if vert_xform:
        flags.append("vxf")
    return {
        "name": "%02d_%s_%s" % (idx, name, "_".join(flags)),
        "lights": lights,
        "front": front,
        "back": back,
        "scene_ambient": scene,
        "local_viewer": d["local_viewer"],
        "two_side": d["two_side"],
        "modelview": mv16,
        "vertices": verts,
    }


# ------------------------------------------------------------ Mesa render

_GL_INFO = {}


def render(case):
    """Draw one case in a fresh OSMesa context, return Mesa's feedback:
    a list of triangles, each a list of 3 (window xyz, rgba) pairs."""
    ctx = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_RGBA, 24, 0, 0, None)
    if not ctx:
        raise RuntimeError("OSMesaCreateContextExt failed")
    buf = arrays.GLubyteArray.zeros((VIEWPORT, VIEWPORT, 4))
    if not osmesa.OSMesaMakeCurrent(ctx, buf, GL.GL_UNSIGNED_BYTE,
                                    VIEWPORT, VIEWPORT):
        raise RuntimeError("OSMesaMakeCurrent failed")
    try:
        _GL_INFO.setdefault("renderer", GL.glGetString(GL.GL_RENDERER).decode())
        _GL_INFO.setdefault("version", GL.glGetString(GL.GL_VERSION).decode())
        GL.glViewport(0, 0, VIEWPORT, VIEWPORT)
        GL.glMatrixMode(GL.GL_PROJECTION)
        GL.glLoadIdentity()
        GL.glOrtho(-10, 10, -10, 10, -10, 10)
        GL.glMatrixMode(GL.GL_MODELVIEW)
        GL.glDisable(GL.GL_NORMALIZE)
        GL.glDisable(GL.GL_RESCALE_NORMAL)
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glFrontFace(GL.GL_CCW)
        GL.glEnable(GL.GL_LIGHTING)
        for l in case["lights"]:
            li = GL.GL_LIGHT0 + l["index"]
            GL.glEnable(li)
            if l.get("defaults"):
                continue
            GL.glLoadMatrixf(l["modelview"])
            for key, pname in (("ambient", GL.GL_AMBIENT),
                               ("diffuse", GL.GL_DIFFUSE),
                               ("specular", GL.GL_SPECULAR),
                               ("position", GL.GL_POSITION),
                               ("spot_direction", GL.GL_SPOT_DIRECTION)):
                GL.glLightfv(li, pname, l[key])
            for key, pname in (("spot_exponent", GL.GL_SPOT_EXPONENT),
                               ("spot_cutoff", GL.GL_SPOT_CUTOFF),
                               ("constant_attenuation", GL.GL_CONSTANT_ATTENUATION),
                               ("linear_attenuation", GL.GL_LINEAR_ATTENUATION),
                               ("quadratic_attenuation", GL.GL_QUADRATIC_ATTENUATION)):
                GL.glLightf(li, pname, l[key])
        for side, face in (("front", GL.GL_FRONT), ("back", GL.GL_BACK)):
            mat = case[side]
            if mat is None:
                continue
            for key, pname in (("ambient", GL.GL_AMBIENT),
                               ("diffuse", GL.GL_DIFFUSE),
                               ("specular", GL.GL_SPECULAR),
                               ("emission", GL.GL_EMISSION)):
                GL.glMaterialfv(face, pname, mat[key])
            GL.glMaterialf(face, GL.GL_SHININESS, mat["shininess"])
        if case["scene_ambient"] is not None:
            GL.glLightModelfv(GL.GL_LIGHT_MODEL_AMBIENT, case["scene_ambient"])
        GL.glLightModeli(GL.GL_LIGHT_MODEL_LOCAL_VIEWER, int(case["local_viewer"]))
        GL.glLightModeli(GL.GL_LIGHT_MODEL_TWO_SIDE, int(case["two_side"]))
        GL.glLoadMatrixf(case["modelview"])

        n_tri = len(case["vertices"]) // 3
        size = n_tri * (2 + 3 * 7) + 64
        fb = (ctypes.c_float * size)()
        RAW.glFeedbackBuffer(size, GL.GL_3D_COLOR, fb)
        RAW.glRenderMode(GL.GL_FEEDBACK)
        GL.glBegin(GL.GL_TRIANGLES)
        for v in case["vertices"]:
            GL.glNormal3f(*v["normal"])
            GL.glVertex3f(*v["position"])
        GL.glEnd()
        count = RAW.glRenderMode(GL.GL_RENDER)
        err = GL.glGetError()
        if err != GL.GL_NO_ERROR or count < 0:
            raise RuntimeError("GL error %r / feedback count %d" % (err, count))
        return parse_feedback(list(fb[:count]))
    finally:
        osmesa.OSMesaDestroyContext(ctx)


def parse_feedback(data):
    tris = []
    i = 0
    polygon = float(GL.GL_POLYGON_TOKEN)
    while i < len(data):
        tok = data[i]
        if tok == polygon:
            n = int(data[i + 1])
            i += 2
            poly = []
            for _ in range(n):
                poly.append((data[i:i + 3], data[i + 3:i + 7]))
                i += 7
            if n != 3:
                raise RuntimeError("polygon with %d vertices" % n)
            tris.append(poly)
        else:
            raise RuntimeError("unexpected feedback token %r at %d" % (tok, i))
    return tris


def window_xyz(m, p):
    e = m @ np.append(p, 1.0)
    ndc = e[:3] / 10.0  # glOrtho(-10,10,...): x,y,z scaled; z negated
    ndc[2] = -ndc[2]
    return np.array([(ndc[0] + 1) * VIEWPORT / 2, (ndc[1] + 1) * VIEWPORT / 2,
                     (ndc[2] + 1) / 2])


def attach_colours(case, tris):
    """Match Mesa's feedback vertices to ours (by window position) and store
    the colours; check the face orientation against Mesa's positions."""
    verts = case["vertices"]
    if len(tris) != len(verts) // 3:
        raise RuntimeError("%s: %d triangles back, %d drawn"
                           % (case["name"], len(tris), len(verts) // 3))
    m = mat_from16(case["modelview"])
    worst = 0.0
    for t, poly in enumerate(tris):
        ours = [window_xyz(m, verts[3 * t + j]["position"]) for j in range(3)]
        theirs = [np.array(p) for p, _ in poly]
        used = set()
        for p, col in poly:
            d = [np.max(np.abs(np.array(p) - o)) for o in ours]
            j = int(np.argmin(d))
            if j in used:
                raise RuntimeError("ambiguous feedback vertex match")
            used.add(j)
            worst = max(worst, d[j])
            verts[3 * t + j]["color"] = [float(c) for c in col]
        # orientation from Mesa's own window coordinates, taken in the
        # order we drew the vertices (the feedback order may differ)
        order = [None] * 3
        for k, (p, _) in enumerate(poly):
            d = [np.max(np.abs(np.array(p) - o)) for o in ours]
            order[int(np.argmin(d))] = k
        w = [theirs[order[j]] for j in range(3)]
        a = (w[1][0] - w[0][0]) * (w[2][1] - w[0][1]) - \
            (w[2][0] - w[0][0]) * (w[1][1] - w[0][1])
        mesa_face = "front" if a > 0 else "back"
        if mesa_face != verts[3 * t]["face"]:
            raise RuntimeError("%s: face mismatch in triangle %d"
                               % (case["name"], t))
    if worst > 1e-2:
        raise RuntimeError("%s: feedback positions off by %g"
                           % (case["name"], worst))


# --------------------------------------------------- spec §2.14.1 in numpy

def full_light(l):
    return gl_default_light(l["index"]) if l.get("defaults") else l


def spec_colour(case, v):
    """OpenGL 2.1 §2.14.1 lighting of one vertex, float64; returns the
    unclamped RGBA."""
    m = mat_from16(case["modelview"])
    p_eye = (m @ np.append(v["position"], 1.0))[:3]
    n_eye = np.linalg.inv(m[:3, :3]).T @ np.array(v["normal"])
    side = "front"
    if case["two_side"] and v["face"] == "back":
        side = "back"
        n_eye = -n_eye
    mat = case[side] or GL_DEFAULT_MATERIAL
    am, dm, sm, em = (np.array(mat[k]) for k in
                      ("ambient", "diffuse", "specular", "emission"))
    shin = mat["shininess"]
    scene = np.array(case["scene_ambient"] or GL_DEFAULT_SCENE_AMBIENT)
    c = em[:3] + am[:3] * scene[:3]
    for l in map(full_light, case["lights"]):
        lm = mat_from16(l["modelview"])
        pos = lm @ np.array(l["position"])
        if pos[3] != 0.0:
            vp = pos[:3] / pos[3] - p_eye
            dist = np.linalg.norm(vp)
            vp = vp / dist
            att = 1.0 / (l["constant_attenuation"] + l["linear_attenuation"] * dist
                         + l["quadratic_attenuation"] * dist * dist)
        else:
            vp = unit(pos[:3])
            att = 1.0
        if l["spot_cutoff"] != 180.0:
            sd = unit(lm[:3, :3] @ np.array(l["spot_direction"]))
            cosang = float(np.dot(-vp, sd))
            if cosang >= math.cos(math.radians(l["spot_cutoff"])):
                spot = max(cosang, 0.0) ** l["spot_exponent"]
            else:
                spot = 0.0
        else:
            spot = 1.0
        ndl = float(np.dot(n_eye, vp))
        la, ld, ls = (np.array(l[k]) for k in ("ambient", "diffuse", "specular"))
        term = am[:3] * la[:3] + max(ndl, 0.0) * dm[:3] * ld[:3]
        if ndl > 0.0:
            if case["local_viewer"]:
                h = vp + unit(-p_eye)
            else:
                h = vp + np.array([0.0, 0.0, 1.0])
            h = unit(h)
            ndh = max(float(np.dot(n_eye, h)), 0.0)
            f = 1.0 if (ndh == 0.0 and shin == 0.0) else ndh ** shin
            term = term + f * sm[:3] * ls[:3]
        c = c + att * spot * term
    return np.append(c, dm[3])


# ------------------------------------------------------------------- output

def dump(doc):
    """Stable, compact-ish JSON: one vertex per line."""
    def j(x):
        return json.dumps(x, separators=(", ", ": "))
    out = ["{"]
    for k in ("generator", "renderer", "version", "seed"):
        out.append(' %s: %s,' % (j(k), j(doc[k])))
    out.append(' "cases": [')
    for ci, case in enumerate(doc["cases"]):
        out.append("  {")
        out.append('   "name": %s,' % j(case["name"]))
        out.append('   "lights": [')
        for li, l in enumerate(case["lights"]):
            out.append("    %s%s" % (j(l), "," if li + 1 < len(case["lights"]) else ""))
        out.append("   ],")
        for k in ("front", "back", "scene_ambient", "local_viewer",
                  "two_side", "modelview"):
            out.append("   %s: %s," % (j(k), j(case[k])))
        out.append('   "vertices": [')
        vs = case["vertices"]
        for vi, v in enumerate(vs):
            out.append("    %s%s" % (j(v), "," if vi + 1 < len(vs) else ""))
        out.append("   ]")
        out.append("  }%s" % ("," if ci + 1 < len(doc["cases"]) else ""))
    out.append(" ]")
    out.append("}")
    return "\n".join(out) + "\n"


def build():
    rng = np.random.default_rng(SEED)
    cases = []
    for idx, d in enumerate(design_cases(rng)):
        case = realise_case(rng, idx, d)
        attach_colours(case, render(case))
        cases.append(case)
    return {
        "generator": "tests/reference/generate_opengl.py",
        "renderer": _GL_INFO["renderer"],
        "version": _GL_INFO["version"],
        "seed": SEED,
        "cases": cases,
    }


def report(doc):
    overall = 0.0
    n_vert = 0
    rgb_clamped = rgb_total = 0
    all_clamped = all_total = 0
    unclamped_out = 0
    for case in doc["cases"]:
        worst = 0.0
        for v in case["vertices"]:
            raw = spec_colour(case, v)
            want = np.clip(raw, 0.0, 1.0)
            got = np.array(v["color"])
            worst = max(worst, float(np.max(np.abs(got - want))))
            rgb_clamped += int(np.sum((got[:3] == 0.0) | (got[:3] == 1.0)))
            all_clamped += int(np.sum((got == 0.0) | (got == 1.0)))
            unclamped_out += int(np.sum((raw[:3] <= 0.0) | (raw[:3] >= 1.0)))
            rgb_total += 3
            all_total += 4
            n_vert += 1
        overall = max(overall, worst)
        flag = "  <-- above 1e-5" if worst > 1e-5 else ""
        print("%-52s %3d vertices  max|Mesa-spec| = %.3e%s"
              % (case["name"], len(case["vertices"]), worst, flag))
    print("renderer: %s | version: %s" % (doc["renderer"], doc["version"]))
    print("cases: %d, vertices: %d" % (len(doc["cases"]), n_vert))
    print("overall max|Mesa-spec| = %.3e" % overall)
    print("RGB channels exactly 0 or 1: %d / %d = %.4f"
          % (rgb_clamped, rgb_total, rgb_clamped / rgb_total))
    print("RGB channels whose spec value is <= 0 or >= 1: %d / %d = %.4f"
          % (unclamped_out, rgb_total, unclamped_out / rgb_total))
    print("RGBA channels exactly 0 or 1: %d / %d = %.4f"
          % (all_clamped, all_total, all_clamped / all_total))
    return overall


def probe():
    """Cases outside the reference set, where Mesa departs from the spec.

    Mesa 22's fixed-function vertex program (main/ffvertex_prog.c) gives:
    1. (control, agrees) spot cut-off on a directional (w = 0) light: the
       spec's spot_i formula does not exempt w = 0 and Mesa applies it too
       (here the single light lies outside its cone: only emission and
       scene ambient remain).
    2. shininess 0 with an attenuated positional light or with any spot
       light (directional ones included), i.e. whenever Mesa has an
       attenuation factor: the key "material_shininess_is_zero" (both
       shininesses 0) makes Mesa skip the N.H dot product
       and feed LIT with (N.L, N.L, N.L, N.L), i.e. a specular factor of
       (N.L)^(N.L) instead of 1.
    3. two-sided lighting, front shininess 0, back shininess != 0 (or the
       reverse): Mesa's LIT evaluates 0^0 as 0 where N.L > 0 and N.H <= 0,
       the spec has 0^0 = 1.  (With both shininesses 0 and no attenuated
       light Mesa uses a special path that does match the spec.)
    """
    rng = np.random.default_rng(1)
    base = dict(local_viewer=False, two_side=False, scene_ambient=None,
                modelview=identity16())
    verts = make_vertices(rng, identity16(), 22)
    center = np.zeros(3)
    l_dspot = make_light(rng, 0, 1, False, False, False, center)
    l_dspot["position"] = f32([0.3, 0.2, 1.0, 0.0])
    l_dspot["spot_direction"] = f32([0.0, 0.0, -1.0])
    l_dspot["spot_cutoff"] = 5.0  # -L.D ~ 0.94 < cos 5deg: spec says spot = 0
    l_dspot["spot_exponent"] = 2.0
    l_pos = make_light(rng, 1, 1, True, False, False, center)
    l_dirs = [make_light(rng, i, 3, False, False, False, center)
              for i in range(3)]
    front0 = make_material(rng, 0.0)
    back_s = make_material(rng, 20.0)
    for name, lights, front, back, two_side in (
            ("directional_spot", [l_dspot], make_material(rng, 10.0), None, False),
            ("positional_shininess0", [l_pos], front0, None, False),
            ("two_side_front_shininess0_back_20", l_dirs, front0, back_s, True)):
        case = dict(base, name="probe_" + name, lights=lights, front=front,
                    back=back, two_side=two_side,
                    vertices=[dict(v) for v in verts])
        attach_colours(case, render(case))
        worst = 0.0
        for v in case["vertices"]:
            want = np.clip(spec_colour(case, v), 0, 1)
            worst = max(worst, float(np.max(np.abs(np.array(v["color"]) - want))))
        print("%-44s max|Mesa-spec| = %.3e" % (case["name"], worst))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="compare with the existing JSON instead of writing")
    ap.add_argument("--probe", action="store_true",
                    help="run the off-reference experiments")
    args = ap.parse_args()
    if args.probe:
        probe()
        return 0
    doc = build()
    text = dump(doc)
    overall = report(doc)
    if args.check:
        with open(OUT) as f:
            same = f.read() == text
        print("JSON %s" % ("identical" if same else "DIFFERS"))
        return 0 if same else 1
    with open(OUT, "w") as f:
        f.write(text)
    print("wrote %s" % OUT)
    return 0 if overall <= 1e-5 else 2


if __name__ == "__main__":
    sys.exit(main())
