#!/usr/bin/python3
"""Writes a synthetic but realistic `ius run` folder (the layout of docs/run-folder.md,
docs/run-folder.md) for the report's test and for looking at the report without a run.

  make_sample_run.py OUT_DIR [--seed N] [--without us,coverage,telemetry,...]
                             [--fail-phase NAME] [--board-dir DIR]

60 s of telemetry at 100 Hz: localise (hold), orbit (the reconstruction's joint moves), fuse,
approach, image-guided contact (d_d lowered in 0.25 mm steps, the force rising 0 -> 0.5 N through
a 300 N/m Winkler contact while the image quality rises), a raster scan over a polygon on the
chart, retract, park. Two safety events (a force spike over the warn level, a probe-speed clamp),
30 ultrasound frames with 8-bit PNG thumbnails (speckle, with a bright band once coupled), the
coverage map computed from the probe path, and run.json with one figure out of bounds.
--without drops optional parts (to test the report's notices); --fail-phase marks that phase
failed and the later ones skipped, as `ius run` records a failed phase.
Only the Python standard library and numpy (python3-numpy).
"""
import argparse
import json
import os
import shutil
import struct
import sys
import zlib

import numpy as np

RATE_HZ = 100.0
DURATION_S = 60.0
WINKLER_N_PER_M = 300.0  # boards/sim: 6.25e5 N/m^3 over the 12 x 40 mm face
FOOTPRINT_HALF_WIDTH_M = 0.0055  # half the 11 mm aperture swept across the line
FOOTPRINT_HALF_LENGTH_M = 0.001

PHASES = [  # name, sim start, sim end, wall seconds, message when ok
    ("localise", 0.0, 3.0, 0.41, "plane from 4 markers, residual 0.21 mm"),
    ("orbit", 3.0, 21.0, 6.8, "24 views at 45 deg, 0.30 m"),
    ("fuse", 21.0, 24.0, 2.3, "mesh of 48210 triangles published, ingested"),
    ("approach", 24.0, 30.0, 1.1, "at 0.5 mm above the surface"),
    ("contact", 30.0, 36.5, 2.9, "echo fraction 0.981 >= 0.976 at d_d = -1.75 mm"),
    ("scan", 36.5, 54.0, 4.2, "raster, 4 lines at 8 mm spacing, 14 mm/s"),
    ("retract", 54.0, 57.5, 0.7, "10 mm off the surface"),
    ("park", 57.5, 60.0, 0.5, "parked"),
]

REGION = [(-0.025, -0.015), (0.020, -0.018), (0.028, 0.000), (0.022, 0.016), (-0.018, 0.018),
          (-0.028, 0.002)]
RASTER_S2 = [-0.011, -0.003, 0.005, 0.013]
RASTER_S1 = (-0.023, 0.024)

CONTACT_STEP_M = 2.5e-4
CONTACT_START_D_M = 2.5e-4
CONTACT_STEPS = 8
CONTACT_FIRST_STEP_S = 30.3
CONTACT_STEP_PERIOD_S = 0.75
CONTACT_QUALITY = [0.31, 0.45, 0.62, 0.78, 0.88, 0.94, 0.968, 0.981]

EVENTS = [  # t, watch, value, limit, action
    (44.2, "contact_force_warn", None, 2.0, "warn"),  # value: the spike's peak
    (50.8, "probe_speed", 0.0523, 0.05, "clamp"),
]


def phase_of(t):
    for name, start, end, _, _ in PHASES:
        if start <= t < end:
            return name
    return PHASES[-1][0]


def first_order(target, t, tau_s):
    """The response of a first-order lag to a sampled setpoint (the distance controller)."""
    out = np.empty_like(target)
    out[0] = target[0]
    alpha = 1.0 - np.exp(-(t[1] - t[0]) / tau_s)
    for i in range(1, len(target)):
        out[i] = out[i - 1] + alpha * (target[i] - out[i - 1])
    return out


