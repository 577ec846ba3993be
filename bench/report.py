#!/usr/bin/env python3
"""Turns one run of solver_bench (Google Benchmark JSON) into the tables of BENCHMARKS.md.

Every ratio is computed from the one JSON file, so both sides of a ratio were measured in the same
run on the same machine state. Usage:

    report.py SOLVER_BENCH_JSON [--cli CLI_RUNS_JSON] [--machine MACHINE_JSON] [--summary OUT_JSON]

Prints Markdown tables to stdout; --summary also writes the headline ratios and goal checks as JSON.
Benchmark names are `<group>/<body>/<cells>/t<threads>` (bench/bench_registry.hpp).
"""

import argparse
import json
import statistics
import sys


def load_runs(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b["run_name"] if "run_name" in b else b["name"]
        # Google Benchmark appends attributes (/process_time, /real_time, /iterations:N) to the name.
        parts = [p for p in name.split("/")
                 if p not in ("real_time", "process_time") and not p.startswith("iterations:")]
        if len(parts) != 4:
            continue
        group, body, cells, threads = parts
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        # Repetitions: keep the fastest (the least disturbed on a shared machine).
        seconds = b["real_time"] * scale
        cpu_seconds = b["cpu_time"] * scale
        key = (group, body, int(cells), int(threads[1:]))
        if key not in runs or seconds < runs[key]["seconds"]:
            entry = dict(b)
            entry["seconds"] = seconds
            entry["cpu_seconds"] = cpu_seconds
            runs[key] = entry
    return data.get("context", {}), runs


def fmt(x, digits=3):
    if x is None:
        return "-"
    if x == 0:
        return "0"
    if abs(x) >= 100:
        return f"{x:.0f}"
    if abs(x) >= 10:
        return f"{x:.1f}"
    return f"{x:.{digits - 1}f}" if abs(x) >= 1 else f"{x:.{digits}g}"


def table(headers, rows):
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    for r in rows:
        out.append("| " + " | ".join(r) + " |")
    return "\n".join(out)


class Report:
    def __init__(self, runs):
        self.runs = runs

    def get(self, group, body, cells, threads=1):
        return self.runs.get((group, body, cells, threads))

    def seconds(self, *key):
        r = self.get(*key)
        return r["seconds"] if r else None

    def cpu_seconds(self, *key):
        """CPU time of the whole process per iteration (MeasureProcessCPUTime)."""
        r = self.get(*key)
        return r["cpu_seconds"] if r else None

    def mrays(self, *key):
        """Throughput in millions of items (rays, or cells for the adaptive mode) per second."""
        r = self.get(*key)
        return r["items_per_second"] / 1e6 if r and "items_per_second" in r else None

    def counter(self, name, *key):
        r = self.get(*key)
        return r.get(name) if r else None

    def scenes(self):
        return sorted({(body, cells) for (group, body, cells, _) in self.runs if group == "ray.umbra"},
                      key=lambda s: (triangles_order(s[0]), s[1]))


def triangles_order(body):
    order = {"box12": 0, "sphere1k": 1, "sphere10k": 2, "sphere100k": 3}
    return order.get(body, 10 + TRACKING_BODIES.index(body) if body in TRACKING_BODIES else 99)


# The realistic scenes of issue 16 (bench/bench_scenes.hpp): the wing's plane through the body.
TRACKING_BODIES = ["cad_box12", "cad_sphere10k", "cad_sphere100k", "cad_torus10k", "cad_torus100k", "cad_dish25k",
                   "cad_soup200k"]
# The bodies the ratio goals are about (the 10k ones are there for the cost growth).
REALISTIC_BODIES = ["cad_box12", "cad_sphere100k", "cad_torus100k", "cad_dish25k", "cad_soup200k"]


def ray_lit_fraction(rep, body):
    """The ray step's lit fraction on a 1000^2 scene, from its blocked and traced counts."""
    blocked = rep.counter("blocked", "ray.umbra", body, 1000, 1)
    rays = rep.counter("rays", "ray.umbra", body, 1000, 1)
    return 1.0 - blocked / rays if blocked is not None and rays else None


def section(out, title, headers, rows):
    """Appends the section `## title` with its table, or nothing when it has no rows (its
    benchmarks were not run)."""
    if rows:
        out.append(f"## {title}\n")
        out.append(table(headers, rows))
        out.append("")


def ms(seconds):
    return None if seconds is None else 1e3 * seconds


def ratio(a, b):
    return a / b if a is not None and b not in (None, 0) else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench_json")
    ap.add_argument("--cli", help="JSON written by run_benchmarks.sh for the `umbra run` timings")
    ap.add_argument("--cli-steps", help="JSON written by run_benchmarks.sh: `umbra run` step costs of the realistic scenes")
    ap.add_argument("--cli-year-mesh", help="JSON written by run_benchmarks.sh: `umbra run` of a year with the 100k sphere")
    ap.add_argument("--machine", help="JSON with the machine description")
    ap.add_argument("--summary", help="write headline ratios and goal checks here")
    args = ap.parse_args()

    context, runs = load_runs(args.bench_json)
    rep = Report(runs)
    out = []
    summary = {"ratios": {}, "goals": []}

    if args.machine:
        with open(args.machine) as f:
            machine = json.load(f)
        out.append("## Machine\n")
        for k, v in machine.items():
            out.append(f"- {k}: {v}")
        out.append("")
    out.append(f"Google Benchmark: {context.get('date', '?')}, load average at start "
               f"{', '.join(f'{x:.2f}' for x in context.get('load_avg', []))}\n")

    # 1. The ray path against raw Embree, per scene.
    rows = []
    for body, cells in rep.scenes():
        raw16 = rep.mrays("ray.raw16", body, cells, 1)
        umbra = rep.mrays("ray.umbra", body, cells, 1)
        rows.append([
            body, f"{cells}^2", fmt(rep.counter("triangles", "ray.umbra", body, cells, 1), 3),
            fmt(raw16), fmt(rep.mrays("ray.raw1", body, cells, 1)), fmt(umbra),
            fmt(ratio(umbra, raw16)),
            fmt(ratio(rep.mrays("ray.raw16", body, cells, 2), raw16)),
            fmt(ratio(rep.mrays("ray.umbra", body, cells, 2), umbra)),
            fmt(ratio(rep.cpu_seconds("ray.umbra", body, cells, 2), rep.cpu_seconds("ray.umbra", body, cells, 1))),
            fmt(rep.mrays("ray.umbra", body, cells, 2)),
        ])
        if rep.counter("blocked", "ray.umbra", body, cells, 1) != rep.counter("blocked", "ray.raw16", body, cells, 1):
            rows[-1][0] += " (!) blocked counts differ"
    out.append("## Ray step against raw Embree (Mrays/s, same rays, mask written)\n")
    out.append(table(["body", "cells", "triangles", "raw16 1t", "raw1 1t", "Umbra 1t", "Umbra / raw16",
                      "raw16 2t/1t", "Umbra 2t/1t", "Umbra CPU 2t/1t", "Umbra 2t"], rows))
    out.append("\n2t/1t: wall-clock throughput ratio of 2 threads to 1 (the goal's measure; it needs a free "
               "second core). CPU 2t/1t: CPU time of the whole process, 2 threads over 1; 1.00 means the "
               "second thread did no extra work, so the step scales to 2x wherever a core is free.")
    out.append("")

    # 2. Where the ray step's time goes, at 1000^2.
    rows = []
    for body in ("box12", "sphere100k"):
        cells = 1000
        base = rep.mrays("ray.raw16", body, cells, 1)
        variants = [
            ("ray.raw16", "raw rtcOccluded16, static robust scene of body + panel (the baseline)"),
            ("ray.raw16fast", "raw, same scene without RTC_SCENE_FLAG_ROBUST"),
            ("ray.raw16dyn", "raw, the old Umbra layout: DYNAMIC + LOW two-level scene"),
            ("ray.raw16body", "raw, Umbra's body scene: the body alone, static robust"),
            ("ray.umbra.nocull", "Umbra step, culling off: every ray through Embree"),
            ("ray.umbra", "Umbra step (culling on), mask written"),
            ("ray.umbra.area", "Umbra step, totals only (what `umbra run` asks)"),
        ]
        for group, label in variants:
            v = rep.mrays(group, body, cells, 1)
            if v is not None:
                rows.append([body, group, label, fmt(v), fmt(ratio(v, base))])
    out.append("## Ray step, decomposed (1000^2 cells, 1 thread)\n")
    out.append(table(["body", "benchmark", "what", "Mrays/s", "/ raw16"], rows))
    out.append("")

    # 3. Adaptive mode.
    rows = []
    for body, cells in rep.scenes():
        full = rep.seconds("ray.umbra", body, cells, 1)
        ad = rep.seconds("ray.adaptive", body, cells, 1)
        rays = rep.counter("rays", "ray.adaptive", body, cells, 1)
        full_rays = rep.counter("rays", "ray.umbra", body, cells, 1)
        same = rep.counter("blocked", "ray.adaptive", body, cells, 1) == rep.counter("blocked", "ray.umbra", body, cells, 1)
        rows.append([body, f"{cells}^2", fmt(full * 1e3 if full else None), fmt(ad * 1e3 if ad else None),
                     fmt(ratio(full, ad)), fmt(rays, 3), fmt(ratio(full_rays, rays)),
                     fmt(ratio(rep.seconds("ray.adaptive", body, cells, 1), rep.seconds("ray.adaptive", body, cells, 2))),
                     "yes" if same else "NO"])
    out.append("## Adaptive ray step (spacing 8) against the full step (1 thread, mask written)\n")
    out.append(table(["body", "cells", "full ms", "adaptive ms", "speed-up", "rays traced", "fewer rays",
                      "adaptive 2t/1t", "same totals"], rows))
    out.append("")

    # 4. Projection against rays.
    rows = []
    for body, cells in rep.scenes():
        ray = rep.seconds("ray.umbra", body, cells, 1)
        area = rep.seconds("proj.area", body, cells, 1)
        cl = rep.seconds("proj.cells", body, cells, 1)
        if area is None and cl is None:
            continue
        rows.append([body, f"{cells}^2", fmt(ray * 1e3 if ray else None), fmt(area * 1e6 if area else None),
                     fmt(cl * 1e3 if cl else None), fmt(ratio(ray, area)), fmt(ratio(ray, cl))])
    section(out, "Projection step against the ray step (1 thread)",
            ["body", "cells", "ray step ms", "projection area us", "projection cells ms",
             "ray / proj area", "ray / proj cells"], rows)

    # 5. Peers.
    rows = []
    for body, cells in rep.scenes():
        cg = rep.mrays("peer.cgal", body, cells, 1)
        br = rep.mrays("peer.brute", body, cells, 1)
        if cg is None and br is None:
            continue
        umbra = rep.mrays("ray.umbra", body, cells, 1)
        raw16 = rep.mrays("ray.raw16", body, cells, 1)
        rows.append([body, f"{cells}^2", fmt(umbra), fmt(raw16), fmt(cg), fmt(br), fmt(ratio(umbra, cg)),
                     fmt(ratio(raw16, cg)), fmt(ratio(umbra, br)),
                     f"{fmt(rep.counter('disagree', 'peer.cgal', body, cells, 1), 3)} / "
                     f"{fmt(rep.counter('disagree', 'peer.brute', body, cells, 1), 3)}"])
    section(out, "Peers on the same rays (Mrays/s, 1 thread; the peers trace an even subsample)",
            ["body", "cells", "Umbra", "raw16", "CGAL AABB", "brute force", "Umbra / CGAL",
             "raw16 / CGAL", "Umbra / brute", "disagree CGAL / brute"], rows)

    # Receivers (issue 18): faces + panels per step, both solvers, rays at several face densities.
    rows = []
    for body in sorted({b for (g, b, _, _) in runs if g == "faces.proj"}):
        proj = rep.seconds("faces.proj", body, 0, 1)
        proj_panels = rep.seconds("panels.proj", body, 0, 1)
        ray_panels = rep.seconds("panels.ray", body, 0, 1)
        receivers = rep.counter("receivers", "faces.proj", body, 0, 1)
        rows.append([body, fmt(receivers, 3), "projection (exact)", fmt(ms(proj_panels)), fmt(ms(proj)), "", "0", "",
                     ""])
        for density in (400, 2500, 10000):
            group = f"faces.ray{density}"
            t = rep.seconds(group, body, 0, 1)
            if t is None:
                continue
            face_rays = rep.counter("face_rays", group, body, 0, 1)
            per_40k = (t - ray_panels) * 40000.0 / face_rays if face_rays and ray_panels is not None else None
            rows.append([body, fmt(receivers, 3), f"rays, {density}/m^2", fmt(ms(ray_panels)), fmt(ms(t)),
                         fmt(face_rays, 3), fmt(rep.counter("max_err_m2", group, body, 0, 1), 3),
                         fmt(ratio(t, proj)), fmt(ms(per_40k))])
    section(out, "Receivers: every body face and panel side with the panels (ms per step, 1 thread)",
            ["scene", "receivers", "solver", "panels only", "faces + panels", "face rays",
             "max lit-area error m^2", "rays / projection", "ms per 40k face rays"], rows)

    # The receivers over a turn of the Sun (the default spacecraft, projection, faces_bench.cpp).
    panels_turn = rep.seconds("panels.proj.turn", "default", 0, 1)
    faces_turn = rep.seconds("faces.proj.turn", "default", 0, 1)
    if panels_turn is not None and faces_turn is not None:
        out.append("## Receivers over a turn of the Sun: the default spacecraft, projection (ms per step, 1 thread)\n")
        out.append(table(["receivers", "panels only", "faces + panels", "the faces' cost"],
                         [[fmt(rep.counter("receivers", "faces.proj.turn", "default", 0, 1), 3), fmt(ms(panels_turn)),
                           fmt(ms(faces_turn)), fmt(ms(faces_turn - panels_turn))]]))
        out.append("")

    # The power model's step (power_bench.cpp): 1000 strings of 20 cells, a bypass diode per cell.
    rows = []
    for group, label in (("power.lit", "fully lit"), ("power.shaded", "slanted shadow edge")):
        for threads in (1, 2):
            t = rep.seconds(group, "panel200x100", 0, threads)
            if t is not None:
                rows.append([label, str(threads),
                             fmt(rep.counter("distinct_strings", group, "panel200x100", 0, threads), 3), fmt(ms(t))])
    section(out, "The power model's step: a 200 x 100-cell panel in 1000 strings (ms per step)",
            ["lit fractions", "threads", "distinct strings", "ms"], rows)

    # 6. Whole runs.
    rows = []
    for (group, label, cells, threads), r in sorted(runs.items()):
        if not group.startswith("run."):
            continue
        rows.append([group[4:], label, str(cells) if cells else "file", str(threads), fmt(r["seconds"]),
                     fmt(r.get("steps"), 3), fmt(r["items_per_second"] / 1e3 if "items_per_second" in r else None)])
    if args.cli:
        with open(args.cli) as f:
            cli = json.load(f)
        for c in cli:
            rows.append([c["method"] + " (umbra run CLI)", c["label"], str(c.get("cells", "file")), "2",
                         fmt(c["seconds"]), fmt(c.get("steps"), 3),
                         fmt(c["steps"] / c["seconds"] / 1e3 if c.get("steps") else None)
                         + f"; peak RSS {c['max_rss_mb']:.0f} MB"
                         + (f" ({c['baseline_rss_mb']:.0f} MB of it the program and its libraries)"
                            if "baseline_rss_mb" in c else "")])
    section(out, "Whole runs at 60 s steps (engine through run_simulation; CLI with CSV output)",
            ["solver", "span", "cells", "threads", "seconds", "steps", "k steps/s"], rows)

    # Goals (issue 5).
    def goal(text, value, target, higher=True, unit="x"):
        ok = value is not None and (value >= target if higher else value <= target)
        summary["goals"].append({"goal": text, "value": value, "target": target, "met": ok})
        mark = "met" if ok else ("NOT met" if value is not None else "not measured")
        return [text, (fmt(value) + unit) if value is not None else "-", ("≥ " if higher else "≤ ") + fmt(target) + unit, mark]

    g = []
    for body, target in (("sphere100k", 0.9), ("box12", 0.8)):
        v = ratio(rep.mrays("ray.umbra", body, 1000, 1), rep.mrays("ray.raw16", body, 1000, 1))
        summary["ratios"][f"umbra_over_raw16/{body}"] = v
        g.append(goal(f"Umbra ray step / raw rtcOccluded16, {body}, 1000^2", v, target))
    for body in ("box12", "sphere100k"):
        v = ratio(rep.mrays("ray.umbra", body, 1000, 2), rep.mrays("ray.umbra", body, 1000, 1))
        summary["ratios"][f"umbra_2t_over_1t/{body}"] = v
        g.append(goal(f"Umbra ray step 2 threads / 1 thread, {body}, 1000^2", v, 1.8))
    for body, cells in rep.scenes():
        if cells != 1000 or body in TRACKING_BODIES:
            continue
        ray = rep.seconds("ray.umbra", body, 1000, 1)
        v = ratio(ray, rep.seconds("proj.area", body, 1000, 1))
        summary["ratios"][f"ray_over_projection_area/{body}"] = v
        g.append(goal(f"ray step 1000^2 / projection area step, {body}", v, 100))
        v = ratio(ray, rep.seconds("proj.cells", body, 1000, 1))
        summary["ratios"][f"ray_over_projection_cells/{body}"] = v
        g.append(goal(f"ray step 1000^2 / projection exact cells step, {body}", v, 10))
    for body in ("box12",):
        v = ratio(rep.counter("rays", "ray.umbra", body, 1000, 1), rep.counter("rays", "ray.adaptive", body, 1000, 1))
        summary["ratios"][f"adaptive_fewer_rays/{body}"] = v
        g.append(goal(f"adaptive: fewer rays, default-like scene ({body}), 1000^2", v, 10))
        v = ratio(rep.seconds("ray.umbra", body, 1000, 1), rep.seconds("ray.adaptive", body, 1000, 1))
        summary["ratios"][f"adaptive_speedup/{body}"] = v
        g.append(goal(f"adaptive: faster per step, default-like scene ({body}), 1000^2", v, 5))
    for body in ("box12", "sphere100k"):
        v = ratio(rep.mrays("ray.umbra", body, 1000, 1), rep.mrays("peer.cgal", body, 1000, 1))
        summary["ratios"][f"umbra_over_cgal/{body}"] = v
    year_p = rep.seconds("run.projection", "year", 0, 2)
    year_r = rep.seconds("run.raytrace", "year", 100, 2)
    if args.cli:
        for c in cli:
            if c["label"] == "year" and c["method"] == "projection":
                g.append(goal("year at 60 s, projection, `umbra run` CLI, 2 cores [s]", c["seconds"], 10, False, " s"))
            if c["label"] == "year" and c["method"] == "raytrace":
                g.append(goal("year at 60 s, raytrace 100^2, `umbra run` CLI, 2 cores [s]", c["seconds"], 60, False, " s"))
            if c["label"] == "year":
                g.append(goal(f"peak memory of the year run ({c['method']}) [MB]", c["max_rss_mb"], 100, False, " MB"))
                if "baseline_rss_mb" in c:
                    g.append(goal(f"year run ({c['method']}): peak RSS above the process's own baseline [MB]",
                                  c["max_rss_mb"] - c["baseline_rss_mb"], 100, False, " MB"))
    g.append(goal("year at 60 s, projection, engine only, 2 threads [s]", year_p, 10, False, " s"))
    g.append(goal("year at 60 s, raytrace 100^2, engine only, 2 threads [s]", year_r, 60, False, " s"))
    out.append("## Goals of issue 5\n")
    out.append(table(["goal", "measured", "target", ""], g))
    out.append("")

    # Issue 16: the realistic scenes.
    rows = []
    area_ratios = []
    g16 = []
    for body in TRACKING_BODIES:
        ray = rep.seconds("ray.umbra.area", body, 1000, 1) or rep.seconds("ray.umbra", body, 1000, 1)
        area = rep.seconds("proj.area", body, 1000, 1)
        cl = rep.seconds("proj.cells", body, 1000, 1)
        if ray is None and area is None:
            continue
        rows.append([body, fmt(rep.counter("triangles", "proj.area", body, 1000, 1), 3),
                     fmt(ray * 1e3 if ray else None), fmt(area * 1e3 if area else None), fmt(cl * 1e3 if cl else None),
                     fmt(ratio(ray, area)), fmt(ratio(ray, cl)),
                     fmt(rep.counter("lit_fraction", "proj.area", body, 1000, 1), 6),
                     fmt(ray_lit_fraction(rep, body), 6)])
        if body in REALISTIC_BODIES:
            v = ratio(ray, area)
            summary["ratios"][f"ray_over_projection_area/{body}"] = v
            if v is not None:
                area_ratios.append(v)
            g16.append(goal(f"ray step / projection area step, {body}, 1000^2", v, 10))
            v = ratio(ray, cl)
            summary["ratios"][f"ray_over_projection_cells/{body}"] = v
            g16.append(goal(f"ray step / projection exact cells step, {body}, 1000^2", v, 3))
    if rows:
        section(out, "Realistic scenes: the wing's plane through the body (1000^2 cells, 1 thread)",
                ["body", "triangles", "ray step ms", "projection area ms", "projection cells ms",
                 "ray / proj area", "ray / proj cells", "lit fraction (proj)", "lit fraction (rays)"], rows)
        if area_ratios:
            median = statistics.median(area_ratios)
            summary["ratios"]["ray_over_projection_area/median"] = median
            g16.append(goal("ray step / projection area step, median of the realistic scenes", median, 30))
        # The same scenes over an orbit (bench_scenes.hpp, tracking_orbit()): a new Sun every step,
        # as `umbra run` gives them, so what a step touches is not left in cache by the last one.
        orows = []
        orbit_ratios = []
        for body in TRACKING_BODIES:
            ray = rep.seconds("ray.orbit", body, 1000, 1)
            proj = rep.seconds("proj.orbit", body, 1000, 1)
            fine = rep.seconds("proj.orbit5s", body, 1000, 1)
            if ray is None and proj is None:
                continue
            v = ratio(ray, proj)
            orows.append([body, fmt(ray * 1e3 if ray else None), fmt(proj * 1e3 if proj else None), fmt(v),
                          fmt(fine * 1e3 if fine else None), fmt(ratio(ray, fine)),
                          fmt(rep.counter("mean_lit_fraction", "proj.orbit", body, 1000, 1), 6),
                          fmt(rep.counter("mean_lit_fraction", "ray.orbit", body, 1000, 1), 6)])
            if body in REALISTIC_BODIES:
                summary["ratios"][f"orbit_ray_over_projection/{body}"] = v
                g16.append(goal(f"over an orbit, ray step / projection area step, {body}", v, 10))
                if v is not None:
                    orbit_ratios.append(v)
        section(out, "Realistic scenes over an orbit (a new Sun every step; 1000^2 cells, 1 thread)",
                ["body", "ray step ms", "projection area ms", "ray / proj",
                 "projection, 5 s steps ms", "ray / proj, 5 s steps", "mean lit fraction (proj)",
                 "mean lit fraction (rays)"], orows)
        if orbit_ratios:
            median = statistics.median(orbit_ratios)
            summary["ratios"]["orbit_ray_over_projection/median"] = median
            g16.append(goal("over an orbit, ray step / projection area step, median", median, 30))
        # The contour alone, updated every step against walked every step (ContourShadow's
        # coherent angle): 95, 285, 1140 steps an orbit are 3.8, 1.3 and 0.32 deg a step.
        crows = []
        for body in TRACKING_BODIES:
            row = [body]
            for steps in (95, 285, 1140):
                walk = rep.seconds(f"contour.walk{steps}", body, 1000, 1)
                update = rep.seconds(f"contour.update{steps}", body, 1000, 1)
                row += [fmt(walk * 1e3 if walk else None), fmt(update * 1e3 if update else None),
                        fmt(ratio(update, walk))]
            if any(c is not None and c != fmt(None) for c in row[1:]):
                crows.append(row)
        section(out, "The contour over an orbit: updated from the last step against walked (ms a step, 1 thread)",
                ["body"] + [f"{h}, {d}" for d in ("3.8 deg", "1.3 deg", "0.32 deg")
                            for h in ("walk", "update", "update / walk")], crows)
        # The work of a 60 s step: the whole contour walked against the walk for the wing alone
        # (classify_for, what the solver takes for one panel), from the benchmarks' work counters.
        wrows = []
        for body in TRACKING_BODIES:
            walk = rep.seconds("contour.walk95", body, 1000, 1)
            near = rep.seconds("contour.near95", body, 1000, 1)
            if walk is None or near is None:
                continue
            def both(name):
                return (f"{fmt(rep.counter(name, 'contour.walk95', body, 1000, 1), 4)} / "
                        f"{fmt(rep.counter(name, 'contour.near95', body, 1000, 1), 4)}")
            wrows.append([body, fmt(walk * 1e3), fmt(near * 1e3), fmt(ratio(walk, near))] +
                         [both(n) for n in ("cone_nodes", "cross_edges", "contour", "box_nodes", "cut_faces", "arcs")] +
                         [fmt(rep.counter("outer_nodes", "contour.near95", body, 1000, 1), 4),
                          fmt(rep.counter("chords", "contour.near95", body, 1000, 1), 4)])
        section(out, "A 60 s step's contour and loops: the whole contour walked / the walk for the wing alone (1 thread)",
                ["body", "whole ms", "wing alone ms", "whole / alone", "cone nodes", "cross edges",
                 "contour half-edges", "box nodes", "faces cut", "arcs", "nodes left beyond the window",
                 "chords"], wrows)
        for shape in ("sphere", "torus"):
            v = ratio(rep.seconds("proj.area", f"cad_{shape}100k", 1000, 1),
                      rep.seconds("proj.area", f"cad_{shape}10k", 1000, 1))
            summary["ratios"][f"projection_100k_over_10k/{shape}"] = v
            g16.append(goal(f"projection area step at 100k / at 10k triangles, {shape}", v, 4, False))
        if args.cli_steps:
            with open(args.cli_steps) as f:
                steps = json.load(f)
            by = {(c["body"], c["method"]): c["step_seconds"] for c in steps}
            crows = []
            cli_ratios = []
            for body in REALISTIC_BODIES:
                ray, proj = by.get((body, "raytrace")), by.get((body, "projection"))
                if ray is None and proj is None:
                    continue
                v = ratio(ray, proj)
                crows.append([body, fmt(ray * 1e3 if ray else None), fmt(proj * 1e3 if proj else None), fmt(v)])
                summary["ratios"][f"cli_ray_over_projection/{body}"] = v
                g16.append(goal(f"`umbra run` step, ray / projection, {body}", v, 10))
                if v is not None:
                    cli_ratios.append(v)
            section(out, "Realistic scenes through `umbra run` (marginal step: 621 minus 21 steps, 1 thread)",
                    ["body", "ray step ms", "projection step ms", "ray / projection"], crows)
            if cli_ratios:
                median = statistics.median(cli_ratios)
                g16.append(goal("`umbra run` step, ray / projection, median", median, 30))
        if args.cli_year_mesh:
            with open(args.cli_year_mesh) as f:
                year = json.load(f)
            if year.get("solved_seconds") is not None:
                out.append("## A year at 60 s with the 100k sphere for a body (`umbra run`, projection, two 100 x 50-cell wings, 2 threads)\n")
                out.append(table(["steps", "solved in (s)", "whole command, wall (s)"],
                                 [[str(year["steps"]), fmt(year["solved_seconds"]), fmt(year["wall_seconds"])]]))
                out.append("")
                summary["ratios"]["year_sphere100k_solved_seconds"] = year["solved_seconds"]
                g16.append(goal("a year at 60 s, cad_sphere100k, projection, 2 threads: `solved` time",
                                year["solved_seconds"], 10, False, " s"))
        out.append("## Goals of issue 16\n")
        out.append(table(["goal", "measured", "target", ""], g16))
        out.append("")

    print("\n".join(out))
    if args.summary:
        with open(args.summary, "w") as f:
            json.dump(summary, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
