#!/usr/bin/python3
"""The run report (tools/report/ius-report) on synthetic run folders (make_sample_run.py).

  test_report.py --report PATH/ius-report [--work-dir DIR]

Checks, with readers independent of the report's code (html.parser, a PNG chunk reader with
CRC checks, json):
  - a full run folder gives report.html; every <img> it references exists and is a valid PNG
    of a reasonable size (>= 600 px wide for plots, at most 2000 px);
  - each figure of run.json appears in the HTML with its value and OK or FAILED (text, not
    colour only), the verdict says FAILED when a figure is out of bounds;
  - all figures in bounds: the verdict says PASSED;
  - a failed phase is named as FAILED with its message; skipped phases say skipped;
  - without us/, coverage, telemetry or safety events the report is still written and says
    what is missing;
  - without run.json ius-report exits non-zero and its message names run.json.
Exit 0 when all pass.
"""
import argparse
import html
import html.parser
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_SAMPLE = os.path.join(HERE, "make_sample_run.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
ARGS = None


def png_size(path):
    """(width, height) of a PNG after checking the signature, every chunk's CRC and that
    IHDR comes first and IEND last; raises AssertionError otherwise."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature"
    position, kinds, size = 8, [], None
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        (crc,) = struct.unpack(">I", data[position + 8 + length:position + 12 + length])
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == crc, f"{path}: bad CRC in {kind}"
        if kind == b"IHDR":
            size = struct.unpack(">II", body[:8])
        kinds.append(kind)
        position += 12 + length
    assert kinds and kinds[0] == b"IHDR" and kinds[-1] == b"IEND", f"{path}: chunks {kinds}"
    assert b"IDAT" in kinds, f"{path}: no image data"
    return size


class Page(html.parser.HTMLParser):
    """The <img> sources and the visible text of the report."""

    def __init__(self):
        super().__init__()
        self.images, self.links, self.text = [], [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        if tag == "a":
            self.links.append(attrs.get("href", ""))

    def handle_data(self, data):
        self.text.append(data)


def make_run(directory, *options):
    subprocess.run([PYTHON, MAKE_SAMPLE, directory, *options], check=True,
                   stdout=subprocess.DEVNULL)
    return directory


def report(run_dir):
    return subprocess.run([PYTHON, ARGS.report, run_dir], capture_output=True, text=True)


def parse(run_dir):
    with open(os.path.join(run_dir, "report.html")) as f:
        page = Page()
        page.feed(f.read())
    return page, re.sub(r"\s+", " ", " ".join(page.text))


def row_texts(run_dir):
    """The text of each table row (<tr>), whitespace collapsed."""
    with open(os.path.join(run_dir, "report.html")) as f:
        source = f.read()
    rows = re.findall(r"<tr[^>]*>(.*?)</tr>", source, flags=re.S)
    return [html.unescape(re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", r))).strip()
            for r in rows]


class ReportTest(unittest.TestCase):
    """One sample run; the variants are copies with parts removed or run.json edited."""

    @classmethod
    def setUpClass(cls):
        cls.work = ARGS.work_dir or tempfile.mkdtemp(prefix="ius-report-test-")
        if os.path.exists(cls.work):
            shutil.rmtree(cls.work)
        os.makedirs(cls.work)
        cls.sample = make_run(os.path.join(cls.work, "sample"))

    def variant(self, name, remove=(), fail_phase=""):
        run_dir = os.path.join(self.work, name)
        shutil.copytree(self.sample, run_dir, ignore=shutil.ignore_patterns("plots",
                                                                             "report.html"))
        for part in remove:
            path = os.path.join(run_dir, part)
            shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)
        if fail_phase:  # as `ius run` records it: the phase failed, the later ones skipped
            with open(os.path.join(run_dir, "run.json")) as f:
                record = json.load(f)
            names = [p["name"] for p in record["phases"]]
            for p in record["phases"][names.index(fail_phase):]:
                p["status"], p["message"] = "skipped", "not run: an earlier phase failed"
            record["phases"][names.index(fail_phase)].update(
                status="failed", message="contact lost (force 0.01 N < 0.05 N for 0.5 s)")
            with open(os.path.join(run_dir, "run.json"), "w") as f:
                json.dump(record, f)
        return run_dir

    def check_written(self, run_dir):
        result = report(run_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        path = os.path.join(run_dir, "report.html")
        self.assertEqual(result.stdout.strip(), path)
        self.assertTrue(os.path.isfile(path))
        return parse(run_dir)

    def check_images(self, run_dir, page):
        for src in page.images:
            path = os.path.join(run_dir, src)
            self.assertTrue(os.path.isfile(path), f"<img src={src}> does not exist")
            width, height = png_size(path)
            self.assertTrue(600 <= width <= 2000 and 150 <= height <= 2000,
                            f"{src}: {width} x {height} px")
            self.assertGreater(os.path.getsize(path), 5000, f"{src}: suspiciously small")

    def test_full_run(self):
        run_dir = self.variant("full")
        page, text = self.check_written(run_dir)
        self.assertEqual(sorted(os.path.basename(s) for s in page.images),
                         ["coverage.png", "force.png", "timeline.png", "tracking.png"])
        self.check_images(run_dir, page)
        with open(os.path.join(run_dir, "run.json")) as f:
            figures = json.load(f)["figures"]
        self.assertTrue(any(not f["ok"] for f in figures), "the sample has a failed figure")
        rows = row_texts(run_dir)
        for figure in figures:
            matching = [r for r in rows if r.startswith(figure["name"] + " ")]
            self.assertEqual(len(matching), 1, figure["name"])
            cells = matching[0].split()
            self.assertAlmostEqual(float(cells[1]), figure["value"],
                                   delta=abs(figure["value"]) * 1e-3, msg=matching[0])
            self.assertEqual(cells[2], figure["unit"])
            self.assertIn(figure["bound"] or "reported", matching[0])
            # A figure without a bound is not ticked: it says so.
            expected = ("no bound" if not figure["bound"] else "OK") if figure["ok"] else "FAILED"
            self.assertTrue(matching[0].endswith(expected), matching[0])
        failed = [f["name"] for f in figures if not f["ok"]]
        verdict = text.split("Board")[0]
        self.assertIn(f"FAILED: {len(failed)} of {len(figures)} figures out of bounds", verdict)
        for name in failed:
            self.assertIn(name, verdict, "the verdict names the failed figure")
        # The safety events' table, with the watch names of safety_events.csv.
        self.assertIn("contact_force_warn", text)
        self.assertIn("probe_speed", text)
        # The files of the run are linked, and the note on 3D Slicer is there.
        for name in ("mesh.ply", "us/volume.nrrd", "us/sequence.mha", "telemetry.csv"):
            self.assertIn(name, page.links)
        self.assertIn("3D Slicer", text)
        self.assertNotIn("Not available", text)

    def test_all_in_bounds_passes(self):
        run_dir = self.variant("all_ok", remove=("telemetry.csv", "coverage.json"))
        with open(os.path.join(run_dir, "run.json")) as f:
            record = json.load(f)
        for figure in record["figures"]:
            figure["ok"] = True
        with open(os.path.join(run_dir, "run.json"), "w") as f:
            json.dump(record, f)
        _, text = self.check_written(run_dir)
        self.assertIn(f"PASSED: all {len(record['figures'])} figures in bounds",
                      text.split("Board")[0])
        self.assertNotIn("FAILED", text.split("Board")[0])

    def test_failed_phase_and_no_ultrasound(self):
        run_dir = self.variant("failed_phase_no_us", remove=("us",), fail_phase="scan")
        page, text = self.check_written(run_dir)
        self.check_images(run_dir, page)
        self.assertIn("Phase scan FAILED: contact lost", text.split("Board")[0])
        rows = row_texts(run_dir)
        scan = [r for r in rows if r.startswith("scan ")]
        self.assertEqual(len(scan), 1)
        self.assertIn("FAILED", scan[0].split())
        for later in ("retract", "park"):
            self.assertIn("skipped", [r for r in rows if r.startswith(later + " ")][0])
        self.assertIn("force.png", " ".join(page.images))
        self.assertIn("Not available: us/frames.csv is missing", text)
        self.assertIn("us/volume.nrrd missing", text)

    def test_without_coverage_telemetry_and_events(self):
        run_dir = self.variant("no_coverage_telemetry",
                               remove=("coverage.pgm", "telemetry.csv", "safety_events.csv"))
        page, text = self.check_written(run_dir)
        self.check_images(run_dir, page)
        self.assertEqual([os.path.basename(s) for s in page.images], ["timeline.png"])
        self.assertIn("Not available: coverage.pgm missing: no coverage map", text)
        self.assertIn("telemetry.csv is missing: no force plot", text)
        self.assertIn("telemetry.csv is missing: no tracking plot", text)
        self.assertIn("Not available: safety_events.csv is missing", text)

    def test_missing_run_json_fails_naming_the_file(self):
        run_dir = self.variant("no_run_json", remove=("run.json",))
        result = report(run_dir)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(os.path.join(run_dir, "run.json") + ": missing", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(run_dir, "report.html")))

    def test_unreadable_run_json_fails_naming_the_file(self):
        run_dir = self.variant("bad_run_json")
        with open(os.path.join(run_dir, "run.json"), "w") as f:
            f.write('{"phases": [')
        result = report(run_dir)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("run.json: not readable as JSON", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(run_dir, "report.html")))


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--report", required=True, help="the ius-report script")
    parser.add_argument("--work-dir", default="", help="where the run folders go (kept)")
    ARGS, rest = parser.parse_known_args()
    started = time.monotonic()
    outcome = unittest.main(argv=[sys.argv[0], "-v", *rest], exit=False)
    print(f"report_test_seconds {time.monotonic() - started:.1f} s")
    sys.exit(0 if outcome.result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