def raster_path(t, t0, t1):
    """(s1, s2) along the boustrophedon at constant speed between t0 and t1."""
    vertices = []
    for k, s2 in enumerate(RASTER_S2):
        a, b = RASTER_S1 if k % 2 == 0 else RASTER_S1[::-1]
        vertices += [(a, s2), (b, s2)]
    vertices = np.array(vertices)
    seg = np.linalg.norm(np.diff(vertices, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0) * cum[-1]
    return np.interp(s, cum, vertices[:, 0]), np.interp(s, cum, vertices[:, 1])


def make_telemetry(rng):
    t = np.arange(0.0, DURATION_S, 1.0 / RATE_HZ)
    n = len(t)
    phase = np.array([phase_of(x) for x in t])
    surface = np.isin(phase, ["approach", "contact", "scan", "retract"])

    # Distance setpoint and response (m): approach from 30 mm, contact steps, hold, retract.
    d_d = np.full(n, np.nan)
    ap = phase == "approach"
    d_d[ap] = CONTACT_START_D_M + (0.030 - CONTACT_START_D_M) * np.exp(-(t[ap] - 24.0) / 1.2)
    ct = (phase == "contact") | (phase == "scan")
    steps = np.clip(np.floor((t - CONTACT_FIRST_STEP_S) / CONTACT_STEP_PERIOD_S) + 1, 0,
                    CONTACT_STEPS - 1)
    d_d[ct] = CONTACT_START_D_M - CONTACT_STEP_M * steps[ct]
    rt = phase == "retract"
    d_d[rt] = d_d[ct][-1] + (0.010 - d_d[ct][-1]) * (1 - np.exp(-(t[rt] - 54.0) / 0.8))
    d = np.full(n, np.nan)
    d[surface] = first_order(d_d[surface], t[surface], 0.08)
    d[surface] += rng.normal(0.0, 2.0e-5, surface.sum())
    sc = phase == "scan"
    d[sc] += 1.2e-4 * np.sin(2 * np.pi * 0.35 * t[sc]) + rng.normal(0.0, 8.0e-5, sc.sum())

    # Normal force: the Winkler contact, the tissue a little stiffer in places, one spike.
    stiffness = WINKLER_N_PER_M * (1.0 + 0.08 * np.sin(2 * np.pi * 0.21 * t))
    force = np.where(surface, np.maximum(0.0, -np.nan_to_num(d)) * stiffness, 0.0)
    force += 1.6 * np.exp(-0.5 * ((t - EVENTS[0][0]) / 0.08) ** 2)
    force = np.maximum(0.0, force + rng.normal(0.0, 0.004, n))
    in_contact = (force > 0.03) & surface

    # Position on the chart: still during approach and contact, the raster during the scan.
    s1_d = np.full(n, np.nan)
    s2_d = np.full(n, np.nan)
    s1_d[surface], s2_d[surface] = RASTER_S1[0], RASTER_S2[0]
    s1_d[sc], s2_d[sc] = raster_path(t[sc], 36.8, 53.6)
    s1_d[rt], s2_d[rt] = s1_d[sc][-1], s2_d[sc][-1]
    s1 = s1_d + rng.normal(0.0, 2.0e-5, n)
    s2 = s2_d + rng.normal(0.0, 2.0e-5, n)
    psi_d = np.where(surface, 0.0, np.nan)
    align = np.where(surface, np.abs(rng.normal(0.0, 0.6, n)) + 0.3 * np.abs(np.sin(t)), np.nan)
    align[sc] += 0.4 * np.abs(np.sin(2 * np.pi * 0.5 * t[sc]))

    mode = np.where(surface, "surface", np.where(np.isin(phase, ["orbit", "park"]), "joint",
                                                 "hold"))
    safety = np.full(n, "normal")  # warn and clamp do not change the safety state
    q0 = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785])
    orbit = np.clip((t - 3.0) / 18.0, 0.0, 1.0) * (phase == "orbit")
    q = q0 + 0.35 * np.outer(np.sin(2 * np.pi * orbit), [1, 0.2, 0.4, 0.3, 0.5, 0.2, 0.6])
    q += rng.normal(0.0, 2e-5, q.shape)
    tau = np.array([0.0, -12.0, 0.5, 18.0, 0.4, 2.1, 0.05]) + rng.normal(0.0, 0.05, q.shape)
    tcp_z = 0.12 + np.nan_to_num(d, nan=0.06)
    columns = {
        "t_s": t, "cycle": np.arange(n) * 10, "mode": mode, "state": np.full(n, "normal"),
        "safety": safety, "in_contact": in_contact.astype(int), "force_n": force,
    }
    for j in range(7):
        columns[f"q{j + 1}"] = q[:, j]
    for j in range(7):
        columns[f"tau{j + 1}"] = tau[:, j]
    columns.update({
        "fx": rng.normal(0.0, 0.01, n), "fy": rng.normal(0.0, 0.01, n), "fz": -force,
        "tx": rng.normal(0.0, 1e-3, n), "ty": rng.normal(0.0, 1e-3, n),
        "tz": rng.normal(0.0, 1e-3, n),
        "s1": np.where(surface, s1, np.nan), "s2": np.where(surface, s2, np.nan), "d": d,
        "align_deg": align, "s1_d": s1_d, "s2_d": s2_d, "d_d": d_d, "psi_d": psi_d,
        "tcp_x": 0.5 + np.nan_to_num(s1), "tcp_y": np.nan_to_num(s2), "tcp_z": tcp_z,
        "tcp_qw": np.zeros(n), "tcp_qx": np.ones(n), "tcp_qy": np.zeros(n),
        "tcp_qz": np.zeros(n),
    })
    return columns


HEADER = ("t_s,cycle,mode,state,safety,in_contact,force_n,"
          "q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7,fx,fy,fz,tx,ty,tz,"
          "s1,s2,d,align_deg,s1_d,s2_d,d_d,psi_d,tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz")


def write_telemetry(path, columns):
    names = HEADER.split(",")
    with open(path, "w") as out:
        out.write(HEADER + "\n")
        for i in range(len(columns["t_s"])):
            fields = []
            for name in names:
                v = columns[name][i]
                if isinstance(v, (str, np.str_)):
                    fields.append(str(v))
                elif name in ("cycle", "in_contact"):
                    fields.append(str(int(v)))
                elif np.isnan(v):
                    fields.append("nan")
                else:
                    fields.append(f"{v:.6g}")
            out.write(",".join(fields) + "\n")


def write_png_grey(path, image):
    """An 8-bit greyscale PNG (colour type 0), written with zlib only."""
    image = np.ascontiguousarray(image, dtype=np.uint8)
    h, w = image.shape
    raw = b"".join(b"\x00" + image[r].tobytes() for r in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n")
        out.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        out.write(chunk(b"IDAT", zlib.compress(raw, 6)))
        out.write(chunk(b"IEND", b""))


def bmode_thumbnail(rng, coupling, band_depth=0.45, width=160, height=120):
    """Speckle (Rayleigh amplitude, smeared along the beam), log-compressed. Uncoupled: only the
    lens reverberations near the top; coupled: tissue echo fading with depth and the bright band
    of a boundary below the surface."""
    depth = np.linspace(0.0, 1.0, height)[:, None]
    speckle = rng.rayleigh(1.0, (height, width))
    kernel = np.array([0.25, 0.5, 1.0, 0.5, 0.25])
    speckle = np.apply_along_axis(lambda c: np.convolve(c, kernel / kernel.sum(), "same"), 0,
                                  speckle)
    reverb = 0.8 * (np.cos(2 * np.pi * depth * 14) > 0.7) * np.exp(-depth * 6)
    tissue = 0.25 * coupling * np.exp(-depth * 2.5)
    band = 1.2 * coupling * np.exp(-0.5 * ((depth - band_depth) / 0.025) ** 2)
    envelope = (1 - coupling) * reverb + tissue + band + 0.01
    amplitude = speckle * envelope
    db = 20 * np.log10(amplitude + 1e-4)
    image = np.clip((db + 42.0) / 45.0, 0.0, 1.0) * 255
    return image.astype(np.uint8)


def write_us(run, rng, columns, with_thumbnails=True):
    os.makedirs(os.path.join(run, "us", "thumbs"), exist_ok=True)
    t = columns["t_s"]
    rows = []
    for k in range(CONTACT_STEPS):
        t_frame = CONTACT_FIRST_STEP_S + CONTACT_STEP_PERIOD_S * k + 0.6
        rows.append((t_frame, "contact", CONTACT_QUALITY[k]))
    for t_frame in np.linspace(37.2, 53.2, 22):
        rows.append((float(t_frame), "scan", float(np.clip(rng.normal(0.975, 0.006), 0, 1))))
    with open(os.path.join(run, "us", "frames.csv"), "w") as out:
        out.write("index,t_s,stage,force_n,contact_quality,pose_valid,thumbnail\n")
        for index, (t_frame, stage, quality) in enumerate(rows):
            i = int(np.searchsorted(t, t_frame))
            coupling = float(np.clip((quality - 0.3) / 0.68, 0.0, 1.0))
            thumb = ""
            if with_thumbnails:
                thumb = f"us/thumbs/frame_{index:04d}.png"
                band = 0.45 + 0.08 * np.sin(index * 0.7) if stage == "scan" else 0.45
                write_png_grey(os.path.join(run, thumb), bmode_thumbnail(rng, coupling, band))
            out.write(f"{index},{t_frame:.3f},{stage},{columns['force_n'][i]:.4f},"
                      f"{quality:.4f},1,{thumb}\n")
    # Stand-ins for the sequence and the volume (valid headers, tiny data).
    with open(os.path.join(run, "us", "sequence.mha"), "wb") as out:
        out.write(b"ObjectType = Image\nNDims = 3\nDimSize = 16 12 30\n"
                  b"ElementType = MET_UCHAR\nElementDataFile = LOCAL\n")
        out.write(bytes(16 * 12 * 30))
    with open(os.path.join(run, "us", "volume.nrrd"), "wb") as out:
        out.write(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 16 16\n"
                  b"spacing: 0.5 0.5 0.5\nencoding: raw\n\n")
        out.write(rng.integers(0, 255, 16 ** 3, dtype=np.uint8).tobytes())


def point_in_polygon(x, y, polygon):
    inside = np.zeros_like(x, dtype=bool)
    n = len(polygon)
    for i in range(n):
        x0, y0 = polygon[i]
        x1, y1 = polygon[(i + 1) % n]
        crosses = ((y0 > y) != (y1 > y))
        x_cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0 + 1e-300)
        inside ^= crosses & (x < x_cross)
    return inside


def write_coverage(run, columns):
    h = 5e-4
    poly = np.array(REGION)
    origin = poly.min(axis=0) - h
    size = poly.max(axis=0) + h - origin
    width, height = int(np.ceil(size[0] / h)), int(np.ceil(size[1] / h))
    gx = origin[0] + (np.arange(width) + 0.5) * h
    gy = origin[1] + (np.arange(height) + 0.5) * h
    X, Y = np.meshgrid(gx, gy)  # row 0 = smallest s2
    region = point_in_polygon(X, Y, REGION)
    swept = np.zeros_like(region)
    contact = columns["in_contact"].astype(bool)
    for s1, s2 in zip(columns["s1"][contact], columns["s2"][contact]):
        c0 = max(0, int((s1 - FOOTPRINT_HALF_LENGTH_M - origin[0]) / h))
        c1 = min(width, int((s1 + FOOTPRINT_HALF_LENGTH_M - origin[0]) / h) + 1)
        r0 = max(0, int((s2 - FOOTPRINT_HALF_WIDTH_M - origin[1]) / h))
        r1 = min(height, int((s2 + FOOTPRINT_HALF_WIDTH_M - origin[1]) / h) + 1)
        swept[r0:r1, c0:c1] = True
    image = np.where(region, np.where(swept, 255, 128), 0).astype(np.uint8)
    pct = 100.0 * (region & swept).sum() / region.sum()
    with open(os.path.join(run, "coverage.pgm"), "wb") as out:
        out.write(f"P5\n{width} {height}\n255\n".encode())
        out.write(image.tobytes())
    with open(os.path.join(run, "coverage.json"), "w") as out:
        json.dump({"region": [list(v) for v in REGION], "origin": list(origin), "spacing_m": h,
                   "width": width, "height": height, "coverage_pct": round(pct, 2)}, out,
                  indent=2)
    return pct


def write_mesh(run):
    n = 20
    xs = np.linspace(-0.04, 0.04, n)
    verts = [(x + 0.5, y, 0.12 - 8.0 * (x * x + y * y)) for y in xs for x in xs]
    faces = []
    for r in range(n - 1):
        for c in range(n - 1):
            a = r * n + c
            faces += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
    with open(os.path.join(run, "mesh.ply"), "w") as out:
        out.write(f"ply\nformat ascii 1.0\nelement vertex {len(verts)}\nproperty float x\n"
                  f"property float y\nproperty float z\nelement face {len(faces)}\n"
                  "property list uchar int vertex_indices\nend_header\n")
        out.writelines(f"{x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in verts)
        out.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def write_board(run, board_dir):
    target = os.path.join(run, "board")
    if board_dir and os.path.isfile(os.path.join(board_dir, "board.yaml")):
        shutil.copytree(board_dir, target)
        return
    os.makedirs(target, exist_ok=True)
    with open(os.path.join(target, "board.yaml"), "w") as out:
        out.write("name: sim\nlimits:\n  force:\n    contact_warn_n: 2.0\n"
                  "    contact_limit_n: 3.0\n    total_limit_n: 5.0\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out_dir")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--without", default="",
                        help="comma-separated: us, thumbnails, coverage, telemetry, "
                             "safety_events, mesh, run.json")
    parser.add_argument("--fail-phase", default="")
    parser.add_argument("--board-dir", default=os.path.join(here, "..", "..", "boards", "sim"))
    args = parser.parse_args()
    without = {w for w in args.without.split(",") if w}
    known = {"us", "thumbnails", "coverage", "telemetry", "safety_events", "mesh", "run.json"}
    if without - known:
        sys.exit(f"make_sample_run: --without: unknown part(s) {sorted(without - known)}")
    if args.fail_phase and args.fail_phase not in [p[0] for p in PHASES]:
        sys.exit(f"make_sample_run: --fail-phase: no phase '{args.fail_phase}'")

    run = args.out_dir
    if os.path.exists(run):
        shutil.rmtree(run)
    os.makedirs(run)
    rng = np.random.default_rng(args.seed)
    columns = make_telemetry(rng)
    write_board(run, args.board_dir)
    if "telemetry" not in without:
        write_telemetry(os.path.join(run, "telemetry.csv"), columns)
    if "safety_events" not in without:
        with open(os.path.join(run, "safety_events.csv"), "w") as out:
            out.write("t_s,cycle,watch,value,limit,action\n")
            for t_event, watch, value, limit, action in EVENTS:
                i = int(round(t_event * RATE_HZ))
                if value is None:
                    value = float(columns["force_n"][i - 10:i + 10].max())
                out.write(f"{t_event:.3f},{columns['cycle'][i]},{watch},{value:.4g},{limit:.4g},"
                          f"{action}\n")
    if "us" not in without:
        write_us(run, rng, columns, with_thumbnails="thumbnails" not in without)
    pct = write_coverage(run, columns) if "coverage" not in without else float("nan")
    if "mesh" not in without:
        write_mesh(run)
    with open(os.path.join(run, "plane.json"), "w") as out:
        json.dump({"centre": [0.5, 0.0, 0.1], "normal": [0.0, 0.0, 1.0],
                   "markers_used": [0, 1, 2, 3], "residual_m": 2.1e-4,
                   "centre_error_m": 3.4e-4, "normal_error_deg": 0.21}, out, indent=2)
    with open(os.path.join(run, "perception.txt"), "w") as out:
        out.write("views 24\nmesh_triangles 48210\nmesh_rms_mm 0.31\n")

    phases, failed = [], False
    for name, start, end, wall, message in PHASES:
        status = "ok"
        if failed:
            status, message = "skipped", "not run: an earlier phase failed"
        elif name == args.fail_phase:
            status, failed = "failed", True
            message = f"{name}: contact lost (force 0.01 N < 0.05 N for 0.5 s) at s1 = 12.4 mm"
        phases.append({"name": name, "status": status, "sim_start_s": start, "sim_end_s": end,
                       "wall_s": wall, "message": message})
    contact = columns["in_contact"].astype(bool)
    err = (columns["d"] - columns["d_d"])[contact & (columns["t_s"] > 36.5)] * 1e3
    figures = [
        ("demo_max_force_n", float(columns["force_n"].max()), "N", "<= 3.3", None),
        ("demo_contact_force_n", 0.52, "N", "", True),
        ("demo_d_rms_mm", float(np.sqrt(np.mean(err ** 2))), "mm", "<= 0.5", None),
        ("demo_normal_err_deg_rms", 2.31, "deg", "<= 2", False),
        ("demo_coverage_pct", None if np.isnan(pct) else pct, "%", ">= 90", None),
        ("demo_mesh_rms_mm", 0.31, "mm", "<= 0.5", True),
        ("demo_inclusion_centroid_error_mm_max", 0.62, "mm", "<= 1", True),
        ("demo_wall_s", 18.9, "s", "<= 60", True),
        ("demo_sim_s", DURATION_S, "s", "", True),
    ]
    figure_rows = []
    for name, value, unit, bound, ok in figures:
        if ok is None:
            if value is None:
                ok = False
            else:
                relation, limit = bound.split()
                ok = value <= float(limit) if relation == "<=" else value >= float(limit)
        figure_rows.append({"name": name, "value": value, "unit": unit, "bound": bound,
                            "ok": bool(ok)})
    record = {"board_dir": os.path.abspath(args.board_dir), "board_name": "sim",
              "command_line": f"ius run --board boards/sim --seed {args.seed} --pattern raster",
              "seed": args.seed, "started_utc": "2026-12-15T10:42:07Z", "phases": phases,
              "figures": figure_rows, "region": [list(v) for v in REGION]}
    if "run.json" not in without:
        with open(os.path.join(run, "run.json"), "w") as out:
            json.dump(record, out, indent=2)
    print(run)


if __name__ == "__main__":
    main()
